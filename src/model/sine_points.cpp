// The grouped sine series of sine_points.h: per group one pass over the terms (folded by k mod
// 2S), then the 2S folded sums turned into the values at every span by a small product with W.
// Plain loops over contiguous rows, so that they vectorise (wide_loops.h).
#include "sine_points.h"

#include <algorithm>
#include <cmath>

#include "wide_loops.h"

namespace wirewave {

namespace {
// re[t mod P] = sum_t (c_t - minus_t) e_re[t] over t < n, im likewise: the terms folded by k mod P
WIREWAVE_WIDE_LOOP
void fold(const double* __restrict c, const double* __restrict minus, const double* __restrict e_re,
          const double* __restrict e_im, int P, int n, double* __restrict re, double* __restrict im) {
  std::fill(re, re + P, 0.0);
  std::fill(im, im + P, 0.0);
  int t0 = 0;
  for (; t0 + P <= n; t0 += P)
    for (int r = 0; r < P; ++r) {
      const double d = minus ? c[t0 + r] - minus[t0 + r] : c[t0 + r];
      re[r] += d * e_re[t0 + r];
      im[r] += d * e_im[t0 + r];
    }
  for (int r = 0; t0 + r < n; ++r) {
    const double d = minus ? c[t0 + r] - minus[t0 + r] : c[t0 + r];
    re[r] += d * e_re[t0 + r];
    im[r] += d * e_im[t0 + r];
  }
}

// c_t += e_re[t] a[t mod P] + e_im[t] b[t mod P] (minus_t -= the same): the folded sums spread
// back over the terms
WIREWAVE_WIDE_LOOP
void unfold(const double* __restrict a, const double* __restrict b, const double* __restrict e_re,
            const double* __restrict e_im, int P, int n, double* __restrict c, double* __restrict minus) {
  for (int t0 = 0; t0 < n; t0 += P) {
    const int m = std::min(P, n - t0);
    for (int r = 0; r < m; ++r) {
      const double v = e_re[t0 + r] * a[r] + e_im[t0 + r] * b[r];
      c[t0 + r] += v;
      if (minus) minus[t0 + r] -= v;
    }
  }
}

// out[j] = sum_r w[r][j] x[r] (w as [r][j] with J columns): a small matrix times a vector
WIREWAVE_WIDE_LOOP
void rows_times(const double* __restrict w, const double* __restrict x, int P, int J, double* __restrict out) {
  std::fill(out, out + J, 0.0);
  for (int r = 0; r < P; ++r)
    for (int j = 0; j < J; ++j) out[j] += w[r * J + j] * x[r];
}
}  // namespace

SinePoints::SinePoints(const std::vector<double>& x, double L, int terms, int periods,
                       const std::vector<double>& weights)
    : terms_(terms), period_(2 * std::max(1, periods)) {
  const int S = period_ / 2;
  const double a = L / S, tol = 1e-9 * std::max(1.0, L);
  spans_ = S + 1;

  // each point as j a + s p, 0 <= p <= a / 2, grouped by p
  std::vector<double> offsets;
  for (double xi : x) {
    const int j = std::clamp(static_cast<int>(std::lround(xi / a)), 0, S);
    const double p = xi - j * a;
    const double ap = std::abs(p);
    std::size_t g = 0;
    while (g < offsets.size() && std::abs(offsets[g] - ap) > tol) ++g;
    if (g == offsets.size()) offsets.push_back(ap);
    point_group_.push_back(static_cast<int>(g));
    point_span_.push_back(j);
    point_sign_.push_back(p < 0 ? -1 : 1);
  }
  for (double p : offsets) {
    Group grp;
    for (int k = 1; k <= terms; ++k) {
      const double w = weights.empty() ? 1.0 : weights[static_cast<std::size_t>(k - 1)];
      grp.re.push_back(w * std::cos(k * M_PI * p / L));
      grp.im.push_back(w * std::sin(k * M_PI * p / L));
    }
    groups_.push_back(std::move(grp));
  }
  // W^(k j) = exp(i pi (k j mod 2S) / S) for k = t + 1, reduced before the angle so it is exact
  w_re_.resize(static_cast<std::size_t>(spans_ * period_));
  w_im_ = w_re_t_ = w_im_t_ = w_re_;
  for (int j = 0; j < spans_; ++j)
    for (int r = 0; r < period_; ++r) {
      const double angle = M_PI * (((r + 1) * j) % period_) / S;
      w_re_[j * period_ + r] = w_re_t_[r * spans_ + j] = std::cos(angle);
      w_im_[j * period_ + r] = w_im_t_[r * spans_ + j] = std::sin(angle);
    }
  sum_re_.assign(groups_.size() * period_, 0.0);
  sum_im_ = sum_re_;
  span_a_.assign(groups_.size() * spans_, 0.0);
  span_b_ = span_a_;
}

void SinePoints::evaluate(const double* c, double* values, const double* minus) const {
  const int P = period_, J = spans_;
  // per group: B(r) = sum over k = r mod 2S of c_k E_p(k); then at every span j
  // Im(sum_r W^(r j) B(r)) = (Re W B_im)_j s + (Im W B_re)_j, B conjugated for s = -1
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    fold(c, minus, groups_[g].re.data(), groups_[g].im.data(), P, terms_, &sum_re_[g * P], &sum_im_[g * P]);
    rows_times(w_re_t_.data(), &sum_im_[g * P], P, J, &span_a_[g * J]);
    rows_times(w_im_t_.data(), &sum_re_[g * P], P, J, &span_b_[g * J]);
  }
  for (std::size_t i = 0; i < point_group_.size(); ++i) {
    const std::size_t at = static_cast<std::size_t>(point_group_[i] * J + point_span_[i]);
    values[i] = point_sign_[i] * span_a_[at] + span_b_[at];
  }
}

void SinePoints::add_transpose(const double* values, double* c, double* minus) const {
  const int P = period_, J = spans_;
  // per group and span: a_j = sum v_i, b_j = sum s_i v_i over its points
  std::fill(span_a_.begin(), span_a_.end(), 0.0);
  std::fill(span_b_.begin(), span_b_.end(), 0.0);
  for (std::size_t i = 0; i < point_group_.size(); ++i) {
    const std::size_t at = static_cast<std::size_t>(point_group_[i] * J + point_span_[i]);
    span_a_[at] += values[i];
    span_b_[at] += point_sign_[i] * values[i];
  }
  // A(r) = sum_j a_j Im W^(r j), B(r) = sum_j b_j Re W^(r j); then c_k += Re E_p(k) A(k mod 2S) +
  // Im E_p(k) B(k mod 2S), group after group
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    rows_times(w_im_.data(), &span_a_[g * J], J, P, &sum_im_[g * P]);
    rows_times(w_re_.data(), &span_b_[g * J], J, P, &sum_re_[g * P]);
    unfold(&sum_im_[g * P], &sum_re_[g * P], groups_[g].re.data(), groups_[g].im.data(), P, terms_, c, minus);
  }
}

}  // namespace wirewave
