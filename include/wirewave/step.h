#pragma once
// Stepping a run: one State from initial_state(), advanced by step() one time step at a time.
// simulate() is this loop with a recorder; a caller can drive it alone (a controller, a
// hardware-in-the-loop rig, a checkpoint), read the contact forces and the wire between steps,
// and set State::external_force_N to push on a pantograph's masses.
#include <vector>

#include "wirewave/model.h"
#include "wirewave/recording.h"
#include "wirewave/state.h"

namespace wirewave {

/// The state at t_0: the catenary and every pantograph at rest in static equilibrium.
State initial_state(const Model& model);

/// Advance `state` from t_k to t_{k+1}, the same fixed sequence for every catenary model:
///  1. predict: the catenary's free motion (models that solve the contacts jointly);
///  2. pantographs: each chain's free motion, or (wire known under each head) its whole step;
///  3. solve: the contact forces at t_{k+1}, jointly with the catenary where it couples the heads;
///  4. commit: the chains, then the catenary; the contact forces of t_{k+1};
///  5. check: not a number, or the motion's energy beyond divergence_energy_J(): RunError;
///  6. k + 1, t = (k + 1) dt.
/// Throws std::invalid_argument if State::external_force_N does not fit the pantographs. After a
/// RunError the State is unspecified (the run diverged: start again from a copy).
void step(const Model& model, State& state);

/// The energy of the motion: every chain's kinetic and strain energy (with the potential of its
/// static force) plus the catenary's about static equilibrium [J].
double energy_J(const Model& model, const State& state);

/// The bound beyond which a run has diverged [J]: every chain's static strain energy plus 100
/// times the work its static, aerodynamic and external forces do over one metre (no contact line
/// moves a metre: uplift stays below 0.3 m), at least 100 J.
double divergence_energy_J(const Model& model, const State& state);

/// The wire field now, at the catenary model's stations (Recording::field_x_m).
WireSnapshot wire_field(const Model& model, const State& state);

/// Contact-wire uplift at pantograph i's contact point now [m].
double wire_uplift_at_head_m(const Model& model, const State& state, std::size_t i);

}  // namespace wirewave
