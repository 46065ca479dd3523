#pragma once
// Parameter studies: a base scene, the scene keys to vary and their values, expanded into a
// fixed list of cases (a full grid, or one parameter at a time around the base), run on
// several processes or in shards, and collected into results.csv and a study report.
#include <functional>
#include <string>
#include <vector>

#include "wirewave/error.h"

namespace wirewave {

/// One varied scene key and its values (TOML value texts).
struct StudyParameter {
  std::string key;
  std::vector<std::string> values;
  std::string base_value;  ///< the base scene's value of the key, as TOML text
  SourceLoc loc;           ///< where it was given: study file line, or "--vary"
};

/// A whole study, as read from a study file or built from a scene and --vary options.
struct Study {
  std::string name, description;
  std::string source_path;         ///< the study file, or the scene for a scene plus --vary
  std::string scene_path;          ///< the base scene
  std::vector<std::string> sets;   ///< overrides of the base scene, KEY=VALUE
  std::string design = "grid";     ///< "grid" | "one_at_a_time"
  std::vector<StudyParameter> parameters;
  int pantographs = 1;  ///< of the base scene (check_study fills it)
};

/// One case of a study: which value of each parameter (-1: the base value) and its overrides.
struct StudyCase {
  int index = 0;
  std::vector<int> level;          ///< per parameter
  std::vector<std::string> sets;   ///< the study's base overrides, then this case's, KEY=VALUE
};

/// Read a study file (throws SceneError naming file, line and key).
Study load_study(const std::string& path);

/// Whether a TOML file is a study (it has a top-level `scene` key or `[[vary]]` tables).
bool is_study_file(const std::string& path);

/// A study of one scene: no parameters yet (add them with add_vary).
Study study_of_scene(const std::string& scene_path, const std::vector<std::string>& sets);

/// Add a parameter from `KEY=START:STOP:COUNT` (COUNT evenly spaced values) or `KEY=[v1, v2]`
/// (throws SceneError located at "--vary").
void add_vary(Study& study, const std::string& arg);

/// Check every parameter against the scene's keys before anything runs: an unknown key, a value
/// of the wrong type or out of range is a SceneError located where the parameter was given.
/// Fills each parameter's base_value. Values that are valid but inconsistent with the rest of
/// a case (a speed above the wave speed) are left for the case to fail.
void check_study(Study& study);

/// The cases in their fixed order: grid with the first parameter varying slowest; one at a
/// time: the base case, then each parameter's values in turn.
std::vector<StudyCase> expand_cases(const Study& study);

/// Which cases a shard runs: case c belongs to shard (c mod count) + 1, shards numbered 1..count.
std::vector<StudyCase> shard_cases(const std::vector<StudyCase>& cases, int shard, int count);

/// The study as TOML text with its cases: written beside the results, read back by sweep-merge.
std::string study_toml(const Study& study, int case_count, int shard, int shard_count);

/// Read back what study_toml wrote (throws SceneError).
Study read_study_toml(const std::string& path, int* case_count, int* shard, int* shard_count);

/// What one case produced: a row of results.csv (without the case columns) or a failure.
struct CaseResult {
  int index = 0;
  bool ok = false;
  std::string message;              ///< why it failed
  std::vector<std::string> values;  ///< the metric cells, in results_header() order
};

/// The header of results.csv: case, status, message, each parameter's key, then per pantograph
/// i every statistic of metrics.json as p{i}_<name> and p{i}_quality (pass or fail).
std::vector<std::string> results_header(const Study& study);


/// Options of a study run.
struct StudyRun {
  int jobs = 1;               ///< worker processes
  bool case_reports = true;   ///< write the full report of every case under cases/
  /// Called after each finished case with the number done, failed and the total.
  std::function<void(int done, int failed, int total)> progress;
};

/// Run `cases` of `study` with `run.jobs` worker processes, one case per process, writing case
/// reports under `dir`/cases/; returns the results in case order.
std::vector<CaseResult> run_study(const Study& study, const std::vector<StudyCase>& cases, const std::string& dir,
                                  const StudyRun& run);

/// One parsed row of results.csv.
struct ResultRow {
  int index = 0;
  bool ok = false;
  std::string message;
  std::vector<std::string> cells;  ///< every column, as text
};

/// The rows of results.csv for cases and their results (same order): the varied values (the
/// base value where a case keeps it), then the metric cells.
std::vector<ResultRow> result_rows(const Study& study, const std::vector<StudyCase>& cases,
                                   const std::vector<CaseResult>& results);

/// results.csv text: the header, then the rows as given (cells quoted only where they must be).
std::string results_csv(const std::vector<std::string>& header, const std::vector<ResultRow>& rows);

/// Read results.csv (throws SceneError naming the file and line).
std::vector<ResultRow> read_results_csv(const std::string& path, std::vector<std::string>* header);

/// Write the study report (index.html and its figures) into an existing folder, from the study
/// and its results.csv rows; case reports are linked where `dir`/cases/case_NNNN exists.
void write_study_report(const std::string& dir, const Study& study, const std::vector<std::string>& header,
                        const std::vector<ResultRow>& rows);

}  // namespace wirewave
