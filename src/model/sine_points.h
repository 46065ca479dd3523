#pragma once
// A sine series sum_k w_k c_k sin(k pi x / L), k = 1..n, at a fixed set of points (droppers,
// supports), and its transpose (point forces projected onto the modes, c_k += w_k sum_i v_i
// sin(k pi x_i / L)); w_k is an optional weight per term (a dropper clamp's spreading factor).
// The string model uses it for the dropper forces T_i of the paper's eq. (5), spread over l_T,
// for the supports, and for the wire field at fixed stations.
// Done point by point this is n multiply-adds per point and dominated the string model's step;
// here the points are grouped by their place in the span, because a catenary repeats span by span:
//   x = j a + s p, a = L / S the span, s = +-1, so sin(k pi x / L) = Im(W^(k j) E_p(k)^s),
//   W = exp(i pi / S), E_p(k) = exp(i k pi p / L),
// and W^(k j) depends on k only through k mod 2S. Writing k = m 2S + r + 1, E_p(k) = u_p(r) v_p(m)
// splits too, so one pass over the n terms per group (with a scalar per block of 2S terms) serves
// every span. The same sums regrouped, exact to rounding whatever the points (places in the span
// that differ by less than 1e-9 L share a group; a point alone in its group costs about four
// times the direct sum, so it is never much worse).
#include <vector>

namespace wirewave {

class SinePoints {
 public:
  /// Points x_i in [0, L]; `terms` = n; `periods` = S, the number of equal spans in L; `weights`
  /// w_k (n of them, or empty for 1).
  SinePoints(const std::vector<double>& x_m, double length_m, int terms, int periods,
             const std::vector<double>& weights = {});

  /// values_i = sum_k w_k (c_k - minus_k) sin(k pi x_i / L); c (and minus, if given) hold n
  /// terms, c[0] is mode 1.
  void evaluate(const double* c, double* values, const double* minus = nullptr) const;
  /// c_k += w_k sum_i values_i sin(k pi x_i / L), and minus_k -= the same if given: the transpose.
  void add_transpose(const double* values, double* c, double* minus = nullptr) const;

  std::size_t size() const { return point_group_.size(); }
  std::size_t groups() const { return groups_.size(); }

 private:
  // terms run over t = k - 1 = m P + r, P = 2S: block m, residue r
  struct Group {
    std::vector<double> u_re, u_im;  ///< u(r) = exp(i (r + 1) pi p / L), r < P
    std::vector<double> v_re, v_im;  ///< v(m) = exp(i m P pi p / L), one per block
  };
  int terms_ = 0, period_ = 0;  ///< n; P = 2S, the period of W^(k j) in k
  int spans_ = 0;               ///< S + 1 (the values j = 0..S) rounded up to a multiple of 4
  std::vector<double> weights_;
  std::vector<Group> groups_;
  std::vector<int> point_group_, point_span_, point_sign_;  ///< per point: its group, j and s
  std::vector<double> w_re_, w_im_;                         ///< W^(k j) for k = r + 1, r < P, as [j][r], r padded to 4
  std::vector<double> w_re_t_, w_im_t_;                     ///< the same as [r][j], j padded to 4
  // work space, reused by every call (the model steps one string at a time)
  mutable std::vector<double> terms_work_, fold_re_, fold_im_, b_re_, b_im_, span_a_, span_b_;
};

}  // namespace wirewave
