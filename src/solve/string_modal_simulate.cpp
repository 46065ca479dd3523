// The `string_modal` time loop, the paper's section 3 traversal algorithm: at every step the
// modal coordinates of the contact wire and the messenger (eq. (5)-(7)) and each pantograph
// (eq. (1)-(4)) advance by the central difference (eq. (13)); the contact is checked at every
// step; with two or more pantographs each is solved in turn with the others' forces frozen.
#include <algorithm>
#include <cmath>
#include <memory>

#include "../model/sine_points.h"
#include "../model/string_modal.h"
#include "../model/wide_loops.h"
#include "models.h"
#include "wirewave/error.h"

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

struct ModalState {
  std::vector<double> q, q_prev, f, a, b, d;
  ModalState(const ModalString& s, double dt) {
    const std::size_t n = static_cast<std::size_t>(s.modes);
    q.assign(n, 0.0);  // at rest (eq. (6) starts from rest)
    q_prev = f = a = b = d = q;
    for (std::size_t k = 0; k < n; ++k) {
      const double z = s.damping_1_s[k], w2 = s.omega_rad_s[k] * s.omega_rad_s[k];
      const double c_inv = 1.0 / (1 / (dt * dt) + z / (2 * dt));
      a[k] = c_inv / s.modal_mass_kg;
      b[k] = c_inv * (2 / (dt * dt) - w2);
      d[k] = c_inv * (1 / (dt * dt) - z / (2 * dt));
    }
  }
  void step() {
    modal_step(q.size(), a.data(), b.data(), d.data(), q.data(), q_prev.data(), f.data());
    q.swap(q_prev);  // q_prev now holds q_{k+1}
  }
};
}  // namespace

Recording simulate_string_modal(const Model& m, const ProgressFn& progress, const std::vector<long>& field_steps) {
  const SceneDesc& s = m.scene;
  const StringModal& sm = *m.string;
  const int N = sm.contact.modes, Nm = sm.messenger.modes;
  const double dt = m.time_step_s, v = s.run.speed_m_s(), L = sm.contact.length_m;
  const std::size_t n_pan = m.pantographs.size(), nd = sm.droppers.size();
  auto position = [&](std::size_t i, long k) { return s.run.start_m - m.pantographs[i].offset_m + v * dt * k; };
  ModalState cw(sm.contact, dt), mw(sm.messenger, dt);

  // the point couplings in modes, grouped span by span (sine_points.h): droppers with their l_T
  // spread, shared by both strings, which have the same anchors and number of modes; supports
  auto points = [&](const auto& list, const std::vector<double>& weights) {
    std::vector<double> x;
    for (const auto& p : list) x.push_back(p.x_m);
    return SinePoints(x, L, N, s.catenary.span_count, weights);
  };
  const SinePoints drop_points = points(sm.droppers, sm.dropper_spread), arm_points = points(sm.steady_arms, {}),
                   support_points = points(sm.messenger_supports, {});
  std::vector<double> dn(nd), spring_u(std::max(sm.steady_arms.size(), sm.messenger_supports.size()));
  std::vector<bool> slack(nd, false);
  // springs to ground at `at` on one string: force -k u, projected back onto its modes
  auto ground_springs = [&](const SinePoints& at, const std::vector<StringModal::Spring>& springs, ModalState& w) {
    if (springs.empty()) return;
    at.evaluate(w.q.data(), spring_u.data());
    for (std::size_t j = 0; j < springs.size(); ++j) spring_u[j] *= -springs[j].stiffness_N_m;
    at.add_transpose(spring_u.data(), w.f.data());
  };

  // each head at step k: the mode shapes sin(k pi x / L) at the contact point, and the wire's modal
  // height there and under the head width l_F (the shapes times the head's spread, eq. (5)); the
  // record of step k and the step from k share them (the modes change only in the step)
  std::vector<std::vector<double>> point_shape(n_pan, std::vector<double>(static_cast<std::size_t>(N))), head_spread;
  for (std::size_t i = 0; i < n_pan; ++i)
    head_spread.push_back(string_mode_spread(L, N, s.pantographs[i].head_width_m));
  std::vector<double> wire_under_head(n_pan), wire_at_point(n_pan);
  long heads_step = -1;
  auto heads_at = [&](long k) {
    if (k == heads_step) return;
    for (std::size_t i = 0; i < n_pan; ++i) {
      string_mode_sines(position(i, k), L, N, point_shape[i].data());
      point_and_head(cw.q.data(), point_shape[i].data(), head_spread[i].data(), cw.q.size(), wire_at_point[i],
                     wire_under_head[i]);
    }
    heads_step = k;
  };

  // pantographs on the central difference of eq. (13), at rest on the static wire at t = 0
  std::vector<std::unique_ptr<ChainIntegrator>> chains(n_pan);
  std::vector<ChainState> states(n_pan);
  // the contact: the wire's modal height under the head, the left-out modes' compliance in
  // series with the contact spring
  auto contact_point = [&](std::size_t i, double w_modal, double x) {
    ContactPoint c;
    c.wire_free_m = w_modal;
    c.compliance_m_N = sm.contact_residual_at(x);
    c.penalty_N_m = s.contact_stiffness_N_m;
    c.head_force_N = m.pantographs[i].aero_force_N(s.run.speed_kmh);
    return c;
  };
  std::vector<double> forces(n_pan, 0.0);
  for (std::size_t i = 0; i < n_pan; ++i) {
    if (m.pantographs[i].constant_force) {
      forces[i] = m.pantographs[i].static_force_N;
      continue;
    }
    chains[i] = std::make_unique<ChainIntegrator>(IntegratorKind::CentralDifference, m.pantographs[i], dt);
    ContactPoint c = contact_point(i, 0.0, position(i, 0));
    c.compliance_m_N = m.statics->elasticity_at(position(i, 0));
    states[i] = chains[i]->equilibrium(c);
    forces[i] = states[i].contact_force_N;
  }

  // recording: the uplift at the contact point is the modes plus the left-out modes' static answer
  Recording rec;
  rec.pantographs.resize(n_pan);
  for (int station : m.window_supports) rec.support_x_m.push_back(m.statics->mesh().x_m[station]);
  const SinePoints window_points(rec.support_x_m, L, N, s.catenary.span_count);
  std::vector<double> window_uplift(rec.support_x_m.size());
  rec.support_uplift_m.assign(rec.support_x_m.size(), {});
  rec.min_dropper_force_N = nd ? 1e300 : 0.0;
  // the contact forces at t_k, from the heads against the wire, then the record
  auto record = [&](long k) {
    heads_at(k);
    rec.time_s.push_back(dt * k);
    for (std::size_t i = 0; i < n_pan; ++i) {
      const double x = position(i, k);
      if (k > 0 && chains[i]) forces[i] = contact_point(i, wire_under_head[i], x).force_N(states[i].y[0]);
      const double w = wire_at_point[i] + sm.contact_residual_at(x) * forces[i];
      auto& tr = rec.pantographs[i];
      tr.position_m.push_back(x);
      tr.contact_force_N.push_back(forces[i]);
      tr.wire_uplift_m.push_back(w);
      tr.head_displacement_m.push_back(chains[i] ? states[i].y[0] : w);
    }
    window_points.evaluate(cw.q.data(), window_uplift.data());
    for (std::size_t j = 0; j < window_uplift.size(); ++j) rec.support_uplift_m[j].push_back(window_uplift[j]);
    rec.slack_droppers.push_back(static_cast<int>(std::count(slack.begin(), slack.end(), true)));
  };
  // the wire field on the static model's stations: both strings' modes summed there exactly, by
  // the same grouped sums as the droppers (the stations repeat span by span)
  rec.field_x_m = m.statics->mesh().x_m;
  const SinePoints station_points(rec.field_x_m, L, N, s.catenary.span_count);
  auto field_at_stations = [&](const std::vector<double>& q, std::vector<double>& out) {
    out.resize(rec.field_x_m.size());
    station_points.evaluate(q.data(), out.data());
  };
  auto snapshot = [&](long k) {
    WireSnapshot w;
    w.time_s = dt * k;
    field_at_stations(cw.q, w.contact_m);
    if (Nm == N) field_at_stations(mw.q, w.messenger_m);
    // a slack dropper's change dn cancels its static tension
    for (std::size_t d = 0; d < nd; ++d) w.dropper_force_N.push_back(sm.droppers[d].static_tension_N + dn[d]);
    rec.fields.push_back(std::move(w));
  };
  run_time_loop(
      m, progress, rec, field_steps,
      [&](long k) {
        // pantographs in turn: each takes the wire at t_k with the others' forces frozen for the step
        heads_at(k);
        for (std::size_t i = 0; i < n_pan; ++i) {
          if (chains[i]) {
            const double w = wire_under_head[i];  // eq. (5): the wire under the head width l_F
            const ContactPoint now = contact_point(i, w, position(i, k));
            forces[i] = now.force_N(states[i].y[0]);
            chains[i]->step(states[i], now, contact_point(i, w, position(i, k + 1)));
          }
          add_head_force(forces[i], point_shape[i].data(), head_spread[i].data(), cw.f.size(), cw.f.data());
        }
        // droppers: tension change k (w_messenger - w_contact); a slack dropper carries nothing
        if (nd) {
          drop_points.evaluate(mw.q.data(), dn.data(), cw.q.data());
          for (std::size_t d = 0; d < nd; ++d) {
            const StringDropper& dr = sm.droppers[d];
            dn[d] *= dr.stiffness_N_m;
            slack[d] = dr.static_tension_N + dn[d] < 0.0;
            if (slack[d]) dn[d] = -dr.static_tension_N;
            rec.min_dropper_force_N = std::min(rec.min_dropper_force_N, dr.static_tension_N + dn[d]);
          }
          // the same projection serves both: +dn on the contact wire, -dn on the messenger
          drop_points.add_transpose(dn.data(), cw.f.data(), mw.f.data());
        }
        // support springs
        ground_springs(arm_points, sm.steady_arms, cw);
        ground_springs(support_points, sm.messenger_supports, mw);
        // both strings, eq. (13) on each mode
        cw.step();
        mw.step();
        // divergence
        bool bad = !std::isfinite(cw.q[0]) || !std::isfinite(cw.q[N - 1]);
        for (std::size_t i = 0; i < n_pan; ++i)
          bad = bad || (chains[i] && (!std::isfinite(states[i].y[0]) || std::abs(states[i].y[0]) > 10));
        if (bad)
          throw diverged("string_modal", dt * (k + 1), "not a number, or a head beyond 10 m", "reduce run.time_step_s");
      },
      record, snapshot);
  return rec;
}

}  // namespace wirewave
