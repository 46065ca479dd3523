// Window statistics on synthetic recordings with known answers.
#include <catch2/catch.hpp>
#include <cmath>

#include "../helpers.h"
#include "wirewave/metrics.h"

using namespace wirewave;

TEST_CASE("window statistics of a known force signal") {
  const SceneDesc s = load_scene_text(wwtest::simple_scene(4), "m.toml");  // window 60-180 m
  const Model m = build_model(s);
  Recording rec;
  rec.pantographs.resize(1);
  const double v = s.run.speed_m_s(), dt = m.sample_interval_s();
  const long n = std::lround(240.0 / v / dt);
  auto& tr = rec.pantographs[0];
  const double f = 4.0 / (120.0 / v);  // exactly four periods across the 120 m window
  for (long k = 0; k <= n; ++k) {
    const double t = dt * k;
    rec.time_s.push_back(t);
    tr.position_m.push_back(v * t);
    // 2.3 Hz is in the pass band: the filtered force keeps mean 100, amplitude 30
    tr.contact_force_N.push_back(100.0 + 30.0 * std::sin(2 * M_PI * f * (t - 60.0 / v)));
    tr.head_displacement_m.push_back(0.0);
    tr.wire_uplift_m.push_back(0.0);
  }
  long in_window = 0;
  for (double x : tr.position_m) in_window += (x >= 60.0 && x <= 180.0);
  rec.support_x_m = {120.0};
  rec.support_uplift_m = {std::vector<double>(tr.position_m.size(), 0.0)};
  rec.support_uplift_m[0][tr.position_m.size() / 2] = 0.0421;  // inside the window
  rec.support_uplift_m[0][5] = 0.09;                           // before the window: not counted
  const auto filtered = filtered_forces(m, rec);
  const Metrics mt = compute_metrics(m, rec, filtered);
  const auto& p = mt.pantographs[0];
  CHECK(p.samples == in_window);
  CHECK(p.mean_force_N == Approx(100.0).epsilon(0.005));
  CHECK(p.std_force_N == Approx(30.0 / std::sqrt(2.0)).epsilon(0.01));
  CHECK(p.max_force_N == Approx(130.0).epsilon(0.01));
  CHECK(p.min_force_N == Approx(70.0).epsilon(0.01));
  CHECK(p.stat_max_force_N == Approx(p.mean_force_N + 3 * p.std_force_N).epsilon(1e-12));
  CHECK(p.stat_min_force_N == Approx(p.mean_force_N - 3 * p.std_force_N).epsilon(1e-12));
  CHECK(p.contact_loss_percent == 0.0);
  CHECK(p.max_support_uplift_m == Approx(0.0421));

  // 50 raw samples at zero inside the window and 30 outside: loss counts only the inside ones
  long zeroed = 0;
  for (std::size_t k = 0; k < tr.position_m.size() && zeroed < 50; k += 20)
    if (tr.position_m[k] > 70.0 && tr.position_m[k] < 170.0) {
      tr.contact_force_N[k] = 0.0;
      ++zeroed;
    }
  for (std::size_t k = 0; k < 30; ++k) tr.contact_force_N[k] = -1.0;
  const Metrics lossy = compute_metrics(m, rec, filtered_forces(m, rec));
  CHECK(lossy.pantographs[0].contact_loss_percent == Approx(100.0 * 50 / in_window).epsilon(1e-12));
}

TEST_CASE("elasticity statistics: uniformity (e_max - e_min) / (e_max + e_min) over the window") {
  const SceneDesc s = load_scene(wwtest::scene_path("en50318_2002_250.toml"));
  const Model m = build_model(s);
  const ElasticityStats e = elasticity_stats(m.statics(), 240.0, 360.0);
  double lo = 1e300, hi = 0;
  for (double x = 240.0; x <= 360.0; x += 0.25) {
    lo = std::min(lo, m.statics().elasticity_at(x));
    hi = std::max(hi, m.statics().elasticity_at(x));
  }
  CHECK(e.max_m_N == Approx(hi).epsilon(1e-9));
  CHECK(e.min_m_N == Approx(lo).epsilon(1e-9));
  CHECK(e.uniformity == Approx((hi - lo) / (hi + lo)).epsilon(1e-9));
}
