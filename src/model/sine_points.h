#pragma once
// A sine series sum_k c_k sin(k pi x / L), k = 1..n, at a fixed set of points (droppers,
// supports), and its transpose (point forces projected onto the modes). Done point by point this
// is n multiply-adds per point and dominates the string model's step; here the points are grouped
// by their place in the span, because a catenary repeats span by span:
//   x = j a + s p, a = L / S the span, s = +-1, so sin(k pi x / L) = Im(W^(k j) E_p(k)^s),
//   W = exp(i pi / S), E_p(k) = exp(i k pi p / L),
// and W^(k j) depends on k only through k mod 2S. One pass over the n terms per group then serves
// every span. The same sums regrouped: exact to rounding whatever the points (a point alone in
// its group costs four times the direct sum, so it is never much worse).
#include <vector>

namespace wirewave {

class SinePoints {
 public:
  /// Points x_i in [0, L]; `terms` = n; `periods` = S, the number of equal spans in L.
  SinePoints(const std::vector<double>& x_m, double length_m, int terms, int periods);

  /// values_i = sum_k c_k sin(k pi x_i / L); c has `terms` entries (c[0] is mode 1).
  void evaluate(const double* c, double* values) const;
  /// c_k += sum_i values_i sin(k pi x_i / L): the transpose of evaluate.
  void add_transpose(const double* values, double* c) const;

  std::size_t size() const { return point_group_.size(); }
  std::size_t groups() const { return groups_.size(); }

 private:
  struct Group {
    std::vector<double> re, im;  ///< E_p(k) = exp(i k pi p / L) for k = 0 .. padded-1
  };
  int terms_ = 0, period_ = 0;   ///< n; 2S, the period of W^(k j) in k
  int padded_ = 0;               ///< n + 1 rounded up to a multiple of 2S (k = 0 included, c_0 = 0)
  std::vector<Group> groups_;
  std::vector<int> point_group_, point_span_, point_sign_;  ///< per point: its group, j and s
  std::vector<double> w_re_, w_im_;                          ///< W^(r j), [j][r], j = 0..S, r < 2S
  // work space, reused by every call (the model steps one string at a time)
  mutable std::vector<double> work_c_, sum_re_, sum_im_;
};

}  // namespace wirewave
