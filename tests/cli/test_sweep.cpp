// Parameter studies through the command line: the same results whatever the number of jobs or
// shards, bad studies refused before anything runs, failing cases recorded, the physics of a
// static-force study, and the Slurm and GNU parallel example scripts.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../helpers.h"

namespace fs = std::filesystem;
using wwtest::run_cli;

namespace {
std::string en_scene() { return "'" + wwtest::scene_path("en50318_2002_250.toml") + "'"; }

// a 3 x 2 grid on the fast stiffness model; one speed is above the wave speed, so its cases fail
const char* kGrid =
    "--set 'run.model=\"stiffness\"' --vary 'pantograph[0].static_force_N=100:140:3' "
    "--vary 'run.speed_kmh=[250.0, 460.0]'";

std::vector<std::string> csv_column(const std::string& text, const std::string& name) {
  std::stringstream ss(text);
  std::string line;
  std::getline(ss, line);
  std::vector<std::string> header;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  }
  const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  std::vector<std::string> out;
  while (std::getline(ss, line)) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    out.push_back(col < cells.size() ? cells[col] : "");
  }
  return out;
}
}  // namespace

TEST_CASE("sweep: one job, two jobs and three merged shards give byte-identical results.csv") {
  const std::string dir = wwtest::temp_dir("sweep_same");
  auto r1 = run_cli("sweep " + en_scene() + " " + kGrid + " -j 1 -o '" + dir + "/j1' --quiet");
  REQUIRE(r1.code == 0);
  auto r2 = run_cli("sweep " + en_scene() + " " + kGrid + " -j 2 --no-case-reports -o '" + dir + "/j2' --quiet");
  REQUIRE(r2.code == 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = dir + "/s" + std::to_string(k);
    REQUIRE(run_cli("sweep " + en_scene() + " " + kGrid + " --shard " + std::to_string(k) + "/3 -o '" + out +
                    "' --quiet")
                .code == 0);
    shards += " '" + out + "'";
  }
  auto m = run_cli("sweep-merge" + shards + " -o '" + dir + "/merged' --quiet");
  REQUIRE(m.code == 0);
  const std::string a = wwtest::read_file(dir + "/j1/results.csv");
  REQUIRE(a.size() > 200);
  CHECK(a == wwtest::read_file(dir + "/j2/results.csv"));
  CHECK(a == wwtest::read_file(dir + "/merged/results.csv"));
  // each shard holds its share only: cases 0 and 3 in the first of three
  CHECK(csv_column(wwtest::read_file(dir + "/s1/results.csv"), "case") == std::vector<std::string>{"0", "3"});

  // the failing speed is recorded with its message; the study went on
  const auto status = csv_column(a, "status");
  REQUIRE(status.size() == 6);
  CHECK(status == std::vector<std::string>{"ok", "failed", "ok", "failed", "ok", "failed"});
  CHECK(a.find("460 km/h is not below the contact-wire wave speed") != std::string::npos);
  // the study report: every section, the failure shown, case reports linked and present
  for (const std::string d : {"/j1", "/merged"}) {
    const std::string html = wwtest::read_file(dir + d + "/index.html");
    INFO(d);
    for (const char* id : {"study", "sensitivity", "against", "cases", "run"})
      CHECK(html.find(std::string("<section id=\"") + id + "\"") != std::string::npos);
    CHECK(html.find("failed: run.speed_kmh: 460 km/h") != std::string::npos);
    CHECK(html.find("<a href=\"cases/case_0000/index.html\">report</a>") != std::string::npos);
    CHECK(fs::exists(dir + d + "/cases/case_0004/index.html"));
    CHECK(html.find("http") == std::string::npos);
    for (const auto& file : wwtest::page_references(html)) {
      INFO(file);
      CHECK(fs::exists(dir + d + "/" + file));
    }
  }
  // an incomplete set of shards is refused
  m = run_cli("sweep-merge '" + dir + "/s1' '" + dir + "/s2' -o '" + dir + "/bad' --quiet");
  CHECK(m.code == 2);
  CHECK(m.err.find("got 2 of 3 shares") != std::string::npos);
}

TEST_CASE("sweep: a wrong varied key or value stops the study before anything runs, located like scene errors") {
  const std::string dir = wwtest::temp_dir("sweep_bad");
  const std::string study = dir + "/bad.study.toml";
  std::ofstream(study) << "schema_version = 1\nscene = " << en_scene() << "\nset = ['run.model=\"stiffness\"']\n"
                       << "\n[[vary]]\nkey = \"pantograph[0].static_forse_N\"\nvalues = [100.0, 120.0]\n"
                       << "\n[[vary]]\nkey = \"run.speed_kmh\"\nvalues = [\"fast\"]\n";
  auto r = run_cli("sweep '" + study + "' -o '" + dir + "/out'");
  CHECK(r.code == 2);
  INFO(r.err);
  CHECK(r.err.find(study + ":6:7: error: pantograph[0].static_forse_N: value 100.0: unknown key (did you mean "
                           "pantograph[0].static_force_N?)") != std::string::npos);
  CHECK(r.err.find(study + ":10:7: error: run.speed_kmh: value \"fast\": expected a number") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
  // the same from --vary, and a malformed range
  r = run_cli("sweep " + en_scene() + " --vary 'run.speed_kmh=200:300' -o '" + dir + "/out'");
  CHECK(r.code == 2);
  CHECK(r.err.find("--vary: error: run.speed_kmh: '200:300' is not a range") != std::string::npos);
  r = run_cli("sweep " + en_scene() + " --vary 'run.speed_kmh=[-5.0]' -o '" + dir + "/out'");
  CHECK(r.code == 2);
  CHECK(r.err.find("--vary: error: run.speed_kmh: value -5.0: -5 is out of range") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
}

TEST_CASE("sweep: raising the static force raises the mean contact force by as much (stiffness model)") {
  // the pantograph and the stiffness model are linear while the head stays in contact, so equal
  // steps of F0 give equal steps of Fm (to 0.5 %, the statistics' sampling). The step is a little
  // under 20 N: the frame's 50 N/m roof spring takes back k2 e F per newton of lift, with e the
  // compliance under the head (< 1 mm/N here), so the step lies within 5 % below 20 N.
  const std::string dir = wwtest::temp_dir("sweep_force");
  auto r = run_cli("sweep " + en_scene() + " --set 'run.model=\"stiffness\"' "
                   "--vary 'pantograph[0].static_force_N=100:160:4' --no-case-reports -o '" + dir + "/out' --quiet");
  REQUIRE(r.code == 0);
  const auto fm = csv_column(wwtest::read_file(dir + "/out/results.csv"), "p0_mean_force_N");
  REQUIRE(fm.size() == 4);
  const double first = std::stod(fm[1]) - std::stod(fm[0]);
  CHECK(first <= 20.0);
  CHECK(first >= 19.0);
  for (std::size_t i = 2; i < fm.size(); ++i) CHECK(std::stod(fm[i]) - std::stod(fm[i - 1]) == Approx(first).epsilon(5e-3));
}

TEST_CASE("sweep: the Slurm array and GNU parallel example scripts produce the one-machine result") {
  const std::string dir = wwtest::temp_dir("sweep_scripts");
  const std::string study = std::string(WIREWAVE_SOURCE_DIR) + "/tests/data/small.study.toml";
  REQUIRE(run_cli("sweep '" + study + "' --no-case-reports -o '" + dir + "/one' --quiet").code == 0);
  // the Slurm job script, run as three array tasks would run it (ids from 1, as --array=1-3 gives)
  const std::string script = std::string(WIREWAVE_SOURCE_DIR) + "/scripts/slurm/sweep.sbatch";
  for (int id = 1; id <= 3; ++id) {
    const std::string cmd = "cd '" + dir + "' && SLURM_ARRAY_TASK_ID=" + std::to_string(id) +
                            " SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 WIREWAVE='" + WIREWAVE_EXE +
                            "' STUDY='" + study + "' OUT=slurm bash '" + script + "' >/dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
  }
  REQUIRE(run_cli("sweep-merge '" + dir + "/slurm/shard_1' '" + dir + "/slurm/shard_2' '" + dir +
                  "/slurm/shard_3' -o '" + dir + "/slurm/merged' --quiet")
              .code == 0);
  const std::string one = wwtest::read_file(dir + "/one/results.csv");
  CHECK(one == wwtest::read_file(dir + "/slurm/merged/results.csv"));
  // the GNU parallel script (it falls back to xargs -P when parallel is not installed)
  const std::string par = std::string(WIREWAVE_SOURCE_DIR) + "/scripts/sweep_parallel.sh";
  const std::string cmd = "WIREWAVE='" + std::string(WIREWAVE_EXE) + "' bash '" + par + "' '" + study + "' 3 '" +
                          dir + "/par' >/dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(one == wwtest::read_file(dir + "/par/merged/results.csv"));
}
