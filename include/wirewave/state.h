#pragma once
// State: everything that changes during a run, as a plain value. The Model is constant; step()
// takes `const Model&` and changes only a State&. Copy a State to checkpoint a run: stepping the
// copy gives the same results, bit for bit, as stepping the original.
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "wirewave/integrator.h"

namespace wirewave {

/// A vector of up to four entries on the catenary's unknowns: a contact's shape functions, or a
/// dropper's (upper end - contact wire) difference.
struct SparseVector {
  int n = 0;
  std::array<int, 4> dof{};
  std::array<double, 4> w{};
  /// sum_k w_k u[dof_k]
  double dot(const std::vector<double>& u) const {
    double s = 0;
    for (int k = 0; k < n; ++k) s += w[k] * u[dof[k]];
    return s;
  }
  /// r[dof_k] += w_k amplitude
  void add_to(std::vector<double>& r, double amplitude) const {
    for (int k = 0; k < n; ++k) r[dof[k]] += w[k] * amplitude;
  }
};

/// Forces on the catenary as (where, amplitude [N]) pairs.
using SparseForces = std::vector<std::pair<SparseVector, double>>;

/// The wires at one instant: uplift from static equilibrium at every station of `field_x_m`.
struct WireSnapshot {
  double time_s = 0.0;
  std::vector<double> contact_m;        ///< contact-wire uplift [m]
  std::vector<double> messenger_m;      ///< messenger uplift [m] (empty where the model has none)
  std::vector<double> stitch_m;         ///< stitch-wire uplift [m] (fe model on a stitched catenary)
  std::vector<double> dropper_force_N;  ///< force in each dropper, line order, 0 when slack [N]
                                        ///< (empty where the model has no dropper forces)
  /// fe on a line with overlaps: the other section's contact wire and messenger where two run
  /// side by side (0 where there is none; LineFacts::second_contact_height_m says where) [m]
  std::vector<double> second_contact_m, second_messenger_m;
};

/// What a catenary model keeps between steps only to save work (factor columns, mode shapes at
/// the heads). It is not part of a State's value: results never depend on it, and a copied State
/// starts with an empty one.
struct StepScratch {
  virtual ~StepScratch() = default;
};

/// Holds a StepScratch; copying gives an empty holder.
class ScratchSlot {
 public:
  ScratchSlot() = default;
  ScratchSlot(const ScratchSlot&) {}
  ScratchSlot& operator=(const ScratchSlot&) {
    ptr.reset();
    return *this;
  }
  ScratchSlot(ScratchSlot&&) noexcept = default;
  ScratchSlot& operator=(ScratchSlot&&) noexcept = default;
  std::unique_ptr<StepScratch> ptr;
};

/// The changing part of a run at t_k = k dt. Vectors whose model does not use them stay empty.
/// Between steps a caller reads any field and sets external_force_N; the other fields are the
/// run's own (to go back, assign a whole copied State: that also resets the scratch). A State is
/// stepped by one thread at a time.
struct State {
  long step = 0;        ///< k
  double time_s = 0.0;  ///< t_k = k dt (computed from k, never accumulated) [s]

  // the pantographs, scene order
  std::vector<ChainState> chains;       ///< per pantograph; empty vectors for a constant force
  std::vector<double> contact_force_N;  ///< per pantograph, at t_k [N] (a constant force: its value)
  /// A line of several tension sections (fe, stiffness): each section's contact wire's share of each
  /// pantograph's force, pantograph i's on section k at i * sections + k [N]; else empty.
  std::vector<double> contact_wire_force_N;
  /// Per pantograph, per mass (head first): a force a caller adds for the next step [N, upward],
  /// entering the chain's equations as its static and aerodynamic loads do (the central
  /// difference takes the loads at t_k, Newmark at t_{k+1}: a force changed between steps acts
  /// half a step later in Newmark). Empty (the default) means none. Kept until changed.
  std::vector<std::vector<double>> external_force_N;

  // the catenary (shapes per model: see each field)
  /// fe: displacement unknowns from static equilibrium, station * B + local [m, rad];
  /// string_modal: modal coordinates q_k, contact wire then messenger [m]; stiffness: empty.
  std::vector<double> wire;
  /// fe: velocity of `wire` [m/s, rad/s]; string_modal: q_{k-1} [m].
  std::vector<double> wire_rate;
  /// fe: K_hat u_k, the effective stiffness times `wire`, carried into the next step [N].
  std::vector<double> wire_effective_load;
  /// fe: forces on the catenary at t_k (loads, contacts, slack droppers).
  SparseForces wire_forces;
  /// fe: per lumped pantograph (scene order, constant forces left out), head in contact.
  std::vector<bool> contact_active;
  /// Per dropper (line order), slack at t_k (fe, string_modal).
  std::vector<bool> dropper_slack;
  /// string_modal: per dropper, the tension change of the last step [N].
  std::vector<double> dropper_force_change_N;
  /// Least dropper force so far (never < 0) [N]; 0 where the model has no dropper forces.
  double min_dropper_force_N = 0.0;

  ScratchSlot scratch;  ///< work saved between steps (not part of the value)
};

}  // namespace wirewave
