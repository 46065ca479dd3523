// EN 50318:2002 acceptance ranges and the check against them.
#include "wirewave/validation.h"

#include <stdexcept>

namespace wirewave {

std::vector<ValidationCase> en50318_2002_cases() {
  const std::string source =
      "[P] EN 50318:2002 reference results as tabulated by Wang, Liu et al., IEEE Trans., Table III "
      "(reference/data.md section 1)";
  auto ranges = [](double fm0, double fm1, double sd0, double sd1, double smax0, double smax1, double smin0,
                   double smin1, double amax0, double amax1, double amin0, double amin1, double up0, double up1) {
    return std::vector<AcceptanceRange>{
        {"mean_force_N", "mean contact force Fm", "N", fm0, fm1},
        {"std_force_N", "standard deviation", "N", sd0, sd1},
        {"stat_max_force_N", "statistical max Fm + 3 sd", "N", smax0, smax1},
        {"stat_min_force_N", "statistical min Fm - 3 sd", "N", smin0, smin1},
        {"max_force_N", "actual max", "N", amax0, amax1},
        {"min_force_N", "actual min", "N", amin0, amin1},
        {"max_support_uplift_mm", "max uplift at support", "mm", up0, up1},
        {"contact_loss_percent", "contact loss", "%", 0, 0},
    };
  };
  return {
      {"en50318_2002_250.toml", 250.0, ranges(110, 120, 26, 31, 190, 210, 20, 40, 175, 210, 50, 75, 48, 55), source},
      {"en50318_2002_300.toml", 300.0, ranges(110, 120, 32, 40, 210, 230, -5, 20, 190, 225, 30, 55, 55, 65), source},
  };
}

std::optional<ValidationCase> validation_case_of(const SceneDesc& scene) {
  const std::string file = scene.source_path.substr(scene.source_path.find_last_of('/') + 1);
  for (const auto& c : en50318_2002_cases())
    if (c.scene_file == file && c.speed_kmh == scene.run.speed_kmh) return c;
  return std::nullopt;
}

double statistic_value(const PantographMetrics& p, const std::string& s) {
  if (s == "max_support_uplift_mm") return 1000.0 * p.max_support_uplift_m;
  for (const auto& st : pantograph_statistics())
    if (s == st.name) return st.value(p);
  throw std::invalid_argument("unknown statistic " + s);
}

std::vector<CheckedStatistic> check_case(const ValidationCase& c, const PantographMetrics& leading) {
  std::vector<CheckedStatistic> out;
  for (const auto& r : c.ranges) {
    CheckedStatistic cs;
    cs.range = r;
    cs.value = statistic_value(leading, r.statistic);
    cs.pass = cs.value >= r.lo && cs.value <= r.hi;
    out.push_back(cs);
  }
  return out;
}

}  // namespace wirewave
