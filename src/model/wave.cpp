// Wave relations of the catenary: speeds, Doppler factor, dropper reflection, amplification.
#include "wirewave/wave.h"

#include <algorithm>
#include <cmath>

namespace wirewave {

double wave_speed_m_s(const WireDesc& w) {
  return w.mass_per_length_kg_m > 0 ? std::sqrt(w.tension_N / w.mass_per_length_kg_m) : 0.0;
}

double moving_window_reach_m(const SceneDesc& s) {
  if (s.run.moving_window_s <= 0) return 0.0;
  double c = 0;
  for (const TensionSection& t : s.catenary.tension_sections()) {
    const CatenaryDesc own = s.catenary.section_catenary(t);
    c = std::max(c, wave_speed_m_s(own.contact_wire));
    if (own.kind != CatenaryKind::SingleWire) c = std::max(c, wave_speed_m_s(own.messenger_wire));
    if (own.kind == CatenaryKind::Stitched) c = std::max(c, wave_speed_m_s(own.stitch_wire));
  }
  return std::max(0.0, c - s.run.speed_m_s()) * s.run.moving_window_s;
}

WaveFacts wave_facts(const SceneDesc& s) {
  WaveFacts f;
  const auto& c = s.catenary;
  const double v = s.run.speed_m_s();
  f.contact_wave_speed_m_s = wave_speed_m_s(c.contact_wire);
  if (c.kind != CatenaryKind::SingleWire) f.messenger_wave_speed_m_s = wave_speed_m_s(c.messenger_wire);
  if (c.kind == CatenaryKind::Stitched) f.stitch_wave_speed_m_s = wave_speed_m_s(c.stitch_wire);
  const double cw = f.contact_wave_speed_m_s;
  f.speed_ratio = v / cw;
  f.doppler_factor = (cw - v) / (cw + v);
  // wave impedances Z = sqrt(T m); docs/sources.md section 4: r = Z_m / (Z_c + Z_m)
  if (c.kind != CatenaryKind::SingleWire) {
    const double zc = std::sqrt(c.contact_wire.tension_N * c.contact_wire.mass_per_length_kg_m);
    const double zm = std::sqrt(c.messenger_wire.tension_N * c.messenger_wire.mass_per_length_kg_m);
    f.reflection_coefficient = zm / (zc + zm);
  }
  f.amplification_coefficient = f.doppler_factor > 0 ? f.reflection_coefficient / f.doppler_factor : 0.0;
  return f;
}

}  // namespace wirewave

namespace wirewave {

double counterforce_leading_N(double F, double Fp, double r, double a, double cq, double ch) {
  // paper eq. (8)
  return r * (cq / (a * a) + ch * a * a) * F + r * (cq / (a * a) + ch * a * a / std::abs(r)) * Fp;
}

double counterforce_trailing_N(double F, double Fp, double r, double a, double cq, double ch) {
  // paper eq. (9)
  return r * (cq / (a * a) + ch * a * a) * F + r * (cq / (a * a) / std::abs(r) + ch * a * a) * Fp;
}

double counterforce_difference_N(double Fp, double r, double a, double cq, double ch) {
  // paper eq. (10)
  return (cq / (a * a) - ch * a * a) * (1 - std::abs(r)) * Fp;
}

void dropper_weights(const SceneDesc& s, double x, double* cq, double* ch) {
  const auto& p = s.catenary.droppers.positions_m;
  if (p.empty()) {
    *cq = *ch = 0.5;
    return;
  }
  // the droppers of x's span ahead of it (its layout stretched to the span)
  const CatenaryDesc::SpanAt span = s.catenary.span_at(x);
  const double local = s.catenary.uniform_spans() ? std::fmod(x, s.catenary.span_length_m) : x - span.start_m;
  double ahead = 0;
  for (std::size_t d = 0; d < p.size(); ++d) ahead += s.catenary.dropper_position_m(span.index, d) > local ? 1 : 0;
  *cq = ahead / static_cast<double>(p.size());
  *ch = 1 - *cq;
}

ReflectedWaves reflected_waves(const SceneDesc& s, double x, double F, double F_other) {
  ReflectedWaves w;
  const WaveFacts f = wave_facts(s);
  w.a = f.doppler_factor;
  w.r = f.reflection_coefficient;
  dropper_weights(s, x, &w.c_q, &w.c_h);
  w.F_N = F;
  w.Fp_N = w.a * F_other;  // our reading: the other's force as it arrives, 0 < F' < F
  w.F_rq_N = counterforce_leading_N(w.F_N, w.Fp_N, w.r, w.a, w.c_q, w.c_h);
  w.F_rh_N = counterforce_trailing_N(w.F_N, w.Fp_N, w.r, w.a, w.c_q, w.c_h);
  w.difference_N = counterforce_difference_N(w.Fp_N, w.r, w.a, w.c_q, w.c_h);
  return w;
}

double paper_modal_amplitude(int k, double F, double Fr, double L, double lF, double S, double m, double V) {
  // paper eq. (7), (11), (12)
  const double kp = k * M_PI;
  return 4 * (F + Fr) * L * L / m / (kp * kp * kp * lF * (S / m - V * V));
}

}  // namespace wirewave
