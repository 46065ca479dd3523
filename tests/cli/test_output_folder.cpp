// Output folders (issue 12): wirewave replaces only a folder it wrote, never a user's file or
// folder, the working, home or root folder, or a folder holding its inputs; concurrent writers
// end in one whole result; a failed, refused or interrupted run leaves the previous result and
// no temporary folder; SIGTERM stops ffmpeg with the run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "../helpers.h"
#include "wirewave/error.h"
#include "wirewave/output_folder.h"

namespace fs = std::filesystem;
using wwtest::run_cli;

namespace {
// a short run of a small catenary: well under a second with the stiffness model
const std::string kShort =
    "--set 'run.model=\"stiffness\"' --set run.end_m=120 --set analysis.window_start_m=60 "
    "--set analysis.window_end_m=120 -q";

// every entry below `dir` with its contents (files) or "<dir>", for before/after comparisons
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out[fs::relative(e.path(), dir).string()] = e.is_directory() ? "<dir>" : wwtest::read_file(e.path().string());
  return out;
}

// a user's project: a scene, a subfolder with a thesis, a home folder
std::string make_project(const std::string& name) {
  const std::string p = wwtest::temp_dir(name);
  std::ofstream(p + "/my.toml") << wwtest::simple_scene(2);
  fs::create_directories(p + "/sub");
  std::ofstream(p + "/sub/thesis.txt") << "three years of work";
  fs::create_directories(p + "/home");
  std::ofstream(p + "/home/.bashrc") << "# mine";
  return p;
}

int exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

// hidden temporary or set-aside folders wirewave left in `dir`
std::vector<std::string> leftovers(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".wirewave-") != std::string::npos)
      out.push_back(e.path().filename().string());
  return out;
}
}  // namespace

TEST_CASE("output folder: a user's folder, file, the working, home and root folder and inputs are refused",
          "[output]") {
  const std::string p = make_project("out-refuse");
  const auto before = snapshot(p);
  struct Case {
    std::string what, output, expect;
  };
  const std::vector<Case> cases = {
      {"the working folder", ".", "is the working folder or a parent of it"},
      {"its parent", "..", "is the working folder or a parent of it"},
      {"the working folder spelled sub/..", "sub/..", "is the working folder or a parent of it"},
      {"the root folder", "/", "is the root folder"},
      {"the home folder", p + "/home", "is the home folder or a parent of it"},
      {"a user's folder", "sub", "was not written by wirewave"},
      {"a regular file", "sub/thesis.txt", "is a file, not a folder"},
      {"the scene file itself", "my.toml", "is a file, not a folder"},
      {"empty", "", "empty folder name"},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    for (const char* cmd : {"simulate", "plot", "render"}) {
      INFO(cmd);
      auto r = run_cli(std::string(cmd) + " my.toml -o '" + c.output + "' " + kShort, p, "HOME='" + p + "/home'");
      INFO(r.err);
      CHECK(r.code == 2);
      CHECK(r.err.find("--output: error: --output: ") == 0);
      CHECK(r.err.find(c.expect) != std::string::npos);
      CHECK(snapshot(p) == before);
    }
  }
  // the folder holding the scene, seen from a folder beside it
  fs::create_directories(p + "/work");
  auto r = run_cli("simulate ../sub/../my.toml -o '" + p + "/work/..' " + kShort, p + "/work");
  CHECK(r.code == 2);
  r = run_cli("simulate '" + p + "/my.toml' -o '" + p + "' " + kShort, wwtest::temp_dir("out-elsewhere"));
  CHECK(r.code == 2);
  CHECK(r.err.find("an input of this run") != std::string::npos);
  // a symbolic link to a folder
  fs::create_directory_symlink(p + "/sub", p + "/link");
  r = run_cli("simulate my.toml -o link " + kShort, p);
  CHECK(r.code == 2);
  CHECK(r.err.find("symbolic link") != std::string::npos);
  fs::remove(p + "/link");
  fs::remove(p + "/work");
  CHECK(snapshot(p) == before);
  // report --from a folder into that same folder
  REQUIRE(run_cli("simulate my.toml -o sim " + std::string(kShort), p).code == 0);
  r = run_cli("report my.toml --from sim -o sim --no-animation " + std::string(kShort), p);
  CHECK(r.code == 2);
  CHECK(r.err.find("an input of this run") != std::string::npos);
  // a report whose default folder name would be reports/..
  std::ofstream(p + "/..toml") << wwtest::simple_scene(2);
  r = run_cli("report ..toml --no-animation " + std::string(kShort), p);
  CHECK(r.code == 2);
  CHECK(wwtest::read_file(p + "/sub/thesis.txt") == "three years of work");
}

TEST_CASE("output folder: an earlier wirewave output is replaced whole, unless a user touched it", "[output]") {
  const std::string p = make_project("out-replace");
  REQUIRE(run_cli("simulate my.toml --frames -o out " + std::string(kShort), p).code == 0);
  CHECK(fs::exists(p + "/out/frames.bin"));
  CHECK(fs::exists(p + "/out/" + std::string(wirewave::kManifestName)));
  // replaced as a whole: the second run writes no frames.bin, so none is left
  auto r = run_cli("simulate my.toml -o out " + std::string(kShort), p);
  REQUIRE(r.code == 0);
  CHECK_FALSE(fs::exists(p + "/out/frames.bin"));
  CHECK(fs::exists(p + "/out/series.csv"));
  // a file of the user's inside it: refused, the file kept
  std::ofstream(p + "/out/notes.txt") << "my notes";
  const auto with_notes = snapshot(p);
  r = run_cli("simulate my.toml -o out " + std::string(kShort), p);
  CHECK(r.code == 2);
  CHECK(r.err.find("'notes.txt'") != std::string::npos);
  CHECK(snapshot(p) == with_notes);
  fs::remove(p + "/out/notes.txt");
  // a folder of the user's inside it
  fs::create_directories(p + "/out/mine");
  r = run_cli("simulate my.toml -o out " + std::string(kShort), p);
  CHECK(r.code == 2);
  fs::remove(p + "/out/mine");
  // a file it wrote, edited since
  std::ofstream(p + "/out/series.csv", std::ios::app) << "1,2,3\n";
  r = run_cli("simulate my.toml -o out " + std::string(kShort), p);
  CHECK(r.code == 2);
  CHECK(r.err.find("changed since wirewave wrote them ('series.csv')") != std::string::npos);
  CHECK(wwtest::read_file(p + "/out/series.csv").find("1,2,3\n") != std::string::npos);
  // an empty folder is fine, and so is a new one below a new parent
  fs::create_directories(p + "/empty");
  CHECK(run_cli("simulate my.toml -o empty " + std::string(kShort), p).code == 0);
  CHECK(run_cli("simulate my.toml -o new/deeper " + std::string(kShort), p).code == 0);
  CHECK(leftovers(p).empty());
}

TEST_CASE("output folder: a folder that changes while a run computes is not replaced", "[output]") {
  const std::string p = wwtest::temp_dir("out-race");
  const std::string target = p + "/out";
  // the user fills the target while the run is writing: the swap refuses and cleans up
  try {
    wirewave::write_dir_atomically(target, [&](const std::string& tmp) {
      std::ofstream(tmp + "/result.txt") << "new";
      fs::create_directories(target);
      std::ofstream(target + "/user.txt") << "mine";
    });
    FAIL("the swap did not refuse a folder the user filled");
  } catch (const wirewave::SceneError& e) {
    CHECK(std::string(e.what()).find("was not written by wirewave") != std::string::npos);
  }
  CHECK(wwtest::read_file(target + "/user.txt") == "mine");
  CHECK_FALSE(fs::exists(target + "/result.txt"));
  CHECK(leftovers(p).empty());
  // a fill that throws leaves nothing
  CHECK_THROWS(wirewave::write_dir_atomically(p + "/other", [](const std::string&) { throw std::runtime_error("x"); }));
  CHECK_FALSE(fs::exists(p + "/other"));
  CHECK(leftovers(p).empty());
  // the temporary folder of a process that died is cleaned by the next writer
  fs::create_directories(p + "/.out2.wirewave-tmp-999999999");
  std::ofstream(p + "/.out2.wirewave-tmp-999999999/.wirewave-incomplete") << "a run that died";
  // a folder of the user's with such a name but no wirewave marker is not touched
  fs::create_directories(p + "/.out2.wirewave-tmp-999999998");
  std::ofstream(p + "/.out2.wirewave-tmp-999999998/mine.txt") << "mine";
  wirewave::write_dir_atomically(p + "/out2", [](const std::string& tmp) { std::ofstream(tmp + "/a.txt") << "a"; });
  CHECK(wwtest::read_file(p + "/.out2.wirewave-tmp-999999998/mine.txt") == "mine");
  fs::remove_all(p + "/.out2.wirewave-tmp-999999998");
  CHECK(leftovers(p).empty());
  CHECK(wwtest::read_file(p + "/out2/a.txt") == "a");
}

TEST_CASE("output folder: a target that cannot be renamed (a mount point) fails cleanly", "[output]") {
  const std::string p = make_project("out-mount");
  fs::create_directories(p + "/mnt");
  // a private mount namespace, so nothing outlives the test; skipped where mounting is not allowed
  if (std::system(("unshare -m sh -c 'mount -t tmpfs none \"" + p + "/mnt\"' 2>/dev/null").c_str()) != 0) {
    WARN("cannot mount a tmpfs here (needs root and unshare): skipped");
    return;
  }
  const std::string cmd = "unshare -m sh -c 'mount -t tmpfs none \"" + p + "/mnt\" && cd \"" + p + "\" && \"" +
                          WIREWAVE_EXE + "\" simulate my.toml -o mnt -q 2>err.txt; echo $? > rc.txt'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(wwtest::read_file(p + "/rc.txt") == "1\n");
  CHECK(wwtest::read_file(p + "/err.txt").find("a mount point or a folder in use?") != std::string::npos);
  CHECK(leftovers(p).empty());
}

TEST_CASE("output folder: six concurrent writers to one folder end in one whole result", "[output]") {
  const std::string p = make_project("out-concurrent");
  for (int round = 0; round < 5; ++round) {
    std::vector<pid_t> pids;
    for (int i = 0; i < 6; ++i)
      pids.push_back(wwtest::start_cli({"simulate", p + "/my.toml", "-o", p + "/out", "--set",
                                        "run.model=\"stiffness\"", "--set", "run.end_m=120", "--set",
                                        "analysis.window_start_m=60", "--set", "analysis.window_end_m=120", "-q"}));
    for (pid_t pid : pids) CHECK(exit_code(pid) == 0);
    CHECK(leftovers(p).empty());
    for (const char* f : {"series.csv", "metrics.json", "run.toml", ".wirewave-manifest"})
      CHECK(fs::exists(p + "/out/" + std::string(f)));
  }
}

TEST_CASE("output folder: SIGTERM during simulate and render --format mp4 leaves the previous output",
          "[output][signal][slow]") {
  const std::string p = make_project("out-signal");
  // a previous result, then a long run into the same folder, stopped mid-way
  REQUIRE(run_cli("simulate my.toml -o out " + std::string(kShort), p).code == 0);
  const auto previous = snapshot(p + "/out");
  const pid_t sim = wwtest::start_cli({"simulate", p + "/my.toml", "-o", p + "/out", "--set", "run.model=\"fe\"",
                                       "--set", "run.time_step_s=5e-6", "-q"});  // several seconds
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(sim, SIGTERM);
  CHECK(exit_code(sim) == 128 + SIGTERM);
  CHECK(leftovers(p).empty());
  CHECK(snapshot(p + "/out") == previous);

  // render --format mp4: wait for ffmpeg to be fed, then stop the run
  REQUIRE(run_cli("render my.toml -o video --format mp4 --width 160 --height 96 " + std::string(kShort), p).code == 0);
  const auto previous_video = snapshot(p + "/video");
  const pid_t ren =
      wwtest::start_cli({"render", p + "/my.toml", "-o", p + "/video", "--format", "mp4", "--width", "640", "--height",
                         "360", "--set", "run.model=\"stiffness\"", "--fps", "120", "-q"});  // 208 frames
  pid_t ffmpeg = 0;
  for (int i = 0; i < 400 && !ffmpeg; ++i) {
    for (const auto& c : wwtest::children_of(ren))
      if (c.command == "ffmpeg") ffmpeg = c.pid;
    if (!ffmpeg) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  REQUIRE(ffmpeg != 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(ren, SIGTERM);
  CHECK(exit_code(ren) == 128 + SIGTERM);
  for (int i = 0; i < 100 && wwtest::alive(ffmpeg); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CHECK_FALSE(wwtest::alive(ffmpeg));
  CHECK(leftovers(p).empty());
  CHECK(snapshot(p + "/video") == previous_video);
}

TEST_CASE("output folder: what a review found: set-aside outputs, nested leftovers, edits hidden by touch, odd paths",
          "[output]") {
  const std::string p = make_project("out-review");
  auto write_a = [](const std::string& text) {
    return [text](const std::string& tmp) { std::ofstream(tmp + "/a.txt") << text; };
  };
  // a previous output set aside by a run killed between its two renames comes back, and a run
  // that then fails leaves it in place
  wirewave::write_dir_atomically(p + "/out", write_a("previous"));
  fs::rename(p + "/out", p + "/.out.wirewave-old-999999999");
  CHECK_THROWS(wirewave::write_dir_atomically(p + "/out", [](const std::string&) { throw std::runtime_error("x"); }));
  CHECK(wwtest::read_file(p + "/out/a.txt") == "previous");
  CHECK(leftovers(p).empty());
  // the temporary folder of a nested writer that was killed is not part of the output
  wirewave::write_dir_atomically(p + "/out", [](const std::string& tmp) {
    fs::create_directories(tmp + "/cases/.case_0001.wirewave-tmp-123");
    std::ofstream(tmp + "/cases/.case_0001.wirewave-tmp-123/half.txt") << "half";
    std::ofstream(tmp + "/cases/done.txt") << "done";
  });
  CHECK_FALSE(fs::exists(p + "/out/cases/.case_0001.wirewave-tmp-123"));
  CHECK(fs::exists(p + "/out/cases/done.txt"));
  // a file edited to the same size and given its old modification time back is still seen
  wirewave::write_dir_atomically(p + "/out", write_a("12345"));
  const auto when = fs::last_write_time(p + "/out/a.txt");
  { std::ofstream(p + "/out/a.txt") << "54321"; }
  fs::last_write_time(p + "/out/a.txt", when);
  CHECK_THROWS_WITH(wirewave::write_dir_atomically(p + "/out", write_a("new")),
                    Catch::Contains("changed since wirewave wrote them"));
  CHECK(wwtest::read_file(p + "/out/a.txt") == "54321");
  // parents a failed run created are removed again
  CHECK_THROWS(
      wirewave::write_dir_atomically(p + "/n1/n2/out", [](const std::string&) { throw std::runtime_error("x"); }));
  CHECK_FALSE(fs::exists(p + "/n1"));
  // refused before the run: a name too long for the hidden sibling, a file on the way
  CHECK_THROWS_WITH(wirewave::check_output_dir(p + "/" + std::string(220, 'x')),
                    Catch::Contains("longer than 200 bytes"));
  CHECK_THROWS_WITH(wirewave::check_output_dir(p + "/my.toml/out"), Catch::Contains("is not a folder"));
  CHECK(leftovers(p).empty());
}
