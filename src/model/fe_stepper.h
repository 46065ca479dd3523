#pragma once
// Newmark average acceleration on the finite-element catenary alone: the effective stiffness
// factored once; a step is one right-hand side, one solve (plus low-rank terms added by the
// caller), one update. Constant; the wire's values live in a State (wire, wire_rate,
// wire_effective_load, wire_forces). Shared by the fe model and the tests of its energy and wave speed.
#include <array>
#include <utility>
#include <vector>

#include "../linalg/block_tridiag.h"
#include "fe_line.h"
#include "wirewave/state.h"

namespace wirewave {

/// The catenary's matrices in blocks of B unknowns per station (B = 4 without stitch wires).
template <int B>
BlockTridiag<B> reduce_blocks(const BlockTridiag<kLocalDofs>& A) {
  BlockTridiag<B> out(A.stations());
  for (std::size_t i = 0; i < A.D.size(); ++i) out.D[i] = A.D[i].template topLeftCorner<B, B>();
  for (std::size_t i = 0; i < A.U.size(); ++i) out.U[i] = A.U[i].template topLeftCorner<B, B>();
  return out;
}

/// Newmark average acceleration (the trapezoidal rule) on the catenary: unknown (station, local)
/// is index station * B + local. The step needs one mass product and one solve: the stiffness
/// product K u_k is taken from K_hat u_k, which the previous step's right-hand side is.
template <int B>
class FeStepper {
 public:
  using Matrix = BlockTridiag<B>;

  FeStepper(const FeLine& fe, double dt, double alpha, double beta)
      : fe_(fe), dt_(dt), n_(B * fe.stations()), M_(reduce_blocks<B>(fe.mass())), K_(reduce_blocks<B>(fe.stiffness())) {
    // K_hat = K + 4/dt^2 M + 2/dt C with C = alpha M + beta K
    const double cm = 4 / (dt * dt) + 2 * alpha / dt, ck = 1 + 2 * beta / dt;
    Kh_ = Matrix::combine(ck, K_, cm, M_);
    Ks_ = K_;
    pin(Kh_);
    pin(Ks_);
    ok_ = Kh_.factor() && Ks_.factor();
    // the products' transposed blocks made now, so that the constant stepper is never written to
    std::vector<double> x(static_cast<std::size_t>(n_), 0.0), y = x;
    M_.multiply(x.data(), y.data());
    K_.multiply(x.data(), y.data());
    Kh_.multiply(x.data(), y.data());
    // r = f_k + f_{k+1} + M [(4/dt^2 + 2 alpha/dt) u + 4/dt v] + (2 beta/dt - 1) K u, with
    // K u = (K_hat u - cm M u) / ck: one mass product
    const double kk = (2 * beta / dt - 1) / ck;
    cu_ = cm - kk * cm;
    cv_ = 4 / dt;
    ckh_ = kk;
  }

  /// False if the effective or static stiffness is not positive definite.
  bool ok() const { return ok_; }
  int size() const { return n_; }
  const Matrix& effective() const { return Kh_; }
  const Matrix& statics() const { return Ks_; }
  const Matrix& mass() const { return M_; }
  const Matrix& stiffness() const { return K_; }
  /// The factor of an added damping C_x in K_hat (2/dt) and in the right-hand side (2/dt (1 - kk)):
  /// the moving window's absorbing layers.
  double damping_in_effective() const { return 2 / dt_; }
  double damping_in_rhs() const { return 2 / dt_ * (1 - ckh_); }

  /// A state at rest at zero displacement (its wire fields sized).
  void rest(State& s) const {
    s.wire.assign(static_cast<std::size_t>(n_), 0.0);
    s.wire_rate = s.wire_effective_load = s.wire;
    s.wire_forces.clear();
  }

  /// Start from s.wire, s.wire_rate as set, with the forces acting now (K_hat u computed once).
  void start(State& s, const SparseForces& forces_now) const {
    s.wire_effective_load.assign(static_cast<std::size_t>(n_), 0.0);
    Kh_.multiply(s.wire.data(), s.wire_effective_load.data());
    s.wire_forces = forces_now;
  }

  /// Right-hand side of the step without the forces at t_{k+1} (the caller adds those); `w` is
  /// scratch. With `stations`, the stations [from, stations) only: the line beyond them is at rest,
  /// and stays so exactly (FeLine: sections no head has reached), or is held (the moving window:
  /// FeWindow), so its entries are left alone.
  void rhs(const State& s, std::vector<double>& r, std::vector<double>& w, int stations = -1, int from = 0) const {
    const int n = stations < 0 ? n_ : B * stations;
    w.resize(static_cast<std::size_t>(n_));
    for (int i = B * from; i < n; ++i) w[i] = cu_ * s.wire[i] + cv_ * s.wire_rate[i];
    M_.multiply(w.data(), r.data(), ckh_, s.wire_effective_load.data(), stations, from);
    for (const auto& [c, a] : s.wire_forces) c.add_to(r, a);
  }

  /// Accept u_{k+1}, solved from r (which holds the loads already added) plus the low-rank forces
  /// `solved` (contacts, slack droppers); `loads` and `solved` are the forces at t_{k+1}. u_new gets
  /// the old u; r is consumed.
  void advance(State& s, std::vector<double>& u_new, std::vector<double>& r, const SparseForces& loads,
               const SparseForces& solved, int stations = -1, int from = 0) const {
    s.wire_effective_load.swap(r);  // r is rebuilt by the next rhs()
    for (const auto& [c, a] : solved) c.add_to(s.wire_effective_load, a);
    std::vector<double>&u = s.wire, &v = s.wire_rate;
    const int n = stations < 0 ? n_ : B * stations;
    for (int i = B * from; i < n; ++i) v[i] = 2 / dt_ * (u_new[i] - u[i]) - v[i];
    u.swap(u_new);
    s.wire_forces = loads;
    s.wire_forces.insert(s.wire_forces.end(), solved.begin(), solved.end());
  }

  /// Kinetic plus strain energy, 1/2 v^T M v + 1/2 u^T K u [J].
  double energy(const State& s) const {
    const std::vector<double>&u = s.wire, &v = s.wire_rate;
    std::vector<double> mv(u.size()), ku(u.size());
    M_.multiply(v.data(), mv.data());
    K_.multiply(u.data(), ku.data());
    double e = 0;
    for (int i = 0; i < n_; ++i) e += 0.5 * (v[i] * mv[i] + u[i] * ku[i]);
    return e;
  }

 private:
  const FeLine& fe_;
  double dt_, cu_ = 0, cv_ = 0, ckh_ = 0;
  int n_;
  Matrix M_, K_, Kh_, Ks_;
  bool ok_ = false;

  // absent or fixed unknowns: identity rows in the factored matrices, so they stay zero
  void pin(Matrix& A) {
    for (int i = 0; i < A.stations(); ++i)
      for (int l = 0; l < B; ++l)
        if (!fe_.active(i, l)) A.D[i](l, l) = 1.0;
  }
};

}  // namespace wirewave
