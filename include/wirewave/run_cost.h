#pragma once
// What a run will cost, estimated from the scene before anything is built: steps, unknowns,
// computing time, memory and output size; and the budget beyond which a run is refused before
// it starts (exit 2), unless the user lifts it (--no-budget).
#include <string>
#include <vector>

#include "wirewave/scene.h"

namespace wirewave {

/// The estimated cost of one run of a scene (doubles: an absurd scene must not overflow).
struct RunCost {
  double steps = 0;           ///< time steps from run.start_m to run.end_m
  double unknowns = 0;        ///< catenary unknowns (fe: mesh; string_modal: modes) + pantograph masses
  double samples = 0;         ///< recorded samples (one per sample interval <= 1 ms)
  double sample_s = 0;        ///< sample interval of the recording [s]
  double window_samples = 0;  ///< samples of the leading pantograph inside the evaluation window
  double cpu_s = 0;           ///< computing time on one core [s] (a slow machine's, see run_cost.cpp)
  double memory_bytes = 0;    ///< peak memory of the run [bytes]
  double output_bytes = 0;    ///< size of a simulate folder without frames.bin [bytes]
};

/// The limits a run must stay inside. Defaults: 1 h of computing, 8 GB of memory, 4 GB of output,
/// ten times the slowest shipped scene or study case or more (docs in README "Budget").
struct RunBudget {
  double cpu_s = 3600.0;
  double memory_bytes = 8e9;
  double output_bytes = 4e9;
  bool lifted = false;  ///< --no-budget: estimate, but refuse nothing for its cost
};

/// The estimate for `scene` (its values checked and defaults filled by load_scene).
RunCost estimate_run_cost(const SceneDesc& scene);

/// "1.2 h", "35 s", "2.4 GB": a cost for messages.
std::string cost_text(double value, bool bytes);

/// Refuse (SceneError, located at the key that sets the cost) a run that cannot be meaningful or
/// finish: fewer than two steps, an evaluation window with fewer samples than the low-pass filter
/// needs, more than 1e12 steps, or an estimate beyond `budget` (unless lifted). Appends to `problems`.
void check_run_cost(const SceneDesc& scene, const RunBudget& budget, std::vector<SceneProblem>& problems);

}  // namespace wirewave
