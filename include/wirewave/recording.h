#pragma once
// Recording: what a run produced, sampled at t_k = k * sample interval (never accumulated).
#include <vector>

namespace wirewave {

/// Samples of one pantograph, one entry per recorded instant.
struct PantographTrace {
  std::vector<double> position_m;           ///< head position along the line [m]
  std::vector<double> contact_force_N;      ///< raw contact force [N]
  std::vector<double> head_displacement_m;  ///< head height above the wire's static height [m]
  std::vector<double> wire_uplift_m;        ///< contact-wire uplift at the contact point [m]
};

/// The wires at one instant: uplift from static equilibrium at every station of `field_x_m`.
struct WireSnapshot {
  double time_s = 0.0;
  std::vector<double> contact_m;    ///< contact-wire uplift [m]
  std::vector<double> messenger_m;  ///< messenger uplift [m] (empty where the model has none)
  std::vector<double> stitch_m;     ///< stitch-wire uplift [m] (fe model on a stitched catenary)
  std::vector<double> dropper_force_N;  ///< force in each dropper, line order, 0 when slack [N]
                                        ///< (empty where the model has no dropper forces)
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

}  // namespace wirewave
