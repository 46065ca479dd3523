#pragma once
// The paper's wave model (sections 2.2 and 3): the contact wire between its anchors A and B is a
// taut string (tension S, mass m per length) solved by modal superposition, eq. (5)-(7). The
// droppers hold it to the messenger, itself a taut string solved by modes between the same
// anchors (a stitch wire enters as its static compliance in series with its droppers), so waves
// cross from wire to wire at every dropper, as the paper's reflected-wave view has it.
// See docs/paper-model.md.
#include <vector>

#include "wirewave/scene.h"

namespace wirewave {

/// One taut string between the anchors, in modes.
struct ModalString {
  double length_m = 0.0;              ///< L_F: anchor A (x = 0) to anchor B
  double tension_N = 0.0;             ///< S_j
  double mass_per_length_kg_m = 0.0;  ///< m_j
  int modes = 0;                      ///< number of sine modes
  double modal_mass_kg = 0.0;         ///< m L / 2, the same for every mode
  std::vector<double> omega_rad_s;    ///< natural circular frequency of mode k at index k-1
  std::vector<double> damping_1_s;    ///< per mode: c_k / m_k = alpha + beta omega_k^2

  /// Static compliance of the modes left out (k > modes) at x for a point load [m/N]: the
  /// truncated modes answer quasi-statically (the static correction of modal truncation).
  double residual_m_N(double x_m) const;
};

/// One dropper of the string model: a spring from the contact wire up to the messenger.
struct StringDropper {
  double x_m = 0.0;               ///< position along the line [m]
  double stiffness_N_m = 0.0;     ///< effective spring in tension: dropper, stitch wire and the
                                  ///< left-out modes of both strings in series [N/m]
  double static_tension_N = 0.0;  ///< from form-finding [N]
};

/// Everything the string model needs, built once.
struct StringModal {
  ModalString contact;         ///< the contact wire
  ModalString messenger;       ///< the messenger (modes = 0 for a single wire)
  double clamp_width_m = 0.0;  ///< l_T: each dropper force spread over this length
  std::vector<StringDropper> droppers;
  /// The l_T spreading factor of a dropper force per mode: the same for both strings, which share
  /// the anchors and the number of modes.
  std::vector<double> dropper_spread;
  /// Point springs to ground: steady arms on the contact wire, supports on the messenger.
  struct Spring {
    double x_m = 0.0, stiffness_N_m = 0.0;
  };
  std::vector<Spring> steady_arms, messenger_supports;
  /// Residual compliance under a pantograph, tabulated along the line every `residual_step_m`.
  std::vector<double> contact_residual_m_N;
  double residual_step_m = 0.25;

  /// Residual compliance of the contact wire under a pantograph at x, interpolated [m/N].
  double contact_residual_at(double x_m) const;
};

/// Build the string model of a scene (simple or stitched catenary, or a single wire).
StringModal build_string_modal(const SceneDesc& scene);

/// Mode shapes sin(k pi x / L), k = 1..n, at x (out[k-1]).
void string_mode_sines(double x_m, double length_m, int n, double* out);

/// The spreading factor of a load of width `width` per mode, k = 1..n: sin(k pi w / 2L) /
/// (k pi w / 2L) (the paper's eq. (6) factor with its 1/l_F of eq. (7)); 1 for a point load.
std::vector<double> string_mode_spread(double length_m, int n, double width_m);

}  // namespace wirewave
