#pragma once
// Model: everything a run needs, built once from a SceneDesc and immutable afterwards.
#include <memory>
#include <vector>

#include "wirewave/integrator.h"
#include "wirewave/pantograph.h"
#include "wirewave/run_cost.h"
#include "wirewave/scene.h"
#include "wirewave/statics.h"
#include "wirewave/wave.h"

namespace wirewave {

class FeCatenary;
struct StringModal;

/// A built, checked run: pantograph matrices, static catenary, time stepping.
struct Model {
  SceneDesc scene;
  std::vector<PantographModel> pantographs;
  std::shared_ptr<const StaticCatenary> statics;  ///< factored once, shared by copies of the Model
  std::shared_ptr<const FeCatenary> fe;           ///< the finite-element catenary (run.model = "fe")
  std::shared_ptr<const StringModal> string;      ///< the paper's string model (run.model = "string_modal")
  WaveFacts waves;
  IntegratorKind integrator = IntegratorKind::CentralDifference;
  double time_step_s = 0.0;          ///< integration step [s]
  long steps = 0;                    ///< number of steps from start_m to end_m
  int record_every = 1;              ///< steps between recorded samples (sample interval <= 1 ms)
  double stability_limit_s = 0.0;    ///< central-difference limit 2/omega_max of the stiffest chain [s]
  std::vector<int> window_supports;  ///< support stations inside the evaluation window
  std::vector<std::string> warnings;  ///< what the user should know before trusting the run

  /// Sample interval of the recording [s].
  double sample_interval_s() const { return time_step_s * record_every; }
  /// Simulated duration [s].
  double duration_s() const { return static_cast<double>(steps) * time_step_s; }
  /// Number of unknowns: the static catenary's plus every pantograph's masses.
  int dofs() const;
};

/// Default time step of the stiffness model [s].
inline constexpr double kStiffnessDefaultStep_s = 2.0e-4;
/// Default time step of the string_modal model [s].
inline constexpr double kStringDefaultStep_s = 5.0e-4;
/// Default time step of the fe model [s].
inline constexpr double kFeDefaultStep_s = 5.0e-4;

/// Build and check a Model (throws SceneError for a run beyond `budget` or that cannot be
/// meaningful, checked before anything is built, and for a step that is unstable or too coarse).
Model build_model(const SceneDesc& scene, const RunBudget& budget = {});

/// Fewest time steps per period of a pantograph head on the contact spring (2 pi sqrt(m1 / k)):
/// below it the run is refused, below twice it there is a warning.
inline constexpr double kMinStepsPerContactPeriod = 10.0;

}  // namespace wirewave
