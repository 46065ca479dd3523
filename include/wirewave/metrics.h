#pragma once
// Metrics: pure functions of the Model and the Recording (EN 50318-style statistics).
#include <string>
#include <vector>

#include "wirewave/model.h"
#include "wirewave/recording.h"

namespace wirewave {

/// Statistics of one pantograph over the evaluation window.
struct PantographMetrics {
  std::string name;
  double mean_force_N = 0, std_force_N = 0;           ///< of the low-pass-filtered force
  double stat_max_force_N = 0, stat_min_force_N = 0;  ///< mean +/- 3 sigma
  double max_force_N = 0, min_force_N = 0;            ///< actual extremes of the filtered force
  double contact_loss_percent = 0;                    ///< share of window samples with raw force <= 0
  double max_support_uplift_m = 0;                    ///< largest steady-arm uplift in the window
  long samples = 0;                                   ///< samples inside the window
};

/// One statistic of a pantograph, by the name metrics.json gives it.
struct NamedStatistic {
  const char* name;
  double (*value)(const PantographMetrics&);
};

/// Every per-pantograph statistic in metrics.json order: the one list metrics.json, a study's
/// results.csv and the validation ranges name them by.
const std::vector<NamedStatistic>& pantograph_statistics();

/// Elasticity over a part of the line: extremes and uniformity (e_max - e_min) / (e_max + e_min).
struct ElasticityStats {
  double max_m_N = 0, min_m_N = 0, uniformity = 0;
};

/// Everything metrics.json holds.
struct Metrics {
  std::vector<PantographMetrics> pantographs;
  ElasticityStats elasticity;
};

/// Elasticity statistics at the stations in [x0, x1].
ElasticityStats elasticity_stats(const StaticCatenary& statics, double x0_m, double x1_m);

/// Low-pass-filtered contact force of each pantograph (the Model's cut-off, zero phase).
std::vector<std::vector<double>> filtered_forces(const Model& model, const Recording& rec);

/// Window statistics of every pantograph, from the recording and its filtered forces.
Metrics compute_metrics(const Model& model, const Recording& rec, const std::vector<std::vector<double>>& filtered);

/// A run evaluated: its filtered contact forces and their statistics, passed around as one value.
struct Evaluation {
  std::vector<std::vector<double>> filtered;  ///< per pantograph, per sample: the low-passed force [N]
  Metrics metrics;
};

/// Filter and evaluate a run.
Evaluation evaluate(const Model& model, const Recording& rec);
/// Evaluate a run whose filtered forces are given (read back from series.csv).
Evaluation evaluate(const Model& model, const Recording& rec, std::vector<std::vector<double>> filtered);

}  // namespace wirewave
