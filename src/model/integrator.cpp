// Central difference (paper eq. (13)) and Newmark average acceleration for a pantograph chain
// whose head rests on a unilateral spring; the spring enters as a rank-one term.
#include "wirewave/integrator.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace wirewave {

std::string integrator_name(IntegratorKind kind) { return name_of(kind); }

namespace {
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
Mat from_row_major(const std::vector<double>& m, int n) {
  return Eigen::Map<const Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(m.data(), n, n);
}
Vec to_vec(const std::vector<double>& v) {
  return Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
}
std::vector<double> to_std(const Vec& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

struct ChainIntegrator::Impl {
  IntegratorKind kind;
  int n;
  double dt;
  Mat M, C, K;
  Vec F0;          // static lifting force on the lowest mass (paper's F_e)
  Mat lhs_inv;     // central difference: (M/dt^2 + C/(2dt))^-1; Newmark: (K + 4M/dt^2 + 2C/dt)^-1
  Vec lhs_inv_e1;  // lhs_inv * e1, for the rank-one contact update
  Mat K_inv;       // for the static start

  // external load vector at one instant: F0 on the lowest mass, aerodynamic force on the head
  Vec load(const ContactPoint& c) const {
    Vec f = F0;
    f(0) += c.head_force_N;
    if (c.mass_force_N)
      for (int i = 0; i < n && i < static_cast<int>(c.mass_force_N->size()); ++i) f(i) += (*c.mass_force_N)[i];
    return f;
  }
};

ChainIntegrator::ChainIntegrator(IntegratorKind kind, const PantographModel& p, double dt_s)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.kind = kind;
  m.n = p.n_masses;
  m.dt = dt_s;
  m.M = from_row_major(p.mass, m.n);
  m.C = from_row_major(p.damping, m.n);
  m.K = from_row_major(p.stiffness, m.n);
  m.F0 = Vec::Zero(m.n);
  m.F0(m.n - 1) = p.static_force_N;
  const double dt = dt_s;
  Mat lhs = kind == IntegratorKind::CentralDifference ? Mat(m.M / (dt * dt) + m.C / (2 * dt))
                                                      : Mat(m.K + 4 * m.M / (dt * dt) + 2 * m.C / dt);
  m.lhs_inv = lhs.inverse();
  m.lhs_inv_e1 = m.lhs_inv.col(0);
  m.K_inv = m.K.fullPivLu().solve(Mat::Identity(m.n, m.n));
}

ChainIntegrator::~ChainIntegrator() = default;
ChainIntegrator::ChainIntegrator(ChainIntegrator&&) noexcept = default;
ChainIntegrator& ChainIntegrator::operator=(ChainIntegrator&&) noexcept = default;
IntegratorKind ChainIntegrator::kind() const { return impl_->kind; }

ChainState ChainIntegrator::equilibrium(const ContactPoint& now) const {
  const Impl& m = *impl_;
  // (K + k e1 e1^T) y = F + k w e1, assuming contact; a chain that would lift off is not in contact
  Mat Kc = m.K;
  const double k = now.stiffness_N_m();
  Kc(0, 0) += k;
  Vec f = m.load(now);
  f(0) += k * now.wire_free_m;
  Vec y = Kc.fullPivLu().solve(f);
  if (k * (y(0) - now.wire_free_m) <= 0.0) y = m.K.fullPivLu().solve(m.load(now));
  return initial_state(to_std(y), std::vector<double>(static_cast<std::size_t>(m.n), 0.0), now);
}

ChainState ChainIntegrator::initial_state(const std::vector<double>& y0, const std::vector<double>& v0,
                                          const ContactPoint& now) const {
  const Impl& m = *impl_;
  const double dt = m.dt;
  Vec y = to_vec(y0), v = to_vec(v0);
  // M a0 = F - C v0 - K y0 - F_c e1
  Vec f = m.load(now) - m.C * v - m.K * y;
  f(0) -= now.force_N(y(0));
  Vec a = m.M.ldlt().solve(f);
  ChainState s;
  s.y = y0;
  s.v = v0;
  s.a = to_std(a);
  s.y_prev = to_std(y - dt * v + dt * dt / 2 * a);
  s.contact_force_N = now.force_N(y(0));
  return s;
}

void ChainIntegrator::step(ChainState& s, const ContactPoint& now, const ContactPoint& next) const {
  const Impl& m = *impl_;
  const double dt = m.dt;
  Vec y = to_vec(s.y), v = to_vec(s.v), a = to_vec(s.a);
  if (m.kind == IntegratorKind::CentralDifference) {
    // paper eq. (13): [M/dt^2 + C/2dt] Y_{k+1} = F_k - [K - 2M/dt^2] Y_k - [M/dt^2 - C/2dt] Y_{k-1},
    // with k_w in K (and k_w w_free in F) while the head is in contact at t_k
    Vec yp = to_vec(s.y_prev);
    Vec f = m.load(now);
    f(0) -= now.force_N(y(0));
    Vec rhs = f - (m.K - 2 * m.M / (dt * dt)) * y - (m.M / (dt * dt) - m.C / (2 * dt)) * yp;
    Vec yn = m.lhs_inv * rhs;
    Vec vn = (yn - yp) / (2 * dt);  // velocity at t_k (central); kept as the step's velocity
    s.y_prev = s.y;
    s.y = to_std(yn);
    s.v = to_std(vn);
    s.a = to_std((yn - 2 * y + yp) / (dt * dt));
    s.contact_force_N = next.force_N(yn(0));
    return;
  }
  // Newmark average acceleration: predict without contact, then the unilateral contact force
  // from the head's compliance (exact: a rank-one correction, Sherman-Morrison)
  const Prediction p = predict(s, next);
  const double k = next.stiffness_N_m();
  double f = k * (p.head_free_m() - next.wire_free_m) / (1.0 + k * p.head_compliance_m_N());
  commit(s, p, f > 0.0 ? f : 0.0);
}

ChainIntegrator::Prediction ChainIntegrator::predict(const ChainState& s, const ContactPoint& next) const {
  const Impl& m = *impl_;
  if (m.kind != IntegratorKind::Newmark) throw std::logic_error("ChainIntegrator::predict is Newmark only");
  const double dt = m.dt;
  const Vec y = to_vec(s.y), v = to_vec(s.v), a = to_vec(s.a);
  // (K + 4M/dt^2 + 2C/dt) y_{k+1} = F_{k+1} + M (4/dt^2 y + 4/dt v + a) + C (2/dt y + v)
  const Vec rhs = m.load(next) + m.M * (4 / (dt * dt) * y + 4 / dt * v + a) + m.C * (2 / dt * y + v);
  Prediction p;
  p.y_free = to_std(m.lhs_inv * rhs);
  p.y_per_newton = to_std(m.lhs_inv_e1);
  return p;
}

ChainIntegrator::Prediction ChainIntegrator::static_prediction(const ContactPoint& now) const {
  const Impl& m = *impl_;
  Prediction p;
  p.y_free = to_std(m.K_inv * m.load(now));
  p.y_per_newton = to_std(m.K_inv.col(0));
  return p;
}

ChainState ChainIntegrator::at_rest(const Prediction& statics, double contact_force_N) const {
  const Impl& m = *impl_;
  ChainState s;
  s.y = to_std(to_vec(statics.y_free) - to_vec(statics.y_per_newton) * contact_force_N);
  s.v.assign(static_cast<std::size_t>(m.n), 0.0);
  s.a = s.v;
  s.y_prev = s.y;
  s.contact_force_N = contact_force_N;
  return s;
}

void ChainIntegrator::commit(ChainState& s, const Prediction& p, double contact_force_N) const {
  const Impl& m = *impl_;
  if (m.kind != IntegratorKind::Newmark) throw std::logic_error("ChainIntegrator::commit is Newmark only");
  const double dt = m.dt;
  const Vec y = to_vec(s.y), v = to_vec(s.v), a = to_vec(s.a);
  const Vec yn = to_vec(p.y_free) - to_vec(p.y_per_newton) * contact_force_N;
  const Vec an = 4 / (dt * dt) * (yn - y) - 4 / dt * v - a;
  const Vec vn = v + dt / 2 * (a + an);
  s.y_prev = s.y;
  s.y = to_std(yn);
  s.v = to_std(vn);
  s.a = to_std(an);
  s.contact_force_N = contact_force_N;
}

double ChainIntegrator::energy_J(const ChainState& s) const {
  const Impl& m = *impl_;
  const Vec y = to_vec(s.y), v = to_vec(s.v);
  return 0.5 * v.dot(m.M * v) + 0.5 * y.dot(m.K * y) - m.F0.dot(y);
}

double ChainIntegrator::static_energy_J() const {
  const Impl& m = *impl_;
  return 0.5 * m.F0.dot(m.K_inv * m.F0);
}

double central_difference_limit_s(const PantographModel& p, double k_head_N_m) {
  std::vector<double> f = pantograph_frequencies_hz(p, k_head_N_m);
  if (f.empty() || f.back() <= 0.0) return 1e300;
  return 2.0 / (2 * M_PI * f.back());
}

}  // namespace wirewave
