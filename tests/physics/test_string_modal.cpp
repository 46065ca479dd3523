// The paper's string model: its eq. (6)-(7) closed form, the 1/(1 - v^2/c^2) growth of the
// quasi-static uplift, modal convergence, eq. (8)-(10), superposition, and the paper's
// conclusions for two pantographs.
#include <catch2/catch.hpp>
#include <cmath>

#include "../helpers.h"
#include "wirewave/metrics.h"
#include "wirewave/simulate.h"
#include "wirewave/wave.h"

using namespace wirewave;

namespace {
using Run = wwtest::SimRun;
using wwtest::run_scene;
SceneDesc wire(double speed_kmh, double head_width, int modes, double force = 100.0) {
  return load_scene_text(
      wwtest::single_wire_scene(60.0, 20000.0, 1.35, 0.0,
                                "[[pantograph]]\nkind = \"constant_force\"\nstatic_force_N = " + std::to_string(force) +
                                    "\nhead_width_m = " + std::to_string(head_width) + "\n",
                                "[run]\nmodel = \"string_modal\"\nspeed_kmh = " + std::to_string(speed_kmh) +
                                    "\nmodes = " + std::to_string(modes) + "\ntime_step_s = 1e-4\n"),
      "wire.toml");
}
// the paper's eq. (6)-(7), written out here: uplift at x = V t under a force F of width l_F
// (l_F -> 0: the point load), string at rest at t = 0
double closed_form(double t, double F, double L, double S, double m, double V, double lF, int modes) {
  const double c = std::sqrt(S / m), x = V * t;
  double y = 0;
  for (int k = 1; k <= modes; ++k) {
    const double kp = k * M_PI;
    const double spread = lF > 0 ? std::sin(kp * lF / (2 * L)) : kp / (2 * L);  // sin(k pi l_F / 2L) / l_F
    const double Ak = 4 * F * L * L / m / (kp * kp * kp * (S / m - V * V));     // eq. (7) without its 1/l_F
    y += Ak * (lF > 0 ? spread / lF : spread) * (std::sin(kp * V * t / L) - V / c * std::sin(kp * c * t / L)) *
         std::sin(kp * x / L);
  }
  return y;
}
}  // namespace

TEST_CASE("string_modal: a constant force on a single wire follows the paper's eq. (6)-(7)") {
  for (double lF : {0.0, 0.5}) {
    INFO("head width l_F = " << lF << " m");
    const double V = 150.0 / 3.6, F = 100.0;
    const Run r = run_scene(wire(150.0, lF, 400, F));
    const auto& tr = r.rec.pantographs[0];
    double peak = 0, worst = 0;
    for (std::size_t k = 0; k < tr.wire_uplift_m.size(); ++k) {
      const double y = closed_form(r.rec.time_s[k], F, 60.0, 20000.0, 1.35, V, lF, 4000);
      peak = std::max(peak, std::abs(y));
      worst = std::max(worst, std::abs(tr.wire_uplift_m[k] - y));
    }
    INFO("peak " << peak << " m, worst difference " << worst << " m");
    CHECK(peak > 0.05);
    CHECK(worst < 0.01 * peak);  // 1 % of the peak: the central difference at 0.1 ms, 400 modes + static correction
  }
}

TEST_CASE("string_modal: the quasi-static uplift under the load grows as 1 / (1 - v^2/c^2)") {
  const double c = std::sqrt(20000.0 / 1.35), L = 60.0, F = 100.0, S = 20000.0, m = 1.35;
  // the uplift under the load is a quasi-static part, the static uplift F x (L - x) / (S L) times
  // an amplification, plus the free vibration left by the start; fit both amplitudes to the run
  // (least squares on two known shapes) and compare the first with 1 / (1 - v^2/c^2)
  auto amplification = [&](double beta) {
    const double V = beta * c;
    const Run r = run_scene(wire(V * 3.6, 0.0, 400, F));
    const auto& tr = r.rec.pantographs[0];
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (std::size_t k = 0; k < tr.position_m.size(); ++k) {
      const double t = r.rec.time_s[k], x = V * t;
      if (x <= 0 || x >= L) continue;
      const double qs = F * x * (L - x) / (S * L);
      double fr = 0;  // the free part's shape: -(V/c) sum 2FL/(m (k pi)^2 c^2) sin(k pi c t/L) sin(k pi x/L)
      for (int j = 1; j <= 2000; ++j) {
        const double kp = j * M_PI;
        fr -= beta * 2 * F * L / (m * kp * kp * c * c) * std::sin(kp * c * t / L) * std::sin(kp * x / L);
      }
      a11 += qs * qs;
      a12 += qs * fr;
      a22 += fr * fr;
      b1 += qs * tr.wire_uplift_m[k];
      b2 += fr * tr.wire_uplift_m[k];
    }
    return (b1 * a22 - b2 * a12) / (a11 * a22 - a12 * a12);
  };
  for (double beta : {0.2, 0.4, 0.6}) {
    INFO("v/c = " << beta);
    CHECK(amplification(beta) == Approx(1.0 / (1.0 - beta * beta)).epsilon(0.01));
  }
}

TEST_CASE("string_modal: doubling the modes moves the contact-force statistics by less than 1 %") {
  // four EN 50318 spans (240 m): 960 modes resolve a 0.5 m half-wave; the statistics converge
  // like the static correction leaves them, well inside 1 % from there
  auto stats = [](int modes) {
    const SceneDesc s = load_scene_text(
        wwtest::simple_scene(4, "[run]\nmodel = \"string_modal\"\nmodes = " + std::to_string(modes) + "\n"),
        "four.toml");
    return run_scene(s).metrics.pantographs[0];
  };
  const auto a = stats(960), b = stats(1920);
  INFO("sd " << a.std_force_N << " -> " << b.std_force_N << ", max " << a.max_force_N << " -> " << b.max_force_N);
  CHECK(b.mean_force_N == Approx(a.mean_force_N).epsilon(0.01));
  CHECK(b.std_force_N == Approx(a.std_force_N).epsilon(0.01));
  CHECK(b.max_force_N == Approx(a.max_force_N).epsilon(0.01));
  CHECK(b.min_force_N == Approx(a.min_force_N).epsilon(0.01));
}

TEST_CASE(
    "paper eq. (8)-(10): the trailing pantograph's counterforce exceeds the leading one's, more so for small |r|") {
  const double a = 0.27, F = 116.0, Fp = 0.27 * 116.0;
  for (double cq : {0.2, 0.5, 0.8}) {
    const double ch = 1 - cq;
    double last = 1e300;
    for (double r : {0.2, 0.44, 0.7, 0.9}) {
      const double rq = counterforce_leading_N(F, Fp, r, a, cq, ch);
      const double rh = counterforce_trailing_N(F, Fp, r, a, cq, ch);
      // eq. (10) is the difference of eq. (9) and eq. (8)
      CHECK(rh - rq == Approx(counterforce_difference_N(Fp, r, a, cq, ch)).epsilon(1e-12));
      CHECK(rh > rq);         // c_q / a^2 > c_h a^2 here: the trailing one gets more
      CHECK(rh - rq < last);  // and the gap shrinks as |r| grows
      last = rh - rq;
    }
  }
  // the sign follows c_q / a^2 - c_h a^2
  CHECK(counterforce_difference_N(10.0, 0.4, 0.9, 0.1, 0.9) < 0);
}

TEST_CASE("string_modal: two constant forces on a catenary answer as the sum of two single runs") {
  // the string model is linear while droppers stay taut: superposition holds at the supports
  const std::string base = "[run]\nmodel = \"string_modal\"\nmodes = 480\nstart_m = 60.0\n";
  auto scene = [&](const std::string& pans) {
    std::string t = wwtest::simple_scene(4, base);
    t = t.substr(0, t.find("[[pantograph]]")) + pans + t.substr(t.find("[run]"));
    return load_scene_text(t, "sup.toml");
  };
  const std::string lead = "[[pantograph]]\nkind = \"constant_force\"\nstatic_force_N = 30.0\n";
  const std::string trail = "[[pantograph]]\nkind = \"constant_force\"\nstatic_force_N = 20.0\noffset_m = 60.0\n";
  const std::string trail_alone = "[[pantograph]]\nkind = \"constant_force\"\nstatic_force_N = 20.0\n";
  const Run both = run_scene(scene(lead + trail));
  const Run a = run_scene(scene(lead));
  // the trailing force alone, started 60 m back
  SceneDesc sb = scene(trail_alone);
  sb.run.start_m = 0.0;
  sb.run.end_m -= 60.0;
  const Run b = run_scene(finish_scene(sb));
  REQUIRE(both.rec.slack_droppers.back() == 0);
  const auto& u = both.rec.support_uplift_m[0];
  for (std::size_t k = 0; k < b.rec.time_s.size(); k += 50)
    CHECK(u[k] == Approx(a.rec.support_uplift_m[0][k] + b.rec.support_uplift_m[0][k]).margin(1e-9));
}

TEST_CASE(
    "string_modal: in the paper's double-pantograph cases the trailing pantograph sees the larger force variation") {
  for (const char* f : {"paper_simple_double_250.toml", "paper_simple_double_350.toml"}) {
    INFO(f);
    const Run r = run_scene(load_scene(wwtest::scene_path(f)));
    const auto& lead = r.metrics.pantographs[0];
    const auto& trail = r.metrics.pantographs[1];
    INFO("sd leading " << lead.std_force_N << ", trailing " << trail.std_force_N);
    CHECK(trail.std_force_N > 1.2 * lead.std_force_N);
    CHECK(trail.mean_force_N == Approx(lead.mean_force_N).epsilon(0.02));
  }
}

TEST_CASE("string_modal: two pantographs behave like two single runs until a wave from the other can reach them") {
  // the paper's double case, 200 m apart, against each pantograph alone on the same line. The
  // strings carry nothing faster than the contact wire's wave speed c, so the trailing one is
  // alone until the leading one's first wave, running back at c, meets it (t = 200 / (c + v)),
  // and the leading one until the trailing one's catches up (200 / (c - v)). Before that the runs
  // agree within 1 % of the static force: the truncated modes spread a suddenly applied force
  // over the whole line (Dirichlet side lobes, about 0.2 % of the local answer at 200 m for 1200
  // modes), a band-limited front has a precursor that grows as it nears, and the central
  // difference runs the highest modes up to 2.4 % fast; so the leading one, whose wave arrives
  // weak and late, is compared up to 0.8 of its arrival time (0.65 N there, 1 N at 0.9).
  const std::string both = wwtest::read_file(wwtest::scene_path("paper_simple_double_250.toml"));
  const auto second = both.find("[[pantograph]]", both.find("[[pantograph]]") + 1), contact = both.find("[contact]");
  const std::string lead_alone = both.substr(0, second) + both.substr(contact);
  std::string trail_alone = both.substr(0, both.find("[[pantograph]]")) + both.substr(second);
  trail_alone.replace(trail_alone.find("offset_m = 200.0\n"), 17, "");
  trail_alone.replace(trail_alone.find("start_m = 200.0"), 15, "start_m = 0.0\nend_m = 600.0");
  const Run r2 = run_scene(load_scene_text(both, "both.toml"));
  const Run lead = run_scene(load_scene_text(lead_alone, "lead.toml"));
  const Run trail = run_scene(load_scene_text(trail_alone, "trail.toml"));
  REQUIRE(r2.rec.time_s.size() == lead.rec.time_s.size());
  REQUIRE(r2.rec.time_s.size() == trail.rec.time_s.size());
  REQUIRE(trail.rec.pantographs[0].position_m[0] == Approx(0.0).margin(1e-12));

  const double c = std::sqrt(27000.0 / 1.082), v = 250.0 / 3.6, F0 = 116.0;
  const double reach_trailing = 200.0 / (c + v), reach_leading = 200.0 / (c - v);
  auto worst = [&](const Run& alone, std::size_t i, double t0, double t1) {
    double w = 0;
    for (std::size_t k = 0; k < r2.rec.time_s.size(); ++k)
      if (r2.rec.time_s[k] >= t0 && r2.rec.time_s[k] < t1)
        w = std::max(w,
                     std::abs(r2.rec.pantographs[i].contact_force_N[k] - alone.rec.pantographs[0].contact_force_N[k]));
    return w;
  };
  const double trail_before = worst(trail, 1, 0.0, 0.95 * reach_trailing);
  const double trail_after = worst(trail, 1, 1.05 * reach_trailing, 1.2 * reach_trailing);
  const double lead_before = worst(lead, 0, 0.0, 0.8 * reach_leading);
  INFO("trailing: " << trail_before << " N before " << reach_trailing << " s, " << trail_after << " N after; leading "
                    << lead_before << " N before " << reach_leading << " s");
  CHECK(trail_before < 0.01 * F0);
  CHECK(lead_before < 0.01 * F0);
  // and the comparison can tell: once the leading one's wave is there, the trailing one differs
  CHECK(trail_after > 0.1 * F0);
}

TEST_CASE("string_modal: pantographs solved in turn converge as the step shrinks") {
  auto sd = [](double dt) {
    const SceneDesc s = load_scene(wwtest::scene_path("paper_simple_double_250.toml"),
                                   {{"run.time_step_s", std::to_string(dt), ""}, {"run.modes", "600", ""}});
    const Run r = run_scene(s);
    return r.metrics.pantographs[1].std_force_N;
  };
  const double a = sd(1e-3), b = sd(5e-4), c = sd(2.5e-4);
  INFO("trailing sd at 1, 0.5, 0.25 ms: " << a << " " << b << " " << c);
  CHECK(std::abs(c - b) < std::abs(b - a) + 1e-9);
  CHECK(std::abs(c - b) < 0.02 * c);
}

TEST_CASE("paper eq. (7): the modal amplitude is the moving-load steady state of a taut string, spread over l_F") {
  // a constant force F moving at V on a string (S, m, length L): mode k, with omega_k = k pi c / L,
  // answers q_k = 2 F / (m L) sin(k pi V t / L) / (omega_k^2 - (k pi V / L)^2) in steady state, so
  // its amplitude is 2 F L / (m (k pi)^2 (S/m - V^2)); spread over l_F the load's share of mode k
  // is sin(x) / x with x = k pi l_F / 2L. Eq. (6) multiplies A_k by sin(x): A_k sin(x) must be
  // that amplitude times sin(x) / x (round-off only: 1e-12 relative).
  const double F = 120.0, Fr = 15.0, L = 600.0, lF = 0.4, S = 20000.0, m = 1.35, V = 250 / 3.6;
  for (int k : {1, 7, 50, 299}) {
    const double x = k * M_PI * lF / (2 * L);
    const double steady = 2 * F * L / (m * std::pow(k * M_PI, 2) * (S / m - V * V));
    CHECK(paper_modal_amplitude(k, F, 0.0, L, lF, S, m, V) * std::sin(x) ==
          Approx(steady * std::sin(x) / x).epsilon(1e-12));
    // (11), (12): the reflected force adds to F linearly
    CHECK(paper_modal_amplitude(k, F, Fr, L, lF, S, m, V) ==
          Approx(paper_modal_amplitude(k, F + Fr, 0.0, L, lF, S, m, V)).epsilon(1e-14));
  }
}
