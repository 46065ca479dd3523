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

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// the error lines of a run
std::vector<std::string> errors(const wwtest::CliRun& r) {
  std::vector<std::string> out;
  for (const auto& l : wwtest::lines_of(r.err))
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
      {"--fps 12.5", "--fps: error: render.fps: 12.5 is not an integer (an integer >= 1 and <= 240 1/s)"},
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

TEST_CASE("readback: an untampered simulate folder is read back", "[readback]") {
  const std::string dir = copy_of_sim("good");
  auto r = run_cli("report " + short_scene() + " --no-animation --from '" + dir + "/sim' -o '" + dir + "/rep'");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(fs::exists(dir + "/rep/index.html"));
  // without frames.bin the wire shapes come from wire_shapes.csv
  fs::remove(dir + "/sim/frames.bin");
  r = run_cli("report " + short_scene() + " --no-animation --from '" + dir + "/sim' -o '" + dir + "/rep2'");
  CHECK(r.code == 0);
  CHECK(wwtest::read_file(dir + "/rep2/index.html").find("wire_shapes.png") != std::string::npos);
}

TEST_CASE("readback: wire_shapes.csv with rows out of order", "[readback]") {
  const std::string dir = copy_of_sim("shapes_swapped");
  fs::remove(dir + "/sim/frames.bin");  // the wire shapes are read from wire_shapes.csv only without it
  auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/wire_shapes.csv"));
  REQUIRE(rows.size() > 20);
  // two stations of the first snapshot swapped: each snapshot must still cover every station in order
  std::swap(rows[5], rows[6]);
  write(dir + "/sim/wire_shapes.csv", wwtest::join_lines(rows));
  refused(dir, "wire_shapes.csv:6:", "position_m: row 5:");
}

TEST_CASE("readback: wire_shapes.csv with a row of another snapshot moved in", "[readback]") {
  const std::string dir = copy_of_sim("shapes_moved");
  fs::remove(dir + "/sim/frames.bin");
  auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/wire_shapes.csv"));
  // the last row (the last snapshot) moved to the front: a snapshot one station too long before
  const std::string last = rows.back();
  rows.pop_back();
  rows.insert(rows.begin() + 1, last);
  write(dir + "/sim/wire_shapes.csv", wwtest::join_lines(rows));
  refused(dir, "wire_shapes.csv:2:1", "time_s: row 1:");
}

TEST_CASE("readback: series.csv cut mid-file", "[readback]") {
  SECTION("at a row's end: too few rows") {
    const std::string dir = copy_of_sim("series_rows");
    auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/series.csv"));
    rows.resize(rows.size() / 2);
    write(dir + "/sim/series.csv", wwtest::join_lines(rows));
    refused(dir, "series.csv", "the file is cut");
  }
  SECTION("inside a number of a row's last cell: the row has all its cells but no line end") {
    const std::string dir = copy_of_sim("series_cut");
    const std::string text = wwtest::read_file(dir + "/sim/series.csv");
    const std::size_t eol = text.find('\n', text.size() / 2);
    write(dir + "/sim/series.csv", text.substr(0, eol - 2));
    refused(dir, "series.csv", "row: the last row has no line end: the file is cut");
  }
}

TEST_CASE("readback: series.csv with a NaN cell", "[readback]") {
  const std::string dir = copy_of_sim("series_nan");
  auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/series.csv"));
  // row 10 (line 11): its contact force (column 3) replaced
  std::vector<std::string> cells;
  std::stringstream ss(rows[10]);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  const int col = static_cast<int>(cells[0].size() + cells[1].size() + 2) + 1;
  cells[2] = "nan";
  rows[10] = cells[0];
  for (std::size_t i = 1; i < cells.size(); ++i) rows[10] += "," + cells[i];
  write(dir + "/sim/series.csv", wwtest::join_lines(rows));
  refused(dir, "series.csv:11:" + std::to_string(col), "p0_contact_force_N: row 10: 'nan' is not a finite number");
}

TEST_CASE("readback: series.csv with its rows reversed", "[readback]") {
  const std::string dir = copy_of_sim("series_reversed");
  auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/series.csv"));
  std::reverse(rows.begin() + 1, rows.end());
  write(dir + "/sim/series.csv", wwtest::join_lines(rows));
  refused(dir, "series.csv:2:1", "time_s: row 1:");
}

TEST_CASE("readback: series.csv with a column renamed", "[readback]") {
  const std::string dir = copy_of_sim("series_header");
  auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/series.csv"));
  rows[0].replace(rows[0].find("p0_contact_force_N"), 18, "p0_contact_force_kN");
  write(dir + "/sim/series.csv", wwtest::join_lines(rows));
  refused(dir,
          "series.csv:1:", "header: column 3 is 'p0_contact_force_kN', where simulate writes 'p0_contact_force_N'");
}

TEST_CASE("readback: supports.csv cut", "[readback]") {
  const std::string dir = copy_of_sim("supports_cut");
  auto rows = wwtest::lines_of(wwtest::read_file(dir + "/sim/supports.csv"));
  REQUIRE(rows[0].find("support_at_") != std::string::npos);
  rows.resize(rows.size() - 100);
  write(dir + "/sim/supports.csv", wwtest::join_lines(rows));
  refused(dir, "supports.csv", "the file is cut");
}

TEST_CASE("readback: frames.bin announcing a huge snapshot count", "[readback]") {
  const std::string dir = copy_of_sim("frames_huge");
  std::string bin = wwtest::read_file(dir + "/sim/frames.bin");
  const std::size_t eol = bin.find('\n');
  std::istringstream header(bin.substr(0, eol));
  std::vector<std::string> words;
  for (std::string w; header >> w;) words.push_back(w);
  REQUIRE(words.size() == 7);
  words[3] = "999999999999999";  // would be petabytes of snapshots
  std::string line;
  for (const auto& w : words) line += (line.empty() ? "" : " ") + w;
  write(dir + "/sim/frames.bin", line + bin.substr(eol));
  refused(dir, "frames.bin:1:1", "header: 999999999999999 snapshots of");
}

TEST_CASE("readback: frames.bin truncated", "[readback]") {
  const std::string dir = copy_of_sim("frames_cut");
  const std::string bin = wwtest::read_file(dir + "/sim/frames.bin");
  write(dir + "/sim/frames.bin", bin.substr(0, bin.size() - 1000));
  refused(dir, "frames.bin:1:1", "the file is cut or edited");
}

TEST_CASE("readback: frames.bin with two snapshots swapped", "[readback]") {
  const std::string dir = copy_of_sim("frames_swapped");
  std::string bin = wwtest::read_file(dir + "/sim/frames.bin");
  // the header's counts give the layout
  std::istringstream header(bin.substr(0, bin.find('\n')));
  std::string magic;
  std::size_t version = 0, n = 0, count = 0, nd = 0, mw = 0, sw = 0;
  header >> magic >> version >> n >> count >> nd >> mw >> sw;
  REQUIRE(count > 3);
  const std::size_t body = bin.find('\n') + 1 + n * 8, snap = 8 + 4 * (n * (1 + mw + sw) + nd);
  REQUIRE(bin.size() == body + count * snap);
  const std::string first = bin.substr(body + snap, snap);
  bin.replace(body + snap, snap, bin.substr(body + 2 * snap, snap));
  bin.replace(body + 2 * snap, snap, first);
  write(dir + "/sim/frames.bin", bin);
  refused(dir, "frames.bin", "snapshot[1]: at t = ");
}
