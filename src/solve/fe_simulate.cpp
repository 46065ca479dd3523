// The `fe` model's time loop: Newmark average acceleration on the whole catenary with the
// effective stiffness factored once; contacts and slack droppers enter as low-rank terms solved
// together with every pantograph in one small system per step (exact for the active set).
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <list>
#include <sstream>
#include <unordered_map>

#include "../model/fe_catenary.h"
#include "block_tridiag.h"
#include "fe_stepper.h"
#include "models.h"
#include "wirewave/error.h"

namespace wirewave {

namespace {

// a column of an inverse with the range [lo, hi) outside of which it is below round-off: the
// effective stiffness K + 4M/dt^2 + ... has a Green's function that decays over about c dt / 2,
// so its columns are local and every product with them costs a few stations, not the line
struct Column {
  std::vector<double> x;
  int lo = 0, hi = 0;
};

// columns of an inverse, K^-1 e_dof, kept for the few unknowns in use
template <typename Matrix>
class ColumnCache {
 public:
  ColumnCache(const Matrix& K, std::size_t capacity) : K_(K), capacity_(capacity) {}
  const Column& column(int dof) {
    auto it = map_.find(dof);
    if (it != map_.end()) {
      order_.splice(order_.begin(), order_, it->second);  // most recently used first
      return it->second->second;
    }
    if (order_.size() >= capacity_) {
      map_.erase(order_.back().first);
      order_.pop_back();
    }
    Column col;
    col.x.assign(static_cast<std::size_t>(K_.size()), 0.0);
    col.x[dof] = 1.0;
    K_.solve(col.x.data());
    // the range beyond which entries are below 1e-15 of the largest (set to zero there)
    double big = 0;
    for (double v : col.x) big = std::max(big, std::abs(v));
    const int n = static_cast<int>(col.x.size());
    col.lo = 0;
    while (col.lo < n && std::abs(col.x[col.lo]) <= 1e-15 * big) col.x[col.lo++] = 0.0;
    col.hi = n;
    while (col.hi > col.lo && std::abs(col.x[col.hi - 1]) <= 1e-15 * big) col.x[--col.hi] = 0.0;
    order_.emplace_front(dof, std::move(col));
    map_[dof] = order_.begin();
    return order_.front().second;
  }

 private:
  const Matrix& K_;
  std::size_t capacity_;
  std::list<std::pair<int, Column>> order_;
  std::unordered_map<int, std::list<std::pair<int, Column>>::iterator> map_;
};

// unknowns are station * B + local dof
Sparse contact_vector(const FeCatenary& fe, const FeCatenary::Shape& sh, int B) {
  Sparse s;
  const int st[4] = {sh.element, sh.element, sh.element + 1, sh.element + 1}, loc[4] = {CW_W, CW_T, CW_W, CW_T};
  for (int k = 0; k < 4; ++k)
    if (fe.active(st[k], loc[k])) {
      s.dof[s.n] = st[k] * B + loc[k];
      s.w[s.n] = sh.weight[k];
      ++s.n;
    }
  return s;
}

Sparse dropper_vector(const FeDropper& d, int B) {
  Sparse s;
  s.n = 2;
  s.dof = {d.station * B + d.upper_local, d.station * B + CW_W, 0, 0};
  s.w = {1.0, -1.0, 0, 0};
  return s;
}

// K^-1 c for a sparse c from cached columns, with its range
template <typename Cache>
void solve_sparse(Cache& cache, const Sparse& c, Column& out) {
  std::fill(out.x.begin() + out.lo, out.x.begin() + std::max(out.lo, out.hi), 0.0);  // the previous use
  out.lo = static_cast<int>(out.x.size());
  out.hi = 0;
  for (int k = 0; k < c.n; ++k) {
    const Column& col = cache.column(c.dof[k]);
    out.lo = std::min(out.lo, col.lo);
    out.hi = std::max(out.hi, col.hi);
  }
  std::fill(out.x.begin() + out.lo, out.x.begin() + std::max(out.lo, out.hi), 0.0);
  for (int k = 0; k < c.n; ++k) {
    const Column& col = cache.column(c.dof[k]);
    const double w = c.w[k];
    for (int i = col.lo; i < col.hi; ++i) out.x[i] += w * col.x[i];
  }
}

// one low-rank term of the coupled system: a contact (unknown force) or a slack dropper
struct Term {
  bool contact;
  int id;              // pantograph or dropper index
  Sparse c;            // where it acts
  Column Z;            // K^-1 c, with its range
  bool valid = false;  // Z belongs to c
};

// what the small system needs to know of every lumped pantograph this step
struct HeadPrediction {
  double head_free_m = 0, compliance_m_N = 0;
};

// the coupled contact / slack-dropper problem of one step (or of the static start), solved by
// active sets: returns the unknown amplitudes per term and updates the active flags
template <typename Cache>
class CoupledSolve {
 public:
  CoupledSolve(const FeCatenary& fe, double contact_stiffness, int block)
      : fe_(fe), kc_(contact_stiffness), B_(block), n_(block * static_cast<int>(fe.mesh().x_m.size())) {}

  // u = u_free + sum Z_j mu_j; contacts: mu = k_c (y1 - z_static - w) >= 0; slack droppers:
  // mu = T + k b.u < 0 (the tension the linear model would carry, added back)
  void solve(Cache& cache, const std::vector<double>& u_free, const std::vector<Sparse>& contacts,
             const std::vector<double>& static_height, const std::vector<HeadPrediction>& heads,
             std::vector<bool>& contact_active, std::vector<bool>& slack, std::vector<double>& contact_force,
             std::vector<double>& u) {
    const auto& dr = fe_.droppers();
    std::vector<double> mu;
    for (int iter = 0; iter < 40; ++iter) {
      // terms of the current active sets (Z columns reused between iterations)
      std::vector<Term*> terms;
      for (std::size_t p = 0; p < contacts.size(); ++p)
        if (contact_active[p]) terms.push_back(&term(true, static_cast<int>(p), contacts[p], cache));
      for (std::size_t d = 0; d < dr.size(); ++d)
        if (slack[d]) terms.push_back(&term(false, static_cast<int>(d), dropper_vector(dr[d], B_), cache));
      const int k = static_cast<int>(terms.size());
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k);
      Eigen::VectorXd rhs(k);
      for (int i = 0; i < k; ++i) {
        const Term& ti = *terms[i];
        const double sign = ti.contact ? 1.0 : -1.0;
        for (int j = 0; j < k; ++j) A(i, j) = sign * ti.c.dot(terms[j]->Z.x);
        if (ti.contact) {
          A(i, i) += 1.0 / kc_ + heads[ti.id].compliance_m_N;
          rhs[i] = heads[ti.id].head_free_m - static_height[ti.id] - ti.c.dot(u_free);
        } else {
          A(i, i) += 1.0 / dr[ti.id].stiffness_N_m;
          rhs[i] = dr[ti.id].static_tension_N / dr[ti.id].stiffness_N_m + ti.c.dot(u_free);
        }
      }
      Eigen::VectorXd m = k ? Eigen::VectorXd(A.partialPivLu().solve(rhs)) : Eigen::VectorXd();
      // the displacement of this active set
      u = u_free;
      for (int j = 0; j < k; ++j) {
        const double a = m[j];
        const Column& Z = terms[j]->Z;
        for (int i = Z.lo; i < Z.hi; ++i) u[i] += a * Z.x[i];
      }
      // complementarity: contacts push, droppers do not push
      bool changed = false;
      std::fill(contact_force.begin(), contact_force.end(), 0.0);
      for (int j = 0; j < k; ++j)
        if (terms[j]->contact) contact_force[terms[j]->id] = m[j];
      for (std::size_t p = 0; p < contacts.size(); ++p) {
        const double gap =
            heads[p].head_free_m - heads[p].compliance_m_N * contact_force[p] - static_height[p] - contacts[p].dot(u);
        if (contact_active[p] && contact_force[p] < 0) {
          contact_active[p] = false;
          changed = true;
        } else if (!contact_active[p] && gap > 0) {
          contact_active[p] = true;
          changed = true;
        }
      }
      for (int j = 0; j < k; ++j)
        if (!terms[j]->contact && m[j] > 0) {
          slack[terms[j]->id] = false;
          changed = true;
        }
      for (std::size_t d = 0; d < dr.size(); ++d)
        if (!slack[d] && dr[d].static_tension_N + dr[d].stiffness_N_m * dropper_vector(dr[d], B_).dot(u) < 0) {
          slack[d] = true;
          changed = true;
        }
      if (!changed) {
        applied.clear();
        for (int j = 0; j < k; ++j) applied.emplace_back(terms[j]->c, m[j]);
        return;
      }
    }
    throw RunError("the contact / dropper active set did not settle in 40 iterations");
  }

  /// The forces of the settled active set: where each acts and its amplitude.
  std::vector<std::pair<Sparse, double>> applied;

  // contact shapes move every step: their columns are recomputed (buffers kept)
  void new_step() {
    for (auto& [key, t] : terms_)
      if (t.contact) t.valid = false;
  }

 private:
  const FeCatenary& fe_;
  double kc_;
  int B_, n_;
  std::unordered_map<long, Term> terms_;

  Term& term(bool contact, int id, const Sparse& c, Cache& cache) {
    const long key = contact ? -1 - id : id;
    Term& t = terms_[key];
    if (!t.valid) {
      t.contact = contact;
      t.id = id;
      t.c = c;
      if (t.Z.x.empty()) t.Z.x.assign(static_cast<std::size_t>(n_), 0.0);
      solve_sparse(cache, c, t.Z);
      t.valid = true;
    }
    return t;
  }
};

template <int B>
Recording run_fe(const Model& m, const ProgressFn& progress, const std::vector<long>& field_steps) {
  using Matrix = BlockTridiag<B>;
  using Cache = ColumnCache<Matrix>;
  const SceneDesc& s = m.scene;
  const FeCatenary& fe = *m.fe;
  const double dt = m.time_step_s, v = s.run.speed_m_s();
  const std::size_t n_pan = m.pantographs.size();
  FeStepper<B> cat(fe, dt, s.catenary.rayleigh_alpha_1_s, s.catenary.rayleigh_beta_s);
  if (!cat.ok()) throw RunError("the catenary's stiffness is not positive definite (a wire without support?)");
  const int n = cat.size();

  auto position = [&](std::size_t i, long k) { return s.run.start_m - m.pantographs[i].offset_m + v * dt * k; };
  std::vector<std::unique_ptr<ChainIntegrator>> chains(n_pan);
  for (std::size_t i = 0; i < n_pan; ++i)
    if (!m.pantographs[i].constant_force)
      chains[i] = std::make_unique<ChainIntegrator>(IntegratorKind::Newmark, m.pantographs[i], dt);
  auto contact_point = [&](std::size_t i) {
    ContactPoint c;
    c.penalty_N_m = s.contact_stiffness_N_m;
    c.head_force_N = m.pantographs[i].aero_force_N(s.run.speed_kmh);
    return c;
  };
  // lumped pantographs are the contact terms; constant forces are loads
  std::vector<std::size_t> lumped;
  for (std::size_t i = 0; i < n_pan; ++i)
    if (chains[i]) lumped.push_back(i);

  // contact shapes and static wire heights at step k
  std::vector<Sparse> shapes(n_pan), lumped_shapes(lumped.size());
  std::vector<double> heights(n_pan), lumped_heights(lumped.size());
  auto place = [&](long k) {
    for (std::size_t i = 0; i < n_pan; ++i) {
      const double x = position(i, k);
      shapes[i] = contact_vector(fe, fe.contact_shape(x), B);
      heights[i] = fe.contact_height_at(x);
    }
    for (std::size_t j = 0; j < lumped.size(); ++j) {
      lumped_shapes[j] = shapes[lumped[j]];
      lumped_heights[j] = heights[lumped[j]];
    }
  };
  // constant forces: loads at their moving points, added to r and listed in `applied`
  auto add_constant_forces = [&](std::vector<double>& r, std::vector<std::pair<Sparse, double>>& applied) {
    applied.clear();
    for (std::size_t i = 0; i < n_pan; ++i)
      if (m.pantographs[i].constant_force) {
        shapes[i].add_to(r, m.pantographs[i].static_force_N);
        applied.emplace_back(shapes[i], m.pantographs[i].static_force_N);
      }
  };
  std::vector<std::pair<Sparse, double>> loads;

  // static start: pantographs raised onto the wire in equilibrium (droppers taut)
  std::vector<double>& u = cat.u;
  std::vector<double> u_free(static_cast<std::size_t>(n), 0.0), u_new = u_free, r = u_free;
  std::vector<ChainState> states(n_pan);
  std::vector<bool> active(lumped.size(), true), slack(fe.droppers().size(), false);
  std::vector<double> forces(lumped.size(), 0.0);
  std::vector<HeadPrediction> heads(lumped.size());
  std::vector<ChainIntegrator::Prediction> preds(lumped.size());
  {
    place(0);
    add_constant_forces(u_free, loads);
    cat.statics().solve(u_free.data());
    Cache static_cache(cat.statics(), 16);
    CoupledSolve<Cache> statics(fe, s.contact_stiffness_N_m, B);
    for (std::size_t j = 0; j < lumped.size(); ++j) {
      preds[j] = chains[lumped[j]]->static_prediction(contact_point(lumped[j]));
      heads[j] = {preds[j].head_free_m(), preds[j].head_compliance_m_N()};
    }
    std::vector<bool> no_slack(fe.droppers().size(), false);
    statics.solve(static_cache, u_free, lumped_shapes, lumped_heights, heads, active, no_slack, forces, u);
    for (std::size_t j = 0; j < lumped.size(); ++j) states[lumped[j]] = chains[lumped[j]]->at_rest(preds[j], forces[j]);
    loads.insert(loads.end(), statics.applied.begin(), statics.applied.end());
    cat.start(loads);  // at rest in static equilibrium with these forces
  }

  // recording: forces, head above the wire's static height, wire uplift, steady arms
  Recording rec;
  rec.pantographs.resize(n_pan);
  std::vector<int> window_dofs;
  for (int station : m.window_supports) {
    rec.support_x_m.push_back(fe.mesh().x_m[station]);
    window_dofs.push_back(station * B + CW_W);
  }
  rec.support_uplift_m.assign(window_dofs.size(), {});
  auto record = [&](long k) {
    rec.time_s.push_back(dt * k);
    std::size_t j = 0;
    for (std::size_t i = 0; i < n_pan; ++i) {
      auto& tr = rec.pantographs[i];
      const double w = shapes[i].dot(u);
      const bool is_lumped = static_cast<bool>(chains[i]);
      tr.position_m.push_back(position(i, k));
      tr.contact_force_N.push_back(is_lumped ? forces[j] : m.pantographs[i].static_force_N);
      tr.wire_uplift_m.push_back(w);
      tr.head_displacement_m.push_back(is_lumped ? states[i].y[0] - heights[i] : w);
      if (is_lumped) ++j;
    }
    for (std::size_t k2 = 0; k2 < window_dofs.size(); ++k2) rec.support_uplift_m[k2].push_back(u[window_dofs[k2]]);
    rec.slack_droppers.push_back(static_cast<int>(std::count(slack.begin(), slack.end(), true)));
  };
  // the force each dropper carries: its linear tension when taut, nothing when slack
  const auto& droppers = fe.droppers();
  rec.min_dropper_force_N = 1e300;
  auto dropper_force = [&](std::size_t d) {
    return slack[d] ? 0.0
                    : droppers[d].static_tension_N + droppers[d].stiffness_N_m * dropper_vector(droppers[d], B).dot(u);
  };
  auto dropper_forces = [&]() {
    for (std::size_t d = 0; d < droppers.size(); ++d)
      rec.min_dropper_force_N = std::min(rec.min_dropper_force_N, dropper_force(d));
  };

  // the wire field: contact-wire and messenger displacement unknowns at every station
  rec.field_x_m = fe.mesh().x_m;
  auto snapshot = [&](long k) {
    WireSnapshot w;
    w.time_s = dt * k;
    for (std::size_t st = 0; st < rec.field_x_m.size(); ++st) {
      w.contact_m.push_back(u[st * static_cast<std::size_t>(B) + CW_W]);
      w.messenger_m.push_back(u[st * static_cast<std::size_t>(B) + MW_W]);
      if (B == 6) w.stitch_m.push_back(u[st * static_cast<std::size_t>(B) + SW_W]);
    }
    for (std::size_t d = 0; d < droppers.size(); ++d) w.dropper_force_N.push_back(dropper_force(d));
    rec.fields.push_back(std::move(w));
  };

  // time loop
  Cache cache(cat.effective(), 96);
  CoupledSolve<Cache> coupled(fe, s.contact_stiffness_N_m, B);
  run_time_loop(
      m, progress, rec, field_steps,
      [&](long k) {
        // right-hand side of the catenary's step, with the constant forces at t_{k+1}
        cat.rhs(r);
        place(k + 1);
        add_constant_forces(r, loads);
        u_free = r;
        cat.effective().solve(u_free.data());
        // pantographs' free motion, then the coupled contact and slack-dropper solve
        for (std::size_t j = 0; j < lumped.size(); ++j) {
          preds[j] = chains[lumped[j]]->predict(states[lumped[j]], contact_point(lumped[j]));
          heads[j] = {preds[j].head_free_m(), preds[j].head_compliance_m_N()};
        }
        coupled.new_step();
        coupled.solve(cache, u_free, lumped_shapes, lumped_heights, heads, active, slack, forces, u_new);
        for (std::size_t j = 0; j < lumped.size(); ++j)
          chains[lumped[j]]->commit(states[lumped[j]], preds[j], forces[j]);
        cat.advance(u_new, r, loads, coupled.applied);
        dropper_forces();
        // divergence: NaN or a displacement no catenary survives
        bool bad = false;
        for (std::size_t j = 0; j < lumped.size(); ++j)
          bad = bad || !std::isfinite(forces[j]) || std::abs(states[lumped[j]].y[0]) > 10.0;
        if (bad || ((k & 255) == 0 &&
                    !std::all_of(u.begin(), u.end(), [](double x) { return std::isfinite(x) && std::abs(x) < 10.0; })))
          throw diverged("fe", dt * (k + 1), "a displacement over 10 m or not a number", "reduce run.time_step_s");
      },
      record, snapshot);
  return rec;
}

}  // namespace

Recording simulate_fe(const Model& m, const ProgressFn& progress, const std::vector<long>& field_steps) {
  return m.fe->block() == 6 ? run_fe<6>(m, progress, field_steps) : run_fe<4>(m, progress, field_steps);
}

}  // namespace wirewave
