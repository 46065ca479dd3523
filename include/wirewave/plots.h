#pragma once
// The standard figures of a run, built from its recording (plots never touch solver state).
#include <vector>

#include "wirewave/figure.h"
#include "wirewave/metrics.h"

namespace wirewave {

/// The paper's figures (head displacement and contact force against position, per pantograph;
/// the contact-wire uplift under the passing pantograph) and the engineering ones (raw and
/// filtered force with the window marked, histogram with Fm and Fm +/- 3 sd of `metrics`,
/// spectrum, support uplift, the wire's shape at the recorded instants, the EN 50318 range
/// chart for a validation case, the static elasticity along the window).
std::vector<NamedFigure> standard_figures(const Model& model, const Recording& rec,
                                          const std::vector<std::vector<double>>& filtered, const Metrics& metrics);

/// Leading-pantograph positions at which the wire-shape figure shows the contact wire: the
/// evaluation window's start, thirds and end [m].
std::vector<double> wire_shape_positions(const Model& model);

/// One-sided amplitude spectrum of a real signal: |X_k| scaled so that a sine of amplitude A
/// shows A at its bin (Eigen's FFT; the signal is used as given, no window).
std::vector<double> amplitude_spectrum(const std::vector<double>& signal);

}  // namespace wirewave
