// Hostile input to render's options and to the simulate folders that `report --from` and
// `render --from` read back (issue 12): every case is bad input, exit 2, one located line naming
// the option or the file, and nothing written.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../helpers.h"

namespace fs = std::filesystem;
using wwtest::run_cli;

namespace {
// the shipped EN 50318 scene shortened to 400 m with the fast stiffness model, 10 frames/s
std::string short_scene() {
  return "'" + wwtest::scene_path("en50318_2002_250.toml") +
         "' --set 'run.model=\"stiffness\"' --set run.end_m=400 --set render.fps=10 --quiet";
}

// one `simulate --frames` folder of the short scene per process (its own: CTest runs the cases
// in parallel processes), copied by each case and removed at exit
const std::string& sim_folder() {
  struct Folder {
    std::string root;
    ~Folder() {
      std::error_code ec;
      fs::remove_all(root, ec);
    }
  };
  static const Folder folder{wwtest::temp_dir("readback_sim_" + std::to_string(::getpid()))};
  static const std::string dir = [] {
    const auto r = run_cli("simulate " + short_scene() + " --frames -o '" + folder.root + "/sim'");
    REQUIRE(r.code == 0);
    return folder.root + "/sim";
  }();
  return dir;
}

// a fresh copy of the folder to tamper with
std::string copy_of_sim(const std::string& name) {
  const std::string dir = wwtest::temp_dir("readback_" + name);
  fs::copy(sim_folder(), dir + "/sim", fs::copy_options::recursive);
  return dir;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// the error lines of a run
std::vector<std::string> errors(const wwtest::CliRun& r) {
  std::vector<std::string> out;
  for (const auto& l : lines_of(r.err))
    if (l.find(": error: ") != std::string::npos) out.push_back(l);
  return out;
}

// report --from and render --from of a tampered folder: exit 2, one problem, located at `where`
// (the file's name in the folder, with its line and column when it has them) and containing
// `what`, no output folder
void refused(const std::string& dir, const std::string& where, const std::string& what) {
  struct Command {
    std::string name, args;
  };
  const std::vector<Command> commands{
      {"report", "report " + short_scene() + " --no-animation --from '" + dir + "/sim' -o '" + dir + "/out_report'"},
      {"render",
       "render " + short_scene() + " --width 320 --height 180 --from '" + dir + "/sim' -o '" + dir + "/out_render'"}};
  for (const auto& c : commands) {
    INFO(c.name << ": " << c.args);
    const auto r = run_cli(c.args);
    INFO(r.err);
    CHECK(r.code == 2);
    const auto errs = errors(r);
    REQUIRE(errs.size() == 1);
    CHECK(errs[0].rfind(dir + "/sim/" + where, 0) == 0);
    CHECK(errs[0].find(what) != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/out_" + c.name));
  }
}
}  // namespace

TEST_CASE("readback: render --fps/--width/--height are scene keys: bad values exit 2 at the option", "[readback]") {
  struct Case {
    std::string args, where;
  };
  // each crashed, ran away, or was silently replaced by the scene's value before
  const std::vector<Case> cases{
      {"--fps inf", "--fps: error: render.fps: expected an integer, got a number (an integer >= 1 and <= 240 1/s)"},
      {"--fps nan", "--fps: error: render.fps: expected an integer, got a number (an integer >= 1 and <= 240 1/s)"},
      {"--fps 1e9", "--fps: error: render.fps: 1000000000 is out of range (an integer >= 1 and <= 240 1/s)"},
      {"--fps 0", "--fps: error: render.fps: 0 is out of range (an integer >= 1 and <= 240 1/s)"},
      {"--fps -1", "--fps: error: render.fps: -1 is out of range (an integer >= 1 and <= 240 1/s)"},
      {"--fps 12.5", "--fps: error: render.fps: expected an integer, got a number (an integer >= 1 and <= 240 1/s)"},
      {"--fps abc", "--fps: error: render.fps: cannot read 'abc' as a TOML value"},
      {"--width -2", "--width: error: render.width_px: -2 is out of range (an integer >= 16 and <= 7680 px)"},
      {"--width 100000 --height 100000",
       "--width: error: render.width_px: 100000 is out of range (an integer >= 16 and <= 7680 px)"},
      {"--width 321", "--width: error: render.width_px: must be even (321)"},
  };
  const std::string dir = wwtest::temp_dir("readback_options");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    DYNAMIC_SECTION(c.args) {
      const std::string out = dir + "/out" + std::to_string(i);
      const auto r = run_cli("render " + short_scene() + " " + c.args + " -o '" + out + "'");
      INFO(r.err);
      CHECK(r.code == 2);
      CHECK(r.err.find(c.where) != std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
  SECTION("both sizes wrong: both reported, each at its option") {
    const auto r = run_cli("render " + short_scene() + " --width 100000 --height 100000 -o '" + dir + "/both'");
    CHECK(r.code == 2);
    CHECK(r.err.find("--height: error: render.height_px: 100000 is out of range (an integer >= 16 and <= 4320 px)") !=
          std::string::npos);
    CHECK(errors(r).size() == 2);
  }
  SECTION("a --set of the key alone stays located at --set") {
    const auto r = run_cli("render " + short_scene() + " --set render.fps=0 -o '" + dir + "/set'");
    CHECK(r.code == 2);
    CHECK(r.err.find("--set: error: render.fps: 0 is out of range") != std::string::npos);
  }
}

TEST_CASE("readback: render refuses more frames or pixels than the budget before running", "[readback]") {
  const std::string dir = wwtest::temp_dir("readback_budget");
  // the whole EN 50318 line at 250 km/h (8.6 s): 240 fps at 7680 x 4320 is 2074 frames of 33 Mpx
  const auto r =
      run_cli("render '" + wwtest::scene_path("en50318_2002_250.toml") +
              "' --set 'run.model=\"stiffness\"' --fps 240 --width 7680 --height 4320 --quiet -o '" + dir + "/out'");
  INFO(r.err);
  CHECK(r.code == 2);
  CHECK(r.err.find("--fps: error: render: ") != std::string::npos);
  CHECK(r.err.find("frames (") != std::string::npos);
  CHECK(r.err.find("over the budget (at most 10000 frames and 1e+10 pixels") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
}
