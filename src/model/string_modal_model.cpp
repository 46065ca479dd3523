// The `string_modal` model, the paper's section 3 traversal algorithm: at every step the modal
// coordinates of the contact wire and the messenger (eq. (5)-(7)) and each pantograph (eq. (1)-(4))
// advance by the central difference (eq. (13)); the contact is checked at every step; with two or
// more pantographs each steps against the wire at t_k with the others' forces frozen (PerHead).
#include <algorithm>
#include <cmath>
#include <memory>

#include "sine_points.h"
#include "string_modal.h"
#include "wide_loops.h"
#include "wirewave/catenary_model.h"

namespace wirewave {

namespace {
// sum_k q_k p_k and sum_k q_k s_k p_k, four partial sums of four each (so that they vectorise,
// always in the same order): the wire at a point and under a head of spread s
WIREWAVE_WIDE_LOOP
void point_and_head(const double* __restrict q, const double* __restrict p, const double* __restrict s, std::size_t n,
                    double& at_point, double& under_head) {
  using namespace wide;
  v4 a0 = {}, a1 = {}, b0 = {}, b1 = {};
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    const v4 qp0 = load4(q + k) * load4(p + k), qp1 = load4(q + k + 4) * load4(p + k + 4);
    a0 += qp0;
    a1 += qp1;
    b0 += qp0 * load4(s + k);
    b1 += qp1 * load4(s + k + 4);
  }
  at_point = sum4(a0 + a1);
  under_head = sum4(b0 + b1);
  for (; k < n; ++k) {
    at_point += q[k] * p[k];
    under_head += q[k] * p[k] * s[k];
  }
}

// f_k += F s_k p_k: a head's force on the modes
WIREWAVE_WIDE_LOOP
void add_head_force(double F, const double* __restrict p, const double* __restrict s, std::size_t n,
                    double* __restrict f) {
  for (std::size_t k = 0; k < n; ++k) f[k] += F * (s[k] * p[k]);
}

// one string's modal coordinates stepped by the paper's eq. (13), mode by mode:
// (1/dt^2 + z/(2 dt)) q_{k+1} = f/m - (w^2 - 2/dt^2) q_k - (1/dt^2 - z/(2 dt)) q_{k-1},
// as q_{k+1} = a f + b q_k - d q_{k-1}
WIREWAVE_WIDE_LOOP
void modal_step(std::size_t n, const double* __restrict a, const double* __restrict b, const double* __restrict d,
                const double* __restrict q, double* __restrict q_prev_to_next, double* __restrict f) {
  for (std::size_t k = 0; k < n; ++k) {
    q_prev_to_next[k] = a[k] * f[k] + b[k] * q[k] - d[k] * q_prev_to_next[k];
    f[k] = 0.0;
  }
}

// one string's step coefficients, eq. (13) mode by mode: q_{k+1} = a f + b q_k - d q_{k-1}
struct ModalCoefficients {
  std::vector<double> a, b, d;
  ModalCoefficients(const ModalString& s, double dt) {
    const std::size_t n = static_cast<std::size_t>(s.modes);
    a.assign(n, 0.0);
    b = d = a;
    for (std::size_t k = 0; k < n; ++k) {
      const double z = s.damping_1_s[k], w2 = s.omega_rad_s[k] * s.omega_rad_s[k];
      const double c_inv = 1.0 / (1 / (dt * dt) + z / (2 * dt));
      a[k] = c_inv / s.modal_mass_kg;
      b[k] = c_inv * (2 / (dt * dt) - w2);
      d[k] = c_inv * (1 / (dt * dt) - z / (2 * dt));
    }
  }
};

// what a step keeps to save work: the heads' mode shapes and the wire under them at one step,
// modal force accumulators, point values
struct StringScratch : StepBuffers {
  long heads_step = -1;                          // the step the head values below belong to
  std::vector<std::vector<double>> point_shape;  // per head: sin(k pi x / L)
  std::vector<double> wire_under_head, wire_at_point;
  std::vector<double> f_contact, f_messenger;  // modal forces of the step
  std::vector<double> spring_u;
};

class StringModalModel final : public CatenaryModel {
 public:
  StringModalModel(const SceneDesc& scene, std::shared_ptr<const StaticCatenary> statics, double dt,
                   const std::vector<double>& window_x_m)
      : sm_(build_string_modal(scene)),
        statics_(std::move(statics)),
        N_(sm_.contact.modes),
        points_(make_points(scene, window_x_m)),
        contact_(sm_.contact, dt),
        messenger_(sm_.messenger, dt) {
    for (const auto& p : scene.pantographs)
      head_spread_.push_back(string_mode_spread(sm_.contact.length_m, N_, p.head_width_m));
  }

  const char* name() const override { return "string_modal"; }
  Coupling coupling() const override { return Coupling::PerHead; }
  int dofs() const override { return sm_.contact.modes + sm_.messenger.modes; }
  const std::vector<double>& field_x_m() const override { return statics_->mesh().x_m; }
  std::string divergence_remedy(const Model&) const override { return "reduce run.time_step_s"; }
  bool records_slack() const override { return true; }

  // the string's own explicit limit: its highest mode, stiffened by a dropper or the contact spring
  double explicit_step_limit_s(double contact_stiffness_N_m) const override {
    double k_point = contact_stiffness_N_m;
    for (const auto& d : sm_.droppers) k_point = std::max(k_point, d.stiffness_N_m);
    for (const auto& sp : sm_.messenger_supports) k_point = std::max(k_point, sp.stiffness_N_m);
    const double w_top =
        std::max(sm_.contact.omega_rad_s.back(), sm_.messenger.modes ? sm_.messenger.omega_rad_s.back() : 0.0);
    const double light = std::min(sm_.contact.modal_mass_kg, sm_.messenger.modes ? sm_.messenger.modal_mass_kg : 1e300);
    const double w_max = std::sqrt(w_top * w_top + k_point * sm_.contact.modes / 2.0 / light);
    return 2.0 / w_max;
  }

  void line_facts(LineFacts& line) const override {
    line.station_x_m = statics_->mesh().x_m;
    line.unknowns = "string modes";
    for (const auto& d : sm_.droppers) {
      LineFacts::Dropper f;
      f.static_tension_N = d.static_tension_N;
      line.droppers.push_back(f);
    }
  }

  std::unique_ptr<StepBuffers> make_scratch(const Model& m) const override {
    auto w = std::make_unique<StringScratch>();
    const std::size_t n_pan = m.pantographs().size(), n = static_cast<std::size_t>(N_);
    w->point_shape.assign(n_pan, std::vector<double>(n));
    w->wire_under_head.assign(n_pan, 0.0);
    w->wire_at_point.assign(n_pan, 0.0);
    w->f_contact.assign(n, 0.0);
    w->f_messenger.assign(static_cast<std::size_t>(sm_.messenger.modes), 0.0);
    w->spring_u.assign(std::max(sm_.steady_arms.size(), sm_.messenger_supports.size()), 0.0);
    return w;
  }

  // pantographs on the central difference of eq. (13), at rest on the static wire at t = 0;
  // both strings at rest (eq. (6) starts from rest)
  void start(const Model& m, State& s) const override {
    const std::size_t n_pan = m.pantographs().size(), nd = sm_.droppers.size();
    s.wire.assign(static_cast<std::size_t>(N_ + sm_.messenger.modes), 0.0);
    s.wire_rate = s.wire;
    s.dropper_slack.assign(nd, false);
    s.dropper_force_change_N.assign(nd, 0.0);
    s.min_dropper_force_N = nd ? 1e300 : 0.0;
    s.chains.assign(n_pan, {});
    s.contact_force_N.assign(n_pan, 0.0);
    for (std::size_t i = 0; i < n_pan; ++i) {
      if (m.pantographs()[i].constant_force) {
        s.contact_force_N[i] = m.pantographs()[i].static_force_N;
        continue;
      }
      ContactPoint c = contact_point(m, i, 0.0, m.position_at_step_m(i, 0));
      c.compliance_m_N = m.statics().elasticity_at(m.position_at_step_m(i, 0));
      s.chains[i] = m.chain(i)->equilibrium(c);
      s.contact_force_N[i] = s.chains[i].contact_force_N;
    }
  }

  // eq. (5): the wire under the head width l_F at t_k, at the positions of t_k and t_{k+1}
  void contacts(const Model& m, State& s, std::size_t i, ContactPoint& now, ContactPoint& next) const override {
    StringScratch& w = heads_at(m, s, s.step);
    now = contact_point(m, i, w.wire_under_head[i], m.position_at_step_m(i, s.step));
    next = contact_point(m, i, w.wire_under_head[i], m.position_at_step_m(i, s.step + 1));
  }

  // the strings under the contact forces of t_k, the droppers' and supports' forces, eq. (13)
  void commit(const Model& m, State& s, const std::vector<double>& forces) const override {
    StringScratch& w = heads_at(m, s, s.step);
    const std::size_t n_pan = m.pantographs().size(), nd = sm_.droppers.size();
    double* q_c = s.wire.data();
    double* q_m = s.wire.data() + N_;
    for (std::size_t i = 0; i < n_pan; ++i)
      add_head_force(forces[i], w.point_shape[i].data(), head_spread_[i].data(), w.f_contact.size(),
                     w.f_contact.data());
    // droppers: tension change k (w_messenger - w_contact); a slack dropper carries nothing
    if (nd) {
      std::vector<double>& dn = s.dropper_force_change_N;
      points_->droppers.evaluate(q_m, dn.data(), q_c);
      for (std::size_t d = 0; d < nd; ++d) {
        const StringDropper& dr = sm_.droppers[d];
        dn[d] *= dr.stiffness_N_m;
        s.dropper_slack[d] = dr.static_tension_N + dn[d] < 0.0;
        if (s.dropper_slack[d]) dn[d] = -dr.static_tension_N;
        s.min_dropper_force_N = std::min(s.min_dropper_force_N, dr.static_tension_N + dn[d]);
      }
      // the same projection serves both: +dn on the contact wire, -dn on the messenger
      points_->droppers.add_transpose(dn.data(), w.f_contact.data(), w.f_messenger.data());
    }
    // support springs
    ground_springs(points_->arms, sm_.steady_arms, q_c, w.f_contact.data(), w);
    ground_springs(points_->supports, sm_.messenger_supports, q_m, w.f_messenger.data(), w);
    // both strings, eq. (13) on each mode; wire_rate holds q_{k-1} and becomes q_{k+1}
    modal_step(static_cast<std::size_t>(N_), contact_.a.data(), contact_.b.data(), contact_.d.data(), q_c,
               s.wire_rate.data(), w.f_contact.data());
    modal_step(static_cast<std::size_t>(sm_.messenger.modes), messenger_.a.data(), messenger_.b.data(),
               messenger_.d.data(), q_m, s.wire_rate.data() + N_, w.f_messenger.data());
    s.wire.swap(s.wire_rate);
    // the contact forces at t_{k+1}: each head against the wire there
    StringScratch& next = heads_at(m, s, s.step + 1);
    for (std::size_t i = 0; i < n_pan; ++i)
      if (m.chain(i)) {
        const double x = m.position_at_step_m(i, s.step + 1);
        s.contact_force_N[i] = contact_point(m, i, next.wire_under_head[i], x).force_N(s.chains[i].y[0]);
      }
  }

  // modal energy: sum m_k (qdot_k^2 + omega_k^2 q_k^2) / 2, qdot from the last step's difference
  double energy_J(const Model& m, const State& s) const override {
    const double dt = m.time_step_s();
    double e = 0;
    auto add = [&](const ModalString& str, std::size_t first) {
      for (std::size_t k = 0; k < static_cast<std::size_t>(str.modes); ++k) {
        const double q = s.wire[first + k], qd = (q - s.wire_rate[first + k]) / dt;
        e += 0.5 * str.modal_mass_kg * (qd * qd + str.omega_rad_s[k] * str.omega_rad_s[k] * q * q);
      }
    };
    add(sm_.contact, 0);
    add(sm_.messenger, static_cast<std::size_t>(N_));
    return e;
  }

  // the uplift at the contact point is the modes plus the left-out modes' static answer
  double wire_uplift_at_head_m(const Model& m, const State& s, std::size_t i) const override {
    const StringScratch& w = heads_at(m, s, s.step);
    return w.wire_at_point[i] + sm_.contact_residual_at(m.position_at_step_m(i, s.step)) * s.contact_force_N[i];
  }

  void support_uplift_m(const Model&, const State& s, std::vector<double>& out) const override {
    out.resize(points_->window.size());
    points_->window.evaluate(s.wire.data(), out.data());
  }

  // the wire field on the static model's stations: both strings' modes summed there exactly, by
  // the same grouped sums as the droppers (the stations repeat span by span)
  void field(const Model&, const State& s, WireSnapshot& out) const override {
    const std::size_t n = statics_->mesh().x_m.size();
    out.contact_m.resize(n);
    points_->stations.evaluate(s.wire.data(), out.contact_m.data());
    if (sm_.messenger.modes == N_) {
      out.messenger_m.resize(n);
      points_->stations.evaluate(s.wire.data() + N_, out.messenger_m.data());
    }
    // a slack dropper's change dn cancels its static tension
    for (std::size_t d = 0; d < sm_.droppers.size(); ++d)
      out.dropper_force_N.push_back(sm_.droppers[d].static_tension_N + s.dropper_force_change_N[d]);
  }

 private:
  // the point couplings in modes, grouped span by span (sine_points.h): droppers with their l_T
  // spread, shared by both strings, which have the same anchors and number of modes; supports;
  // the window's steady arms and the field's stations for the record
  struct Points {
    SinePoints droppers, arms, supports, window, stations;
  };
  StringModal sm_;
  std::shared_ptr<const StaticCatenary> statics_;
  int N_;
  std::shared_ptr<const Points> points_;
  ModalCoefficients contact_, messenger_;         // eq. (13) per mode, each string
  std::vector<std::vector<double>> head_spread_;  // per pantograph: the l_F spread per mode

  std::shared_ptr<const Points> make_points(const SceneDesc& scene, const std::vector<double>& window_x_m) const {
    const double L = sm_.contact.length_m;
    const int spans = scene.catenary.span_count;
    auto points = [&](const auto& list, const std::vector<double>& weights) {
      std::vector<double> x;
      for (const auto& p : list) x.push_back(p.x_m);
      return SinePoints(x, L, N_, spans, weights);
    };
    return std::make_shared<const Points>(Points{
        points(sm_.droppers, sm_.dropper_spread), points(sm_.steady_arms, {}), points(sm_.messenger_supports, {}),
        SinePoints(window_x_m, L, N_, spans), SinePoints(statics_->mesh().x_m, L, N_, spans)});
  }

  // the contact: the wire's modal height under the head, the left-out modes' compliance in
  // series with the contact spring
  ContactPoint contact_point(const Model& m, std::size_t i, double w_modal, double x) const {
    ContactPoint c;
    c.wire_free_m = w_modal;
    c.compliance_m_N = sm_.contact_residual_at(x);
    c.penalty_N_m = m.scene().contact_stiffness_N_m;
    c.head_force_N = m.pantographs()[i].aero_force_N(m.scene().run.speed_kmh);
    return c;
  }

  // each head at step k: the mode shapes sin(k pi x / L) at the contact point, and the wire's modal
  // height there and under the head width l_F (the shapes times the head's spread, eq. (5))
  StringScratch& heads_at(const Model& m, const State& s, long k) const {
    StringScratch& w = scratch_of<StringScratch>(*this, m, s);
    if (w.heads_step == k) return w;
    for (std::size_t i = 0; i < m.pantographs().size(); ++i) {
      string_mode_sines(m.position_at_step_m(i, k), sm_.contact.length_m, N_, w.point_shape[i].data());
      point_and_head(s.wire.data(), w.point_shape[i].data(), head_spread_[i].data(), static_cast<std::size_t>(N_),
                     w.wire_at_point[i], w.wire_under_head[i]);
    }
    w.heads_step = k;
    return w;
  }

  // springs to ground at `at` on one string: force -k u, projected back onto its modes
  void ground_springs(const SinePoints& at, const std::vector<StringModal::Spring>& springs, const double* q, double* f,
                      StringScratch& w) const {
    if (springs.empty()) return;
    at.evaluate(q, w.spring_u.data());
    for (std::size_t j = 0; j < springs.size(); ++j) w.spring_u[j] *= -springs[j].stiffness_N_m;
    at.add_transpose(w.spring_u.data(), f);
  }
};

}  // namespace

std::shared_ptr<const CatenaryModel> make_string_modal_model(const SceneDesc& scene,
                                                             const std::shared_ptr<const StaticCatenary>& statics,
                                                             double dt, const std::vector<double>& window_x_m) {
  return std::make_shared<const StringModalModel>(scene, statics, dt, window_x_m);
}

}  // namespace wirewave
