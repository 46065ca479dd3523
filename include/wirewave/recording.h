#pragma once
// Recording: what a run produced, sampled at t_k = k * sample interval (never accumulated).
#include <array>
#include <utility>
#include <vector>

#include "wirewave/model.h"
#include "wirewave/state.h"

namespace wirewave {

/// Samples of one pantograph, one entry per recorded instant.
struct PantographTrace {
  std::vector<double> position_m;           ///< head position along the line [m]
  std::vector<double> contact_force_N;      ///< raw contact force [N]
  std::vector<double> head_displacement_m;  ///< head height above the wire's static height [m]
  std::vector<double> wire_uplift_m;        ///< contact-wire uplift at the contact point [m]
  /// A head of two strips: each strip's share of contact_force_N [N] (empty otherwise).
  std::array<std::vector<double>, 2> strip_contact_force_N;
  /// A line of several tension sections (fe, stiffness): each section's contact wire's share of
  /// contact_force_N, one list per section [N] (empty otherwise).
  std::vector<std::vector<double>> section_contact_force_N;
};

/// A whole run.
struct Recording {
  std::vector<double> time_s;                         ///< sample times, k * sample interval [s]
  std::vector<PantographTrace> pantographs;           ///< scene order
  std::vector<double> support_x_m;                    ///< steady arms inside the evaluation window [m]
  std::vector<std::vector<double>> support_uplift_m;  ///< [support][sample] contact-wire uplift [m]
  std::vector<int> slack_droppers;                    ///< fe: number of slack droppers at each sample
  double min_dropper_force_N = 0.0;                   ///< fe: least dropper force over the run (never < 0) [N]
  std::vector<double> field_x_m;                      ///< stations of the wire snapshots [m]
  std::vector<WireSnapshot> fields;                   ///< at the steps the run was asked for
  long steps = 0;                                     ///< integration steps taken
  double wall_time_s = 0.0;                           ///< time spent stepping [s]
};

/// Samples a run into a Recording: every record_every steps (t_k = k dt), and the wire field at
/// each of the requested steps. Call record() at t_0 and after every step.
class Recorder {
 public:
  /// `field_steps`: steps at which to keep the wire field (any order; duplicates and steps beyond
  /// the run are ignored).
  Recorder(const Model& model, std::vector<long> field_steps);
  /// Take what is due at the state's step (a sample, a wire field, or nothing).
  void record(const State& state);
  /// The recording so far, with the run's least dropper force and step count taken from `state`.
  Recording finish(const State& state);

 private:
  const Model& m_;
  std::vector<long> field_steps_;
  std::size_t next_field_ = 0;
  Recording rec_;
  std::vector<double> supports_;  // buffer
};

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

/// The step at or just before time t, and the weight (0..1) of the next one.
std::pair<long, double> step_at_time(const Model& model, double t_s);

/// Number of frames of a run at `fps`: t_k = k / fps for every t_k within the run.
long frame_count(const Model& model, double fps);

/// The steps whose wire field the frames need: the two around every frame time.
std::vector<long> frame_field_steps(const Model& model, double fps);

/// Whether the run kept the wire field at every step frame_field_steps(model, fps) names.
bool has_frame_fields(const Model& model, const Recording& rec, double fps);

/// The steps whose wire field a run keeps (the one rule for simulate, report and their
/// read-back): the report's instants (wire_shape_positions), and with `frames` the two steps
/// around every frame at the scene's render.fps; sorted, unique.
std::vector<long> kept_field_steps(const Model& model, bool frames);

}  // namespace wirewave
