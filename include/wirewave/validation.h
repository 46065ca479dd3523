#pragma once
// EN 50318:2002 validation: the reference case's acceptance ranges and the check of a run's
// statistics against them.
#include <optional>
#include <string>
#include <vector>

#include "wirewave/metrics.h"

namespace wirewave {

/// One acceptance range of a statistic.
struct AcceptanceRange {
  std::string statistic;  ///< e.g. "mean_force_N"
  std::string label;      ///< e.g. "mean contact force Fm"
  std::string unit;       ///< e.g. "N"
  double lo = 0, hi = 0;  ///< inclusive bounds, in `unit`
};

/// A validation case: a shipped scene and its ranges.
struct ValidationCase {
  std::string scene_file;  ///< file name under scenes/
  double speed_kmh = 0;
  std::vector<AcceptanceRange> ranges;
  std::string source;  ///< provenance of the ranges
};

/// The EN 50318:2002 reference case at 250 and 300 km/h (ranges [P], reference/data.md section 1).
std::vector<ValidationCase> en50318_2002_cases();

/// The validation case a scene is (its file name and speed match one), if any.
std::optional<ValidationCase> validation_case_of(const SceneDesc& scene);

/// A statistic of a pantograph's metrics in a range's unit (mm for the support uplift).
double statistic_value(const PantographMetrics& p, const std::string& statistic);

/// One checked statistic.
struct CheckedStatistic {
  AcceptanceRange range;
  double value = 0;
  bool pass = false;
};

/// Check the leading pantograph's statistics against every range of a case.
std::vector<CheckedStatistic> check_case(const ValidationCase& c, const PantographMetrics& leading);

}  // namespace wirewave
