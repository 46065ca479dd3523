// The fe model's moving window (run.moving_window_s, src/model/fe_window.h): the window's solve,
// product, columns and layer damping against the same matrices written out densely; a held end
// that conserves energy and an absorbing layer that takes it up; the shipped line within 1 % of
// the whole line on every statistic; the located errors.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <tuple>

#include "../helpers.h"
#include "model/fe_line.h"
#include "model/fe_stepper.h"
#include "model/fe_window.h"
#include "wirewave/evaluation.h"
#include "wirewave/simulate.h"

using namespace wirewave;

namespace {
// the EN 50318:2002 line, `spans` spans, undamped unless given
SceneDesc en50318(int spans, std::vector<Override> ov = {}) {
  ov.push_back({"catenary.span_count", std::to_string(spans), ""});
  ov.push_back({"analysis.window_start_m", "60.0", ""});
  ov.push_back({"analysis.window_end_m", std::to_string(60.0 * spans - 60.0), ""});
  return load_scene(wwtest::scene_path("en50318_2002_250.toml"), ov);
}

// rows and columns [lo, hi) of a block-tridiagonal matrix, dense
template <int B>
Eigen::MatrixXd dense(const BlockTridiag<B>& A, int lo, int hi) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(B * (hi - lo), B * (hi - lo));
  for (int i = lo; i < hi; ++i) {
    d.block<B, B>(B * (i - lo), B * (i - lo)) = A.D[static_cast<std::size_t>(i)];
    if (i + 1 < hi) {
      d.block<B, B>(B * (i - lo), B * (i + 1 - lo)) = A.U[static_cast<std::size_t>(i)];
      d.block<B, B>(B * (i + 1 - lo), B * (i - lo)) = A.U[static_cast<std::size_t>(i)].transpose();
    }
  }
  return d;
}

// the stepper's state released from the static deflection under 50 N at x
template <int B>
State released(const FeLine& line, const FeStepper<B>& st, double x_m) {
  State w;
  st.rest(w);
  const auto sh = line.contact_shape(0, x_m);
  w.wire[static_cast<std::size_t>(B * sh.element + CW_W)] = 50.0 * sh.weight[0];
  w.wire[static_cast<std::size_t>(B * sh.element + CW_T)] = 50.0 * sh.weight[1];
  w.wire[static_cast<std::size_t>(B * (sh.element + 1) + CW_W)] = 50.0 * sh.weight[2];
  w.wire[static_cast<std::size_t>(B * (sh.element + 1) + CW_T)] = 50.0 * sh.weight[3];
  st.statics().solve(w.wire.data());
  return w;
}

// the energy 1/2 v M v + 1/2 u K u of the stations [lo, hi) alone (the window's own system)
template <int B>
double window_energy(const FeStepper<B>& st, const State& s, int lo, int hi) {
  const Eigen::MatrixXd M = dense(st.mass(), lo, hi), K = dense(st.stiffness(), lo, hi);
  const Eigen::Map<const Eigen::VectorXd> u(s.wire.data() + B * lo, B * (hi - lo)),
      v(s.wire_rate.data() + B * lo, B * (hi - lo));
  return 0.5 * v.dot(M * v) + 0.5 * u.dot(K * u);
}

// the window stepped alone, as the fe model steps it (its right-hand side over the window, the
// layers' damping term, the window's solve), with no forces: the energy after each second
template <int B>
std::vector<double> window_free_run(const FeStepper<B>& st, const FeWindow<B>& win, State& s, int steps_per_s,
                                    int seconds) {
  std::vector<double> r(s.wire.size()), un(s.wire.size()), scratch, energy;
  for (int k = 1; k <= steps_per_s * seconds; ++k) {
    st.rhs(s, r, scratch, win.hi, win.lo);
    win.add_damping(s.wire.data(), r.data(), st.damping_in_rhs());
    un = s.wire;
    std::copy(r.begin() + B * win.lo, r.begin() + B * win.hi, un.begin() + B * win.lo);
    win.solve(un.data());
    st.advance(s, un, r, {}, {}, win.hi, win.lo);
    if (k % steps_per_s == 0) energy.push_back(window_energy(st, s, win.lo, win.hi));
  }
  return energy;
}
}  // namespace

TEST_CASE("moving window: its solve, product, columns and layer damping are the window's own matrices") {
  const SceneDesc s = en50318(4);
  const FeLine line(s);
  const double dt = 5e-4;
  FeStepper<4> st(line, dt, 0.0125, 1e-4);
  REQUIRE(st.ok());
  // the stations of spans 1 and 2 (60-180 m), a layer over the last 20 m before 180 m
  const auto& xs = line.station_x_m();
  int lo = 0, hi = 0;
  while (xs[static_cast<std::size_t>(lo)] < 60.0) ++lo;
  while (hi < line.stations() && xs[static_cast<std::size_t>(hi)] <= 180.0) ++hi;
  std::vector<double> eta(static_cast<std::size_t>(hi - lo), 0.0);
  FeWindow<4>::add_layer(eta, lo, xs, lo, hi, 180.0, 20.0, 30.0);
  // the profile: 30 at the end, a quarter of it halfway into the layer, nothing before it
  CHECK(eta.back() == Approx(30.0));
  for (int i = lo; i < hi; ++i) {
    const double x = xs[static_cast<std::size_t>(i)], e = eta[static_cast<std::size_t>(i - lo)];
    if (x < 160.0) CHECK(e == 0.0);
    if (std::abs(x - 170.0) < 1e-9) CHECK(e == Approx(7.5));
  }
  FeWindow<4> win;
  REQUIRE(win.place(st.effective(), st.mass(), lo, hi, eta, st.damping_in_effective()));
  // the same matrices dense: A = K_hat + 2/dt S M S over the window (pinned unknowns: identity rows)
  const int n = 4 * (hi - lo);
  Eigen::VectorXd sq(n);
  for (int i = 0; i < n; ++i) sq[i] = std::sqrt(eta[static_cast<std::size_t>(i / 4)]);
  const Eigen::MatrixXd C = sq.asDiagonal() * dense(st.mass(), lo, hi) * sq.asDiagonal();
  const Eigen::MatrixXd A = dense(st.effective(), lo, hi) + 2 / dt * C;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  std::vector<double> x(static_cast<std::size_t>(st.size()), 7.0), y = x, r(x.size(), 0.0);
  std::copy(b.data(), b.data() + n, x.begin() + 4 * lo);
  win.solve(x.data());
  const Eigen::VectorXd expect = A.ldlt().solve(b);
  const double scale = expect.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i) CHECK(std::abs(x[static_cast<std::size_t>(4 * lo + i)] - expect[i]) < 1e-10 * scale);
  // the stations outside are left alone
  CHECK(x[0] == 7.0);
  CHECK(x.back() == 7.0);
  // the product and the layers' term
  std::copy(b.data(), b.data() + n, y.begin() + 4 * lo);
  std::vector<double> ay(y.size(), 0.0);
  win.product(y.data(), ay.data());
  win.add_damping(y.data(), r.data(), 3.0);
  const Eigen::VectorXd ab = A * b, cb = 3.0 * C * b;
  for (int i = 0; i < n; ++i) {
    CHECK(std::abs(ay[static_cast<std::size_t>(4 * lo + i)] - ab[i]) < 1e-9 * ab.cwiseAbs().maxCoeff());
    CHECK(std::abs(r[static_cast<std::size_t>(4 * lo + i)] - cb[i]) < 1e-9 * cb.cwiseAbs().maxCoeff() + 1e-300);
  }
  // a column solved around its unknown alone: the window's inverse column to round-off, in the
  // middle, at the window's end and inside the layer
  const Eigen::MatrixXd inv = A.inverse();
  for (int station : {lo + (hi - lo) / 2, lo, hi - 3}) {
    const int dof = 4 * station + CW_W;
    std::vector<double> col;
    const int first = win.column(dof, col);
    const Eigen::VectorXd e = inv.col(dof - 4 * lo);
    for (int i = 0; i < n; ++i) {
      const int k = 4 * lo + i - first;
      const double got = k >= 0 && k < static_cast<int>(col.size()) ? col[static_cast<std::size_t>(k)] : 0.0;
      CHECK(std::abs(got - e[i]) < 1e-12 * e.cwiseAbs().maxCoeff());
    }
    // and local: a few dozen stations (its entries fall by about five per station), not the window
    CHECK(static_cast<int>(col.size()) / 4 < (hi - lo) / 2);
  }
}

TEST_CASE("moving window: a held end keeps the window's energy, an absorbing layer takes it up") {
  // undamped, 8 spans, released from a bump in span 2; the window the stations up to 300 m (the
  // line beyond held at rest), each wave running into its end at 300 m again and again
  const SceneDesc s = en50318(8);
  const FeLine line(s);
  FeStepper<4> st(line, 1e-3, 0.0, 0.0);
  REQUIRE(st.ok());
  const auto& xs = line.station_x_m();
  int hi = 0;
  while (xs[static_cast<std::size_t>(hi)] <= 300.0) ++hi;
  for (bool absorbing : {false, true}) {
    std::vector<double> eta(static_cast<std::size_t>(hi), 0.0);
    if (absorbing) FeWindow<4>::add_layer(eta, 0, xs, 0, hi, xs[static_cast<std::size_t>(hi - 1)], 80.0, 30.0);
    FeWindow<4> win;
    REQUIRE(win.place(st.effective(), st.mass(), 0, hi, eta, st.damping_in_effective()));
    State w = released(line, st, 90.0);
    st.start(w, {});
    const double e0 = window_energy(st, w, 0, hi);
    win.product(w.wire.data(), w.wire_effective_load.data());  // the window's K_hat u
    const std::vector<double> e = window_free_run(st, win, w, 1000, 10);
    INFO((absorbing ? "absorbing" : "held")
         << " end: energy " << e0 << " J, after 1, 5, 10 s " << e[0] << ", " << e[4] << ", " << e[9] << " J");
    CHECK(e0 > 0.1);
    if (!absorbing) {
      // a held end does no work: the undamped window conserves its energy as the whole line does
      // (the trapezoidal rule on a linear system, 1e-9 of round-off room as there)
      for (double ek : e) CHECK(std::abs(ek - e0) < 1e-9 * e0);
    } else {
      // damping only takes energy out: under the trapezoidal rule a linear system's energy falls
      // by dt v C v per step, so it never rises (1e-12 of round-off room)
      for (std::size_t k = 1; k < e.size(); ++k) CHECK(e[k] <= e[k - 1] * (1 + 1e-12));
      // the waves reach the layer after about a second (130 m at 122 m/s), and every reflection
      // of the line's droppers and supports runs into it again: after 10 s a fifth is gone at least
      // (measured 30 %: much of the energy stays in the spans' own swinging between the droppers)
      CHECK(e[0] > 0.99 * e0);
      CHECK(e[9] < 0.8 * e0);
    }
  }
}

TEST_CASE("moving window: the shipped three-section line is within 1 % of the whole line", "[slow]") {
  // every statistic of every pantograph (the bound for an approximation); docs/lines.md
  // has the table of all shipped cases (scripts/window_accuracy.py)
  for (const char* file : {"three_sections_300.toml"}) {
    const Model whole = build_model(wwtest::shipped_scene(file, {"run.moving_window_s=0"}));
    const Model windowed = build_model(wwtest::shipped_scene(file));
    REQUIRE(windowed.scene().run.moving_window_s > 0);
    const Evaluation a = evaluate(whole, simulate(whole)), b = evaluate(windowed, simulate(windowed));
    REQUIRE(a.metrics.pantographs.size() == b.metrics.pantographs.size());
    for (std::size_t i = 0; i < a.metrics.pantographs.size(); ++i) {
      const auto &p = a.metrics.pantographs[i], &q = b.metrics.pantographs[i];
      for (const auto& [name, x, y] : {std::tuple<const char*, double, double>{"mean", p.mean_force_N, q.mean_force_N},
                                       {"sd", p.std_force_N, q.std_force_N},
                                       {"stat max", p.stat_max_force_N, q.stat_max_force_N},
                                       {"stat min", p.stat_min_force_N, q.stat_min_force_N},
                                       {"max", p.max_force_N, q.max_force_N},
                                       {"min", p.min_force_N, q.min_force_N},
                                       {"uplift", p.max_support_uplift_m, q.max_support_uplift_m}}) {
        INFO(file << " p" << i << " " << name << ": whole " << x << ", window " << y);
        CHECK(std::abs(y - x) <= 0.01 * std::abs(x));
      }
      CHECK(std::abs(q.contact_loss_percent - p.contact_loss_percent) <= 0.01 * std::max(p.contact_loss_percent, 0.01));
    }
  }
}

TEST_CASE("moving window: too short a window, and a model without one, are located errors") {
  const std::string dir = wwtest::temp_dir("moving_window_bad");
  struct Bad {
    std::string text, says;
  };
  for (const Bad& b : {
           Bad{wwtest::simple_scene(16, "[run]\nmodel = \"fe\"\nmoving_window_s = 3.0\n"),
               "3 s is shorter than the least moving window, 7 s [A]"},
           Bad{wwtest::simple_scene(16, "[run]\nmodel = \"stiffness\"\nmoving_window_s = 7.0\n"),
               "the stiffness model has no moving window"},
       }) {
    INFO(b.text);
    const auto r = wwtest::check_scene_text(b.text, dir, "bad");
    CHECK(r.code == 2);
    CHECK(r.err.find("run.moving_window_s: ") != std::string::npos);
    CHECK(r.err.find(b.says) != std::string::npos);
  }
}
