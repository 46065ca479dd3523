#pragma once
// The time loop: step the Model from start_m to end_m and record (step.h drives it one step at a time).
#include <functional>
#include <vector>

#include "wirewave/model.h"
#include "wirewave/recording.h"

namespace wirewave {

/// Called now and then with the share of the run done (0..1).
using ProgressFn = std::function<void(double)>;

/// Run the Model from initial_state() for model.steps() steps; throws RunError if the run
/// diverges. The wire field is kept at each of `field_steps` (step indices k, time k dt; any
/// order, those outside 0..steps ignored).
Recording simulate(const Model& model, const ProgressFn& progress = {}, const std::vector<long>& field_steps = {});

}  // namespace wirewave
