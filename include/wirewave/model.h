#pragma once
// Model: everything a run needs, built once from a SceneDesc by build_model() and constant
// afterwards (it has no setters; copies share the factored parts). What changes lives in State.
// Threads: the fe and stiffness models may step several States at once on one Model; the
// string_modal model's point sums reuse work space inside it, so step one State at a time there.
#include <memory>
#include <string>
#include <vector>

#include "wirewave/integrator.h"
#include "wirewave/pantograph.h"
#include "wirewave/run_cost.h"
#include "wirewave/scene.h"
#include "wirewave/statics.h"
#include "wirewave/wave.h"

namespace wirewave {

class CatenaryModel;

/// Facts of the line as the model built it, for outputs, drawings and reports.
struct LineFacts {
  /// Stations of the wire field and of the support indices below [m].
  std::vector<double> station_x_m;
  /// Static contact-wire height at each station, as built [m]: fe's form-found line; stiffness's
  /// level design line set off by the as-built deviations, when the scene has them (on a line of
  /// several tension sections its running wire's design line, the overlaps' rise in it); else empty.
  std::vector<double> contact_height_m;
  /// The same for the line as designed [m] (empty when contact_height_m is).
  std::vector<double> design_contact_height_m;
  /// Whether the line has both static profiles, station by station.
  bool has_static_profiles() const {
    return !contact_height_m.empty() && contact_height_m.size() == design_contact_height_m.size() &&
           contact_height_m.size() == station_x_m.size();
  }
  /// One dropper in line order.
  struct Dropper {
    int span = 0;                   ///< span index, 0-based
    double position_m = 0.0;        ///< from the span's first support [m]
    double length_m = 0.0;          ///< length in static equilibrium, as built [m] (0 if not form-found)
    double design_length_m = 0.0;   ///< length in the design's static equilibrium [m]
    double length_error_m = 0.0;    ///< installed length error (positive: longer) [m]
    double static_tension_N = 0.0;  ///< tension in static equilibrium [N]
    bool on_stitch_wire = false;    ///< hangs from the stitch wire, not the messenger (fe)
    int section = 0;                ///< its tension section (fe on a line with overlaps), 0-based
  };
  /// A line with overlaps (fe, stiffness): the static height of the other section's contact wire at each
  /// station where two run side by side (NaN where there is one) [m]; else empty.
  std::vector<double> second_contact_height_m;
  /// Droppers whose forces the model computes (fe, string_modal); empty for stiffness.
  std::vector<Dropper> droppers;
  /// Dropper lengths come from form-finding (fe): droppers.csv is written.
  bool form_found = false;
  /// What the catenary's unknowns are ("finite-element unknowns", "string modes", ...).
  std::string unknowns;
};

/// A built, checked run: pantograph matrices, the catenary model, time stepping.
class Model {
 public:
  /// The scene it was built from.
  const SceneDesc& scene() const { return scene_; }
  /// Pantograph matrices, scene order.
  const std::vector<PantographModel>& pantographs() const { return pantographs_; }
  /// The chain integrator of pantograph i (null for a constant force).
  const ChainIntegrator* chain(std::size_t i) const { return chains_[i].get(); }
  /// The linear static catenary (elasticity, influence lines), shared by every model.
  const StaticCatenary& statics() const { return *statics_; }
  /// The catenary model that run.model names (wirewave/catenary_model.h).
  const CatenaryModel& catenary() const { return *catenary_; }
  /// Wave facts of the contact wire (paper eq. (8)-(12)).
  const WaveFacts& waves() const { return waves_; }
  /// Facts of the line (stations, form-found heights, droppers).
  const LineFacts& line() const { return line_; }
  IntegratorKind integrator() const { return integrator_; }
  /// Integration step [s].
  double time_step_s() const { return time_step_s_; }
  /// Number of steps from start_m to end_m.
  long steps() const { return steps_; }
  /// Steps between recorded samples (sample interval <= 1 ms).
  int record_every() const { return record_every_; }
  /// Central-difference limit 2/omega_max of the stiffest chain [s].
  double stability_limit_s() const { return stability_limit_s_; }
  /// Support stations inside the evaluation window.
  const std::vector<int>& window_supports() const { return window_supports_; }
  /// What the user should know before trusting the run.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Sample interval of the recording [s].
  double sample_interval_s() const { return time_step_s_ * record_every_; }
  /// Simulated duration [s].
  double duration_s() const { return static_cast<double>(steps_) * time_step_s_; }
  /// Number of unknowns: the catenary model's plus every pantograph's masses.
  int dofs() const;
  /// Position of pantograph i at step k: start - offset + (v dt) k [m] (never accumulated).
  double position_at_step_m(std::size_t i, long k) const {
    return scene_.run.start_m - pantographs_[i].offset_m + scene_.run.speed_m_s() * time_step_s_ * k;
  }
  /// Position of pantograph i at time t: start - offset + v t [m].
  double position_at_time_m(std::size_t i, double t_s) const {
    return scene_.run.start_m - pantographs_[i].offset_m + scene_.run.speed_m_s() * t_s;
  }

 private:
  friend Model build_model(const SceneDesc& scene, const RunBudget& budget);
  Model() = default;
  SceneDesc scene_;
  std::vector<PantographModel> pantographs_;
  std::vector<std::shared_ptr<const ChainIntegrator>> chains_;
  std::shared_ptr<const StaticCatenary> statics_;  // factored once, shared by copies of the Model
  std::shared_ptr<const CatenaryModel> catenary_;
  WaveFacts waves_;
  LineFacts line_;
  IntegratorKind integrator_ = IntegratorKind::CentralDifference;
  double time_step_s_ = 0.0;
  long steps_ = 0;
  int record_every_ = 1;
  double stability_limit_s_ = 0.0;
  std::vector<int> window_supports_;
  std::vector<std::string> warnings_;
};

/// Default time step of the stiffness model [s].
inline constexpr double kStiffnessDefaultStep_s = 2.0e-4;
/// Default time step of the string_modal model [s].
inline constexpr double kStringDefaultStep_s = 5.0e-4;
/// Default time step of the fe model [s].
inline constexpr double kFeDefaultStep_s = 5.0e-4;

/// The time step a model takes when run.time_step_s is not given [s].
inline double default_time_step_s(ModelKind model) {
  switch (model) {
    case ModelKind::Fe:
      return kFeDefaultStep_s;
    case ModelKind::StringModal:
      return kStringDefaultStep_s;
    case ModelKind::Stiffness:
      break;
  }
  return kStiffnessDefaultStep_s;
}

/// Build and check a Model (throws SceneError for a run beyond `budget` or that cannot be
/// meaningful, checked before anything is built, and for a step that is unstable or too coarse).
Model build_model(const SceneDesc& scene, const RunBudget& budget = {});

/// Fewest time steps per period of a pantograph head on the contact spring (2 pi sqrt(m1 / k)):
/// below it the run is refused, below twice it there is a warning.
inline constexpr double kMinStepsPerContactPeriod = 10.0;

/// The coarsest time step the fe model's convergence study found converged (docs/validation.md:
/// halving 0.5 ms moves no EN 50318 statistic by 1 %, while 1 ms moves the 300 km/h actual
/// minimum by 1.7 %); a coarser step gets a warning, not a refusal.
inline constexpr double kFeConvergedStepS = 5e-4;

}  // namespace wirewave
