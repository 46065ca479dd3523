#pragma once
// Derived wave quantities of a catenary (reference/data.md section 4).
#include "wirewave/scene.h"

namespace wirewave {

/// Wave relations of the contact wire against the messenger at the run's speed.
struct WaveFacts {
  double contact_wave_speed_m_s = 0.0;     ///< c = sqrt(T/m) of the contact wire [m/s]
  double messenger_wave_speed_m_s = 0.0;   ///< 0 for single_wire [m/s]
  double stitch_wave_speed_m_s = 0.0;      ///< 0 unless stitched [m/s]
  double speed_ratio = 0.0;                ///< beta = v / c
  double doppler_factor = 0.0;             ///< alpha = (c - v) / (c + v)
  double reflection_coefficient = 0.0;     ///< r = Z_m / (Z_c + Z_m), Z = sqrt(T m) (0 for single_wire)
  double amplification_coefficient = 0.0;  ///< gamma = r / alpha
};

/// Wave speed of a wire, sqrt(T/m) [m/s].
double wave_speed_m_s(const WireDesc& wire);

/// The fe model's moving window's reach ahead of the heads [m]: (c - v) x run.moving_window_s, c
/// the fastest wave speed of any wire of any tension section (the waves that run ahead of a head
/// and those an end would send back to it both move at c - v against it); 0 without a window.
/// Behind the heads it reaches kMovingWindowBehindShare of that.
double moving_window_reach_m(const SceneDesc& scene);
inline constexpr double kMovingWindowBehindShare = 0.75;

/// The wave relations of a scene at its run speed.
WaveFacts wave_facts(const SceneDesc& scene);

}  // namespace wirewave

namespace wirewave {

/// The paper's dropper-reflected waves under two pantographs (eq. (8)-(12)), in our reading
/// (reference/data.md section 4, docs/paper-model.md): a = Doppler factor, r = dropper reflection
/// coefficient, c_q / c_h = shares of the span's droppers ahead of / behind the pantograph, F' =
/// the other pantograph's force as it arrives, a F_other (0 < F' < F).
struct ReflectedWaves {
  double a = 0, r = 0;       ///< Doppler factor, reflection coefficient
  double c_q = 0, c_h = 0;   ///< dropper weights ahead / behind
  double F_N = 0, Fp_N = 0;  ///< this pantograph's force F, the other's arriving force F'
  double F_rq_N = 0;         ///< eq. (8): counterforce on the leading pantograph
  double F_rh_N = 0;         ///< eq. (9): counterforce on the trailing pantograph
  double difference_N = 0;   ///< eq. (10): F_rh - F_rq
};

/// Paper eq. (8): F_rq = r (c_q/a^2 + c_h a^2) F + r (c_q/a^2 + c_h a^2/|r|) F'.
double counterforce_leading_N(double F, double Fp, double r, double a, double c_q, double c_h);
/// Paper eq. (9): F_rh = r (c_q/a^2 + c_h a^2) F + r (c_q/(a^2 |r|) + c_h a^2) F'.
double counterforce_trailing_N(double F, double Fp, double r, double a, double c_q, double c_h);
/// Paper eq. (10): F_rh - F_rq = (c_q/a^2 - c_h a^2)(1 - |r|) F' (for r > 0).
double counterforce_difference_N(double Fp, double r, double a, double c_q, double c_h);

/// Shares of a span's droppers ahead of (c_q) and behind (c_h) a position x.
void dropper_weights(const SceneDesc& scene, double x_m, double* c_q, double* c_h);

/// Eq. (8)-(10) for a pantograph at x with force F and the other's force F_other.
ReflectedWaves reflected_waves(const SceneDesc& scene, double x_m, double F_N, double F_other_N);

/// Paper eq. (7) (and (11)-(12) with F_r): modal amplitude
/// A_k = 4 (F + F_r) L^2 / m / ((k pi)^3 l_F (S/m - V^2)); the uplift of eq. (6) is
/// sum_k A_k sin(k pi l_F / 2L) (sin(k pi V t / L) - V/c sin(c k pi t / L)) sin(k pi x / L).
double paper_modal_amplitude(int k, double F_N, double Fr_N, double L_m, double lF_m, double S_N, double m_kg_m,
                             double V_m_s);

}  // namespace wirewave
