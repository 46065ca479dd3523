// wirewave sweep STUDY_OR_SCENE [--vary ...] -o DIR [--jobs N] [--shard K/N]: a parameter
// study on every core of one machine, or one deterministic share of it; and
// wirewave sweep-merge DIR... -o OUT: the shares of a study put back together.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <set>
#include <thread>

#include "common.h"
#include "subcommands.h"
#include "wirewave/error.h"
#include "wirewave/output.h"
#include "wirewave/study.h"

namespace wirewave::cli {

namespace fs = std::filesystem;

namespace {
struct SweepArgs {
  std::string input, out_dir, shard;
  std::vector<std::string> vary, sets;
  int jobs = 0;
  bool one_at_a_time = false, no_case_reports = false, quiet = false;
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool quiet = false;
};

// --shard K/N, or a Slurm array task (SLURM_ARRAY_TASK_ID counted from SLURM_ARRAY_TASK_MIN)
void shard_of(const std::string& arg, int* k, int* n) {
  *k = *n = 1;
  if (arg.empty()) {
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!count || !id) return;
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    *n = std::atoi(count);
    *k = std::atoi(id) - (min ? std::atoi(min) : 0) + 1;
    if (*n < 1 || *k < 1 || *k > *n)
      throw scene_error({"SLURM_ARRAY_TASK_ID", 0, 0}, "--shard",
                         "the Slurm array task " + std::string(id) + " of " + count +
                             " is not a share (use a contiguous --array, or give --shard K/N)");
    return;
  }
  char tail = 0;
  if (std::sscanf(arg.c_str(), "%d/%d%c", k, n, &tail) != 2 || *n < 1 || *k < 1 || *k > *n)
    throw scene_error({"--shard", 0, 0}, "--shard", "'" + arg + "' is not a share (write K/N with 1 <= K <= N)");
}

int sweep(const SweepArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Study st = is_study_file(a.input) ? load_study(a.input) : study_of_scene(a.input, {});
  const std::vector<std::string> inputs = {a.input, st.scene_path};
  check_output_dir(a.out_dir, inputs);  // refused before the cases run, not after them
  st.sets.insert(st.sets.end(), a.sets.begin(), a.sets.end());
  if (a.one_at_a_time) st.design = "one_at_a_time";
  for (const auto& v : a.vary) add_vary(st, v);
  if (st.parameters.empty())
    throw scene_error({a.input, 0, 0}, "vary", "nothing to vary (give [[vary]] tables or --vary KEY=START:STOP:COUNT)");
  check_study(st);  // every key and value checked before anything runs
  int shard = 1, shards = 1;
  shard_of(a.shard, &shard, &shards);
  const auto all = expand_cases(st);
  const auto cases = shard_cases(all, shard, shards);
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!a.quiet)
    std::printf("%s: %zu cases%s, %d job%s\n", st.name.c_str(), cases.size(),
                shards > 1 ? (" (share " + std::to_string(shard) + "/" + std::to_string(shards) + " of " +
                              std::to_string(all.size()) + ")")
                                 .c_str()
                           : "",
                jobs, jobs == 1 ? "" : "s");
  std::fflush(stdout);
  int failed = 0;
  write_dir_atomically(a.out_dir, [&](const std::string& dir) {
    Progress bar(a.quiet, "sweep");
    StudyRun run;
    run.jobs = jobs;
    run.case_reports = !a.no_case_reports;
    run.progress = [&](int done, int bad, int total) {
      failed = bad;
      bar(static_cast<double>(done) / total,
          std::to_string(done) + "/" + std::to_string(total) + " cases" +
              (bad ? ", " + std::to_string(bad) + " failed," : ","));
    };
    const auto results = run_study(st, cases, dir, run);
    const auto header = results_header(st);
    const auto rows = result_rows(st, cases, results);
    write_text_file(dir + "/results.csv", results_csv(header, rows));
    write_text_file(dir + "/study.toml", study_toml(st, static_cast<int>(all.size()), shard, shards));
    write_study_report(dir, st, header, rows);
  }, inputs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.quiet)
    std::printf("%zu cases (%d failed) in %.1f s: %.1f cases per minute; wrote %s/{results.csv,index.html}\n",
                cases.size(), failed, wall, 60.0 * static_cast<double>(cases.size()) / wall, a.out_dir.c_str());
  return 0;
}

int merge(const MergeArgs& a) {
  check_output_dir(a.out_dir, a.dirs);
  // every share must come from the same study and the shares must cover it exactly once
  Study st;
  std::string reference;
  std::vector<std::string> header;
  std::vector<ResultRow> rows;
  std::set<int> shards_seen;
  int total = -1, count = 0;
  for (const auto& d : a.dirs) {
    int cases = 0, shard = 0, shards = 0;
    const Study s = read_study_toml(d + "/study.toml", &cases, &shard, &shards);
    const std::string same = study_toml(s, cases, 1, 1);
    if (reference.empty()) {
      st = s;
      reference = same;
      total = cases;
      count = shards;
    } else if (same != reference || shards != count) {
      throw scene_error({d + "/study.toml", 0, 0}, "study", "a share of another study than " + a.dirs[0]);
    }
    if (!shards_seen.insert(shard).second)
      throw scene_error({d + "/study.toml", 0, 0}, "shard", "share " + std::to_string(shard) + " given twice");
    std::vector<std::string> h;
    auto r = read_results_csv(d + "/results.csv", &h);
    if (!header.empty() && h != header)
      throw scene_error({d + "/results.csv", 1, 1}, "header", "differs from " + a.dirs[0] + "/results.csv");
    header = h;
    rows.insert(rows.end(), r.begin(), r.end());
  }
  if (static_cast<int>(shards_seen.size()) != count)
    throw scene_error({"sweep-merge", 0, 0}, "shard", "got " + std::to_string(shards_seen.size()) + " of " +
                                                           std::to_string(count) + " shares (give every one)");
  std::sort(rows.begin(), rows.end(), [](const ResultRow& x, const ResultRow& y) { return x.index < y.index; });
  for (int i = 0; i < total; ++i)
    if (i >= static_cast<int>(rows.size()) || rows[static_cast<std::size_t>(i)].index != i)
      throw scene_error({"sweep-merge", 0, 0}, "case", "case " + std::to_string(i) + " is missing or repeated");
  write_dir_atomically(a.out_dir, [&](const std::string& dir) {
    write_text_file(dir + "/results.csv", results_csv(header, rows));
    write_text_file(dir + "/study.toml", study_toml(st, total, 1, 1));
    for (const auto& d : a.dirs)
      if (fs::exists(d + "/cases")) fs::copy(d + "/cases", dir + "/cases", fs::copy_options::recursive);
    write_study_report(dir, st, header, rows);
  }, a.dirs);
  if (!a.quiet) std::printf("merged %zu shares, %d cases into %s\n", a.dirs.size(), total, a.out_dir.c_str());
  return 0;
}
}  // namespace

void register_sweep(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<SweepArgs>();
  auto* sub = app.add_subcommand("sweep", "run a parameter study (a study file, or a scene with --vary) in parallel");
  sub->add_option("study", args->input, "study file (TOML with scene and [[vary]]) or a scene file")->required();
  sub->add_option("--vary", args->vary, "KEY=START:STOP:COUNT or KEY=[v1, v2, ...]: one more varied scene key");
  sub->add_option("--set", args->sets, "KEY=VALUE override of the base scene (TOML value)");
  sub->add_flag("--one-at-a-time", args->one_at_a_time, "vary one parameter at a time around the base (default: grid)");
  sub->add_option("-o,--output", args->out_dir, "output folder (results.csv, study.toml, index.html, cases/)")
      ->required();
  sub->add_option("-j,--jobs", args->jobs, "worker processes (default: every core)");
  sub->add_option("--shard", args->shard,
                  "K/N: run only the K-th of N deterministic shares (default: from SLURM_ARRAY_TASK_ID/COUNT)");
  sub->add_flag("--no-case-reports", args->no_case_reports, "skip the full report of every case");
  sub->add_flag("-q,--quiet", args->quiet, "no progress bar or summary");
  sub->callback([&run, args] { run = [args] { return guarded([&] { return sweep(*args); }); }; });

  auto margs = std::make_shared<MergeArgs>();
  auto* m = app.add_subcommand("sweep-merge", "merge the shares of a study (sweep --shard) into one result and report");
  m->add_option("dirs", margs->dirs, "the shares' output folders")->required();
  m->add_option("-o,--output", margs->out_dir, "merged output folder")->required();
  m->add_flag("-q,--quiet", margs->quiet, "no summary");
  m->callback([&run, margs] { run = [margs] { return guarded([&] { return merge(*margs); }); }; });
}

}  // namespace wirewave::cli
