// Contact-force statistics over the evaluation window (scene-format.md, "Output files").
#include "wirewave/metrics.h"

#include <algorithm>
#include <cmath>

#include "wirewave/filter.h"

namespace wirewave {

ElasticityStats elasticity_stats(const StaticCatenary& st, double x0, double x1) {
  ElasticityStats e;
  e.min_m_N = 1e300;
  const auto& x = st.mesh().x_m;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < x0 - 1e-9 || x[i] > x1 + 1e-9) continue;
    e.max_m_N = std::max(e.max_m_N, st.elasticity()[i]);
    e.min_m_N = std::min(e.min_m_N, st.elasticity()[i]);
  }
  if (e.min_m_N > e.max_m_N) e.min_m_N = e.max_m_N;
  const double sum = e.max_m_N + e.min_m_N;
  e.uniformity = sum > 0 ? (e.max_m_N - e.min_m_N) / sum : 0.0;
  return e;
}

std::vector<std::vector<double>> filtered_forces(const Model& m, const Recording& rec) {
  std::vector<std::vector<double>> out;
  for (const auto& p : rec.pantographs)
    out.push_back(lowpass_zero_phase(p.contact_force_N, m.scene().analysis.lowpass_hz, 1.0 / m.sample_interval_s()));
  return out;
}

const std::vector<NamedStatistic>& pantograph_statistics() {
  using P = const PantographMetrics&;
  static const std::vector<NamedStatistic> list = {
      {"mean_force_N", [](P p) { return p.mean_force_N; }},
      {"std_force_N", [](P p) { return p.std_force_N; }},
      {"stat_max_force_N", [](P p) { return p.stat_max_force_N; }},
      {"stat_min_force_N", [](P p) { return p.stat_min_force_N; }},
      {"max_force_N", [](P p) { return p.max_force_N; }},
      {"min_force_N", [](P p) { return p.min_force_N; }},
      {"contact_loss_percent", [](P p) { return p.contact_loss_percent; }},
      {"max_support_uplift_m", [](P p) { return p.max_support_uplift_m; }},
      {"window_samples", [](P p) { return static_cast<double>(p.samples); }},
  };
  return list;
}

Metrics compute_metrics(const Model& m, const Recording& rec, const std::vector<std::vector<double>>& filtered) {
  Metrics out;
  const double x0 = m.scene().analysis.window_start_m, x1 = m.scene().analysis.window_end_m;
  out.elasticity = elasticity_stats(m.statics(), x0, x1);
  for (std::size_t i = 0; i < rec.pantographs.size(); ++i) {
    const auto& tr = rec.pantographs[i];
    PantographMetrics pm;
    pm.name = m.pantographs()[i].name;
    // samples while this pantograph is inside the window
    double sum = 0, sum2 = 0, loss = 0;
    pm.max_force_N = -1e300;
    pm.min_force_N = 1e300;
    for (std::size_t k = 0; k < tr.position_m.size(); ++k) {
      if (!m.scene().analysis.in_window(tr.position_m[k])) continue;
      const double f = filtered[i][k];
      sum += f;
      sum2 += f * f;
      pm.max_force_N = std::max(pm.max_force_N, f);
      pm.min_force_N = std::min(pm.min_force_N, f);
      if (tr.contact_force_N[k] <= 0.0) loss += 1;
      for (const auto& u : rec.support_uplift_m) pm.max_support_uplift_m = std::max(pm.max_support_uplift_m, u[k]);
      ++pm.samples;
    }
    if (pm.samples > 0) {
      const double n = static_cast<double>(pm.samples);
      pm.mean_force_N = sum / n;
      pm.std_force_N = std::sqrt(std::max(0.0, sum2 / n - pm.mean_force_N * pm.mean_force_N));
      pm.contact_loss_percent = 100.0 * loss / n;
    } else {
      pm.max_force_N = pm.min_force_N = 0;
    }
    pm.stat_max_force_N = pm.mean_force_N + 3 * pm.std_force_N;
    pm.stat_min_force_N = pm.mean_force_N - 3 * pm.std_force_N;
    out.pantographs.push_back(pm);
  }
  return out;
}

Evaluation evaluate(const Model& m, const Recording& rec) { return evaluate(m, rec, filtered_forces(m, rec)); }

Evaluation evaluate(const Model& m, const Recording& rec, std::vector<std::vector<double>> filtered) {
  Evaluation e;
  e.filtered = std::move(filtered);
  e.metrics = compute_metrics(m, rec, e.filtered);
  return e;
}

}  // namespace wirewave
