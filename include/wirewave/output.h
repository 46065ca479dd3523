#pragma once
// The output files of `simulate` (scene-format.md), written all-or-nothing.
#include <functional>
#include <string>

#include "wirewave/evaluation.h"
#include "wirewave/model.h"
#include "wirewave/output_folder.h"
#include "wirewave/recording.h"
#include "wirewave/validation.h"

namespace wirewave {

/// Facts about the run that metrics.json reports beside the statistics.
struct RunFacts {
  double wall_time_s = 0.0;  ///< simulation wall time [s]
};

/// series.csv text: time_s, then per pantograph position, raw and filtered force, head, uplift.
std::string series_csv(const Recording& rec, const std::vector<std::vector<double>>& filtered);

/// metrics.json text.
std::string metrics_json(const Model& model, const Recording& rec, const Evaluation& eval);

/// spans.csv text: per pantograph (0-based) and span in the window, its statistics (SpanMetrics).
std::string spans_csv(const Metrics& metrics);

/// elasticity.csv text: position_m, elasticity_m_N at every station in the evaluation window.
std::string elasticity_csv(const Model& model);

/// droppers.csv text (fe model): span, position_m (from the span's first support), length_m,
/// static_tension_N, hangs_from (messenger or stitch_wire); "" for other models.
std::string droppers_csv(const Model& model);

/// supports.csv text: time_s, then the contact-wire uplift at each steady arm in the window,
/// one column `support_at_<x>_m_uplift_m` per support.
std::string supports_csv(const Recording& rec);

/// wire_shapes.csv text: time_s, position_m, contact_uplift_m, messenger_uplift_m (empty when
/// the model has no messenger field), one row per station at each wire_shape_positions instant.
std::string wire_shapes_csv(const Model& model, const Recording& rec);

/// frames.bin bytes: every wire snapshot of the run (float32 after a one-line text header
/// "wirewave-frames 1 STATIONS SNAPSHOTS DROPPERS MESSENGER STITCH"; then the stations as float64;
/// then per snapshot its time as float64 and contact, messenger, stitch uplift and dropper forces
/// as float32), for `render --from` and the report's animation from a simulate folder.
std::string frames_bin(const Recording& rec);

/// run.toml text: what made the folder (wirewave version, model, steps, wall time) and every
/// resolved scene value, so `report --from` can tell whether the folder matches a scene.
std::string run_toml(const Model& model, const Recording& rec);

/// Write the output files of `simulate` (series.csv, metrics.json, elasticity.csv, and
/// droppers.csv for the fe model; supports.csv, wire_shapes.csv and run.toml for `--from`; with
/// `frames` also frames.bin) into an existing folder.
void write_simulation_files(const std::string& dir, const Model& model, const Recording& rec, const Evaluation& eval,
                            bool frames = false);

/// A simulate folder read back: the Recording and the filtered forces it was written from
/// (to the precision of its CSV files; the wire snapshots from frames.bin when it is there).
struct SimulationFiles {
  Recording rec;
  std::vector<std::vector<double>> filtered;
};

/// Read a simulate folder made from `model`'s scene. Throws SceneError (naming the file, the
/// line, the column and the key) when the folder was made from a different scene (every
/// differing key is listed), or a file is missing, malformed, cut or edited: each CSV file must
/// have the exact header simulate writes, one row per sample (t = k * interval) or per snapshot
/// station, every cell a finite number; frames.bin the model's stations and droppers, the
/// snapshots the run keeps in step order, and a size that matches its header (checked before
/// anything is allocated).
SimulationFiles read_simulation_files(const std::string& dir, const Model& model);

/// The file of a simulate (or report) folder that holds the scene it was made from, every value
/// exact and the provenance with it (scene_text): `wirewave simulate DIR/scene.toml` runs the
/// same run, and `report`, `plot` and `render --from DIR` without a scene read it.
inline constexpr const char* kFolderSceneFile = "scene.toml";

/// Write `text` to `path`; throws std::runtime_error if it cannot.
void write_text_file(const std::string& path, const std::string& text);

/// JSON string literal of `s`, escaped.
std::string json_string(const std::string& s);

/// A number in the CSV and JSON outputs (metrics.json, validation.json, results.csv), the one
/// rule: 10 significant digits (%.10g; "nan", "inf" as printf writes them). Not a round trip (a
/// double needs 17 digits for that): ten are far finer than any model or measurement uncertainty
/// of these statistics, and keep the files readable.
std::string output_number(double x);
/// The same for JSON, where a value that is not finite is null.
std::string json_number(double x);

/// One validation case as run: the case, and its statistics checked.
struct ValidatedCase {
  ValidationCase validation;
  std::vector<CheckedStatistic> checked;
};

/// validation.json of `wirewave validate`: every case, its statistics against their ranges, and
/// whether all pass.
std::string validation_json(const std::vector<ValidatedCase>& cases);

}  // namespace wirewave
