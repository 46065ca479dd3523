// Scene parsing: config path of every key, every class of bad input, overrides, reference doc.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "../helpers.h"
#include "scene/spec.h"
#include "wirewave/model.h"
#include "wirewave/scene.h"
#include "wirewave/wave.h"

using namespace wirewave;

namespace {

// a stitched scene with two pantographs in which every key has a distinctive value
const char* kEveryKey = R"(schema_version = 1
name = "every key"
description = "distinct values"
[catenary]
kind = "stitched"
supply = "dc_3kv"
span_count = 4
span_length_m = 52.0
span_lengths_m = [52.0, 52.0, 50.0, 52.0]
support_heights_m = [0.0, 0.01, 0.01, 0.0, 0.0]
encumbrance_m = 1.45
presag_m = 0.031
[catenary.contact_wire]
tension_N = 21111.0
mass_per_length_kg_m = 1.234
bending_stiffness_Nm2 = 177.0
[catenary.messenger_wire]
tension_N = 15555.0
mass_per_length_kg_m = 1.066
bending_stiffness_Nm2 = 122.0
[catenary.stitch_wire]
tension_N = 3333.0
mass_per_length_kg_m = 0.333
length_m = 17.0
bending_stiffness_Nm2 = 3.3
[catenary.droppers]
positions_m = [4.4, 12.0, 26.0, 40.0, 47.6]
stiffness_N_m = 123456.0
mass_kg = 0.21
contact_clamp_mass_kg = 0.171
messenger_clamp_mass_kg = 0.191
clamp_width_m = 0.07
[catenary.supports]
steady_arm_mass_kg = 1.11
steady_arm_stiffness_N_m = 2777.0
messenger_support_stiffness_N_m = 444444.0
form_finding = "held"
steady_arm_length_m = 0.0
steady_arm_angle_deg = 7.5
stagger_m = 0.25
[catenary.hard_spots]
positions_m = [77.5]
masses_kg = [2.22]
stiffnesses_N_m = [3333.0]
[catenary.wear]
starts_m = [130.0]
ends_m = [140.5]
section_fractions = [0.85]
[catenary.dropper_errors]
lengths_m = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.004, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
sd_m = 0.0007
distribution = "uniform"
seed = 7
[catenary.height_deviation]
profile_csv = "PROFILE"
sd_m = 0.0011
shortest_wavelength_m = 41.0
longest_wavelength_m = 199.0
seed = 9
[catenary.overlaps]
start_spans = []
span_count = 5
raise_m = 0.15
contact_wire_tensions_N = [21111.0]
messenger_wire_tensions_N = [15555.0]
contact_wire_masses_kg_m = [1.321]
messenger_wire_masses_kg_m = [1.077]
contact_wire_bending_stiffnesses_Nm2 = [171.0]
messenger_wire_bending_stiffnesses_Nm2 = [121.0]
[catenary.damping]
rayleigh_alpha_1_s = 0.0222
rayleigh_beta_s = 2.2e-4
[[pantograph]]
name = "front"
model = "dsa380"
kind = "lumped"
offset_m = 0.0
static_force_N = 101.0
masses_kg = [7.7, 8.8, 9.9]
stiffnesses_N_m = [7001.0, 8002.0, 9.003]
dampings_Ns_m = [1.1, 2.2, 3.3]
head_width_m = 0.33
end_stop_gaps_up_m = [0.03, 0.0, 0.0]
end_stop_gaps_down_m = [0.02, 0.01, 0.0]
end_stop_stiffness_N_m = 2.5e5
friction_N = [0.0, 1.5, 0.0]
strips = 1
strip_spacing_m = 0.55
[[pantograph]]
name = "rear"
model = ""
kind = "constant_force"
offset_m = 31.0
static_force_N = 88.0
head_width_m = 0.44
[contact]
stiffness_N_m = 61000.0
[run]
model = "stiffness"
integrator = "newmark"
speed_kmh = 222.0
start_m = 33.0
end_m = 190.0
time_step_s = 1.5e-4
element_length_m = 0.4
modes = 77
moving_window_s = 0.0
[analysis]
window_start_m = 60.0
window_end_m = 150.0
lowpass_hz = 17.0
band_edges_hz = [0.0, 3.0, 17.0]
arcing_min_duration_s = 0.007
design_uplift_m = 0.12
criteria = "research"
[render]
width_px = 642
height_px = 362
fps = 24
vertical_exaggeration = 33.0
camera = "closeup"
)";

bool near(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

}  // namespace

TEST_CASE("every scene key, set to a distinctive value, reaches the model") {
  // the height profile's file: 3 mm up around x = 80 m
  const std::string profile = wwtest::temp_dir("every_key") + "/profile.csv";
  {
    std::ofstream f(profile);
    f << "position_m,deviation_m\n70.0,0.0\n80.0,0.003\n90.0,0.0\n";
  }
  std::string text = kEveryKey;
  text.replace(text.find("PROFILE"), 7, profile);
  const SceneDesc scene = load_scene_text(text, "every.toml");
  const Model m = build_model(scene);
  const SceneDesc& s = m.scene();
  const auto& c = s.catenary;
  const auto& p0 = m.pantographs().at(0);
  const auto& mesh = m.statics().mesh();
  auto K = [&](int i, int j) { return p0.stiffness[static_cast<std::size_t>(i * 3 + j)]; };
  auto C = [&](int i, int j) { return p0.damping[static_cast<std::size_t>(i * 3 + j)]; };
  auto M = [&](int i) { return p0.mass[static_cast<std::size_t>(i * 3 + i)]; };

  // each key's check reads what the model built from it (matrices, mesh, waves, step), or the
  // model's copy of the scene where the consumer comes in a later stage
  std::map<std::string, std::function<bool()>> checks = {
      {"schema_version", [&] { return s.schema_version == 1; }},
      {"name", [&] { return s.name == "every key"; }},
      {"description", [&] { return s.description == "distinct values"; }},
      {"catenary.kind", [&] { return c.kind == CatenaryKind::Stitched && m.waves().stitch_wave_speed_m_s > 0; }},
      {"catenary.span_count", [&] { return mesh.support_station.size() == 5; }},
      {"catenary.span_length_m", [&] { return near(mesh.x_m[mesh.support_station[1]], 52.0); }},
      {"catenary.support_heights_m", [&] { return near(c.design_height_m(78.0), 0.01); }},
      {"catenary.span_lengths_m",
       [&] {
         return near(mesh.x_m[mesh.support_station[3]], 154.0) && near(mesh.x_m[mesh.support_station[4]], 206.0);
       }},
      {"catenary.encumbrance_m", [&] { return near(c.encumbrance_m, 1.45); }},
      // (a stiffness line of one section: what overlaps do is in tests/physics/test_overlaps.cpp)
      {"catenary.overlaps.start_spans", [&] { return !c.overlaps.any() && c.tension_sections().size() == 1; }},
      {"catenary.overlaps.span_count", [&] { return c.overlaps.span_count == 5; }},
      {"catenary.overlaps.raise_m", [&] { return near(c.overlaps.raise_m, 0.15); }},
      // (one section, its tensions the catenary's own: what they change is in test_overlaps.cpp)
      {"catenary.overlaps.contact_wire_tensions_N",
       [&] { return c.section_catenary(c.tension_sections()[0]).contact_wire.tension_N == 21111.0; }},
      {"catenary.overlaps.messenger_wire_tensions_N",
       [&] { return c.section_catenary(c.tension_sections()[0]).messenger_wire.tension_N == 15555.0; }},
      // (read, and on a line of one section not used: the catenary's own wires, every model's)
      {"catenary.overlaps.contact_wire_masses_kg_m",
       [&] {
         return c.overlaps.contact_wire_masses_kg_m == std::vector<double>{1.321} &&
                c.section_catenary(c.tension_sections()[0]).contact_wire.mass_per_length_kg_m == 1.234;
       }},
      {"catenary.overlaps.messenger_wire_masses_kg_m",
       [&] { return c.overlaps.messenger_wire_masses_kg_m == std::vector<double>{1.077}; }},
      {"catenary.overlaps.contact_wire_bending_stiffnesses_Nm2",
       [&] { return c.overlaps.contact_wire_bending_stiffnesses_Nm2 == std::vector<double>{171.0}; }},
      {"catenary.overlaps.messenger_wire_bending_stiffnesses_Nm2",
       [&] { return c.overlaps.messenger_wire_bending_stiffnesses_Nm2 == std::vector<double>{121.0}; }},
      {"catenary.presag_m", [&] { return near(c.presag_m, 0.031); }},
      {"catenary.contact_wire.tension_N",
       [&] { return near(m.waves().contact_wave_speed_m_s, std::sqrt(21111.0 / 1.234)); }},
      {"catenary.contact_wire.mass_per_length_kg_m",
       [&] { return near(m.waves().contact_wave_speed_m_s, std::sqrt(21111.0 / 1.234)); }},
      {"catenary.contact_wire.bending_stiffness_Nm2",
       [&] { return near(c.contact_wire.bending_stiffness_Nm2, 177.0); }},
      {"catenary.messenger_wire.tension_N",
       [&] { return near(m.waves().messenger_wave_speed_m_s, std::sqrt(15555.0 / 1.066)); }},
      {"catenary.messenger_wire.mass_per_length_kg_m",
       [&] { return near(m.waves().messenger_wave_speed_m_s, std::sqrt(15555.0 / 1.066)); }},
      {"catenary.messenger_wire.bending_stiffness_Nm2",
       [&] { return near(c.messenger_wire.bending_stiffness_Nm2, 122.0); }},
      {"catenary.stitch_wire.tension_N",
       [&] { return near(m.waves().stitch_wave_speed_m_s, std::sqrt(3333.0 / 0.333)); }},
      {"catenary.stitch_wire.mass_per_length_kg_m",
       [&] { return near(m.waves().stitch_wave_speed_m_s, std::sqrt(3333.0 / 0.333)); }},
      {"catenary.stitch_wire.bending_stiffness_Nm2", [&] { return near(c.stitch_wire.bending_stiffness_Nm2, 3.3); }},
      {"catenary.stitch_wire.length_m",
       [&] {  // 17 m: droppers at 4.4 and 47.6 hang from it (not in the first/last span), 12 and 40 do not
         return mesh.dropper_on_stitch[0] == false && mesh.dropper_on_stitch[4] == true &&
                mesh.dropper_on_stitch[5] == true && mesh.dropper_on_stitch[6] == false;
       }},
      {"catenary.droppers.positions_m",
       [&] { return mesh.dropper_station.size() == 20 && near(mesh.x_m[mesh.dropper_station[7]], 52.0 + 26.0); }},
      {"catenary.droppers.stiffness_N_m", [&] { return near(c.droppers.stiffness_N_m, 123456.0); }},
      {"catenary.droppers.mass_kg", [&] { return near(c.droppers.mass_kg, 0.21); }},
      {"catenary.droppers.contact_clamp_mass_kg", [&] { return near(c.droppers.contact_clamp_mass_kg, 0.171); }},
      {"catenary.droppers.messenger_clamp_mass_kg", [&] { return near(c.droppers.messenger_clamp_mass_kg, 0.191); }},
      {"catenary.supports.steady_arm_mass_kg", [&] { return near(c.supports.steady_arm_mass_kg, 1.11); }},
      // the line as built reaches the stiffness model's static line (design: level)
      {"catenary.dropper_errors.lengths_m",
       [&] {
         return c.dropper_errors.lengths_m.size() == 20 && near(c.dropper_errors.lengths_m[7], 0.004) &&
                m.line().contact_height_m.size() == mesh.x_m.size();
       }},
      {"catenary.dropper_errors.sd_m", [&] { return near(c.dropper_errors.sd_m, 0.0007); }},
      {"catenary.dropper_errors.distribution",
       [&] { return c.dropper_errors.distribution == ErrorDistribution::Uniform; }},
      {"catenary.dropper_errors.seed", [&] { return c.dropper_errors.seed == 7; }},
      {"catenary.height_deviation.profile_csv",
       [&] {
         const auto& h = c.height_deviation;
         return h.profile_positions_m == std::vector<double>{70.0, 80.0, 90.0} &&
                near(h.profile_deviations_m[1], 0.003);
       }},
      {"catenary.height_deviation.sd_m", [&] { return near(c.height_deviation.sd_m, 0.0011); }},
      {"catenary.height_deviation.shortest_wavelength_m",
       [&] { return near(c.height_deviation.shortest_wavelength_m, 41.0); }},
      {"catenary.height_deviation.longest_wavelength_m",
       [&] { return near(c.height_deviation.longest_wavelength_m, 199.0); }},
      {"catenary.height_deviation.seed", [&] { return c.height_deviation.seed == 9; }},
      {"catenary.wear.starts_m", [&] { return c.wear.starts_m.size() == 1 && near(c.wear.starts_m[0], 130.0); }},
      {"catenary.wear.ends_m", [&] { return c.wear.ends_m.size() == 1 && near(c.wear.ends_m[0], 140.5); }},
      {"catenary.wear.section_fractions", [&] { return near(c.wear.fraction_at(135.0), 0.85); }},
      {"catenary.hard_spots.positions_m",
       [&] { return c.hard_spots.positions_m.size() == 1 && near(c.hard_spots.positions_m[0], 77.5); }},
      {"catenary.hard_spots.masses_kg",
       [&] { return c.hard_spots.masses_kg.size() == 1 && near(c.hard_spots.masses_kg[0], 2.22); }},
      {"catenary.hard_spots.stiffnesses_N_m",
       [&] { return c.hard_spots.stiffnesses_N_m.size() == 1 && near(c.hard_spots.stiffnesses_N_m[0], 3333.0); }},
      {"catenary.supports.steady_arm_stiffness_N_m", [&] { return near(c.supports.steady_arm_stiffness_N_m, 2777.0); }},
      // (this stiffness scene has no form-finding: it refuses "free", tested in test_fe.cpp)
      {"catenary.supports.form_finding", [&] { return c.supports.form_finding == SupportCondition::Held; }},
      // (its spring is the arm: the lever's geometry is read but unused, tested in test_fe.cpp)
      {"catenary.supports.steady_arm_length_m", [&] { return !c.steady_arm_lever(); }},
      {"catenary.supports.steady_arm_angle_deg", [&] { return near(c.supports.steady_arm_angle_deg, 7.5); }},
      {"catenary.supports.stagger_m",
       [&] { return near(c.steady_arm_pull_off_N(), 2 * 21111.0 * std::sin(std::atan(0.5 / 52.0))); }},
      {"catenary.supports.messenger_support_stiffness_N_m",
       [&] { return near(c.supports.messenger_support_stiffness_N_m, 444444.0); }},
      {"catenary.damping.rayleigh_alpha_1_s", [&] { return near(c.rayleigh_alpha_1_s, 0.0222); }},
      {"catenary.damping.rayleigh_beta_s", [&] { return near(c.rayleigh_beta_s, 2.2e-4); }},
      {"catenary.droppers.clamp_width_m", [&] { return near(c.droppers.clamp_width_m, 0.07); }},
      {"pantograph[].head_width_m",
       [&] { return near(s.pantographs[0].head_width_m, 0.33) && near(s.pantographs[1].head_width_m, 0.44); }},
      {"pantograph[].name", [&] { return p0.name == "front" && m.pantographs()[1].name == "rear"; }},
      // (the table gives every key of the library file but its aerodynamic force)
      {"pantograph[].model",
       [&] {
         return s.pantographs[0].model == "dsa380" && s.pantographs[0].model_title == "DSA380" &&
                s.pantographs[0].aero_force_N == std::vector<double>{-0.2, 0.0017, 0.00095} &&
                s.pantographs[1].model.empty();
       }},
      {"pantograph[].kind", [&] { return !p0.constant_force && m.pantographs()[1].constant_force; }},
      {"pantograph[].offset_m", [&] { return near(m.pantographs()[1].offset_m, 31.0); }},
      {"pantograph[].static_force_N",
       [&] { return near(p0.static_force_N, 101.0) && near(m.pantographs()[1].static_force_N, 88.0); }},
      {"pantograph[].masses_kg",
       [&] { return p0.n_masses == 3 && near(M(0), 7.7) && near(M(1), 8.8) && near(M(2), 9.9); }},
      {"pantograph[].stiffnesses_N_m",
       [&] {
         return near(K(0, 0), 7001.0) && near(K(1, 1), 7001.0 + 8002.0) && near(K(2, 2), 8002.0 + 9.003) &&
                near(K(1, 2), -8002.0);
       }},
      {"pantograph[].dampings_Ns_m",
       [&] { return near(C(0, 0), 1.1) && near(C(1, 1), 3.3) && near(C(2, 2), 5.5) && near(C(0, 1), -1.1); }},
      {"pantograph[].aero_force_N", [&] { return near(p0.aero_force_N(100.0), -0.2 + 0.17 + 9.5); }},
      {"pantograph[].end_stop_gaps_up_m",
       [&] {
         return p0.stop_gap_up_m == std::vector<double>{0.03, 0.0, 0.0} && !m.pantographs()[1].nonlinear();
       }},
      {"pantograph[].end_stop_gaps_down_m",
       [&] {
         return p0.stop_gap_down_m == std::vector<double>{0.02, 0.01, 0.0};
       }},
      {"pantograph[].end_stop_stiffness_N_m", [&] { return near(p0.stop_stiffness_N_m, 2.5e5); }},
      {"pantograph[].friction_N",
       [&] {
         return p0.friction_N == std::vector<double>{0.0, 1.5, 0.0};
       }},
      // (two strips run on fe only: this stiffness scene gives one, and the spacing a second would have)
      {"pantograph[].strips", [&] { return p0.strips == 1 && p0.n_masses == 3; }},
      {"pantograph[].strip_spacing_m", [&] { return near(s.pantographs[0].strip_spacing_m, 0.55); }},
      {"render.camera", [&] { return s.render.camera == CameraPath::Closeup; }},
      {"contact.stiffness_N_m", [&] { return near(m.stability_limit_s(), central_difference_limit_s(p0, 61000.0)); }},
      {"run.model", [&] { return s.run.model == ModelKind::Stiffness; }},
      {"run.integrator", [&] { return m.integrator() == IntegratorKind::Newmark; }},
      {"run.speed_kmh", [&] { return m.steps() == std::lround((190.0 - 33.0) / (222.0 / 3.6) / 1.5e-4); }},
      {"run.start_m", [&] { return near(s.run.start_m, 33.0); }},
      {"run.end_m", [&] { return near(m.duration_s(), m.steps() * 1.5e-4) && near(s.run.end_m, 190.0); }},
      {"run.time_step_s", [&] { return near(m.time_step_s(), 1.5e-4) && m.record_every() == 6; }},
      {"run.element_length_m",
       [&] {
         double h = 0;
         for (std::size_t i = 1; i < mesh.x_m.size(); ++i) h = std::max(h, mesh.x_m[i] - mesh.x_m[i - 1]);
         return h <= 0.4 + 1e-12 && h > 0.3;
       }},
      {"run.modes", [&] { return s.run.modes == 77; }},
      // (a stiffness run has no moving window: what it does is in tests/physics/test_moving_window.cpp)
      {"run.moving_window_s", [&] { return s.run.moving_window_s == 0.0 && moving_window_reach_m(s) == 0.0; }},
      {"analysis.window_start_m",
       [&] {  // supports at 52, 104, 156: only 104 lies in [60, 150]
         return m.window_supports().size() == 1 && near(mesh.x_m[m.window_supports()[0]], 104.0) &&
                near(s.analysis.window_start_m, 60.0);
       }},
      {"analysis.window_end_m", [&] { return near(s.analysis.window_end_m, 150.0); }},
      {"analysis.lowpass_hz", [&] { return near(s.analysis.lowpass_hz, 17.0); }},
      {"analysis.band_edges_hz",
       [&] {
         return s.analysis.band_edges_hz == std::vector<double>{0.0, 3.0, 17.0};
       }},
      {"analysis.arcing_min_duration_s", [&] { return near(s.analysis.arcing_min_duration_s, 0.007); }},
      {"analysis.design_uplift_m", [&] { return near(s.analysis.design_uplift_m, 0.12); }},
      {"analysis.criteria",
       [&] { return s.analysis.criteria == "research" && s.criteria.title.rfind("Research", 0) == 0; }},
      {"catenary.supply", [&] { return s.catenary.supply == SupplyKind::Dc3kV; }},
      {"render.width_px", [&] { return s.render.width_px == 642; }},
      {"render.height_px", [&] { return s.render.height_px == 362; }},
      {"render.fps", [&] { return s.render.fps == 24; }},
      {"render.vertical_exaggeration", [&] { return near(s.render.vertical_exaggeration, 33.0); }},
  };
  // the checks cover exactly the spec table: a new key needs a check here
  std::set<std::string> spec_keys, checked;
  for (const auto& k : spec::keys()) spec_keys.insert(k.key);
  for (const auto& [k, f] : checks) checked.insert(k);
  CHECK(spec_keys == checked);
  for (const auto& [k, f] : checks) {
    INFO("key " << k);
    CHECK(f());
  }
  // nothing was left to a default: every key was read from the file
  for (const auto& k : s.defaulted_keys) INFO("defaulted: " << k);
  CHECK(s.defaulted_keys.empty());
}

namespace {
// the problems of a scene text that must fail
std::vector<SceneProblem> problems_of(const std::string& text, const std::vector<Override>& ov = {}) {
  try {
    load_scene_text(text, "bad.toml", ov);
  } catch (const SceneError& e) {
    return e.problems();
  }
  return {};
}
bool has(const std::vector<SceneProblem>& ps, const std::string& key, const std::string& text, int line = -1) {
  for (const auto& p : ps)
    if (p.key == key && p.message.find(text) != std::string::npos && (line < 0 || p.loc.line == line)) return true;
  return false;
}
std::string dump(const std::vector<SceneProblem>& ps) {
  std::string s;
  for (const auto& p : ps) s += p.str() + "\n";
  return s;
}
}  // namespace

TEST_CASE("every class of bad input is reported with its location, key and what is allowed") {
  const std::string ok = wwtest::simple_scene(4);
  REQUIRE(problems_of(ok).empty());

  SECTION("syntax error names the line") {
    auto ps = problems_of("schema_version = 1\n[catenary\nkind = 1\n");
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].loc.line == 2);
    CHECK(ps[0].str().rfind("bad.toml:2:", 0) == 0);
  }
  SECTION("type, range, choice and unknown keys, all reported at once") {
    auto ps = problems_of(ok + "[run]\nspeed_kmh = \"fast\"\nmodel = \"fem\"\nelement_length_m = -1.0\nmodle = 1\n");
    INFO(dump(ps));
    CHECK(has(ps, "run.speed_kmh", "expected a number, got a string"));
    CHECK(has(ps, "run.model", "is not allowed (did you mean \"fe\"? one of \"stiffness\", \"string_modal\", \"fe\")"));
    CHECK(has(ps, "run.element_length_m", "out of range (a number >= 0.01 and <= 5 m)"));
    CHECK(has(ps, "run.modle", "unknown key (did you mean run.model?)"));
    CHECK(ps.size() == 4);
    // problems come in file order, each with FILE:LINE:COL
    for (std::size_t i = 1; i < ps.size(); ++i) CHECK(ps[i - 1].loc.line <= ps[i].loc.line);
    CHECK(ps[0].str().find("bad.toml:") == 0);
  }
  SECTION("integers where an integer is required") {
    auto ps = problems_of(ok + "[render]\nfps = 29.97\n");
    CHECK(has(ps, "render.fps", "29.97 is not an integer"));
  }
  SECTION("unknown table with a hint") {
    auto ps = problems_of(ok + "[catenary.contact_wir]\ntension_N = 1.0\n");
    INFO(dump(ps));
    CHECK(has(ps, "catenary.contact_wir", "unknown table (did you mean catenary.contact_wire?)"));
  }
  SECTION("droppers outside the span and unsorted") {
    auto ps = problems_of(ok, {{"catenary.droppers.positions_m", "[5.0, 3.0, 61.0]", ""}});
    INFO(dump(ps));
    CHECK(has(ps, "catenary.droppers.positions_m", "strictly increasing"));
    CHECK(has(ps, "catenary.droppers.positions_m", "not inside the span"));
    CHECK(ps[0].loc.file == "--set");
  }
  SECTION("pantograph arrays of unequal length") {
    auto ps = problems_of(ok, {{"pantograph[0].dampings_Ns_m", "[1.0]", ""}});
    CHECK(has(ps, "pantograph[0].dampings_Ns_m", "has 1 values but masses_kg has 2"));
  }
  SECTION("end stops and friction: one value per element, a stop needs a stiffness") {
    auto ps = problems_of(ok, {{"pantograph[0].friction_N", "[1.0]", ""},
                               {"pantograph[0].end_stop_gaps_up_m", "[0.01, 0.02, 0.03]", ""}});
    INFO(dump(ps));
    CHECK(has(ps, "pantograph[0].friction_N", "has 1 values but masses_kg has 2 (one per element"));
    CHECK(has(ps, "pantograph[0].end_stop_gaps_up_m", "has 3 values but masses_kg has 2"));
    ps = problems_of(ok, {{"pantograph[0].masses_kg", "[7.0, 9.0, 15.0]", ""},
                          {"pantograph[0].stiffnesses_N_m", "[7000.0, 0.0, 50.0]", ""},
                          {"pantograph[0].dampings_Ns_m", "[10.0, 0.0, 90.0]", ""},
                          {"pantograph[0].end_stop_gaps_down_m", "[0.0, 0.05, 0.0]", ""}});
    INFO(dump(ps));
    CHECK(has(ps, "pantograph[0].end_stop_gaps_down_m", "element 2 has a stop but no stiffness"));
    // the roof element's travel is the frame's height on the line: no stop there
    ps = problems_of(ok, {{"pantograph[0].end_stop_gaps_up_m", "[0.0, 0.05]", ""}});
    CHECK(has(ps, "pantograph[0].end_stop_gaps_up_m", "element 2 joins the last mass to the roof"));
    ps = problems_of(ok, {{"pantograph[0].friction_N", "[-1.0, 0.0]", ""}});
    CHECK(has(ps, "pantograph[0].friction_N", ""));
  }
  SECTION("window inside the run") {
    auto ps = problems_of(ok, {{"analysis.window_end_m", "500.0", ""}});
    CHECK(has(ps, "analysis.window_end_m", "the window ends after"));
    ps = problems_of(ok, {{"analysis.window_start_m", "100.0", ""}, {"run.start_m", "150.0", ""}});
    CHECK(has(ps, "analysis.window_start_m", "starts before the run"));
  }
  SECTION("speed below the wave speed") {
    auto ps = problems_of(ok, {{"run.speed_kmh", "450.0", ""}});
    INFO(dump(ps));
    CHECK(has(ps, "run.speed_kmh", "not below the contact-wire wave speed 438.2 km/h"));
  }
  SECTION("trailing pantograph must start on the line") {
    auto ps = problems_of(ok + "[[pantograph]]\nkind = \"constant_force\"\noffset_m = 50.0\n[run]\nstart_m = 10.0\n");
    INFO(dump(ps));
    CHECK(has(ps, "run.start_m", "before the first support"));
  }
  SECTION("the first pantograph leads") {
    auto ps = problems_of(ok, {{"pantograph[0].offset_m", "5.0", ""}});
    CHECK(has(ps, "pantograph[0].offset_m", "leading one"));
  }
  SECTION("keys that do not apply, and required keys missing") {
    auto ps = problems_of(ok + "[catenary.stitch_wire]\ntension_N = 3000.0\n");
    INFO(dump(ps));
    CHECK(has(ps, "catenary.stitch_wire.tension_N", "not used when catenary.kind is not stitched"));
    ps = problems_of(ok, {{"catenary.kind", "\"stitched\"", ""}});
    CHECK(has(ps, "catenary.stitch_wire.length_m", "missing (required"));
    ps = problems_of("[[pantograph]]\nkind = \"constant_force\"\n");
    CHECK(has(ps, "catenary.contact_wire.tension_N", "missing"));
  }
  SECTION("stitch wire consistency") {
    auto ps = problems_of(ok, {{"catenary.kind", "\"stitched\"", ""},
                               {"catenary.stitch_wire.tension_N", "3000.0", ""},
                               {"catenary.stitch_wire.mass_per_length_kg_m", "0.3", ""},
                               {"catenary.stitch_wire.length_m", "8.0", ""}});
    INFO(dump(ps));
    CHECK(has(ps, "catenary.stitch_wire.length_m", "falls on the dropper at 4 m") == false);
    CHECK(has(ps, "catenary.stitch_wire.length_m", "no dropper lies within"));
  }
  SECTION("overrides: bad path, bad value, no '='") {
    auto ps = problems_of(ok, {parse_override("pantograph[3].offset_m=1"), parse_override("run.speed_kmh=[1"),
                               parse_override("speed"), parse_override("run.sped_kmh=3")});
    INFO(dump(ps));
    CHECK(has(ps, "pantograph[3].offset_m", "the scene has no pantograph[3] (it has 1"));
    CHECK(has(ps, "run.speed_kmh", "cannot read '[1' as a TOML value"));
    CHECK(has(ps, "speed", "expected KEY=VALUE"));
    CHECK(has(ps, "run.sped_kmh", "did you mean run.speed_kmh?"));
    for (const auto& p : ps) CHECK(p.str().rfind("--set: error: ", 0) == 0);
  }
  SECTION("provenance marks") {
    auto ps = problems_of(ok + "[provenance]\n\"run.speed_kmh\" = \"from somewhere\"\n\"run.sped\" = \"[A] x\"\n");
    INFO(dump(ps));
    CHECK(has(ps, "provenance.run.speed_kmh", "provenance mark"));
    CHECK(has(ps, "provenance.run.sped", "names no scene key"));
  }
  SECTION("an unstable central-difference step is refused when the model is built") {
    const SceneDesc s =
        load_scene_text(ok, "bad.toml", {{"run.time_step_s", "0.01", ""}, {"contact.stiffness_N_m", "1e7", ""}});
    try {
      build_model(s);
      FAIL("no error");
    } catch (const SceneError& e) {
      INFO(dump(e.problems()));
      CHECK(has(e.problems(), "run.time_step_s", "stability limit"));
      CHECK(e.problems()[0].loc.file == "--set");
    }
  }
}

TEST_CASE("overrides replace values and report --set as their location") {
  const SceneDesc s =
      load_scene(wwtest::scene_path("en50318_2002_250.toml"),
                 {parse_override("run.speed_kmh=300"), parse_override("pantograph[0].masses_kg = [8.0, 14.0]"),
                  parse_override("catenary.droppers.positions_m=[5.0, 55.0]")});
  CHECK(s.run.speed_kmh == 300.0);
  CHECK(s.pantographs[0].masses_kg == std::vector<double>{8.0, 14.0});
  CHECK(s.catenary.droppers.positions_m.size() == 2);
  CHECK(s.locations.at("run.speed_kmh").file == "--set");
  CHECK(s.locations.at("catenary.span_length_m").line > 0);
}

TEST_CASE("derived defaults: window on the central two spans, run over the whole line") {
  const SceneDesc s = load_scene_text(wwtest::simple_scene(6), "x.toml");
  CHECK(s.run.start_m == 0.0);
  CHECK(s.run.end_m == 360.0);
  CHECK(s.analysis.window_start_m == 120.0);
  CHECK(s.analysis.window_end_m == 240.0);
  CHECK(s.name == "simple");
  CHECK(s.pantographs[0].name == "leading");
}

TEST_CASE("every shipped scene loads, carries provenance marks and builds") {
  for (const char* f :
       {"en50318_2002_250.toml", "en50318_2002_300.toml", "china_simple_dsa380.toml", "stitched_350.toml"}) {
    INFO(f);
    const SceneDesc s = load_scene(wwtest::scene_path(f));
    CHECK(s.provenance.size() >= 20);
    CHECK_NOTHROW(build_model(s));
  }
}

TEST_CASE("docs/scene-reference.md is the one the spec table generates") {
  const std::string committed = wwtest::read_file(std::string(WIREWAVE_SOURCE_DIR) + "/docs/scene-reference.md");
  INFO("regenerate with: build/wirewave scene-reference > docs/scene-reference.md");
  CHECK(committed == scene_reference_markdown());
  for (const auto& k : spec::keys()) CHECK(committed.find(k.key.substr(k.key.rfind('.') + 1)) != std::string::npos);
}

namespace {
// a line of a problem as printed: one line, no terminal control characters
bool one_clean_line(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7f) return false;
  return true;
}
}  // namespace

TEST_CASE("hostile nesting is refused before the TOML parser sees it, at the line where it gets too deep", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  // the parser recurses on each of these (and built 50 000 deep headers until the stack ran out)
  std::string header = "[a", dotted = "a", inline_table, arrays;
  for (int i = 1; i < 50000; ++i) header += ".a", dotted += ".a";
  for (int i = 0; i < 50000; ++i) inline_table += "{a=", arrays += "[";
  inline_table += "1" + std::string(50000, '}');
  arrays += "1" + std::string(50000, ']');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"table header", header + "]\nx = 1\n"},
      {"dotted key", dotted + " = 1\n"},
      {"inline tables", "x = " + inline_table + "\n"},
      {"arrays", "x = " + arrays + "\n"},
      {"arrays over several lines, after a string and a comment that look deep",
       "s = \"[[[[{{{{\"\nt = '''\n[[[[\n'''\n# [[[[[[[[[[[[[[[[[[[[\nx = [\n" + arrays + "\n]\n"},
  };
  for (const auto& [what, deep] : cases) {
    INFO(what);
    auto ps = problems_of("schema_version = 1\n" + deep + ok);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].key == "(nesting)");
    CHECK(ps[0].message.find("nested deeper than 16") != std::string::npos);
    CHECK(ps[0].loc.line >= 2);
  }
  // the 17th part of a header is where the limit is crossed: "[a" then ".a" sixteen times
  auto ps = problems_of("schema_version = 1\n" + header + "]\n");
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].loc.line == 2);
  CHECK(ps[0].loc.column == 34);
  // a real scene's nesting, and strings or comments full of brackets, are not counted
  CHECK(problems_of(ok + "[provenance]\ncatenary.supports.steady_arm_mass_kg = \"[A] [[[[[[[[[[[[[[[[[[ x\"\n"
                         "# {{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{\n"
                         "\"pantograph[0].masses_kg\" = '''[S] ]]]]]]]]]]]]\n[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[['''\n")
            .empty());
  // an override is held to the same limit (and to one value)
  ps = problems_of(ok, {{"run.speed_kmh", arrays, ""}, {"run.end_m", "100.0\n[a]\nb = 1", ""}});
  INFO(dump(ps));
  CHECK(has(ps, "run.speed_kmh", "nested deeper than 16"));
  CHECK(has(ps, "run.end_m", "as one TOML value"));
  std::string path = "a";
  for (int i = 0; i < 20; ++i) path += ".a";
  CHECK(has(problems_of(ok, {{path, "1", ""}}), path, "more than 16 parts"));
}

TEST_CASE("a deep [provenance] is refused in one pass; nested and quoted forms both still read", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  std::string deep = "[provenance]\na";
  for (int i = 1; i < 20000; ++i) deep += ".a";
  auto ps = problems_of(ok + deep + " = \"[A] x\"\n");
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "(nesting)");
  CHECK(ps[0].loc.line > 1);
  // a table per part, a dotted key, a quoted key: the same provenance
  const SceneDesc s = load_scene_text(ok + "[provenance]\n\"run.speed_kmh\" = \"[A] quoted\"\n"
                                           "catenary.span_length_m = \"[S] dotted\"\n"
                                           "[provenance.catenary.contact_wire]\ntension_N = \"[P] table\"\n",
                                      "p.toml");
  CHECK(s.provenance.at("run.speed_kmh") == "[A] quoted");
  CHECK(s.provenance.at("catenary.span_length_m") == "[S] dotted");
  CHECK(s.provenance.at("catenary.contact_wire.tension_N") == "[P] table");
  // the same key twice (quoted and dotted) is refused, not silently overridden
  ps = problems_of(ok + "[provenance]\n\"run.speed_kmh\" = \"[A] one\"\nrun.speed_kmh = \"[A] two\"\n");
  INFO(dump(ps));
  CHECK(has(ps, "provenance.run.speed_kmh", "given twice"));
  // a part longer than any key names none, and is not echoed whole
  ps = problems_of(ok + "[provenance]\n\"" + std::string(100000, 'q') + "\" = \"[A] x\"\n");
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key.size() < 200);
}

TEST_CASE("a scene file over 4 MiB is refused at the line where the limit is crossed", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  // 60 000 comment lines of 79 bytes: the limit falls inside line 53 093
  std::string big = ok;
  const std::size_t ok_lines = static_cast<std::size_t>(std::count(ok.begin(), ok.end(), '\n'));
  while (big.size() <= spec::kMaxSceneBytes) big += "#" + std::string(77, '-') + "\n";
  auto ps = problems_of(big);
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "(file)");
  CHECK(ps[0].message.find("at most 4194304 bytes") != std::string::npos);
  CHECK(ps[0].loc.line == static_cast<int>(ok_lines + (spec::kMaxSceneBytes - ok.size()) / 79 + 1));
  // exactly at the limit is still read
  std::string at_limit = ok + "#";
  at_limit += std::string(spec::kMaxSceneBytes - at_limit.size(), '-');
  CHECK(problems_of(at_limit).empty());
}

TEST_CASE("a quoted key name with a dot is refused: it would silently override the key of its table", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  auto ps = problems_of("\"run.speed_kmh\" = 300.0\n" + ok + "[run]\nspeed_kmh = 200.0\n");
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].key == "\"run.speed_kmh\"");
  CHECK(ps[0].loc.line == 1);
  CHECK(ps[0].message.find("write it unquoted, run.speed_kmh = ..., or speed_kmh = ... in [run]") != std::string::npos);
  // at any level, and names with brackets (which would pose as a pantograph's index)
  ps = problems_of(ok + "[run]\n\"x.speed_kmh\" = 1.0\n[\"pantograph[0]\"]\nstatic_force_N = 1.0\n");
  INFO(dump(ps));
  CHECK(has(ps, "run.\"x.speed_kmh\"", "in [run.x]"));
  CHECK(has(ps, "\"pantograph[0]\"", "a key name with [ or ]"));
  CHECK(ps.size() == 2);
}

TEST_CASE("problems of keys not in the file are located at their table, or at line 1", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  SECTION("a required key missing with its table") {
    auto ps = problems_of("schema_version = 1\n[[pantograph]]\nkind = \"constant_force\"\n");
    INFO(dump(ps));
    REQUIRE(has(ps, "catenary.contact_wire.tension_N", "the file has no [catenary.contact_wire] table"));
    for (const auto& p : ps) CHECK(p.loc.line > 0);
    ps = problems_of("[catenary]\nspan_count = 4\n[[pantograph]]\nkind = \"constant_force\"\n");
    INFO(dump(ps));
    CHECK(has(ps, "catenary.contact_wire.tension_N", "missing", 1));
  }
  SECTION("a consistency problem of a defaulted key") {
    // 5 kN on 1.35 kg/m carries waves at 219 km/h, below the default 250 km/h
    std::string slow = ok;
    slow.replace(slow.find("tension_N = 20000.0"), 19, "tension_N = 5000.0");
    auto ps = problems_of(slow);
    INFO(dump(ps));
    REQUIRE(has(ps, "run.speed_kmh", "not below the contact-wire wave speed"));
    CHECK(has(ps, "run.speed_kmh", "(not in the file: the default)", 1));
    ps = problems_of(slow + "[run]\nmodel = \"stiffness\"\n");
    CHECK(has(ps, "run.speed_kmh", "wave speed", static_cast<int>(std::count(slow.begin(), slow.end(), '\n')) + 1));
    // the model's checks too: the default step against a very stiff contact spring
    const SceneDesc s = load_scene_text(ok + "[contact]\nstiffness_N_m = 1e9\n", "stiff.toml");
    try {
      build_model(s);
      FAIL("no error");
    } catch (const SceneError& e) {
      INFO(dump(e.problems()));
      REQUIRE(has(e.problems(), "run.time_step_s", "stability limit"));
      for (const auto& p : e.problems()) CHECK(p.loc.line > 0);
    }
  }
  SECTION("no pantograph") {
    std::string none = ok.substr(0, ok.find("[[pantograph]]"));
    auto ps = problems_of(none);
    INFO(dump(ps));
    REQUIRE(ps.size() == 1);
    CHECK(has(ps, "pantograph", "at least one [[pantograph]]", 1));
    CHECK(ps[0].str().rfind("bad.toml:1:1: error: pantograph: ", 0) == 0);
  }
  SECTION("every problem of a scene file has a line, those of --set say --set") {
    auto ps = problems_of("[catenary]\nkind = \"stitched\"\n",
                          {{"run.speed_kmh", "2000.0", ""}, {"run.modes", "{a = 1}", ""}});
    INFO(dump(ps));
    REQUIRE(ps.size() > 3);
    for (const auto& p : ps) CHECK((p.loc.file == "--set" ? p.loc.line == 0 : p.loc.line > 0));
    CHECK(has(ps, "run.speed_kmh", "out of range"));
    CHECK(has(ps, "run.modes", "expected an integer, got a table"));
  }
}

TEST_CASE("values echoed in messages cannot forge lines or reach the terminal, and are shortened", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  // a choice with a newline, an ESC sequence, a C1 CSI and DEL; a key name with a newline
  const std::string forged = "fe\\nbad.toml:1:1: error: run.model: forged\\u001b[31m red \\u009b2J\\u007f";
  auto ps = problems_of(ok + "[run]\nmodel = \"" + forged + "\"\n\"x\\ny\\u001b\" = 1\n");
  INFO(dump(ps));
  REQUIRE(ps.size() == 2);
  for (const auto& p : ps) {
    CHECK(p.message.find('\n') == std::string::npos);
    CHECK(p.message.find('\x1b') == std::string::npos);
    CHECK(p.key.find('\n') == std::string::npos);
    CHECK(one_clean_line(p.str()));
  }
  CHECK(has(ps, "run.model",
            "\"fe\\nbad.toml:1:1: error: run.model: forged\\x1b[31m red \\u009b2J\\x7f\" is not allowed"));
  CHECK(has(ps, "run.x\\ny\\x1b", "unknown key"));
  // a long value: its start and its size
  ps = problems_of(ok + "[run]\nmodel = \"" + std::string(5000, 'z') + "\"\n");
  REQUIRE(ps.size() == 1);
  CHECK(ps[0].message.find(std::string(60, 'z') + "... (5000 bytes)\" is not allowed") != std::string::npos);
  CHECK(ps[0].message.size() < 200);
  // an override's value and key alike
  ps = problems_of(ok, {{"run.model", "\"a\\u001bb\"", ""}, {"run.x\x1b[2J", "1", ""}});
  INFO(dump(ps));
  for (const auto& p : ps) CHECK(one_clean_line(p.str()));
  CHECK(spec::echo("\xff\xc0\x8a ok \xe2\x82\xac") == "\\xff\\xc0\\x8a ok \xe2\x82\xac");
}

TEST_CASE("nan and inf are refused as not finite, from the file and from --set", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  auto ps = problems_of(ok, {parse_override("run.speed_kmh=nan")});
  INFO(dump(ps));
  REQUIRE(ps.size() == 1);
  CHECK(has(ps, "run.speed_kmh", "nan is not a finite number (nan and inf are not allowed; a number >= 1"));
  CHECK_FALSE(has(ps, "run.speed_kmh", "got a number"));
  ps = problems_of(ok + "[run]\nspeed_kmh = -inf\nend_m = inf\n[contact]\nstiffness_N_m = +nan\n");
  INFO(dump(ps));
  CHECK(has(ps, "run.speed_kmh", "-inf is not a finite number", -1));
  CHECK(has(ps, "run.end_m", "inf is not a finite number"));
  CHECK(has(ps, "contact.stiffness_N_m", "nan is not a finite number"));
  ps = problems_of(ok, {{"pantograph[0].masses_kg", "[7.0, nan]", ""}});
  CHECK(has(ps, "pantograph[0].masses_kg", "element nan is not a finite number"));
}

TEST_CASE("a huge unknown key gets no suggestion, and is answered without comparing it", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  const std::string huge(100000, 'k');
  auto ps = problems_of(ok + "[run]\n" + huge + " = 1\n[" + huge + "]\n");
  INFO(dump(ps));
  REQUIRE(ps.size() == 2);
  CHECK(has(ps, "run." + std::string(116, 'k') + "... (100004 bytes)", "unknown key (see docs/scene-reference.md)"));
  CHECK(ps[1].message == "unknown table");
  for (const auto& p : ps) CHECK(p.str().size() < 300);
  // by construction: a name over twice the longest key is not compared (the edit distance is quadratic)
  CHECK(spec::closest_key(std::string(2 * spec::longest_key() + 1, 'k')).empty());
  CHECK(spec::closest_key("run.speed_kmhh") == "run.speed_kmh");
}

TEST_CASE("a million-element array gives one bounded problem, not one per element", "[scene]") {
  std::string text = wwtest::simple_scene(4);
  std::string many = "[1";
  for (int i = 1; i < 1000000; ++i) many += ",1";
  many += "]";
  const auto at = text.find("[5.0, 10.5");
  text.replace(at, text.find(']', at) + 1 - at, many);
  auto ps = problems_of(text);
  INFO(dump(ps).substr(0, 2000));
  REQUIRE(ps.size() == 1);
  CHECK(has(ps, "catenary.droppers.positions_m", "has 1000000 elements (an array of 1 to 1000 numbers"));
  CHECK(ps[0].str().size() < 300);
  // within the size, many droppers out of order or outside the span: one problem of each kind
  std::string hundreds = "[";
  for (int i = 0; i < 500; ++i) hundreds += std::string(i ? ", " : "") + (i % 2 ? "70.0" : "1.0");
  ps = problems_of(wwtest::simple_scene(4), {{"catenary.droppers.positions_m", hundreds + "]", ""}});
  INFO(dump(ps));
  REQUIRE(ps.size() == 2);
  CHECK(has(ps, "catenary.droppers.positions_m", "dropper at 70 m and 249 more are not inside the span"));
  CHECK(has(ps, "catenary.droppers.positions_m", "(70 is followed by 1 and 248 more)"));
}

TEST_CASE("names and free text have a bounded length; speed a physical lower bound", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  const std::string huge(1 << 20, 'n');
  auto ps = problems_of("name = \"" + huge + "\"\ndescription = \"" + huge + "\"\n" + ok.substr(ok.find("[catenary]")) +
                        "name = \"" + huge + "\"\n");
  INFO(dump(ps).substr(0, 2000));
  REQUIRE(ps.size() == 3);
  CHECK(has(ps, "name", "... (1048576 bytes)\" is too long (a string of at most 256 bytes)"));
  CHECK(has(ps, "description", "is too long (a string of at most 4096 bytes)"));
  CHECK(has(ps, "pantograph[0].name", "is too long (a string of at most 256 bytes)"));
  for (const auto& p : ps) CHECK(p.str().size() < 300);
  CHECK(problems_of("name = \"" + std::string(256, 'n') + "\"\n" + ok.substr(ok.find("[catenary]"))).empty());
  // 1e-300 km/h would take 1e300 steps; below walking pace is refused
  ps = problems_of(ok, {{"run.speed_kmh", "1e-300", ""}});
  CHECK(has(ps, "run.speed_kmh", "1e-300 is out of range (a number >= 1 and <= 1000 km/h)"));
  CHECK(problems_of(ok, {{"run.speed_kmh", "1.0", ""}}).empty());
}

TEST_CASE("a wide hostile scene costs a bounded answer: pantographs and problems are capped", "[scene]") {
  const std::string ok = wwtest::simple_scene(4);
  // 250 000 empty [[pantograph]] tables: refused as a whole past the 64th, not key by key
  std::string many = ok;
  for (int i = 0; i < 250000; ++i) many += "[[pantograph]]\n";
  auto ps = problems_of(many);
  REQUIRE_FALSE(ps.empty());
  CHECK(has(ps, "pantograph", "the scene has 250001 [[pantograph]] tables (at most 64",
            static_cast<int>(std::count(ok.begin(), ok.end(), '\n')) + 64));
  CHECK(ps.size() < 300);
  // 5000 unknown keys: the first 1000 problems, then how many more
  std::string keys = ok + "[run]\n";
  for (int i = 0; i < 5000; ++i) keys += "k" + std::to_string(i) + " = 1\n";
  ps = problems_of(keys);
  REQUIRE(ps.size() == spec::kMaxProblems + 1);
  CHECK(ps.back().key == "(more)");
  CHECK(ps.back().message.find("4000 more problems not listed") == 0);
  CHECK(ps.back().loc.line > 0);
}
