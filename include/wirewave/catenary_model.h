#pragma once
// The one interface of the three catenary models (stiffness, string_modal, fe; one file each in
// src/model/): what each supplies to the shared step (src/solve/step.cpp) and to the recorder
// (src/record/). Nothing outside src/model/ asks which model it is.
//
// A virtual class, not a std::variant: the step calls a handful of coarse functions per step
// (each doing O(wire) work), so a virtual call costs nothing measurable; a new model is one new
// file that nothing else has to list, and Model stays a plain class with one pointer.
#include <memory>
#include <string>
#include <vector>

#include "wirewave/model.h"
#include "wirewave/state.h"

namespace wirewave {

/// How the contact forces of a step are found.
enum class Coupling {
  /// The wire under each head is a known height and compliance for the step (the wire as it is
  /// at t_k, or a quasi-static spring): each pantograph steps alone against it, and the catenary
  /// then steps under the contact forces.
  PerHead,
  /// The wire's answer couples every head (and every slack dropper): the catenary predicts its
  /// free motion, each pantograph its free motion and head compliance, and the contact forces at
  /// t_{k+1} are solved together.
  Joint,
};

/// A lumped pantograph's head over a step without contact force: free height and compliance.
struct HeadPrediction {
  double head_free_m = 0;     ///< head height at t_{k+1} with no contact force [m]
  double compliance_m_N = 0;  ///< head lowering per newton of contact force [m/N]
  /// A head of two strips: the other strip's contact (its index among the heads), and this strip's
  /// lowering per newton on that one [m/N]; -1 for a head of one strip.
  int partner = -1;
  double cross_compliance_m_N = 0;
  /// The share of the head's contact spring (contact.stiffness_N_m) at this contact: 1, or a half
  /// on each of two strips.
  double contact_spring_share = 1.0;
};

/// A chain's prediction as the contacts of its head's strips, appended to `heads`: one, or two
/// that answer each other's force.
void add_strip_heads(const ChainIntegrator::Prediction& p, int strips, std::vector<HeadPrediction>& heads);

/// The buffers the shared step keeps between steps (models derive their own scratch from it).
struct StepBuffers : StepScratch {
  const void* owner = nullptr;  ///< the Model these buffers were made for
  std::vector<double> forces;   ///< contact forces of the step, per pantograph (Joint: per strip of a lumped one) [N]
  std::vector<HeadPrediction> heads;
  std::vector<ChainIntegrator::Prediction> predictions;
};

/// What a catenary model supplies; every function takes the constant Model and a State.
class CatenaryModel {
 public:
  virtual ~CatenaryModel() = default;

  /// The run.model name ("stiffness", "string_modal", "fe"), for messages.
  virtual const char* name() const = 0;
  virtual Coupling coupling() const = 0;
  /// Number of catenary unknowns (modal coordinates or finite-element unknowns).
  virtual int dofs() const = 0;
  /// Contact wires a head can touch, one per tension section (State::contact_wire_force_N).
  virtual int contact_wires() const { return 1; }
  /// Stations of the wire field [m].
  virtual const std::vector<double>& field_x_m() const = 0;
  /// The model's own stability limit of an explicit step [s] (1e300 if none).
  virtual double explicit_step_limit_s(double /*contact_stiffness_N_m*/) const { return 1e300; }
  /// Stations, form-found heights and droppers of the line.
  virtual void line_facts(LineFacts& line) const = 0;
  /// What to do when a run of this model diverges.
  virtual std::string divergence_remedy(const Model& m) const = 0;

  /// A fresh scratch for this model (derived from StepBuffers).
  virtual std::unique_ptr<StepBuffers> make_scratch(const Model& m) const = 0;
  /// The state at t_0: catenary and pantographs at rest in static equilibrium (s.chains,
  /// s.contact_force_N and the catenary's fields are set).
  virtual void start(const Model& m, State& s) const = 0;

  /// The contact of lumped pantograph i over the step from t_k: at its position at t_k (`now`)
  /// and t_{k+1} (`next`). PerHead: the wire's height and compliance under the head; Joint: only
  /// the contact spring and the head force (the wire enters in solve_contacts).
  virtual void contacts(const Model& m, State& s, std::size_t i, ContactPoint& now, ContactPoint& next) const = 0;
  /// Joint: the catenary's free motion to t_{k+1} without contact forces.
  virtual void predict(const Model& m, State& s) const;
  /// Joint: the contact forces at t_{k+1} of the lumped pantographs' strips (scene order, a strip
  /// after strip, constant forces left out) from their heads' predictions, solved with the
  /// catenary and its slack droppers.
  virtual void solve_contacts(const Model& m, State& s, const std::vector<HeadPrediction>& heads,
                              std::vector<double>& forces) const;
  /// Finish the step to t_{k+1} under `forces`: PerHead, the contact forces of t_k per pantograph;
  /// Joint, those just solved per strip of a lumped pantograph. Sets s.contact_force_N to the
  /// pantographs' forces at t_{k+1}.
  virtual void commit(const Model& m, State& s, const std::vector<double>& forces) const = 0;

  /// Energy of the catenary's motion about static equilibrium (kinetic plus strain) [J].
  virtual double energy_J(const Model& m, const State& s) const = 0;

  // what the recorder samples, at the state's step
  /// Contact-wire uplift at pantograph i's contact point [m].
  virtual double wire_uplift_at_head_m(const Model& m, const State& s, std::size_t i) const = 0;
  /// The height the head's displacement is measured from (the wire's static height there) [m].
  virtual double head_reference_m(const Model&, const State&, std::size_t) const { return 0.0; }
  /// Contact-wire uplift at each steady arm of the evaluation window [m].
  virtual void support_uplift_m(const Model& m, const State& s, std::vector<double>& out) const = 0;
  /// The model reports a number of slack droppers at each sample.
  virtual bool records_slack() const { return false; }
  /// The wire field at every station of field_x_m() (time_s is set by the caller).
  virtual void field(const Model& m, const State& s, WireSnapshot& out) const = 0;
};

/// The model that scene.run.model names, built once (throws SceneError for what it cannot run).
/// The three models (one file each): `window_supports` are the stations of the steady arms in the
/// evaluation window, `dt` the time step.
/// The stiffness model's wire is level at its design height; `as_built` sets it off by the line's
/// as-built static deviation (height and slope per station of the statics' mesh; empty: none).
struct StaticDeviation {
  std::vector<double> height_m, slope;
  std::vector<double> design_height_m;  ///< the design's own part of height_m (its support heights; empty: 0)
};
std::shared_ptr<const CatenaryModel> make_stiffness_model(const std::shared_ptr<const StaticCatenary>& statics,
                                                          const std::vector<int>& window_supports,
                                                          StaticDeviation as_built = {});
/// The stiffness model on a line of several tension sections (docs/lines.md): each head on the
/// wires within its reach, the ones it lifts to under its static force sharing it.
std::shared_ptr<const CatenaryModel> make_stiffness_line_model(const SceneDesc& scene,
                                                               const std::shared_ptr<const StaticCatenary>& statics,
                                                               const std::vector<int>& window_supports);
std::shared_ptr<const CatenaryModel> make_string_modal_model(const SceneDesc& scene,
                                                             const std::shared_ptr<const StaticCatenary>& statics,
                                                             double dt, const std::vector<double>& window_x_m);
std::shared_ptr<const CatenaryModel> make_fe_model(const SceneDesc& scene, double dt,
                                                   const std::vector<int>& window_supports);

/// The model's scratch for this State, made on first use (or when the State comes from another Model).
template <typename Scratch>
Scratch& scratch_of(const CatenaryModel& cat, const Model& m, const State& s) {
  auto& slot = const_cast<ScratchSlot&>(s.scratch);  // a cache: never part of the value
  if (!slot.ptr || static_cast<StepBuffers*>(slot.ptr.get())->owner != &cat) {
    slot.ptr = cat.make_scratch(m);
    static_cast<StepBuffers*>(slot.ptr.get())->owner = &cat;
  }
  return static_cast<Scratch&>(*slot.ptr);
}

}  // namespace wirewave
