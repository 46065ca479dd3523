// wirewave simulate SCENE -o DIR: run the model and write series.csv, metrics.json, elasticity.csv.
#include <cstdio>
#include <memory>

#include "common.h"
#include "subcommands.h"
#include "wirewave/metrics.h"
#include "wirewave/output.h"
#include "wirewave/simulate.h"
#include "wirewave/wave.h"

namespace wirewave::cli {

namespace {
struct SimulateArgs : SceneArgs {
  std::string out_dir;
  bool frames = false;
  bool fail_on_verdict = false;
};

int simulate_cmd(const SimulateArgs& args) {
  const std::vector<std::string> inputs = {scene_path_of(args)};
  check_output_dir(args.out_dir, inputs);  // refused before the run, not after it
  const CompletedRun run = run_scene(args, "simulate", args.frames);
  const SceneDesc& scene = run.scene;
  const Model& m = run.model;
  const Recording& rec = run.rec;
  const Metrics& mt = run.eval.metrics;
  write_dir_atomically(
      args.out_dir, [&](const std::string& dir) { write_simulation_files(dir, m, rec, run.eval, args.frames); },
      inputs);
  if (args.quiet) return verdict_exit(run.eval.verdict, args.fail_on_verdict, true);
  std::printf("%s: %s model, %.1f km/h, %.2f s simulated in %.3f s (real-time factor %.0f)\n", scene.name.c_str(),
              name_of(scene.run.model), scene.run.speed_kmh, m.duration_s(), rec.wall_time_s,
              m.duration_s() / std::max(rec.wall_time_s, 1e-9));
  std::printf("window %.1f-%.1f m, force low-passed at %.0f Hz\n", scene.analysis.window_start_m,
              scene.analysis.window_end_m, scene.analysis.lowpass_hz);
  if (scene.run.moving_window_s > 0)
    std::printf(
        "moving window (an approximation, docs/lines.md): the line computed from %.0f m behind the heads to "
        "%.0f m ahead of them\n",
        kMovingWindowBehindShare * moving_window_reach_m(scene), moving_window_reach_m(scene));
  std::printf("%-12s %8s %8s %9s %9s %8s %8s %7s %10s\n", "pantograph", "Fm [N]", "sd [N]", "Fm+3sd", "Fm-3sd",
              "max [N]", "min [N]", "loss %", "uplift mm");
  for (const auto& p : mt.pantographs)
    std::printf("%-12s %8.1f %8.1f %9.1f %9.1f %8.1f %8.1f %7.2f %10.1f\n", p.name.c_str(), p.mean_force_N,
                p.std_force_N, p.stat_max_force_N, p.stat_min_force_N, p.max_force_N, p.min_force_N,
                p.contact_loss_percent, 1000 * p.max_support_uplift_m);
  std::printf(
      "wrote %s/{series.csv,metrics.json,spans.csv,elasticity.csv%s} (and supports.csv, wire_shapes.csv, run.toml%s "
      "for `--from`)\n",
      args.out_dir.c_str(), m.line().form_found ? ",droppers.csv" : "", args.frames ? ", frames.bin" : "");
  return verdict_exit(run.eval.verdict, args.fail_on_verdict, false);
}
}  // namespace

void register_simulate(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand("simulate", "run a scene and write series.csv, metrics.json, elasticity.csv");
  add_scene_args(sub, *args);
  sub->add_option("-o,--output", args->out_dir,
                  "output folder: new, empty or an earlier wirewave output (replaced as a whole when the run succeeds)")
      ->required();
  sub->add_flag("--frames", args->frames,
                "also keep the wire field around every frame time (render.fps) in frames.bin, for render --from and "
                "report --from with its animation");
  add_fail_on_verdict(sub, args->fail_on_verdict);
  sub->callback([&run, args] { run = [args] { return guarded([&] { return simulate_cmd(*args); }); }; });
}

}  // namespace wirewave::cli
