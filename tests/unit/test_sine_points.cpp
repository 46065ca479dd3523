// The grouped sine series (src/model/sine_points.h) against the direct sums it replaces: the same
// sums regrouped, so they agree to rounding for any points, periodic or not, and the transpose is
// the exact adjoint of the evaluation.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "../../src/model/sine_points.h"

using wirewave::SinePoints;

namespace {
// sum_k c_k sin(k pi x / L), written out
double direct(const std::vector<double>& c, double x, double L) {
  double s = 0;
  for (std::size_t k = 1; k <= c.size(); ++k) s += c[k - 1] * std::sin(static_cast<double>(k) * M_PI * x / L);
  return s;
}

void check_against_direct(const std::vector<double>& x, double L, int n, int periods) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(static_cast<std::size_t>(n)), v(x.size());
  for (double& ck : c) ck = u(rng);
  for (double& vi : v) vi = u(rng);
  const SinePoints sp(x, L, n, periods);
  REQUIRE(sp.size() == x.size());

  // evaluation: rounding of n terms of size 1 is far below 1e-10
  std::vector<double> got(x.size());
  sp.evaluate(c.data(), got.data());
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(got[i] == Approx(direct(c, x[i], L)).margin(1e-10));

  // transpose: c_k += sum_i v_i sin(k pi x_i / L), on top of what c held
  std::vector<double> t(c);
  sp.add_transpose(v.data(), t.data());
  for (int k = 1; k <= n; k += 7) {
    double want = c[static_cast<std::size_t>(k - 1)];
    for (std::size_t i = 0; i < x.size(); ++i) want += v[i] * std::sin(k * M_PI * x[i] / L);
    CHECK(t[static_cast<std::size_t>(k - 1)] == Approx(want).margin(1e-10));
  }
  // the two share work space: an evaluation after a transpose is still the direct sum
  sp.evaluate(c.data(), got.data());
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(got[i] == Approx(direct(c, x[i], L)).margin(1e-10));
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
