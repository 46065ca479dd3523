// The stiffness model (scene-format.md): every pantograph runs on the spring k_w(x) = 1/e(x),
// in series with the contact spring, at its moving position; contact is lost when it would pull.
// The wire's answer is quasi-static: uplift e(x) F under the head, G(x_s, x) F at the supports.
#include "wirewave/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "models.h"
#include "wirewave/error.h"

namespace wirewave {

namespace {
// linear interpolation of a station table at x
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t j = static_cast<std::size_t>(it - xs.begin()), i = j - 1;
  const double t = (x - xs[i]) / (xs[j] - xs[i]);
  return (1 - t) * ys[i] + t * ys[j];
}
}  // namespace

Recording simulate_stiffness(const Model& m, const ProgressFn& progress, const std::vector<long>& field_steps) {
  const SceneDesc& s = m.scene;
  const StaticCatenary& st = *m.statics;
  const double v = s.run.speed_m_s(), dt = m.time_step_s;
  const std::size_t n_pan = m.pantographs.size();
  const auto& xs = st.mesh().x_m;

  // influence lines of the steady arms in the window (one block solve each)
  std::vector<std::vector<double>> influence;
  Recording rec;
  for (int station : m.window_supports) {
    influence.push_back(st.influence_line(station));
    rec.support_x_m.push_back(xs[station]);
  }
  const std::size_t n_samples = static_cast<std::size_t>(m.steps / m.record_every) + 1;
  rec.pantographs.resize(n_pan);
  rec.time_s.reserve(n_samples);
  for (auto& p : rec.pantographs) {
    p.position_m.reserve(n_samples);
    p.contact_force_N.reserve(n_samples);
    p.head_displacement_m.reserve(n_samples);
    p.wire_uplift_m.reserve(n_samples);
  }
  rec.support_uplift_m.assign(influence.size(), {});

  // the contact point of pantograph i at step k: quasi-static wire, no free motion
  const double aero_v = s.run.speed_kmh;
  auto position = [&](std::size_t i, long k) { return s.run.start_m - m.pantographs[i].offset_m + v * dt * k; };
  auto contact = [&](std::size_t i, long k) {
    ContactPoint c;
    c.compliance_m_N = st.elasticity_at(position(i, k));
    c.penalty_N_m = s.contact_stiffness_N_m;
    c.head_force_N = m.pantographs[i].aero_force_N(aero_v);
    return c;
  };

  // start from static equilibrium on the wire
  // (a constant_force pantograph has no chain: no integrator)
  std::vector<std::unique_ptr<ChainIntegrator>> integrators(n_pan);
  std::vector<ChainState> states(n_pan);
  for (std::size_t i = 0; i < n_pan; ++i) {
    const auto& p = m.pantographs[i];
    if (p.constant_force) continue;
    integrators[i] = std::make_unique<ChainIntegrator>(m.integrator, p, dt);
    states[i] = integrators[i]->equilibrium(contact(i, 0));
  }

  // record one sample: forces, head and wire heights, support uplifts
  std::vector<double> forces(n_pan);
  auto record = [&](long k) {
    rec.time_s.push_back(dt * k);
    for (std::size_t i = 0; i < n_pan; ++i) {
      const auto& p = m.pantographs[i];
      const double x = position(i, k), e = st.elasticity_at(x);
      const double f = p.constant_force ? p.static_force_N : states[i].contact_force_N;
      forces[i] = f;
      auto& tr = rec.pantographs[i];
      tr.position_m.push_back(x);
      tr.contact_force_N.push_back(f);
      tr.wire_uplift_m.push_back(e * f);
      tr.head_displacement_m.push_back(p.constant_force ? e * f : states[i].y[0]);
    }
    for (std::size_t j = 0; j < influence.size(); ++j) {
      double u = 0.0;
      for (std::size_t i = 0; i < n_pan; ++i) u += interpolate(xs, influence[j], position(i, k)) * forces[i];
      rec.support_uplift_m[j].push_back(u);
    }
  };

  // the wire field: the quasi-static line under the pantographs' forces, through the influence
  // lines of the two stations around each head
  rec.field_x_m = xs;
  auto snapshot = [&](long k) {
    WireSnapshot w;
    w.time_s = dt * k;
    w.contact_m.assign(xs.size(), 0.0);
    for (std::size_t i = 0; i < n_pan; ++i) {
      const double x = position(i, k);
      if (x <= xs.front() || x >= xs.back()) continue;
      const std::size_t r = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
      const double a = (x - xs[r - 1]) / (xs[r] - xs[r - 1]);
      const auto g0 = st.influence_line(static_cast<int>(r - 1)), g1 = st.influence_line(static_cast<int>(r));
      for (std::size_t j = 0; j < xs.size(); ++j) w.contact_m[j] += forces[i] * ((1 - a) * g0[j] + a * g1[j]);
    }
    rec.fields.push_back(std::move(w));
  };

  run_time_loop(
      m, progress, rec, field_steps,
      [&](long k) {
        for (std::size_t i = 0; i < n_pan; ++i) {
          if (!integrators[i]) continue;
          integrators[i]->step(states[i], contact(i, k), contact(i, k + 1));
          const double y1 = states[i].y[0];
          if (!std::isfinite(y1) || std::abs(y1) > 10.0) {
            std::ostringstream o;
            o << "x = " << position(i, k + 1) << " m: pantograph " << m.pantographs[i].name << " head displacement "
              << y1 << " m";
            throw diverged("stiffness", dt * (k + 1), o.str(),
                           "reduce run.time_step_s or use run.integrator = \"newmark\"");
          }
        }
      },
      record, snapshot);
  return rec;
}

std::vector<double> wire_shape_positions(const Model& m) {
  const double w0 = m.scene.analysis.window_start_m, w1 = m.scene.analysis.window_end_m;
  return {w0, w0 + (w1 - w0) / 3, w0 + 2 * (w1 - w0) / 3, w1};
}

const WireSnapshot* snapshot_at_step(const Model& m, const Recording& rec, long step) {
  const double t = m.time_step_s * static_cast<double>(step);
  const auto it = std::lower_bound(rec.fields.begin(), rec.fields.end(), t - 0.25 * m.time_step_s,
                                   [](const WireSnapshot& w, double x) { return w.time_s < x; });
  return it != rec.fields.end() && std::abs(it->time_s - t) <= 0.25 * m.time_step_s ? &*it : nullptr;
}

std::vector<const WireSnapshot*> snapshots_at_steps(const Model& m, const Recording& rec,
                                                    const std::vector<long>& steps) {
  std::vector<const WireSnapshot*> out;
  for (long k : steps)
    if (const WireSnapshot* w = snapshot_at_step(m, rec, k); w && (out.empty() || out.back() != w)) out.push_back(w);
  return out;
}

std::vector<long> steps_at_positions(const Model& m, const std::vector<double>& positions_m) {
  std::vector<long> out;
  const double per_step = m.scene.run.speed_m_s() * m.time_step_s;
  for (double x : positions_m)
    out.push_back(std::clamp(std::lround((x - m.scene.run.start_m) / per_step), 0L, m.steps));
  std::sort(out.begin(), out.end());
  return out;
}

Recording simulate(const Model& m, const ProgressFn& progress, const std::vector<long>& field_steps) {
  const auto start = std::chrono::steady_clock::now();
  Recording rec = m.fe       ? simulate_fe(m, progress, field_steps)
                  : m.string ? simulate_string_modal(m, progress, field_steps)
                             : simulate_stiffness(m, progress, field_steps);
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rec;
}

}  // namespace wirewave
