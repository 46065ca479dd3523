#pragma once
// The fe model's moving computational window (run.moving_window_s): a step solves only the
// stations [lo, hi) around the heads; the line outside is taken as at rest (no coupling across
// the window's ends: each end fixed at zero displacement). At each end an absorbing layer of
// mass-proportional damping, rising from zero inside to its largest at the end, takes up the
// waves that leave the window, so that a fixed end does not send them back to the heads. The
// window moves in whole steps; each move builds and factors its own effective stiffness (the
// cost of a few time steps, once per move).
#include <cmath>
#include <vector>

#include "../linalg/block_tridiag.h"

namespace wirewave {

template <int B>
class FeWindow {
 public:
  using Matrix = BlockTridiag<B>;

  int lo = 0, hi = 0;  ///< stations computed

  /// The window [lo, hi) of the effective stiffness Kh with the damping C_x = S M S added, S the
  /// diagonal of sqrt(eta) per station (eta [1/s]: zero but in the layers), times `in_effective`
  /// (Newmark: 2/dt). False if not positive definite.
  bool place(const Matrix& Kh, const Matrix& M, int from, int to, const std::vector<double>& eta, double in_effective) {
    lo = from;
    hi = to;
    const int n = hi - lo;
    A_ = Matrix(n);
    layers_.clear();
    for (int i = 0; i < n; ++i) {
      const double e = eta[static_cast<std::size_t>(i)];
      const double en = i + 1 < n ? eta[static_cast<std::size_t>(i + 1)] : 0.0;
      A_.D[i] = Kh.D[lo + i] + in_effective * e * M.D[lo + i];
      if (i + 1 < n) A_.U[i] = Kh.U[lo + i] + in_effective * std::sqrt(e * en) * M.U[lo + i];
    }
    // the layers' damping by itself, for the right-hand side: each run of stations with eta > 0
    for (int i = 0; i < n;) {
      if (eta[static_cast<std::size_t>(i)] <= 0) {
        ++i;
        continue;
      }
      int j = i;
      while (j < n && eta[static_cast<std::size_t>(j)] > 0) ++j;
      Layer l{lo + i, Matrix(j - i)};
      for (int k = i; k < j; ++k) {
        const double e = eta[static_cast<std::size_t>(k)];
        l.C.D[k - i] = e * M.D[lo + k];
        if (k + 1 < j) l.C.U[k - i] = std::sqrt(e * eta[static_cast<std::size_t>(k + 1)]) * M.U[lo + k];
      }
      layers_.push_back(std::move(l));
      i = j;
    }
    return A_.factor();
  }

  /// An absorbing layer's damping added to eta (one entry per station of the window from `from`):
  /// the stations [first, end) within `layer` of the window's end at x_end (xs: the stations'
  /// places) get eta_end d^2, d = 1 - |x - x_end| / layer the depth into the layer (1 at the end).
  static void add_layer(std::vector<double>& eta, int from, const std::vector<double>& xs, int first, int end,
                        double x_end, double layer, double eta_end) {
    for (int i = first; i < end; ++i) {
      const double d = 1 - std::abs(xs[static_cast<std::size_t>(i)] - x_end) / layer;
      if (d > 0) eta[static_cast<std::size_t>(i - from)] += eta_end * d * d;
    }
  }

  /// x = A^-1 x over the window (entries outside left alone).
  void solve(double* x) const { A_.solve(x + B * lo); }
  /// Column `dof` of A^-1 (dof inside the window) into y, solved on the stations around it alone:
  /// the columns of an effective stiffness fall by about five from one station to the next (the
  /// consistent mass couples neighbours), so some stations each side, widened until both ends are
  /// below 1e-17 of the largest entry (or reach the window's), give the column to round-off.
  /// Returns the unknown y[0] stands for.
  int column(int dof, std::vector<double>& y) const {
    const int s = dof / B;
    for (int reach = 4;; reach *= 2) {
      const int a = std::max(lo, s - reach), b = std::min(hi, s + reach + 1);
      Matrix local(b - a);
      for (int i = a; i < b; ++i) {
        local.D[i - a] = A_.D[i - lo];
        if (i + 1 < b) local.U[i - a] = A_.U[i - lo];
      }
      local.factor();
      y.assign(static_cast<std::size_t>(B * (b - a)), 0.0);
      y[static_cast<std::size_t>(dof - B * a)] = 1.0;
      local.solve(y.data());
      double big = 0, ends = 0;
      for (double v : y) big = std::max(big, std::abs(v));
      for (int l = 0; l < B; ++l) {
        if (a > lo) ends = std::max(ends, std::abs(y[static_cast<std::size_t>(l)]));
        if (b < hi) ends = std::max(ends, std::abs(y[y.size() - 1 - static_cast<std::size_t>(l)]));
      }
      if (ends <= 1e-17 * big || (a == lo && b == hi)) return B * a;
    }
  }
  /// y = A u over the window.
  void product(const double* u, double* y) const { A_.multiply(u + B * lo, y + B * lo); }
  /// r += c C_x u (the layers' damping term of the step's right-hand side).
  void add_damping(const double* u, double* r, double c) const {
    for (const Layer& l : layers_) {
      buffer_.assign(static_cast<std::size_t>(B * l.C.stations()), 0.0);
      l.C.multiply(u + B * l.first, buffer_.data());
      for (std::size_t i = 0; i < buffer_.size(); ++i) r[B * l.first + static_cast<int>(i)] += c * buffer_[i];
    }
  }

 private:
  struct Layer {
    int first;  // first station
    Matrix C;   // its damping
  };
  Matrix A_;
  std::vector<Layer> layers_;
  mutable std::vector<double> buffer_;
};

}  // namespace wirewave
