#pragma once
// Symmetric block-tridiagonal matrices, one block per mesh station: the storage and solver of the
// static and finite-element catenary. Blocks are fixed-size Eigen matrices, so the products and
// the block LDL^T sweeps vectorize; cost O(stations B^3) to factor, O(stations B^2) to solve.
#include <Eigen/Dense>
#include <vector>

namespace wirewave {

/// D[i] is station i's block, U[i] couples station i to i+1 (the (i+1, i) block is U[i]^T).
template <int B>
class BlockTridiag {
 public:
  using Block = Eigen::Matrix<double, B, B>;
  using Vec = Eigen::Matrix<double, B, 1>;

  BlockTridiag() = default;
  explicit BlockTridiag(int stations)
      : D(static_cast<std::size_t>(stations), Block::Zero()),
        U(static_cast<std::size_t>(stations > 0 ? stations - 1 : 0), Block::Zero()) {}

  std::vector<Block> D, U;

  int stations() const { return static_cast<int>(D.size()); }
  int size() const { return B * stations(); }

  /// alpha A + beta C (same layout).
  static BlockTridiag combine(double alpha, const BlockTridiag& A, double beta, const BlockTridiag& C) {
    BlockTridiag out(A.stations());
    for (std::size_t i = 0; i < A.D.size(); ++i) out.D[i] = alpha * A.D[i] + beta * C.D[i];
    for (std::size_t i = 0; i < A.U.size(); ++i) out.U[i] = alpha * A.U[i] + beta * C.U[i];
    return out;
  }

  /// y = A x (x, y of size B * stations), or y = A x + c z when z is given; over the stations
  /// [from, first) only when given (A's coupling past them taken as zero: the rest of y is left alone).
  void multiply(const double* x, double* y, double c = 0.0, const double* z = nullptr, int first = -1,
                int from = 0) const {
    const int n = first < 0 ? stations() : first;
    if (Ut_.size() != U.size()) {  // transposed couplings, stored once for the products
      Ut_.resize(U.size());
      for (std::size_t i = 0; i < U.size(); ++i) Ut_[i] = U[i].transpose();
    }
    auto X = [x](int i) { return Eigen::Map<const Vec>(x + B * i); };
    for (int i = from; i < n; ++i) {
      Vec s = D[i] * X(i);
      if (i + 1 < n) s.noalias() += U[i] * X(i + 1);
      if (i > from) s.noalias() += Ut_[i - 1] * X(i - 1);
      if (z) s.noalias() += c * Eigen::Map<const Vec>(z + B * i);
      Eigen::Map<Vec>(y + B * i) = s;
    }
  }

  /// Block LDL^T: S_0 = D_0, S_i = D_i - U_{i-1}^T S_{i-1}^-1 U_{i-1}; false if not positive definite.
  bool factor() {
    const int n = stations();
    S_inv_.resize(D.size());
    L_.resize(D.size());
    for (int i = 0; i < n; ++i) {
      Block S = D[i];
      if (i > 0) {
        L_[i] = U[i - 1].transpose() * S_inv_[i - 1];  // the multiplier of station i - 1
        S.noalias() -= L_[i] * U[i - 1];
      }
      Eigen::LLT<Block> llt(S);
      if (llt.info() != Eigen::Success) return false;
      S_inv_[i] = llt.solve(Block::Identity());
    }
    // backward multipliers W_i = S_i^-1 U_i: the sweep's dependent chain is then one product
    W_.resize(U.size());
    for (std::size_t i = 0; i < U.size(); ++i) W_[i] = S_inv_[i] * U[i];
    return true;
  }

  /// Solve A x = r in place after factor(); with `first` stations only (A's coupling past them
  /// zero, so the same numbers as the whole solve there: the rest of x is left alone).
  void solve(double* x, int first = -1) const {
    const int n = first < 0 ? stations() : first;
    // forward: y_i = r_i - L_i y_{i-1}
    for (int i = 1; i < n; ++i) Eigen::Map<Vec>(x + B * i) -= L_[i] * Eigen::Map<const Vec>(x + B * (i - 1));
    // backward: x_i = S_i^-1 y_i - W_i x_{i+1}
    Vec next = S_inv_[n - 1] * Eigen::Map<const Vec>(x + B * (n - 1));
    Eigen::Map<Vec>(x + B * (n - 1)) = next;
    for (int i = n - 2; i >= 0; --i) {
      next = S_inv_[i] * Eigen::Map<const Vec>(x + B * i) - W_[i] * next;
      Eigen::Map<Vec>(x + B * i) = next;
    }
  }

  /// Diagonal blocks of the inverse (selected inversion after factor()): the forward Schur
  /// complements S_i and the backward ones R_i give G_ii = (S_i + R_i - D_i)^-1.
  std::vector<Block> inverse_diagonal() const {
    const int n = stations();
    std::vector<Block> G(D.size());
    Block R_next_inv = Block::Zero();
    for (int i = n - 1; i >= 0; --i) {
      Block R = D[i];
      if (i + 1 < n) R.noalias() -= U[i] * R_next_inv * U[i].transpose();
      Block S = D[i];
      if (i > 0) S.noalias() -= L_[i] * U[i - 1];
      G[i] = (S + R - D[i]).llt().solve(Block::Identity());
      R_next_inv = R.llt().solve(Block::Identity());
    }
    return G;
  }

 private:
  std::vector<Block> S_inv_, L_, W_;  // inverted forward Schur complements, forward and backward multipliers
  mutable std::vector<Block> Ut_;     // U_i^T, made by the first product (D and U must not change after)
};

}  // namespace wirewave
