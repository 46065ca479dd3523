// The `fe` model: Newmark average acceleration on the whole catenary with the effective
// stiffness factored once; contacts and slack droppers enter as low-rank terms solved together
// with every pantograph in one small system per step (exact for the active set): Joint coupling.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <list>
#include <unordered_map>

#include "../linalg/block_tridiag.h"
#include "fe_line.h"
#include "fe_stepper.h"
#include "fe_window.h"
#include "wirewave/catenary_model.h"
#include "wirewave/error.h"
#include "wirewave/wave.h"

namespace wirewave {

namespace {

// a column of an inverse with the range [lo, hi) outside of which it is below round-off: the
// effective stiffness K + 4M/dt^2 + ... has a Green's function that falls by about five per
// station, so its columns are local and every product with them costs some stations, not the line
struct Column {
  std::vector<double> x;
  int lo = 0, hi = 0;
};

// the same, stored from lo on: x[i - lo] is entry i
struct Piece {
  std::vector<double> x;
  int lo = 0, hi = 0;
};

// the piece of y (entry i of the column: y[i - first]) beyond which its entries are below 1e-15 of
// the largest
Piece trim(const std::vector<double>& y, int first) {
  double big = 0;
  for (double v : y) big = std::max(big, std::abs(v));
  int a = 0, b = static_cast<int>(y.size());
  while (a < b && std::abs(y[static_cast<std::size_t>(a)]) <= 1e-15 * big) ++a;
  while (b > a && std::abs(y[static_cast<std::size_t>(b - 1)]) <= 1e-15 * big) --b;
  Piece p;
  p.x.assign(y.begin() + a, y.begin() + b);
  p.lo = first + a;
  p.hi = first + b;
  return p;
}

// columns of an inverse, K^-1 e_dof, kept for the few unknowns in use
template <int B>
class ColumnCache {
 public:
  ColumnCache(const BlockTridiag<B>& K, std::size_t capacity) : K_(K), capacity_(capacity) {}
  /// Columns solved over the first `stations` stations only (the rest of the line decoupled and
  /// at rest: FeLine's sections no head has reached); -1: all.
  void limit(int stations) { stations_ = stations; }
  /// Columns of the moving window's matrix instead (zero for an unknown outside it): every
  /// column kept so far dropped.
  void use(const FeWindow<B>* window) {
    window_ = window;
    map_.clear();
    order_.clear();
  }
  const Piece& column(int dof) {
    auto it = map_.find(dof);
    if (it != map_.end()) {
      order_.splice(order_.begin(), order_, it->second);  // most recently used first
      return it->second->second;
    }
    if (order_.size() >= capacity_) {
      map_.erase(order_.back().first);
      order_.pop_back();
    }
    Piece col;
    if (window_) {
      // solved around the unknown (one the window holds does not move: its column is zero)
      if (dof >= B * window_->lo && dof < B * window_->hi) {
        const int first = window_->column(dof, work_);
        col = trim(work_, first);
      }
    } else {
      work_.assign(static_cast<std::size_t>(K_.size()), 0.0);
      work_[static_cast<std::size_t>(dof)] = 1.0;
      K_.solve(work_.data(), stations_);
      col = trim(work_, 0);
    }
    order_.emplace_front(dof, std::move(col));
    map_[dof] = order_.begin();
    return order_.front().second;
  }

 private:
  const BlockTridiag<B>& K_;
  std::size_t capacity_;
  int stations_ = -1;
  const FeWindow<B>* window_ = nullptr;
  std::vector<double> work_;
  std::list<std::pair<int, Piece>> order_;
  std::unordered_map<int, std::list<std::pair<int, Piece>>::iterator> map_;
};

// unknowns are station * B + local dof
SparseVector contact_vector(const FeLine& fe, const WireShape& sh, int B) {
  SparseVector s;
  const int st[4] = {sh.element, sh.element, sh.element + 1, sh.element + 1}, loc[4] = {CW_W, CW_T, CW_W, CW_T};
  for (int k = 0; k < 4; ++k)
    if (fe.active(st[k], loc[k])) {
      s.dof[s.n] = st[k] * B + loc[k];
      s.w[s.n] = sh.weight[k];
      ++s.n;
    }
  return s;
}

SparseVector dropper_vector(const FeDropper& d, int B) {
  SparseVector s;
  s.n = 2;
  s.dof = {d.station * B + d.upper_local, d.station * B + CW_W, 0, 0};
  s.w = {1.0, -1.0, 0, 0};
  return s;
}

// K^-1 c for a sparse c from cached columns, with its range
template <typename Cache>
void solve_sparse(Cache& cache, const SparseVector& c, Column& out) {
  std::fill(out.x.begin() + out.lo, out.x.begin() + std::max(out.lo, out.hi), 0.0);  // the previous use
  out.lo = static_cast<int>(out.x.size());
  out.hi = 0;
  for (int k = 0; k < c.n; ++k) {
    const Piece& col = cache.column(c.dof[k]);
    if (col.hi <= col.lo) continue;
    out.lo = std::min(out.lo, col.lo);
    out.hi = std::max(out.hi, col.hi);
  }
  std::fill(out.x.begin() + out.lo, out.x.begin() + std::max(out.lo, out.hi), 0.0);
  for (int k = 0; k < c.n; ++k) {
    const Piece& col = cache.column(c.dof[k]);
    const double w = c.w[k];
    for (int i = col.lo; i < col.hi; ++i) out.x[i] += w * col.x[static_cast<std::size_t>(i - col.lo)];
  }
}

// a wire's displacement at a point from its (w, theta) unknowns there (contact wire: CW_W, CW_T)
double wire_value(const std::vector<double>& u, const WireShape& sh, int w, int B) {
  const auto i = static_cast<std::size_t>(sh.element * B), j = static_cast<std::size_t>((sh.element + 1) * B);
  const auto wl = static_cast<std::size_t>(w);
  return sh.weight[0] * u[i + wl] + sh.weight[1] * u[i + wl + 1] + sh.weight[2] * u[j + wl] +
         sh.weight[3] * u[j + wl + 1];
}

// one low-rank term of the coupled system: a contact (unknown force) or a slack dropper
struct Term {
  bool contact;
  int id;              // pantograph or dropper index
  SparseVector c;      // where it acts
  Column Z;            // K^-1 c, with its range
  bool valid = false;  // Z belongs to c
};

// the coupled contact / slack-dropper problem of one step (or of the static start), solved by
// active sets: returns the unknown amplitudes per term and updates the active flags
template <typename Cache>
class CoupledSolve {
 public:
  CoupledSolve(const FeLine& fe, double contact_stiffness, int block)
      : fe_(fe),
        kc_(contact_stiffness),
        B_(block),
        n_(block * fe.stations()),
        wires_(static_cast<int>(fe.sections().size())) {}

  // u = u_free + sum Z_j mu_j; contacts: mu = k_c (y1 - z_static - w) >= 0; slack droppers:
  // mu = T + k b.u < 0 (the tension the linear model would carry, added back). Contact p is
  // strip p / wires on wire p % wires (an empty shape: that wire is out of the head's reach); the
  // contacts of one strip share its head's compliance, a strip's partner answers by its cross one.
  void solve(Cache& cache, const std::vector<double>& u_free, const std::vector<SparseVector>& contacts,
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
        if (slack[d] && computed(dr[d]))
          terms.push_back(&term(false, static_cast<int>(d), dropper_vector(dr[d], B_), cache));
      const int k = static_cast<int>(terms.size());
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k);
      Eigen::VectorXd rhs(k);
      for (int i = 0; i < k; ++i) {
        const Term& ti = *terms[i];
        const double sign = ti.contact ? 1.0 : -1.0;
        for (int j = 0; j < k; ++j) A(i, j) = sign * ti.c.dot(terms[j]->Z.x);
        if (ti.contact) {
          // the contact spring is the head's, shared by its strips (each wire's contact its own)
          const HeadPrediction& h = heads[static_cast<std::size_t>(ti.id / wires_)];
          A(i, i) += 1.0 / (h.contact_spring_share * kc_) + h.compliance_m_N;
          // the same strip on another wire, and the other strip of the same head, when in contact too
          for (int j = 0; j < k; ++j) {
            if (!terms[j]->contact || j == i) continue;
            const int strip = terms[j]->id / wires_;
            if (strip == ti.id / wires_) A(i, j) += h.compliance_m_N;
            if (strip == h.partner) A(i, j) += h.cross_compliance_m_N;
          }
          rhs[i] = h.head_free_m - static_height[ti.id] - ti.c.dot(u_free);
        } else {
          A(i, i) += 1.0 / dr[ti.id].stiffness_N_m;
          rhs[i] = dr[ti.id].static_tension_N / dr[ti.id].stiffness_N_m + ti.c.dot(u_free);
        }
      }
      Eigen::VectorXd m = k ? Eigen::VectorXd(A.partialPivLu().solve(rhs)) : Eigen::VectorXd();
      // the displacement of this active set
      // (a moving window's held stations are in u already, as in u_free)
      if (hi_ < (1 << 30))
        std::copy(u_free.begin() + B_ * lo_, u_free.begin() + B_ * hi_, u.begin() + B_ * lo_);
      else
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
      // (a strip's force on all its wires)
      auto strip_force = [&](int strip) {
        double f = 0;
        for (int wi = 0; wi < wires_; ++wi) f += contact_force[static_cast<std::size_t>(strip * wires_ + wi)];
        return f;
      };
      for (std::size_t p = 0; p < contacts.size(); ++p) {
        if (contacts[p].n == 0) {  // out of reach
          changed = changed || contact_active[p];
          contact_active[p] = false;
          continue;
        }
        const HeadPrediction& h = heads[p / static_cast<std::size_t>(wires_)];
        const double partner = h.partner >= 0 ? h.cross_compliance_m_N * strip_force(h.partner) : 0.0;
        const double gap = h.head_free_m - h.compliance_m_N * strip_force(static_cast<int>(p) / wires_) - partner -
                           static_height[p] - contacts[p].dot(u);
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
        if (!slack[d] && computed(dr[d]) &&
            dr[d].static_tension_N + dr[d].stiffness_N_m * dropper_vector(dr[d], B_).dot(u) < 0) {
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
  SparseForces applied;

  // contact shapes move every step: their columns are recomputed (buffers kept)
  void new_step() {
    for (auto& [key, t] : terms_)
      if (t.contact) t.valid = false;
  }

  // the moving window's stations [lo, hi): droppers outside it are held as they are (slack or
  // taut); every column is solved again
  void window(int lo, int hi) {
    lo_ = lo;
    hi_ = hi;
    for (auto& [key, t] : terms_) t.valid = false;
  }

 private:
  const FeLine& fe_;
  double kc_;
  int B_, n_, wires_;
  int lo_ = 0, hi_ = 1 << 30;  // stations computed
  std::unordered_map<long, Term> terms_;

  bool computed(const FeDropper& d) const { return d.station >= lo_ && d.station < hi_; }

  Term& term(bool contact, int id, const SparseVector& c, Cache& cache) {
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

// what an fe step keeps to save work: factor columns, the coupled solve's terms, buffers
template <int B>
struct FeScratch : StepBuffers {
  using Cache = ColumnCache<B>;
  FeScratch(const FeLine& fe, const BlockTridiag<B>& effective, double contact_stiffness, int n, std::size_t n_pan,
            std::size_t n_contacts)
      : cache(effective, 96), coupled(fe, contact_stiffness, B) {
    u_free.assign(static_cast<std::size_t>(n), 0.0);
    u_new = r = u_free;
    shapes.resize(n_pan);
    heights.resize(n_pan);
    lumped_shapes.resize(n_contacts);
    lumped_heights.resize(n_contacts);
    contact_forces.resize(n_contacts);
  }
  Cache cache;
  CoupledSolve<Cache> coupled;
  std::vector<double> u_free, u_new, r, w;
  std::vector<SparseVector> shapes, lumped_shapes;  // contact shapes at t_{k+1}: running wire, each strip on each wire
  std::vector<double> heights, lumped_heights;      // static wire heights there [m]
  std::vector<double> contact_forces;               // the last solve's force of each strip on each wire [N]
  SparseForces loads;                               // constant forces at t_{k+1}
  int stations = -1;                                // the step's stations: those of the sections reached
  FeWindow<B> window;                               // the moving window, when the run has one
  int from = 0;                                     // its first station (0: none)
  std::array<int, 3> placed{-1, -1, -1};            // the window's place: its move, first and end station
  std::array<int, 2> placed_for{-1, -1};            // the move and stations reached it was found for
};

template <int B>
class FeModel final : public CatenaryModel {
 public:
  using Matrix = BlockTridiag<B>;
  using Cache = ColumnCache<B>;

  FeModel(std::shared_ptr<const FeLine> fe, const SceneDesc& scene, double dt, const std::vector<int>& window)
      : fe_(std::move(fe)),
        stepper_(*fe_, dt, scene.catenary.rayleigh_alpha_1_s, scene.catenary.rayleigh_beta_s),
        reach_m_(moving_window_reach_m(scene)) {
    if (!stepper_.ok()) throw RunError("the catenary's stiffness is not positive definite (a wire without support?)");
    // the window's steady arms (stations of the line's mesh) on their running wires
    for (int station : window)
      window_dofs_.push_back(fe_->running_station(fe_->field_x_m()[static_cast<std::size_t>(station)]) * B + CW_W);
  }

  const char* name() const override { return "fe"; }
  Coupling coupling() const override { return Coupling::Joint; }
  int dofs() const override { return fe_->dofs(); }
  int contact_wires() const override { return static_cast<int>(fe_->sections().size()); }
  const std::vector<double>& field_x_m() const override { return fe_->field_x_m(); }
  std::string divergence_remedy(const Model&) const override { return "reduce run.time_step_s"; }
  bool records_slack() const override { return true; }

  void line_facts(LineFacts& line) const override {
    line.station_x_m = fe_->field_x_m();
    line.contact_height_m = fe_->field_contact_height_m();
    line.design_contact_height_m = fe_->field_design_contact_height_m();
    line.form_found = true;
    line.unknowns = "catenary";
    if (fe_->sections().size() > 1) line.second_contact_height_m = fe_->second_contact_height_m();
    for (const auto& d : fe_->droppers())
      line.droppers.push_back({d.span, d.position_m, d.length_m, d.design_length_m, d.length_error_m,
                               d.static_tension_N, d.upper_local == SW_W, d.section});
  }

  std::unique_ptr<StepBuffers> make_scratch(const Model& m) const override {
    return std::make_unique<FeScratch<B>>(*fe_, stepper_.effective(), m.scene().contact_stiffness_N_m, stepper_.size(),
                                          m.pantographs().size(), contact_count(m));
  }

  // static start: pantographs raised onto the wire in equilibrium (droppers taut)
  void start(const Model& m, State& s) const override {
    FeScratch<B>& w = scratch_of<FeScratch<B>>(*this, m, s);
    const std::size_t n_pan = m.pantographs().size(), n_contacts = contact_count(m);
    const std::size_t wires = fe_->sections().size();
    stepper_.rest(s);
    s.chains.assign(n_pan, {});
    s.contact_force_N.assign(n_pan, 0.0);
    s.contact_active.assign(n_contacts, true);
    s.dropper_slack.assign(fe_->droppers().size(), false);
    s.min_dropper_force_N = 1e300;
    std::vector<double>& forces = w.contact_forces;
    std::fill(forces.begin(), forces.end(), 0.0);
    std::vector<HeadPrediction> heads;
    std::vector<ChainIntegrator::Prediction> preds(n_pan);
    std::fill(w.u_free.begin(), w.u_free.end(), 0.0);
    place(m, w, 0);
    add_constant_forces(m, w, w.u_free);
    stepper_.statics().solve(w.u_free.data());
    Cache static_cache(stepper_.statics(), 16);
    CoupledSolve<Cache> statics(*fe_, m.scene().contact_stiffness_N_m, B);
    // (a chain with end stops: its stops settled again against the contact forces found, until
    // they are those the solve assumed; three passes settle any stop the static force can close)
    bool nonlinear = false;
    for (const auto& p : m.pantographs()) nonlinear = nonlinear || p.nonlinear();
    std::vector<bool> no_slack(fe_->droppers().size(), false);
    std::vector<double> strips;
    for (int pass = 0; pass < (nonlinear ? 3 : 1); ++pass) {
      heads.clear();
      strip_forces(forces, wires, strips);
      for (std::size_t i = 0, c = 0; i < n_pan; ++i)
        if (m.chain(i)) {
          const int n_strips = m.pantographs()[i].strips;
          const double found = pass == 0 ? NAN : strips[c] + (n_strips == 2 ? strips[c + 1] : 0.0);
          preds[i] = m.chain(i)->static_prediction(contact_point(m, i), found);
          add_strip_heads(preds[i], n_strips, heads);
          c += static_cast<std::size_t>(n_strips);
        }
      s.contact_active.assign(n_contacts, true);
      statics.solve(static_cache, w.u_free, w.lumped_shapes, w.lumped_heights, heads, s.contact_active, no_slack,
                    forces, s.wire);
    }
    strip_forces(forces, wires, strips);
    for (std::size_t i = 0, c = 0; i < n_pan; ++i)
      if (m.chain(i)) {
        const bool two = m.pantographs()[i].strips == 2;
        s.chains[i] = m.chain(i)->at_rest(preds[i], strips[c], two ? strips[c + 1] : 0.0);
        c += two ? 2 : 1;
      }
    set_forces(m, s, strips);
    SparseForces loads = w.loads;
    loads.insert(loads.end(), statics.applied.begin(), statics.applied.end());
    stepper_.start(s, loads);  // at rest in static equilibrium with these forces
  }

  void contacts(const Model& m, State&, std::size_t i, ContactPoint& now, ContactPoint& next) const override {
    now = next = contact_point(m, i);
  }

  // right-hand side of the catenary's step, with the constant forces at t_{k+1}, solved without contacts
  void predict(const Model& m, State& s) const override {
    FeScratch<B>& w = scratch_of<FeScratch<B>>(*this, m, s);
    w.stations = reached_stations(m, s.step + 1);
    w.cache.limit(w.stations);
    if (reach_m_ > 0) move_window(m, s, w, s.step + 1);
    stepper_.rhs(s, w.r, w.w, w.stations, w.from);
    if (reach_m_ > 0) w.window.add_damping(s.wire.data(), w.r.data(), stepper_.damping_in_rhs());
    place(m, w, s.step + 1);
    add_constant_forces(m, w, w.r);
    std::copy(w.r.begin() + B * w.from, w.r.begin() + B * w.stations, w.u_free.begin() + B * w.from);
    if (reach_m_ > 0)
      w.window.solve(w.u_free.data());
    else
      stepper_.effective().solve(w.u_free.data(), w.stations);
  }

  // the coupled contact and slack-dropper solve: each strip's force, the sum over its wires
  void solve_contacts(const Model& m, State& s, const std::vector<HeadPrediction>& heads,
                      std::vector<double>& forces) const override {
    FeScratch<B>& w = scratch_of<FeScratch<B>>(*this, m, s);
    w.coupled.new_step();
    w.coupled.solve(w.cache, w.u_free, w.lumped_shapes, w.lumped_heights, heads, s.contact_active, s.dropper_slack,
                    w.contact_forces, w.u_new);
    strip_forces(w.contact_forces, fe_->sections().size(), forces);
  }

  // accept the step; the least dropper force so far
  void commit(const Model& m, State& s, const std::vector<double>& forces) const override {
    FeScratch<B>& w = scratch_of<FeScratch<B>>(*this, m, s);
    stepper_.advance(s, w.u_new, w.r, w.loads, w.coupled.applied, w.stations, w.from);
    for (std::size_t d = 0; d < fe_->droppers().size(); ++d)
      s.min_dropper_force_N = std::min(s.min_dropper_force_N, dropper_force(s, d));
    set_forces(m, s, forces);
  }

  double energy_J(const Model&, const State& s) const override { return stepper_.energy(s); }

  // what is recorded at a head is its running wire's
  double wire_uplift_at_head_m(const Model& m, const State& s, std::size_t i) const override {
    const double x = m.position_at_step_m(i, s.step);
    return contact_vector(*fe_, fe_->contact_shape(fe_->owner_at(x), x), B).dot(s.wire);
  }
  double head_reference_m(const Model& m, const State& s, std::size_t i) const override {
    const double x = m.position_at_step_m(i, s.step);
    return fe_->contact_height_at(fe_->owner_at(x), x);
  }
  void support_uplift_m(const Model&, const State& s, std::vector<double>& out) const override {
    out.resize(window_dofs_.size());
    for (std::size_t j = 0; j < window_dofs_.size(); ++j) out[j] = s.wire[static_cast<std::size_t>(window_dofs_[j])];
  }

  // the wire field: each wire's displacement at every station of the line, on its running wire
  void field(const Model&, const State& s, WireSnapshot& out) const override {
    for (const WireShape& sh : fe_->field_shapes()) {
      out.contact_m.push_back(wire_value(s.wire, sh, CW_W, B));
      out.messenger_m.push_back(wire_value(s.wire, sh, MW_W, B));
      if (B == 6) out.stitch_m.push_back(wire_value(s.wire, sh, SW_W, B));
    }
    // the other section's wires beside it, where there is one
    for (const WireShape& sh : fe_->sections().size() > 1 ? fe_->second_shapes() : std::vector<WireShape>{}) {
      out.second_contact_m.push_back(sh.element < 0 ? 0.0 : wire_value(s.wire, sh, CW_W, B));
      out.second_messenger_m.push_back(sh.element < 0 ? 0.0 : wire_value(s.wire, sh, MW_W, B));
    }
    for (std::size_t d = 0; d < fe_->droppers().size(); ++d) out.dropper_force_N.push_back(dropper_force(s, d));
  }

 private:
  std::shared_ptr<const FeLine> fe_;
  FeStepper<B> stepper_;
  std::vector<int> window_dofs_;  // contact-wire unknowns of the window's steady arms
  double reach_m_ = 0;  // the moving window's reach ahead of the heads, kBehindShare of it behind (0: the whole line)

  // The moving window at step k (run.moving_window_s): from kBehindShare of the reach behind the
  // rearmost strip to the reach plus kMoveShare of it ahead of the foremost one (within the
  // sections reached), moved on by that share each time the foremost strip has run it. (Behind,
  // the waves matter only as they come back; ahead, the wire the head will meet is in the
  // window.) Each end that cuts a section carries an absorbing layer over its outer kLayerShare
  // of the reach: mass-proportional damping eta rising as the square of the depth into the layer
  // to kAbsorbing_1_s at the end (eta / 2 is the decay rate of a wave's amplitude: on the layer's
  // mean, a third of the end's, a wave at 120 m/s loses a factor e per 24 m it runs in it, some
  // e^7 over the 82 m layer of the shipped lines there and back). The line outside is taken as
  // at rest in its static equilibrium (the window's ends fixed at zero displacement, where the
  // layer has brought the wire); the stations a window leaves keep their last displacement in the
  // outputs and stand still. The constants [A]: measured on the shipped three-section lines
  // (docs/lines.md); the statistics hardly move with kAbsorbing_1_s from 5 to 100 and grow
  // worse with longer layers (they damp the waves running ahead of a head that it meets).
  static constexpr double kLayerShare = 0.3, kAbsorbing_1_s = 30.0, kMoveShare = 0.1,
                          kBehindShare = kMovingWindowBehindShare;

  // where the window is at step k, a function of k alone (so a copied State, whose scratch
  // starts empty, places it as the run did): the stretch the front has run since step 0 in whole
  // moves, and the sections reached
  struct WindowPlace {
    int cell = 0, lo = 0, hi = 0;  // the moves made; its stations [lo, hi)
    double x_lo = 0, x_hi = 0;     // its ends [m]
    std::array<int, 3> key() const { return {cell, lo, hi}; }
  };
  // the strips' front and rear at step k
  void front_rear(const Model& m, long step, double& front, double& rear) const {
    rear = 1e300;
    front = -1e300;
    for (std::size_t i = 0; i < m.pantographs().size(); ++i)
      for (double o : m.pantographs()[i].strip_offset_m) {
        rear = std::min(rear, m.position_at_step_m(i, step) + o);
        front = std::max(front, m.position_at_step_m(i, step) + o);
      }
  }
  // the whole moves the front has made by step k
  int window_cell(const Model& m, long k) const {
    double front0, rear0, front, rear;
    front_rear(m, 0, front0, rear0);
    front_rear(m, k, front, rear);
    return static_cast<int>(std::floor((front - front0) / (kMoveShare * reach_m_) + 1e-9));
  }
  WindowPlace window_place(const Model& m, long k, int reached) const {
    double front0, rear0;
    front_rear(m, 0, front0, rear0);
    const double move = kMoveShare * reach_m_;
    WindowPlace p;
    p.cell = window_cell(m, k);
    p.x_hi = front0 + (p.cell + 1) * move + reach_m_;
    p.x_lo = rear0 + p.cell * move - kBehindShare * reach_m_;
    const std::vector<double>& xs = fe_->station_x_m();
    while (p.lo < reached - 1 && xs[static_cast<std::size_t>(p.lo)] < p.x_lo) ++p.lo;
    for (int i = p.lo; i < reached; ++i)
      if (xs[static_cast<std::size_t>(i)] <= p.x_hi) p.hi = i + 1;
    p.hi = std::max(p.hi, p.lo + 1);
    return p;
  }

  void move_window(const Model& m, State& s, FeScratch<B>& w, long k) const {
    // (the stations' scan only when the move or the sections reached change: not every step)
    const std::array<int, 2> at{window_cell(m, k), w.stations};
    if (w.placed_for == at) {
      w.stations = w.window.hi;
      w.from = w.window.lo;
      return;
    }
    w.placed_for = at;
    const WindowPlace p = window_place(m, k, w.stations);
    if (w.placed == p.key()) {
      w.stations = w.window.hi;
      w.from = w.window.lo;
      return;
    }
    // a fresh scratch (a copied State) where the run kept its window: the State's K_hat u is
    // that window's already
    const bool kept = w.placed[0] < 0 && k > 1 && window_place(m, k - 1, reached_stations(m, k - 1)).key() == p.key();
    const int lo = p.lo, hi = p.hi;
    // the absorbing layers, where an end cuts a section
    std::vector<double> eta(static_cast<std::size_t>(hi - lo), 0.0);
    const auto first_of = [&](int st) { return fe_->sections()[fe_->section_of(st)].first_station; };
    const auto end_of = [&](int st) {
      const std::size_t sec = fe_->section_of(st);
      return sec + 1 < fe_->sections().size() ? fe_->sections()[sec + 1].first_station : fe_->stations();
    };
    const std::vector<double>& xs = fe_->station_x_m();
    const double layer = kLayerShare * reach_m_;
    if (lo > first_of(lo))
      FeWindow<B>::add_layer(eta, lo, xs, lo, std::min(end_of(lo), hi), p.x_lo, layer, kAbsorbing_1_s);
    if (hi < end_of(hi - 1))
      FeWindow<B>::add_layer(eta, lo, xs, std::max(first_of(hi - 1), lo), hi, p.x_hi, layer, kAbsorbing_1_s);
    if (!w.window.place(stepper_.effective(), stepper_.mass(), lo, hi, eta, stepper_.damping_in_effective()))
      throw RunError("the moving window's effective stiffness is not positive definite");
    w.placed = p.key();
    // the step's invariant over the new window: wire_effective_load = K_hat u; the held stations
    // stand still, and are their own free solution
    if (!kept) w.window.product(s.wire.data(), s.wire_effective_load.data());
    // (and nothing of them in K_hat u, or in the buffer it swaps with: the same in a copied State)
    for (std::vector<double>* v : {&s.wire_rate, &s.wire_effective_load, &w.r}) {
      v->resize(s.wire.size(), 0.0);
      std::fill(v->begin(), v->begin() + B * lo, 0.0);
      std::fill(v->begin() + B * hi, v->end(), 0.0);
    }
    w.u_free = w.u_new = s.wire;
    w.cache.use(&w.window);
    w.coupled.window(lo, hi);
    w.stations = hi;
    w.from = lo;
  }

  // the contacts of the lumped pantographs: one per strip and wire
  std::size_t contact_count(const Model& m) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < m.pantographs().size(); ++i)
      n += m.chain(i) ? static_cast<std::size_t>(m.pantographs()[i].strips) : 0;
    return n * fe_->sections().size();
  }

  // the stations of the sections some head has reached by step k (in reach of a strip, or of a
  // constant force's running wire): the sections ahead are at rest and decoupled, so they stay
  // exactly at rest and are left out of the step; once reached, a section stays in
  int reached_stations(const Model& m, long k) const {
    double front = -1e300;
    for (std::size_t i = 0; i < m.pantographs().size(); ++i) {
      double ahead = 0;
      for (double o : m.pantographs()[i].strip_offset_m) ahead = std::max(ahead, o);
      front = std::max(front, m.position_at_step_m(i, k) + ahead);
    }
    const auto& sec = fe_->sections();
    for (std::size_t j = 1; j < sec.size(); ++j)
      if (front < sec[j].at.reach_from_m) return sec[j].first_station;
    return fe_->stations();
  }

  // each strip's force: the sum of its contacts on every wire
  static void strip_forces(const std::vector<double>& contact, std::size_t wires, std::vector<double>& strips) {
    strips.assign(contact.size() / wires, 0.0);
    for (std::size_t p = 0; p < contact.size(); ++p) strips[p / wires] += contact[p];
  }

  ContactPoint contact_point(const Model& m, std::size_t i) const {
    ContactPoint c;
    c.penalty_N_m = m.scene().contact_stiffness_N_m;
    c.head_force_N = m.pantographs()[i].aero_force_N(m.scene().run.speed_kmh);
    return c;
  }

  // contact shapes and static wire heights at step k: at each pantograph on its running wire, and
  // at each strip of the lumped ones on every wire within reach (none: an empty shape)
  void place(const Model& m, FeScratch<B>& w, long k) const {
    const std::size_t wires = fe_->sections().size();
    for (std::size_t i = 0, j = 0; i < m.pantographs().size(); ++i) {
      const double x = m.position_at_step_m(i, k);
      const std::size_t own = fe_->owner_at(x);
      w.shapes[i] = contact_vector(*fe_, fe_->contact_shape(own, x), B);
      w.heights[i] = fe_->contact_height_at(own, x);
      if (!m.chain(i)) continue;
      const auto& p = m.pantographs()[i];
      for (int c = 0; c < p.strips; ++c, ++j) {
        const double xc = x + p.strip_offset_m[static_cast<std::size_t>(c)];
        for (std::size_t k2 = 0; k2 < wires; ++k2) {
          const std::size_t slot = j * wires + k2;
          if (!fe_->in_reach(k2, xc)) {
            w.lumped_shapes[slot] = SparseVector{};
            w.lumped_heights[slot] = 0.0;
          } else if (wires == 1 && p.strips == 1) {
            w.lumped_shapes[slot] = w.shapes[i];
            w.lumped_heights[slot] = w.heights[i];
          } else {
            w.lumped_shapes[slot] = contact_vector(*fe_, fe_->contact_shape(k2, xc), B);
            w.lumped_heights[slot] = fe_->contact_height_at(k2, xc);
          }
        }
      }
    }
  }

  // constant forces: loads at their moving points (on the running wire), added to r and listed in `loads`
  void add_constant_forces(const Model& m, FeScratch<B>& w, std::vector<double>& r) const {
    w.loads.clear();
    for (std::size_t i = 0; i < m.pantographs().size(); ++i)
      if (m.pantographs()[i].constant_force) {
        w.shapes[i].add_to(r, m.pantographs()[i].static_force_N);
        w.loads.emplace_back(w.shapes[i], m.pantographs()[i].static_force_N);
      }
  }

  // the contact forces at the state's time: the solved ones of the lumped pantographs (their
  // strips' sum), the constant ones; on a line of several sections, each wire's share
  void set_forces(const Model& m, State& s, const std::vector<double>& forces) const {
    const std::size_t wires = fe_->sections().size();
    if (wires > 1) s.contact_wire_force_N.assign(m.pantographs().size() * wires, 0.0);
    const FeScratch<B>& w = scratch_of<FeScratch<B>>(*this, m, s);
    for (std::size_t i = 0, j = 0; i < m.pantographs().size(); ++i) {
      if (!m.chain(i)) {
        s.contact_force_N[i] = m.pantographs()[i].static_force_N;
        if (wires > 1)
          s.contact_wire_force_N[i * wires + fe_->owner_at(m.position_at_step_m(i, s.step))] = s.contact_force_N[i];
        continue;
      }
      double sum = 0;
      for (int c = 0; c < m.pantographs()[i].strips; ++c, ++j) {
        sum += forces[j];
        for (std::size_t k = 0; wires > 1 && k < wires; ++k)
          s.contact_wire_force_N[i * wires + k] += w.contact_forces[j * wires + k];
      }
      s.contact_force_N[i] = sum;
    }
  }

  // the force a dropper carries: its linear tension when taut, nothing when slack
  double dropper_force(const State& s, std::size_t d) const {
    const FeDropper& dr = fe_->droppers()[d];
    return s.dropper_slack[d] ? 0.0 : dr.static_tension_N + dr.stiffness_N_m * dropper_vector(dr, B).dot(s.wire);
  }
};

}  // namespace

std::shared_ptr<const CatenaryModel> make_fe_model(const SceneDesc& scene, double dt,
                                                   const std::vector<int>& window_supports) {
  auto fe = std::make_shared<const FeLine>(scene);
  if (fe->block() == 6) return std::make_shared<const FeModel<6>>(fe, scene, dt, window_supports);
  return std::make_shared<const FeModel<4>>(fe, scene, dt, window_supports);
}

}  // namespace wirewave
