// The mode shapes under a moving head by their recurrence, and the grouped sine series (src/model/sine_points.h)
// against the direct sums it replaces: the same sums regrouped, so they agree to rounding for any points, periodic or
// not, and the transpose is the exact adjoint of the evaluation.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "../../src/model/sine_points.h"
#include "../../src/model/string_modal.h"

using wirewave::SinePoints;

namespace {
// sum_k c_k sin(k pi x / L), written out
double direct(const std::vector<double>& c, double x, double L) {
  double s = 0;
  for (std::size_t k = 1; k <= c.size(); ++k) s += c[k - 1] * std::sin(static_cast<double>(k) * M_PI * x / L);
  return s;
}

// the direct sums with a weight per term: sum_k w_k (c_k - minus_k) sin(k pi x / L), and
// c_k += w_k sum_i v_i sin(k pi x_i / L)
void check_against_direct(const std::vector<double>& x, double L, int n, int periods) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(static_cast<std::size_t>(n)), minus(c), w(c), v(x.size());
  for (double& ck : c) ck = u(rng);
  for (double& mk : minus) mk = u(rng);
  for (double& wk : w) wk = u(rng);
  for (double& vi : v) vi = u(rng);
  std::vector<double> diff(c), weighted(c);
  for (std::size_t k = 0; k < c.size(); ++k) {
    diff[k] = w[k] * (c[k] - minus[k]);
    weighted[k] = w[k] * c[k];
  }
  const SinePoints plain(x, L, n, periods), sp(x, L, n, periods, w);
  REQUIRE(sp.size() == x.size());

  // evaluation: rounding of n terms of size 1 is far below 1e-10
  std::vector<double> got(x.size());
  plain.evaluate(c.data(), got.data());
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(got[i] == Approx(direct(c, x[i], L)).margin(1e-10));
  sp.evaluate(c.data(), got.data());
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(got[i] == Approx(direct(weighted, x[i], L)).margin(1e-10));
  sp.evaluate(c.data(), got.data(), minus.data());
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(got[i] == Approx(direct(diff, x[i], L)).margin(1e-10));

  // transpose: c_k += w_k sum_i v_i sin(k pi x_i / L) on top of what c held, minus_k -= it
  // (and without weights or a second target: straight into c)
  std::vector<double> t(c), t_minus(minus), t_plain(c);
  sp.add_transpose(v.data(), t.data(), t_minus.data());
  plain.add_transpose(v.data(), t_plain.data());
  for (int k = 1; k <= n; k += 7) {
    const std::size_t at = static_cast<std::size_t>(k - 1);
    double sum = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += v[i] * std::sin(k * M_PI * x[i] / L);
    CHECK(t[at] == Approx(c[at] + w[at] * sum).margin(1e-10));
    CHECK(t_minus[at] == Approx(minus[at] - w[at] * sum).margin(1e-10));
    CHECK(t_plain[at] == Approx(c[at] + sum).margin(1e-10));
  }
  // the two share work space: an evaluation after a transpose is still the direct sum
  sp.evaluate(c.data(), got.data(), minus.data());
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(got[i] == Approx(direct(diff, x[i], L)).margin(1e-10));
}
}  // namespace

TEST_CASE("sine points: droppers repeating span by span give the direct sums, with few groups") {
  // 16 spans of 50 m, six droppers placed symmetrically in each, supports at every span end
  const double L = 800.0;
  std::vector<double> x;
  for (int j = 0; j < 16; ++j)
    for (double p : {5.0, 13.0, 21.0, 29.0, 37.0, 45.0}) x.push_back(50.0 * j + p);
  for (int j = 0; j <= 16; ++j) x.push_back(50.0 * j);
  check_against_direct(x, L, 1200, 16);
  // 5 and 45 m are one offset seen from either support: three dropper groups and the supports
  CHECK(SinePoints(x, L, 1200, 16).groups() == 4);
}

TEST_CASE("sine points: irregular points and a count of terms that is no multiple of the period") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 330.0);
  std::vector<double> x{0.0, 330.0, 165.0};
  for (int i = 0; i < 40; ++i) x.push_back(u(rng));
  check_against_direct(x, 330.0, 517, 6);
  check_against_direct(x, 330.0, 517, 1);
}

TEST_CASE("sine points: the mode shapes under a head by recurrence are sin(k pi x / L)") {
  // the recurrence runs 8 lanes apart; its rounding grows like k eps, so 1e-11 at 2400 modes
  const double L = 800.0;
  std::vector<double> out(2400);
  for (double x : {0.0, 1e-3, 0.069, 5.0, 123.456, 399.99, 400.0, 650.5, 799.93, 800.0}) {
    wirewave::string_mode_sines(x, L, 2400, out.data());
    double worst = 0;
    for (int k = 1; k <= 2400; ++k) worst = std::max(worst, std::abs(out[k - 1] - std::sin(k * M_PI * x / L)));
    INFO("x = " << x);
    CHECK(worst < 1e-11);
  }
}
