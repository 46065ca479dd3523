// The stiffness model (scene-format.md): every pantograph runs on the spring k_w(x) = 1/e(x),
// in series with the contact spring, at its moving position; contact is lost when it would pull.
// The wire's answer is quasi-static: uplift e(x) F under the head, G(x_s, x) F at the supports.
// On a line of several tension sections the head meets every wire within its reach: see Wires.
#include <algorithm>
#include <cmath>

#include "assembly.h"
#include "wirewave/catenary_model.h"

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

// The wires a head meets at x on a line of several tension sections: each wire within reach at
// its design height z_k (SectionLine) with its own elasticity e_k. A head pushing up with force F
// lifts the lowest wire by y and touches another once y reaches its height above the lowest, so
// F = sum_k max(0, y - (z_k - z_min)) / e_k: piecewise linear in y, solved here. The run's spring
// is the secant y / F at the pantograph's static force (the stiffness model is linear); the
// force F of each step is shared by that law (the shares sum to F).
struct Wires {
  std::vector<double> z, e;  // per section: static height [m], elasticity [m/N] (e 0: out of reach)
  double z_min = 0;

  // the lowest wire's uplift under an upward force F >= 0 [m]
  double uplift(double F) const {
    // the wires in order of their height: add each one's stiffness once y reaches it
    std::vector<std::pair<double, double>> by_height;  // gap above the lowest, stiffness
    for (std::size_t k = 0; k < z.size(); ++k)
      if (e[k] > 0) by_height.emplace_back(z[k] - z_min, 1 / e[k]);
    std::sort(by_height.begin(), by_height.end());
    double k_sum = 0, f_at = 0;  // stiffness of the wires touched, force at the current gap
    for (std::size_t j = 0; j < by_height.size(); ++j) {
      k_sum += by_height[j].second;
      const double next = j + 1 < by_height.size() ? by_height[j + 1].first : 1e300;
      const double f_next = f_at + k_sum * (next - by_height[j].first);
      if (F <= f_next) return by_height[j].first + (F - f_at) / k_sum;
      f_at = f_next;
    }
    return 0.0;
  }
  // wire k's share of the force F
  double share(std::size_t k, double F) const {
    if (e[k] <= 0 || F <= 0) return 0.0;
    return std::max(0.0, uplift(F) - (z[k] - z_min)) / e[k];
  }
};

// A line of several tension sections as the stiffness model sees it: each section's place, reach
// and design heights (straight between its supports' heights with the overlaps' rise: the
// one-section model's level design line, raised where a section leaves or arrives).
struct SectionLine {
  std::vector<TensionSection> at;
  std::vector<CatenaryDesc> catenary;
  std::vector<double> end_m;  // each section's last support [m]

  explicit SectionLine(const CatenaryDesc& c) : at(c.tension_sections()) {
    const std::vector<double> x = c.support_positions_m();
    for (const TensionSection& t : at) {
      catenary.push_back(c.section_catenary(t));
      end_m.push_back(x[static_cast<std::size_t>(t.last_support)]);
    }
  }
  std::size_t size() const { return at.size(); }
  bool in_reach(std::size_t k, double x_m) const { return x_m >= at[k].reach_from_m && x_m <= at[k].reach_to_m; }
  std::size_t owner_at(double x_m) const { return running_section(at, x_m); }
  double height_at(std::size_t k, double x_m) const { return catenary[k].design_height_m(x_m - at[k].start_m); }
  // the other section beside the running one at x, between its anchors (-1: none; where two
  // anchors share a support, the one before, as FeLine takes it)
  int beside(double x_m) const {
    const std::size_t k = owner_at(x_m);
    int found = -1;
    for (std::size_t j : {k + 1, k - 1})
      if (j < at.size() && x_m >= at[j].start_m && x_m <= end_m[j]) found = static_cast<int>(j);
    return found;
  }
};

class StiffnessModel final : public CatenaryModel {
 public:
  StiffnessModel(std::shared_ptr<const StaticCatenary> statics, const std::vector<int>& window_supports,
                 StaticDeviation as_built, std::shared_ptr<const SectionLine> line = nullptr)
      : statics_(std::move(statics)), as_built_(std::move(as_built)), line_(std::move(line)) {
    // influence lines of the steady arms in the window (one block solve each; on a line of several
    // sections, of the running wire there)
    for (int station : window_supports) {
      influence_.push_back(statics_->influence_line(station));
      if (line_) support_section_.push_back(line_->owner_at(statics_->mesh().x_m[static_cast<std::size_t>(station)]));
    }
  }

  const char* name() const override { return "stiffness"; }
  Coupling coupling() const override { return Coupling::PerHead; }
  int contact_wires() const override { return line_ ? static_cast<int>(line_->size()) : 1; }
  int dofs() const override { return statics_->dofs(); }
  const std::vector<double>& field_x_m() const override { return statics_->mesh().x_m; }
  std::string divergence_remedy(const Model&) const override {
    return "reduce run.time_step_s or use run.integrator = \"newmark\"";
  }
  void line_facts(LineFacts& line) const override {
    line.station_x_m = statics_->mesh().x_m;
    line.unknowns = "catenary";
    if (line_) {  // the sections' design wires: the running one's, and the other beside it
      for (double x : line.station_x_m) {
        line.contact_height_m.push_back(line_->height_at(line_->owner_at(x), x));
        const int j = line_->beside(x);
        line.second_contact_height_m.push_back(j < 0 ? std::nan("") : line_->height_at(static_cast<std::size_t>(j), x));
      }
      line.design_contact_height_m = line.contact_height_m;
      return;
    }
    if (!as_built_.height_m.empty()) {
      line.contact_height_m = as_built_.height_m;
      line.design_contact_height_m = as_built_.design_height_m;
      line.design_contact_height_m.resize(as_built_.height_m.size(), 0.0);
    }
  }
  std::unique_ptr<StepBuffers> make_scratch(const Model&) const override { return std::make_unique<StepBuffers>(); }

  // start from static equilibrium on the wire
  void start(const Model& m, State& s) const override {
    const std::size_t n_pan = m.pantographs().size();
    s.chains.assign(n_pan, {});
    s.contact_force_N.assign(n_pan, 0.0);
    for (std::size_t i = 0; i < n_pan; ++i) {
      const auto& p = m.pantographs()[i];
      if (p.constant_force) {
        s.contact_force_N[i] = p.static_force_N;
        continue;
      }
      s.chains[i] = m.chain(i)->equilibrium(contact(m, i, 0));
      s.contact_force_N[i] = s.chains[i].contact_force_N;
    }
    share_forces(m, s, s.step);
  }

  void contacts(const Model& m, State& s, std::size_t i, ContactPoint& now, ContactPoint& next) const override {
    now = contact(m, i, s.step);
    next = contact(m, i, s.step + 1);
  }

  // the wire is quasi-static: the chains carry the whole step; their contact force at t_{k+1}
  void commit(const Model& m, State& s, const std::vector<double>&) const override {
    for (std::size_t i = 0; i < s.chains.size(); ++i)
      if (m.chain(i)) s.contact_force_N[i] = s.chains[i].contact_force_N;
    share_forces(m, s, s.step + 1);  // (the force of t_{k+1}, where the heads are then)
  }

  // strain energy of the quasi-static wire under the heads, sum e F^2 / 2 (no kinetic part)
  double energy_J(const Model& m, const State& s) const override {
    double e = 0;
    for (std::size_t i = 0; i < s.contact_force_N.size(); ++i)
      e += 0.5 * compliance_at(m, i, s.step) * s.contact_force_N[i] * s.contact_force_N[i];
    return e;
  }

  // the head's displacement is measured from the wire's static height (as built)
  double head_reference_m(const Model& m, const State& s, std::size_t i) const override {
    if (line_) return wires_at(m.position_at_step_m(i, s.step)).z_min;
    return static_height_at(m.position_at_step_m(i, s.step));
  }

  double wire_uplift_at_head_m(const Model& m, const State& s, std::size_t i) const override {
    if (line_) return compliance_at(m, i, s.step) * s.contact_force_N[i];  // (the spring the head moved on)
    return statics_->elasticity_at(m.position_at_step_m(i, s.step)) * s.contact_force_N[i];
  }

  void support_uplift_m(const Model& m, const State& s, std::vector<double>& out) const override {
    const auto& xs = statics_->mesh().x_m;
    out.assign(influence_.size(), 0.0);
    for (std::size_t j = 0; j < influence_.size(); ++j) {
      double u = 0.0;
      for (std::size_t i = 0; i < s.contact_force_N.size(); ++i)
        u += interpolate(xs, influence_[j], m.position_at_step_m(i, s.step)) * force_on(s, i, j);
      out[j] = u;
    }
  }

  // the wire field: the quasi-static line under the pantographs' forces, through the influence
  // lines of the two stations around each head
  void field(const Model& m, const State& s, WireSnapshot& w) const override {
    const auto& xs = statics_->mesh().x_m;
    w.contact_m.assign(xs.size(), 0.0);
    if (line_) {
      line_field(m, s, w);
      return;
    }
    for (std::size_t i = 0; i < s.contact_force_N.size(); ++i) {
      const double x = m.position_at_step_m(i, s.step);
      if (x <= xs.front() || x >= xs.back()) continue;
      const std::size_t r = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
      const double a = (x - xs[r - 1]) / (xs[r] - xs[r - 1]);
      const auto g0 = statics_->influence_line(static_cast<int>(r - 1));
      const auto g1 = statics_->influence_line(static_cast<int>(r));
      for (std::size_t j = 0; j < xs.size(); ++j)
        w.contact_m[j] += s.contact_force_N[i] * ((1 - a) * g0[j] + a * g1[j]);
    }
  }

 private:
  std::shared_ptr<const StaticCatenary> statics_;
  StaticDeviation as_built_;
  std::shared_ptr<const SectionLine> line_;     // a line of several sections
  std::vector<std::vector<double>> influence_;  // [window support][station] uplift per newton [m/N]
  std::vector<std::size_t> support_section_;    // a line of several sections: each window support's section

  // the wires a head meets at x (a line of several sections)
  Wires wires_at(double x_m) const {
    Wires w;
    const std::size_t n = line_->size();
    w.z.assign(n, 0.0);
    w.e.assign(n, 0.0);
    w.z_min = 1e300;
    for (std::size_t k = 0; k < n; ++k)
      if (line_->in_reach(k, x_m)) {
        w.z[k] = line_->height_at(k, x_m);
        w.e[k] = statics_->section_elasticity_at(k, x_m);
        if (w.e[k] > 0) w.z_min = std::min(w.z_min, w.z[k]);
      }
    if (w.z_min > 1e299) w.z_min = line_->height_at(line_->owner_at(x_m), x_m);
    return w;
  }

  // the wire's compliance under pantograph i at step k: e(x), or on a line of several sections
  // the secant y / F of the wires it meets at its static force
  double compliance_at(const Model& m, std::size_t i, long k) const {
    const double x = m.position_at_step_m(i, k);
    if (!line_) return statics_->elasticity_at(x);
    const double f0 = std::max(1.0, m.pantographs()[i].static_force_N);
    return wires_at(x).uplift(f0) / f0;
  }

  // each pantograph's force on each section's wire at step k (a line of several sections)
  void share_forces(const Model& m, State& s, long step) const {
    if (!line_) return;
    const std::size_t n = line_->size();
    s.contact_wire_force_N.assign(s.contact_force_N.size() * n, 0.0);
    for (std::size_t i = 0; i < s.contact_force_N.size(); ++i) {
      const Wires w = wires_at(m.position_at_step_m(i, step));
      for (std::size_t k = 0; k < n; ++k) s.contact_wire_force_N[i * n + k] = w.share(k, s.contact_force_N[i]);
    }
  }

  // pantograph i's force on the wire of window support j
  double force_on(const State& s, std::size_t i, std::size_t j) const {
    if (!line_) return s.contact_force_N[i];
    return s.contact_wire_force_N[i * line_->size() + support_section_[j]];
  }

  // the wire field on a line of several sections: each station's running wire, and the other
  // section's beside it, under the heads' shares of their forces on them
  void line_field(const Model& m, const State& s, WireSnapshot& w) const {
    const auto& xs = statics_->mesh().x_m;
    const std::size_t n = line_->size();
    w.second_contact_m.assign(xs.size(), 0.0);
    for (std::size_t i = 0; i < s.contact_force_N.size(); ++i) {
      const double x = m.position_at_step_m(i, s.step);
      if (x <= xs.front() || x >= xs.back()) continue;
      const int r = static_cast<int>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
      const double a = (x - xs[static_cast<std::size_t>(r - 1)]) /
                       (xs[static_cast<std::size_t>(r)] - xs[static_cast<std::size_t>(r - 1)]);
      for (std::size_t k = 0; k < n; ++k) {
        const double f = s.contact_wire_force_N[i * n + k];
        if (f == 0) continue;
        const auto g0 = statics_->influence_line(r - 1, static_cast<int>(k));
        const auto g1 = statics_->influence_line(r, static_cast<int>(k));
        for (std::size_t j = 0; j < xs.size(); ++j) {
          const double u = f * ((1 - a) * g0[j] + a * g1[j]);
          if (line_->owner_at(xs[j]) == k)
            w.contact_m[j] += u;
          else if (line_->beside(xs[j]) == static_cast<int>(k))
            w.second_contact_m[j] += u;
        }
      }
    }
  }

  // the wire's static height at x: the design's level line (0) set off by the as-built deviation,
  // interpolated as the finite elements do (Hermite, on heights and slopes)
  double static_height_at(double x_m) const {
    if (as_built_.height_m.empty()) return 0.0;
    return hermite_height(statics_->mesh().x_m, as_built_.height_m, as_built_.slope, x_m);
  }

  // the contact point of pantograph i at step k: quasi-static wire, no free motion
  ContactPoint contact(const Model& m, std::size_t i, long k) const {
    ContactPoint c;
    c.wire_free_m = line_ ? wires_at(m.position_at_step_m(i, k)).z_min : static_height_at(m.position_at_step_m(i, k));
    c.compliance_m_N = compliance_at(m, i, k);
    c.penalty_N_m = m.scene().contact_stiffness_N_m;
    c.head_force_N = m.pantographs()[i].aero_force_N(m.scene().run.speed_kmh);
    return c;
  }
};

}  // namespace

std::shared_ptr<const CatenaryModel> make_stiffness_model(const std::shared_ptr<const StaticCatenary>& statics,
                                                          const std::vector<int>& window_supports,
                                                          StaticDeviation as_built) {
  return std::make_shared<const StiffnessModel>(statics, window_supports, std::move(as_built));
}

std::shared_ptr<const CatenaryModel> make_stiffness_line_model(const SceneDesc& scene,
                                                               const std::shared_ptr<const StaticCatenary>& statics,
                                                               const std::vector<int>& window_supports) {
  return std::make_shared<const StiffnessModel>(statics, window_supports, StaticDeviation{},
                                                std::make_shared<const SectionLine>(scene.catenary));
}

}  // namespace wirewave
