// wirewave plot [SCENE] -o DIR [--from SIMDIR]: run the scene (or read a simulate folder) and
// write its standard figures as PNG and SVG.
#include <cstdio>
#include <memory>

#include "common.h"
#include "subcommands.h"
#include "wirewave/output.h"
#include "wirewave/plots.h"
#include "wirewave/simulate.h"

namespace wirewave::cli {

namespace {
struct PlotArgs : SceneArgs {
  std::string out_dir, from_dir;
};

int plot(const PlotArgs& args) {
  // the scene: the one given, with --from alone the folder's own, else the bundled default
  const SceneArgs scene_args = with_folder_scene(args, args.from_dir);
  const std::vector<std::string> inputs = {scene_path_of(scene_args), args.from_dir};
  check_output_dir(args.out_dir, inputs);  // refused before the run, not after it
  const CompletedRun run =
      args.from_dir.empty() ? run_scene(scene_args, "simulate") : reuse_run(scene_args, args.from_dir);
  const auto figures = standard_figures(run.model, run.rec, run.eval);
  write_dir_atomically(
      args.out_dir,
      [&](const std::string& dir) {
        for (const auto& nf : figures) {
          write_figure_png(nf.figure, dir + "/" + nf.name + ".png");
          write_figure_svg(nf.figure, dir + "/" + nf.name + ".svg");
        }
      },
      inputs);
  if (!args.quiet) std::printf("wrote %zu figures (PNG and SVG) to %s\n", figures.size(), args.out_dir.c_str());
  return 0;
}
}  // namespace

void register_plot(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<PlotArgs>();
  auto* sub = app.add_subcommand("plot", "run a scene and write its figures (PNG and SVG)");
  add_scene_args(sub, *args, false);
  sub->add_option("-o,--output", args->out_dir,
                  "output folder: new, empty or an earlier wirewave output (replaced as a whole when it succeeds)")
      ->required();
  add_from_option(sub, args->from_dir, "plot");
  sub->callback([&run, args] { run = [args] { return guarded([&] { return plot(*args); }); }; });
}

}  // namespace wirewave::cli
