// Building the Model: pantographs, static catenary, integrator, step and sampling, with checks
// that need more than the scene (stability of the explicit step, low-pass below Nyquist).
#include "wirewave/model.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "../scene/validate.h"
#include "fe_catenary.h"
#include "wirewave/catenary_model.h"

namespace wirewave {

int Model::dofs() const {
  int n = catenary_->dofs();
  for (const auto& p : pantographs_) n += p.n_masses;
  return n;
}

// only models with Joint coupling predict and solve the contacts with the catenary
// a chain's prediction as the contacts of its strips: one, or two that answer each other's force
void add_strip_heads(const ChainIntegrator::Prediction& p, int strips, std::vector<HeadPrediction>& heads) {
  const int first = static_cast<int>(heads.size());
  if (strips == 2) {
    heads.push_back({p.y_free[0], p.y_per_newton[0], first + 1, p.y_per_newton_2[0], 0.5});
    heads.push_back({p.y_free[1], p.y_per_newton_2[1], first, p.y_per_newton[1], 0.5});
  } else {
    heads.push_back({p.head_free_m(), p.head_compliance_m_N()});
  }
}

void CatenaryModel::predict(const Model&, State&) const {
  throw std::logic_error(std::string(name()) + ": predict() is for models that solve the contacts jointly");
}
void CatenaryModel::solve_contacts(const Model&, State&, const std::vector<HeadPrediction>&,
                                   std::vector<double>&) const {
  throw std::logic_error(std::string(name()) + ": solve_contacts() is for models that solve the contacts jointly");
}

namespace {
// the stiffness model's line off the level one: the finite-element statics found as designed
// and as built (the one form-finding), their difference per station, and the design's heights at
// the supports (the same statics found for the line without them: its gradients and the messenger
// following them); none when the scene has neither
StaticDeviation as_built_deviation(const SceneDesc& scene) {
  StaticDeviation d;
  const bool heights = !scene.catenary.support_heights_m.empty();
  if (!scene.catenary.as_built_differs() && !heights) return d;
  const FeCatenary fe(scene);
  std::unique_ptr<FeCatenary> level;
  if (heights) {  // the level line, as designed only
    SceneDesc flat = scene;
    flat.catenary.support_heights_m.clear();
    flat.catenary.dropper_errors = {};
    flat.catenary.height_deviation = {};
    level = std::make_unique<FeCatenary>(flat);
  }
  const auto& base_z = level ? level->design_contact_height_m() : fe.design_contact_height_m();
  const auto& base_slope = level ? level->design_contact_slope() : fe.design_contact_slope();
  for (std::size_t i = 0; i < fe.contact_height_m().size(); ++i) {
    d.height_m.push_back(fe.contact_height_m()[i] - base_z[i]);
    d.slope.push_back(fe.contact_slope()[i] - base_slope[i]);
    if (level) d.design_height_m.push_back(fe.design_contact_height_m()[i] - base_z[i]);
  }
  return d;
}
}  // namespace

Model build_model(const SceneDesc& scene, const RunBudget& budget) {
  // one validated path: a scene from the loader, unchanged since
  if (!is_finished(scene))
    throw std::invalid_argument(
        "build_model: the scene has not been validated, or was changed after it was (pass it through "
        "finish_scene(), or load it with load_scene())");
  // what the run will cost, before any mesh, factorisation or mode is built
  {
    std::vector<SceneProblem> cost;
    check_run_cost(scene, budget, cost);
    if (!cost.empty()) throw SceneError(cost);
  }
  Model m;
  m.scene_ = scene;
  for (const auto& p : scene.pantographs) m.pantographs_.push_back(build_pantograph(p));
  m.statics_ = std::make_shared<const StaticCatenary>(scene);
  m.waves_ = wave_facts(scene);
  const ModelKind kind = scene.run.model;
  const bool fe = kind == ModelKind::Fe, string = kind == ModelKind::StringModal;
  m.integrator_ = scene.run.integrator ? *scene.run.integrator
                  : fe                 ? IntegratorKind::Newmark
                                       : IntegratorKind::CentralDifference;
  m.time_step_s_ = scene.run.time_step_s > 0 ? scene.run.time_step_s : default_time_step_s(kind);

  // what the chosen model cannot run, refused before any of it is built
  std::vector<SceneProblem> problems;
  if (string && m.integrator_ != IntegratorKind::CentralDifference)
    problems.push_back(
        {location_of(scene, "run.integrator"), "run.integrator",
         "the string_modal model follows the paper: it runs with \"central_difference\" (eq. (13)) only"});
  if (string && !scene.catenary.support_heights_m.empty())
    problems.push_back({location_of(scene, "catenary.support_heights_m"), "catenary.support_heights_m",
                        "the string_modal model is the paper's taut string, level and without statics, so its "
                        "contact wire has no gradients (run them with \"fe\" or \"stiffness\")"});
  if (string && !scene.catenary.uniform_spans())
    problems.push_back({location_of(scene, "catenary.span_lengths_m"), "catenary.span_lengths_m",
                        "the string_modal model is the paper's: its dropper-reflected waves (eq. (9)-(12)) take "
                        "every span of one length (run spans of their own lengths with \"fe\" or \"stiffness\")"});
  if (string && !scene.catenary.hard_spots.positions_m.empty())
    problems.push_back({location_of(scene, "catenary.hard_spots.positions_m"), "catenary.hard_spots.positions_m",
                        "the string_modal model is the paper's taut string with its droppers and has no hard spots "
                        "(run them with \"fe\", or \"stiffness\" for their springs)"});
  if (string && !scene.catenary.wear.starts_m.empty())
    problems.push_back({location_of(scene, "catenary.wear.starts_m"), "catenary.wear.starts_m",
                        "the string_modal model's contact wire is one uniform taut string and has no worn stretches "
                        "(run them with \"fe\", or \"stiffness\" for their bending stiffness)"});
  if (string && scene.catenary.dropper_errors.any()) {
    const char* key = scene.catenary.dropper_errors.key();
    problems.push_back({location_of(scene, key), key,
                        "the string_modal model is the paper's taut string, level and without statics, so it has "
                        "no as-built dropper lengths (run them with \"fe\" or \"stiffness\")"});
  }
  if (string && scene.catenary.height_deviation.any()) {
    const char* key = scene.catenary.height_deviation.key();
    problems.push_back({location_of(scene, key), key,
                        "the string_modal model is the paper's taut string, level and without statics, so it has "
                        "no height deviations (run them with \"fe\" or \"stiffness\")"});
  }
  for (std::size_t i = 0; i < scene.pantographs.size(); ++i)
    if (!fe && scene.pantographs[i].kind == PantographKind::Lumped && scene.pantographs[i].strips == 2) {
      const std::string key = "pantograph[" + std::to_string(i) + "].strips";
      problems.push_back({location_of(scene, key), key,
                          string ? "the string_modal model is the paper's string with one contact point per "
                                   "pantograph: two strips run with \"fe\""
                                 : "the stiffness model's wire is a point spring under each contact, with no "
                                   "elasticity between two points of it, so two strips close together would each "
                                   "take the whole wire's stiffness: two strips run with \"fe\""});
    }
  if (!fe && scene.catenary.supports.form_finding != SupportCondition::Held)
    problems.push_back(
        {location_of(scene, "catenary.supports.form_finding"), "catenary.supports.form_finding",
         std::string("the ") + name_of(kind) + " model has no form-finding (its wire is at its design heights), so \"" +
             name_of(scene.catenary.supports.form_finding) + "\" would change nothing: it runs with \"fe\""});
  if (string && scene.catenary.overlaps.any())
    problems.push_back({location_of(scene, "catenary.overlaps.start_spans"), "catenary.overlaps.start_spans",
                        std::string("the ") + name_of(kind) +
                            " model runs one tension section (the paper's string between two anchors): a line of "
                            "several sections with overlaps runs with \"fe\" or \"stiffness\""});
  if (!fe && scene.run.moving_window_s > 0)
    problems.push_back({location_of(scene, "run.moving_window_s"), "run.moving_window_s",
                        std::string("the ") + name_of(kind) +
                            " model has no moving window (it computes its whole line every step): it is the fe "
                            "model's; leave it out or 0"});
  if (fe && m.integrator_ != IntegratorKind::Newmark)
    problems.push_back({location_of(scene, "run.integrator"), "run.integrator",
                        "the fe model is implicit: it runs with \"newmark\" (average acceleration) only"});
  if (!problems.empty()) throw SceneError(problems);

  // steady arms inside the evaluation window (for the support-uplift metric)
  const auto& mesh = m.statics_->mesh();
  for (std::size_t j = 1; j + 1 < mesh.support_station.size(); ++j) {
    const double x = mesh.x_m[mesh.support_station[j]];
    if (scene.analysis.in_window(x)) m.window_supports_.push_back(mesh.support_station[j]);
  }
  // the catenary model, and what it knows of the line
  std::vector<double> window_x;
  for (int st : m.window_supports_) window_x.push_back(mesh.x_m[static_cast<std::size_t>(st)]);
  switch (kind) {
    case ModelKind::Fe:
      m.catenary_ = make_fe_model(scene, m.time_step_s_, m.window_supports_);
      break;
    case ModelKind::StringModal:
      m.catenary_ = make_string_modal_model(scene, m.statics_, m.time_step_s_, window_x);
      break;
    case ModelKind::Stiffness:
      m.catenary_ = scene.catenary.overlaps.any()
                        ? make_stiffness_line_model(scene, m.statics_, m.window_supports_)
                        : make_stiffness_model(m.statics_, m.window_supports_, as_built_deviation(scene));
      break;
  }
  m.catenary_->line_facts(m.line_);

  // stiffest head spring any pantograph can meet: the contact spring alone (e -> 0 at anchors)
  m.stability_limit_s_ = 1e300;
  for (const auto& p : m.pantographs_)
    if (!p.constant_force)
      m.stability_limit_s_ = std::min(m.stability_limit_s_, central_difference_limit_s(p, scene.contact_stiffness_N_m));
  auto fmt = [](double x) {
    std::ostringstream o;
    o.precision(4);
    o << x;
    return o.str();
  };
  // the model's own limit (the string's highest mode, stiffened by a dropper or the contact spring)
  m.stability_limit_s_ =
      std::min(m.stability_limit_s_, m.catenary_->explicit_step_limit_s(scene.contact_stiffness_N_m));
  if (!fe && m.integrator_ == IntegratorKind::CentralDifference && m.time_step_s_ >= m.stability_limit_s_)
    problems.push_back({location_of(scene, "run.time_step_s"), "run.time_step_s",
                        fmt(m.time_step_s_) + " s is not below the central-difference stability limit 2/omega_max = " +
                            fmt(m.stability_limit_s_) +
                            " s of the stiffest pantograph mode on the contact spring (use a smaller step, or "
                            "run.integrator = \"newmark\")"});

  // the contact spring's period on the lightest head: a step too coarse to follow it turns the
  // contact into a step artefact (spurious "contact loss"), whatever the integrator's stability
  for (std::size_t i = 0; i < scene.pantographs.size(); ++i) {
    const auto& p = scene.pantographs[i];
    if (p.kind == PantographKind::ConstantForce || p.masses_kg.empty()) continue;
    const double period_s = 2 * M_PI * std::sqrt(p.masses_kg[0] / scene.contact_stiffness_N_m);
    const double per_period = period_s / m.time_step_s_;
    const std::string what = "the head of " + p.name + " (m1 = " + fmt(p.masses_kg[0]) +
                             " kg) on the contact spring (" + fmt(scene.contact_stiffness_N_m) +
                             " N/m) has a period of " + fmt(period_s) + " s, " + fmt(per_period) + " time steps of " +
                             fmt(m.time_step_s_) + " s";
    if (per_period < kMinStepsPerContactPeriod)
      problems.push_back({location_of(scene, "contact.stiffness_N_m"), "contact.stiffness_N_m",
                          what + ": at least " + fmt(kMinStepsPerContactPeriod) +
                              " are needed to follow the contact (a softer contact spring, or run.time_step_s <= " +
                              fmt(period_s / kMinStepsPerContactPeriod) + " s)"});
    else if (per_period < 2 * kMinStepsPerContactPeriod)
      m.warnings_.push_back("contact.stiffness_N_m: " + what + "; fewer than " + fmt(2 * kMinStepsPerContactPeriod) +
                            " per period distort the contact force (run.time_step_s <= " +
                            fmt(period_s / (2 * kMinStepsPerContactPeriod)) + " s would not)");
  }

  // stiffness: the quasi-static line has no inertia and is the design's static line, so hard spots
  // act by their springs alone
  if (kind == ModelKind::Stiffness &&
      std::any_of(scene.catenary.hard_spots.masses_kg.begin(), scene.catenary.hard_spots.masses_kg.end(),
                  [](double mass) { return mass > 0; }))
    m.warnings_.push_back(
        "catenary.hard_spots.masses_kg: the stiffness model is quasi-static (no inertia, the design's static "
        "line), so the hard spots' masses have no effect there, only their springs (run with \"fe\" for the "
        "masses)");

  if (kind == ModelKind::Stiffness && !scene.catenary.wear.starts_m.empty())
    m.warnings_.push_back(
        "catenary.wear: the stiffness model is quasi-static (no wire mass), so a worn stretch acts there by its "
        "lower bending stiffness alone (run with \"fe\" for its lighter wire)");

  // fe: a step coarser than the converged one runs, but its statistics are not converged
  if (fe && m.time_step_s_ > kFeConvergedStepS * (1 + 1e-9))
    m.warnings_.push_back("run.time_step_s: " + fmt(m.time_step_s_) + " s is coarser than " + fmt(kFeConvergedStepS) +
                          " s, the step the fe convergence study found converged (docs/validation.md: 1e-3 s moves "
                          "the EN 50318 300 km/h actual minimum by 1.7 %), so the statistics may not be converged");

  // time stepping: positions are start + v t_k, t_k = k dt, never accumulated
  const double v = scene.run.speed_m_s();
  m.steps_ = std::max(1L, std::lround((scene.run.end_m - scene.run.start_m) / v / m.time_step_s_));
  m.record_every_ = std::max(1, static_cast<int>(std::floor(1.0e-3 / m.time_step_s_ + 1e-9)));
  const double nyquist = 0.5 / m.sample_interval_s();
  if (scene.analysis.lowpass_hz >= nyquist)
    problems.push_back({location_of(scene, "analysis.lowpass_hz"), "analysis.lowpass_hz",
                        fmt(scene.analysis.lowpass_hz) + " Hz is not below the Nyquist frequency " + fmt(nyquist) +
                            " Hz of the recorded series (< " + fmt(nyquist) + " Hz)"});
  if (!scene.analysis.band_edges_hz.empty() && scene.analysis.band_edges_hz.back() >= nyquist)
    problems.push_back({location_of(scene, "analysis.band_edges_hz"), "analysis.band_edges_hz",
                        "the last edge " + fmt(scene.analysis.band_edges_hz.back()) +
                            " Hz is not below the Nyquist frequency " + fmt(nyquist) +
                            " Hz of the recorded series (every edge < " + fmt(nyquist) + " Hz)"});
  if (!problems.empty()) throw SceneError(problems);

  // the pantographs' integrators, factored once
  for (const auto& p : m.pantographs_)
    m.chains_.push_back(p.constant_force ? nullptr
                                         : std::make_shared<const ChainIntegrator>(m.integrator_, p, m.time_step_s_));
  return m;
}

}  // namespace wirewave
