// The grouped sine series of sine_points.h: the weighted terms once, per group one pass over them
// folded by k mod 2S, then the 2S folded sums turned into the values at every span by a small
// product with W; the transpose runs the same steps backwards. Plain loops on four doubles at a
// time, compiled for AVX2 and the baseline (wide_loops.h).
#include "sine_points.h"

#include <algorithm>
#include <cmath>

#include "wide_loops.h"

namespace wirewave {

namespace {
using namespace wide;

// out_t = w_t (c_t - minus_t), minus and w optional
WIREWAVE_WIDE_LOOP
void weigh(const double* __restrict c, const double* __restrict minus, const double* __restrict w, int n,
           double* __restrict out) {
  for (int t = 0; t < n; ++t) {
    const double d = minus ? c[t] - minus[t] : c[t];
    out[t] = w ? w[t] * d : d;
  }
}

// c_t += w_t g_t, minus_t -= w_t g_t (minus and w optional)
WIREWAVE_WIDE_LOOP
void spread_back(const double* __restrict g, const double* __restrict w, int n, double* __restrict c,
                 double* __restrict minus) {
  for (int t = 0; t < n; ++t) {
    const double v = w ? w[t] * g[t] : g[t];
    c[t] += v;
    if (minus) minus[t] -= v;
  }
}

// re[r] = sum_m c[m P + r] v_re[m], im likewise with v_im (t = m P + r < n): the terms folded by
// their residue, eight residues at a time so that the partial sums stay in registers
WIREWAVE_WIDE_LOOP
void fold(const double* __restrict c, const double* __restrict v_re, const double* __restrict v_im, int P, int n,
          double* __restrict re, double* __restrict im) {
  int r0 = 0;
  for (; r0 + 8 <= P; r0 += 8) {
    v4 r_lo = {}, r_hi = {}, i_lo = {}, i_hi = {};
    int m = 0, t0 = r0;
    for (; t0 + 8 <= n; ++m, t0 += P) {
      const v4 lo = load4(c + t0), hi = load4(c + t0 + 4), vr = splat4(v_re[m]), vi = splat4(v_im[m]);
      r_lo += lo * vr;
      r_hi += hi * vr;
      i_lo += lo * vi;
      i_hi += hi * vi;
    }
    store4(re + r0, r_lo);
    store4(re + r0 + 4, r_hi);
    store4(im + r0, i_lo);
    store4(im + r0 + 4, i_hi);
    for (; t0 < n; ++m, t0 += P)  // the last, partial block
      for (int r = 0; r < 8 && t0 + r < n; ++r) {
        re[r0 + r] += c[t0 + r] * v_re[m];
        im[r0 + r] += c[t0 + r] * v_im[m];
      }
  }
  for (; r0 < P; ++r0) {  // residues left when P is no multiple of 8
    re[r0] = im[r0] = 0.0;
    for (int m = 0, t = r0; t < n; ++m, t += P) {
      re[r0] += c[t] * v_re[m];
      im[r0] += c[t] * v_im[m];
    }
  }
}

// g[m P + r] += v_re[m] a[r] + v_im[m] b[r]: folded sums spread back over the terms
WIREWAVE_WIDE_LOOP
void unfold(const double* __restrict a, const double* __restrict b, const double* __restrict v_re,
            const double* __restrict v_im, int P, int n, double* __restrict g) {
  for (int m = 0, t0 = 0; t0 < n; ++m, t0 += P) {
    const int width = std::min(P, n - t0);
    const v4 vr = splat4(v_re[m]), vi = splat4(v_im[m]);
    int r = 0;
    for (; r + 4 <= width; r += 4) store4(g + t0 + r, load4(g + t0 + r) + vr * load4(a + r) + vi * load4(b + r));
    for (; r < width; ++r) g[t0 + r] += v_re[m] * a[r] + v_im[m] * b[r];
  }
}

// out[j] = sum_r w[r][j] x[r] (w as [r][j] with J columns, J a multiple of 4): a small matrix
// times a vector, sixteen columns at a time in four independent partial sums
WIREWAVE_WIDE_LOOP
void rows_times(const double* __restrict w, const double* __restrict x, int P, int J, double* __restrict out) {
  int j = 0;
  for (; j + 16 <= J; j += 16) {
    v4 a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (int r = 0; r < P; ++r) {
      const v4 xr = splat4(x[r]);
      const double* row = w + r * J + j;
      a0 += load4(row) * xr;
      a1 += load4(row + 4) * xr;
      a2 += load4(row + 8) * xr;
      a3 += load4(row + 12) * xr;
    }
    store4(out + j, a0);
    store4(out + j + 4, a1);
    store4(out + j + 8, a2);
    store4(out + j + 12, a3);
  }
  for (; j < J; j += 4) {
    v4 a0 = {};
    for (int r = 0; r < P; ++r) a0 += load4(w + r * J + j) * splat4(x[r]);
    store4(out + j, a0);
  }
}
}  // namespace

SinePoints::SinePoints(const std::vector<double>& x, double L, int terms, int periods,
                       const std::vector<double>& weights)
    : terms_(terms), period_(2 * std::max(1, periods)), weights_(weights) {
  const int S = period_ / 2, P = period_, blocks = (terms + P - 1) / P;
  const double a = L / S, tol = 1e-9 * std::max(1.0, L);
  spans_ = (S + 1 + 3) / 4 * 4;    // j = 0..S, padded for rows_times
  const int Pc = (P + 3) / 4 * 4;  // r < P, padded likewise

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
  // E_p(k) = u(r) v(m) for k = m P + r + 1; the angles reduced by whole turns where they are exact
  for (double p : offsets) {
    Group grp;
    for (int r = 0; r < P; ++r) {
      grp.u_re.push_back(std::cos((r + 1) * M_PI * p / L));
      grp.u_im.push_back(std::sin((r + 1) * M_PI * p / L));
    }
    for (int m = 0; m < blocks; ++m) {
      grp.v_re.push_back(std::cos(m * P * M_PI * p / L));
      grp.v_im.push_back(std::sin(m * P * M_PI * p / L));
    }
    groups_.push_back(std::move(grp));
  }
  // W^(k j) = exp(i pi (k j mod 2S) / S) for k = r + 1, reduced before the angle so it is exact;
  // zero in the padding
  w_re_.assign(static_cast<std::size_t>(spans_ * Pc), 0.0);
  w_im_ = w_re_t_ = w_im_t_ = w_re_;
  for (int j = 0; j <= S; ++j)
    for (int r = 0; r < P; ++r) {
      const double angle = M_PI * (((r + 1) * j) % P) / S;
      w_re_[j * Pc + r] = w_re_t_[r * spans_ + j] = std::cos(angle);
      w_im_[j * Pc + r] = w_im_t_[r * spans_ + j] = std::sin(angle);
    }
  terms_work_.assign(static_cast<std::size_t>(terms), 0.0);
  fold_re_.assign(static_cast<std::size_t>(Pc), 0.0);
  fold_im_ = b_re_ = b_im_ = fold_re_;
  span_a_.assign(groups_.size() * spans_, 0.0);
  span_b_ = span_a_;
}

void SinePoints::evaluate(const double* c, double* values, const double* minus) const {
  const int P = period_, J = spans_;
  // the terms as given, or weighted and differenced into the work space
  const bool plain = !minus && weights_.empty();
  if (!plain) weigh(c, minus, weights_.empty() ? nullptr : weights_.data(), terms_, terms_work_.data());
  const double* terms = plain ? c : terms_work_.data();
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const Group& grp = groups_[g];
    // B(r) = u(r) sum_m c_(m P + r) v(m): the terms with k = r + 1 mod 2S, times E_p(k)
    fold(terms, grp.v_re.data(), grp.v_im.data(), P, terms_, fold_re_.data(), fold_im_.data());
    for (int r = 0; r < P; ++r) {
      b_re_[r] = grp.u_re[r] * fold_re_[r] - grp.u_im[r] * fold_im_[r];
      b_im_[r] = grp.u_re[r] * fold_im_[r] + grp.u_im[r] * fold_re_[r];
    }
    // at every span j: Im(sum_r W^(k j) B(r)) = s (Re W B_im)_j + (Im W B_re)_j (B conjugated for
    // s = -1)
    rows_times(w_re_t_.data(), b_im_.data(), P, J, &span_a_[g * J]);
    rows_times(w_im_t_.data(), b_re_.data(), P, J, &span_b_[g * J]);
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
  // straight into c, or into the work space to be weighted and given to both
  const bool plain = !minus && weights_.empty();
  double* terms = plain ? c : terms_work_.data();
  if (!plain) std::fill(terms_work_.begin(), terms_work_.end(), 0.0);
  // A(r) = sum_j a_j Im W^(k j), B(r) = sum_j b_j Re W^(k j) over the spans j = 0..S only (the
  // padding rows are zero); the term k gets
  // Re E_p(k) A + Im E_p(k) B = v_re(m) (A u_re + B u_im) + v_im(m) (B u_re - A u_im)
  const int rows = P / 2 + 1, cols = static_cast<int>(fold_re_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const Group& grp = groups_[g];
    rows_times(w_im_.data(), &span_a_[g * J], rows, cols, fold_im_.data());
    rows_times(w_re_.data(), &span_b_[g * J], rows, cols, fold_re_.data());
    for (int r = 0; r < P; ++r) {
      b_re_[r] = fold_im_[r] * grp.u_re[r] + fold_re_[r] * grp.u_im[r];
      b_im_[r] = fold_re_[r] * grp.u_re[r] - fold_im_[r] * grp.u_im[r];
    }
    unfold(b_re_.data(), b_im_.data(), grp.v_re.data(), grp.v_im.data(), P, terms_, terms);
  }
  if (!plain) spread_back(terms_work_.data(), weights_.empty() ? nullptr : weights_.data(), terms_, c, minus);
}

}  // namespace wirewave
