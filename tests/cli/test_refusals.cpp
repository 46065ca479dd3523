// Runs that cannot finish or cannot mean anything are refused before they start (issue 12):
// the cost estimate against what a run really takes, the budget and --no-budget, a run of one
// step, a window too short for the low-pass filter, a contact spring the step cannot follow.
#include <catch2/catch.hpp>
#include <filesystem>

#include "../helpers.h"
#include "wirewave/model.h"
#include "wirewave/run_cost.h"
#include "wirewave/scene.h"

namespace fs = std::filesystem;
using wwtest::run_cli;

TEST_CASE("run cost: the estimate counts the steps and unknowns the model builds", "[cost]") {
  for (const char* model : {"fe", "string_modal", "stiffness"}) {
    INFO(model);
    const auto scene = wirewave::load_scene(wwtest::scene_path("en50318_2002_250.toml"),
                                            {wirewave::parse_override(std::string("run.model=\"") + model + "\"")});
    const wirewave::RunCost c = wirewave::estimate_run_cost(scene);
    const wirewave::Model m = wirewave::build_model(scene);
    // steps: the same formula before rounding; unknowns: fe's mesh counted from the element
    // length (exact but for the stations droppers add), the string's modes exactly
    CHECK(c.steps == Approx(static_cast<double>(m.steps())).epsilon(1e-6));
    if (std::string(model) != "stiffness") CHECK(c.unknowns == Approx(m.dofs()).epsilon(0.05));
    CHECK(c.window_samples == Approx(120.0 / (250 / 3.6) / m.sample_interval_s()).epsilon(1e-6));
  }
}

TEST_CASE("run cost: the output estimate is within a factor 2 of a simulate folder", "[cost]") {
  const std::string dir = wwtest::temp_dir("cost-output");
  const std::string scene = wwtest::scene_path("en50318_2002_250.toml");
  REQUIRE(run_cli("simulate '" + scene + "' --set 'run.model=\"stiffness\"' -o '" + dir + "/out' -q").code == 0);
  double bytes = 0;
  for (const auto& e : fs::directory_iterator(dir + "/out")) bytes += static_cast<double>(e.file_size());
  const auto c =
      wirewave::estimate_run_cost(wirewave::load_scene(scene, {wirewave::parse_override("run.model=\"stiffness\"")}));
  CHECK(c.output_bytes > bytes / 2);
  CHECK(c.output_bytes < bytes * 2);
}

TEST_CASE("run cost: beyond the budget refused with the estimate, --no-budget lifts it", "[cost]") {
  const std::string scene = "'" + wwtest::scene_path("en50318_2002_250.toml") + "'";
  // 1e-7 s with fe: 86 million steps of 4800 unknowns, hours
  auto r = run_cli("check " + scene + " --set run.time_step_s=1e-7");
  CHECK(r.code == 2);
  CHECK(r.err.find("--set: error: run.time_step_s: the run would need about") == 0);
  CHECK(r.err.find("h of computing (8.64e+07 steps x 4806 unknowns, fe model; budget 1 h)") != std::string::npos);
  CHECK(r.err.find("--no-budget") != std::string::npos);
  r = run_cli("check " + scene + " --set run.time_step_s=1e-7 --no-budget");
  CHECK(r.code == 0);
  CHECK(r.out.find("lifted by --no-budget") != std::string::npos);
  // simulate refuses it too, and writes nothing
  const std::string dir = wwtest::temp_dir("cost-budget");
  r = run_cli("simulate " + scene + " --set run.time_step_s=1e-7 -o '" + dir + "/out'");
  CHECK(r.code == 2);
  CHECK_FALSE(fs::exists(dir + "/out"));
  // a speed with absurdly many steps: refused whatever the budget
  r = run_cli("check " + scene + " --set run.speed_kmh=1e-300 --no-budget");
  CHECK(r.code == 2);
  CHECK(r.err.find("--set: error: run.speed_kmh: ") == 0);
}

TEST_CASE("run cost: a run of one step or a window shorter than the filter needs is refused", "[cost]") {
  const std::string scene = "'" + wwtest::scene_path("en50318_2002_250.toml") + "'";
  // 1 mm of run at 250 km/h is a fraction of one 0.5 ms step
  auto r = run_cli("check " + scene +
                   " --set run.start_m=300 --set run.end_m=300.001 --set analysis.window_start_m=300 "
                   "--set analysis.window_end_m=300.001");
  CHECK(r.code == 2);
  CHECK(r.err.find("run.end_m: the run is 0 time step(s) long (at least 2") != std::string::npos);
  // a 5 m window at 250 km/h lasts 72 ms: fewer than the 150 samples of three 20 Hz periods
  r = run_cli("check " + scene + " --set analysis.window_start_m=300 --set analysis.window_end_m=305");
  CHECK(r.code == 2);
  CHECK(r.err.find("analysis.window_end_m: the evaluation window holds 72 samples, fewer than the 150") !=
        std::string::npos);
  // with a 60 Hz cut-off 50 samples are enough
  CHECK(run_cli("check " + scene +
                " --set analysis.window_start_m=300 --set analysis.window_end_m=305 "
                "--set analysis.lowpass_hz=60")
            .code == 0);
}

TEST_CASE("run cost: a contact spring the time step cannot follow is refused, a marginal one warned", "[cost]") {
  const std::string scene = "'" + wwtest::scene_path("en50318_2002_250.toml") + "'";
  // 1e9 N/m on a 7.2 kg head: period 2 pi sqrt(7.2 / 1e9) = 0.533 ms, about one 0.5 ms step
  auto r = run_cli("check " + scene + " --set contact.stiffness_N_m=1e9");
  CHECK(r.code == 2);
  CHECK(r.err.find("contact.stiffness_N_m: the head of leading (m1 = 7.2 kg) on the contact spring (1e+09 N/m) has a "
                   "period of 0.0005331 s, 1.066 time steps") != std::string::npos);
  // 1e7 N/m: period 5.33 ms, 10.7 steps: runs, with a warning
  r = run_cli("check " + scene + " --set contact.stiffness_N_m=1e7");
  CHECK(r.code == 0);
  CHECK(r.out.find("warning          contact.stiffness_N_m:") != std::string::npos);
  // the shipped scene's own spring: 150 steps per period, no warning
  r = run_cli("check " + scene);
  CHECK(r.code == 0);
  CHECK(r.out.find("warning") == std::string::npos);
}

TEST_CASE("run cost: a video without ffmpeg is refused before the run (exit 2), PNG frames need none", "[cost]") {
  const std::string dir = wwtest::temp_dir("no-ffmpeg");
  const std::string scene = "'" + wwtest::scene_path("en50318_2002_250.toml") + "'";
  const std::string short_run =
      " --set 'run.model=\"stiffness\"' --set run.end_m=300 --set analysis.window_start_m=240 "
      "--set analysis.window_end_m=300 --width 160 --height 96 -q";
  // a PATH without ffmpeg (wirewave itself is started by its full path)
  auto r = run_cli("render " + scene + " --format mp4 -o '" + dir + "/video'" + short_run, "", "PATH=/nonexistent");
  CHECK(r.code == 2);
  CHECK(r.err.find("--format: error: --format: ffmpeg is not installed") == 0);
  CHECK_FALSE(fs::exists(dir + "/video"));
  r = run_cli("render " + scene + " --format png -o '" + dir + "/frames'" + short_run, "", "PATH=/nonexistent");
  CHECK(r.code == 0);
  CHECK(fs::exists(dir + "/frames/frame_00000.png"));
}
