#pragma once
// The time loop: step the Model from start_m to end_m and record.
#include <functional>
#include <vector>

#include "wirewave/model.h"
#include "wirewave/recording.h"

namespace wirewave {

/// Called now and then with the share of the run done (0..1).
using ProgressFn = std::function<void(double)>;

/// Run the Model's catenary model; throws RunError if the run diverges. The wire field is kept
/// at each of `field_steps` (step indices k, time k dt; sorted, within 0..steps).
Recording simulate(const Model& model, const ProgressFn& progress = {}, const std::vector<long>& field_steps = {});

/// Leading-pantograph positions at which reports show the contact wire's shape: the evaluation
/// window's start, thirds and end [m].
std::vector<double> wire_shape_positions(const Model& model);

/// The recorded wire snapshot at step k, or nullptr if the run did not keep one.
const WireSnapshot* snapshot_at_step(const Model& model, const Recording& rec, long step);

/// The recorded wire snapshots at these steps (those the run kept), in step order.
std::vector<const WireSnapshot*> snapshots_at_steps(const Model& model, const Recording& rec,
                                                    const std::vector<long>& steps);

/// Steps at which the leading pantograph is nearest to each of `positions_m`.
std::vector<long> steps_at_positions(const Model& model, const std::vector<double>& positions_m);

}  // namespace wirewave
