// The grouped sine series of sine_points.h: per group one pass over the terms (folded by k mod
// 2S), then a short sum over 2S per point.
#include "sine_points.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace wirewave {

namespace {
using Mat = Eigen::Map<Eigen::MatrixXd>;
using ConstMat = Eigen::Map<const Eigen::MatrixXd>;
using Vec = Eigen::Map<Eigen::VectorXd>;
using ConstVec = Eigen::Map<const Eigen::VectorXd>;
}  // namespace

SinePoints::SinePoints(const std::vector<double>& x, double L, int terms, int periods)
    : terms_(terms), period_(2 * std::max(1, periods)) {
  const int S = period_ / 2;
  const double a = L / S, tol = 1e-9 * std::max(1.0, L);
  padded_ = (terms + 1 + period_ - 1) / period_ * period_;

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
    for (int k = 0; k < padded_; ++k) {
      grp.re.push_back(std::cos(k * M_PI * p / L));
      grp.im.push_back(std::sin(k * M_PI * p / L));
    }
    groups_.push_back(std::move(grp));
  }
  // W^(r j) = exp(i pi (r j mod 2S) / S), reduced before the angle so it is exact for large r j
  for (int j = 0; j <= S; ++j)
    for (int r = 0; r < period_; ++r) {
      const double angle = M_PI * ((r * j) % period_) / S;
      w_re_.push_back(std::cos(angle));
      w_im_.push_back(std::sin(angle));
    }
  work_c_.assign(static_cast<std::size_t>(padded_), 0.0);
  sum_re_.assign(groups_.size() * period_, 0.0);
  sum_im_.assign(groups_.size() * period_, 0.0);
}

void SinePoints::evaluate(const double* c, double* values) const {
  const int P = period_, M = padded_ / P;
  // k = 0 and the padding past n are zero (the transpose uses the same space)
  work_c_[0] = 0.0;
  std::copy(c, c + terms_, work_c_.begin() + 1);
  std::fill(work_c_.begin() + 1 + terms_, work_c_.end(), 0.0);
  const ConstMat C(work_c_.data(), P, M);
  // per group: B(r) = sum over k = r mod 2S of c_k E_p(k)
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    Vec(&sum_re_[g * P], P) = (C.array() * ConstMat(groups_[g].re.data(), P, M).array()).rowwise().sum();
    Vec(&sum_im_[g * P], P) = (C.array() * ConstMat(groups_[g].im.data(), P, M).array()).rowwise().sum();
  }
  // per point: Im(sum_r W^(r j) B(r)), with B conjugated for s = -1
  for (std::size_t i = 0; i < point_group_.size(); ++i) {
    const std::size_t g = static_cast<std::size_t>(point_group_[i]) * P, j = static_cast<std::size_t>(point_span_[i]) * P;
    values[i] = point_sign_[i] * ConstVec(&w_re_[j], P).dot(ConstVec(&sum_im_[g], P)) +
                ConstVec(&w_im_[j], P).dot(ConstVec(&sum_re_[g], P));
  }
}

void SinePoints::add_transpose(const double* values, double* c) const {
  const int P = period_, M = padded_ / P;
  // per group: A(r) = sum_i v_i Im W^(r j_i), B(r) = sum_i s_i v_i Re W^(r j_i)
  std::fill(sum_re_.begin(), sum_re_.end(), 0.0);
  std::fill(sum_im_.begin(), sum_im_.end(), 0.0);
  for (std::size_t i = 0; i < point_group_.size(); ++i) {
    const std::size_t g = static_cast<std::size_t>(point_group_[i]) * P, j = static_cast<std::size_t>(point_span_[i]) * P;
    Vec(&sum_im_[g], P) += values[i] * ConstVec(&w_im_[j], P);
    Vec(&sum_re_[g], P) += (point_sign_[i] * values[i]) * ConstVec(&w_re_[j], P);
  }
  // c_k += sum over groups of Re E_p(k) A(k mod 2S) + Im E_p(k) B(k mod 2S)
  Mat C(work_c_.data(), P, M);
  C.setZero();
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    C.array() += ConstMat(groups_[g].re.data(), P, M).array().colwise() * ConstVec(&sum_im_[g * P], P).array() +
                 ConstMat(groups_[g].im.data(), P, M).array().colwise() * ConstVec(&sum_re_[g * P], P).array();
  }
  Vec(c, terms_) += ConstVec(work_c_.data() + 1, terms_);
}

}  // namespace wirewave
