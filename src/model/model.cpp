// Building the Model: pantographs, static catenary, integrator, step and sampling, with checks
// that need more than the scene (stability of the explicit step, low-pass below Nyquist).
#include "wirewave/model.h"

#include <cmath>
#include <sstream>

#include "../scene/validate.h"
#include "fe_catenary.h"
#include "string_modal.h"

namespace wirewave {

int Model::dofs() const {
  int n = fe ? fe->dofs() : string ? string->contact.modes + string->messenger.modes : statics ? statics->dofs() : 0;
  for (const auto& p : pantographs) n += p.n_masses;
  return n;
}

Model build_model(const SceneDesc& scene, const RunBudget& budget) {
  // what the run will cost, before any mesh, factorisation or mode is built
  {
    std::vector<SceneProblem> cost;
    check_run_cost(scene, budget, cost);
    if (!cost.empty()) throw SceneError(cost);
  }
  Model m;
  m.scene = scene;
  for (const auto& p : scene.pantographs) m.pantographs.push_back(build_pantograph(p));
  m.statics = std::make_shared<const StaticCatenary>(scene);
  m.waves = wave_facts(scene);
  const bool fe = scene.run.model == "fe";
  const bool string = scene.run.model == "string_modal";
  if (fe) m.fe = std::make_shared<const FeCatenary>(scene);
  if (string) m.string = std::make_shared<const StringModal>(build_string_modal(scene));
  m.integrator = !scene.run.integrator.empty() ? integrator_from_name(scene.run.integrator)
                 : fe                          ? IntegratorKind::Newmark
                                               : IntegratorKind::CentralDifference;
  m.time_step_s = scene.run.time_step_s > 0 ? scene.run.time_step_s
                  : fe                      ? kFeDefaultStep_s
                  : string                  ? kStringDefaultStep_s
                                            : kStiffnessDefaultStep_s;

  // stiffest head spring any pantograph can meet: the contact spring alone (e -> 0 at anchors)
  m.stability_limit_s = 1e300;
  for (const auto& p : m.pantographs)
    if (!p.constant_force)
      m.stability_limit_s = std::min(m.stability_limit_s, central_difference_limit_s(p, scene.contact_stiffness_N_m));
  std::vector<SceneProblem> problems;
  if (string && m.integrator != IntegratorKind::CentralDifference)
    problems.push_back(
        {location_of(scene, "run.integrator"), "run.integrator",
         "the string_modal model follows the paper: it runs with \"central_difference\" (eq. (13)) only"});
  if (fe && m.integrator != IntegratorKind::Newmark)
    problems.push_back({location_of(scene, "run.integrator"), "run.integrator",
                        "the fe model is implicit: it runs with \"newmark\" (average acceleration) only"});
  auto fmt = [](double x) {
    std::ostringstream o;
    o.precision(4);
    o << x;
    return o.str();
  };
  // the string's own limit: its highest mode, stiffened by a dropper or the contact spring
  if (string) {
    const auto& sm = *m.string;
    double k_point = scene.contact_stiffness_N_m;
    for (const auto& d : sm.droppers) k_point = std::max(k_point, d.stiffness_N_m);
    for (const auto& sp : sm.messenger_supports) k_point = std::max(k_point, sp.stiffness_N_m);
    const double w_top =
        std::max(sm.contact.omega_rad_s.back(), sm.messenger.modes ? sm.messenger.omega_rad_s.back() : 0.0);
    const double light = std::min(sm.contact.modal_mass_kg, sm.messenger.modes ? sm.messenger.modal_mass_kg : 1e300);
    const double w_max = std::sqrt(w_top * w_top + k_point * sm.contact.modes / 2.0 / light);
    m.stability_limit_s = std::min(m.stability_limit_s, 2.0 / w_max);
  }
  if (!fe && m.integrator == IntegratorKind::CentralDifference && m.time_step_s >= m.stability_limit_s)
    problems.push_back({location_of(scene, "run.time_step_s"), "run.time_step_s",
                        fmt(m.time_step_s) + " s is not below the central-difference stability limit 2/omega_max = " +
                            fmt(m.stability_limit_s) +
                            " s of the stiffest pantograph mode on the contact spring (use a smaller step, or "
                            "run.integrator = \"newmark\")"});

  // the contact spring's period on the lightest head: a step too coarse to follow it turns the
  // contact into a step artefact (spurious "contact loss"), whatever the integrator's stability
  for (std::size_t i = 0; i < scene.pantographs.size(); ++i) {
    const auto& p = scene.pantographs[i];
    if (p.kind == "constant_force" || p.masses_kg.empty()) continue;
    const double period_s = 2 * M_PI * std::sqrt(p.masses_kg[0] / scene.contact_stiffness_N_m);
    const double per_period = period_s / m.time_step_s;
    const std::string what = "the head of " + p.name + " (m1 = " + fmt(p.masses_kg[0]) + " kg) on the contact spring (" +
                             fmt(scene.contact_stiffness_N_m) + " N/m) has a period of " + fmt(period_s) + " s, " +
                             fmt(per_period) + " time steps of " + fmt(m.time_step_s) + " s";
    if (per_period < kMinStepsPerContactPeriod)
      problems.push_back({location_of(scene, "contact.stiffness_N_m"), "contact.stiffness_N_m",
                          what + ": at least " + fmt(kMinStepsPerContactPeriod) +
                              " are needed to follow the contact (a softer contact spring, or run.time_step_s <= " +
                              fmt(period_s / kMinStepsPerContactPeriod) + " s)"});
    else if (per_period < 2 * kMinStepsPerContactPeriod)
      m.warnings.push_back("contact.stiffness_N_m: " + what + "; fewer than " +
                           fmt(2 * kMinStepsPerContactPeriod) +
                           " per period distort the contact force (run.time_step_s <= " +
                           fmt(period_s / (2 * kMinStepsPerContactPeriod)) + " s would not)");
  }

  // time stepping: positions are start + v t_k, t_k = k dt, never accumulated
  const double v = scene.run.speed_m_s();
  m.steps = std::max(1L, std::lround((scene.run.end_m - scene.run.start_m) / v / m.time_step_s));
  m.record_every = std::max(1, static_cast<int>(std::floor(1.0e-3 / m.time_step_s + 1e-9)));
  const double nyquist = 0.5 / m.sample_interval_s();
  if (scene.analysis.lowpass_hz >= nyquist)
    problems.push_back({location_of(scene, "analysis.lowpass_hz"), "analysis.lowpass_hz",
                        fmt(scene.analysis.lowpass_hz) + " Hz is not below the Nyquist frequency " + fmt(nyquist) +
                            " Hz of the recorded series (< " + fmt(nyquist) + " Hz)"});
  if (!problems.empty()) throw SceneError(problems);

  // steady arms inside the evaluation window (for the support-uplift metric)
  const auto& mesh = m.statics->mesh();
  for (std::size_t j = 1; j + 1 < mesh.support_station.size(); ++j) {
    const double x = mesh.x_m[mesh.support_station[j]];
    if (x >= scene.analysis.window_start_m - 1e-9 && x <= scene.analysis.window_end_m + 1e-9)
      m.window_supports.push_back(mesh.support_station[j]);
  }
  return m;
}

}  // namespace wirewave
