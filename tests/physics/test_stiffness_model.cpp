// The stiffness model end to end: quasi-static limits against closed forms, contact loss,
// several pantographs, convergence in dt, agreement of the integrators, divergence detection.
#include <catch2/catch.hpp>
#include <cmath>

#include "../helpers.h"
#include "wirewave/metrics.h"
#include "wirewave/simulate.h"
#include "wirewave/step.h"

using namespace wirewave;

namespace {
using Run = wwtest::SimRun;
using wwtest::run_scene;
// the EN 50318 scene on the stiffness model, with its stations every 0.25 m
Run run_en50318(std::vector<Override> ov = {}) {
  ov.insert(ov.begin(), {{"run.model", "\"stiffness\"", ""}, {"run.element_length_m", "0.25", ""}});
  return run_scene(load_scene(wwtest::scene_path("en50318_2002_250.toml"), ov));
}
}  // namespace

TEST_CASE("constant force on a single wire: uplift under the load is x (L - x) F / (T L)") {
  const double L = 60.0, T = 20000.0, F = 100.0;
  const SceneDesc s = load_scene_text(
      wwtest::single_wire_scene(L, T, 1.35, 1e-3, "[[pantograph]]\nkind = \"constant_force\"\nstatic_force_N = 100.0\n",
                                "[run]\nspeed_kmh = 100.0\nelement_length_m = 0.1\n"),
      "wire.toml");
  const Run r = run_scene(s);
  const auto& tr = r.rec.pantographs[0];
  const double peak = F * L / (4 * T);
  for (std::size_t k = 0; k < tr.position_m.size(); ++k) {
    const double x = tr.position_m[k];
    CHECK(std::abs(tr.wire_uplift_m[k] - F * x * (L - x) / (T * L)) < 1e-3 * peak);
    CHECK(tr.contact_force_N[k] == F);
  }
}

TEST_CASE("slow lumped pantograph: the contact force is the static split F0 k_w / (k1 + k_w)") {
  // one mass on a roof spring k1 = 300 N/m; single wire with closed-form e(x) = x (L - x) / (T L)
  const double L = 60.0, T = 20000.0, F0 = 120.0, k1 = 300.0, kc = 50000.0;
  const SceneDesc s =
      load_scene_text(wwtest::single_wire_scene(
                          L, T, 1.35, 1e-3,
                          "[[pantograph]]\nstatic_force_N = 120.0\nmasses_kg = [10.0]\nstiffnesses_N_m = [300.0]\n"
                          "dampings_Ns_m = [200.0]\n",
                          "[run]\nspeed_kmh = 2.0\nelement_length_m = 0.1\ntime_step_s = 1e-3\n"),
                      "slow.toml");
  const Run r = run_scene(s);
  const auto& tr = r.rec.pantographs[0];
  int checked = 0;
  for (std::size_t k = 0; k < tr.position_m.size(); k += 500) {
    const double x = tr.position_m[k];
    if (x < 5.0 || x > 55.0) continue;
    const double kw = 1.0 / (x * (L - x) / (T * L) + 1.0 / kc);
    CHECK(tr.contact_force_N[k] == Approx(F0 * kw / (k1 + kw)).epsilon(0.005));
    ++checked;
  }
  CHECK(checked > 50);
}

TEST_CASE("several pantographs: each runs on its own k_w(x); the leading one is unchanged by a trailing one") {
  const Run single = run_en50318({{"run.start_m", "120.0", ""}});
  const SceneDesc two = load_scene(
      wwtest::scene_path("en50318_2002_250.toml"),
      {{"run.model", "\"stiffness\"", ""}, {"run.element_length_m", "0.25", ""}, {"run.start_m", "120.0", ""}});
  SceneDesc s2 = two;
  PantographDesc trailing = s2.pantographs[0];
  trailing.name = "trailing";
  trailing.offset_m = 120.0;  // two spans: on a periodic line it meets the same k_w(x)
  s2.pantographs.push_back(trailing);
  const Run both = run_scene(s2);
  REQUIRE(both.metrics.pantographs.size() == 2);
  CHECK(both.metrics.pantographs[0].mean_force_N == Approx(single.metrics.pantographs[0].mean_force_N).epsilon(1e-12));
  CHECK(both.metrics.pantographs[0].std_force_N == Approx(single.metrics.pantographs[0].std_force_N).epsilon(1e-12));
  // the trailing pantograph passes the window two spans later over identical spans
  CHECK(both.metrics.pantographs[1].std_force_N == Approx(single.metrics.pantographs[0].std_force_N).epsilon(0.01));
  CHECK(both.rec.pantographs[1].position_m[0] == Approx(0.0).margin(1e-12));
}

TEST_CASE("contact is lost when the head would pull, never negative") {
  const Run r = run_en50318({{"pantograph[0].static_force_N", "25.0", ""},
                             {"run.speed_kmh", "300.0", ""},
                             {"pantograph[0].dampings_Ns_m", "[0.0, 5.0]", ""}});
  const auto& pm = r.metrics.pantographs[0];
  CHECK(pm.contact_loss_percent > 1.0);
  double min_raw = 1e300;
  for (double f : r.rec.pantographs[0].contact_force_N) min_raw = std::min(min_raw, f);
  CHECK(min_raw == 0.0);
  // while the head is off the wire it is below the wire's static height
  const auto& tr = r.rec.pantographs[0];
  for (std::size_t k = 0; k < tr.contact_force_N.size(); ++k)
    if (tr.contact_force_N[k] == 0.0) CHECK(tr.head_displacement_m[k] <= 1e-12);
}

TEST_CASE("statistics converge as dt is halved, and the two integrators agree") {
  const Run a = run_en50318({{"run.time_step_s", "4e-4", ""}});
  const Run b = run_en50318({{"run.time_step_s", "2e-4", ""}});
  const Run c = run_en50318({{"run.time_step_s", "1e-4", ""}});
  const Run nm = run_en50318({{"run.time_step_s", "1e-4", ""}, {"run.integrator", "\"newmark\"", ""}});
  const auto sd = [](const Run& r) { return r.metrics.pantographs[0].std_force_N; };
  const auto fm = [](const Run& r) { return r.metrics.pantographs[0].mean_force_N; };
  INFO("sigma at dt 4e-4, 2e-4, 1e-4: " << sd(a) << " " << sd(b) << " " << sd(c) << ", Newmark " << sd(nm));
  // tolerance: the model samples e(x) on 0.25 m stations; 0.2 % is far above the step error left
  CHECK(std::abs(sd(c) - sd(b)) < 0.002 * sd(c));
  CHECK(std::abs(sd(c) - sd(b)) <= std::abs(sd(b) - sd(a)) + 1e-9);
  CHECK(std::abs(fm(c) - fm(b)) < 0.002 * fm(c));
  CHECK(sd(nm) == Approx(sd(c)).epsilon(0.002));
  CHECK(fm(nm) == Approx(fm(c)).epsilon(0.002));
}

TEST_CASE("support uplift: a constant force passing a steady arm lifts it by F / (k_s + 2 T / L)") {
  // two string spans on a steady-arm spring k_s: the support's stiffness is k_s plus T/L per side
  const double L = 60.0, T = 20000.0, F = 150.0, ks = 2000.0;
  std::string text =
      wwtest::single_wire_scene(L, T, 1.35, 1e-3, "[[pantograph]]\nkind = \"constant_force\"\nstatic_force_N = 150.0\n",
                                "[run]\nspeed_kmh = 100.0\nelement_length_m = 0.1\n"
                                "[catenary.supports]\nsteady_arm_stiffness_N_m = 2000.0\n");
  text.replace(text.find("span_count = 1"), 14, "span_count = 2");
  const Run r = run_scene(load_scene_text(text, "two-spans.toml"));
  REQUIRE(r.rec.support_x_m.size() == 1);
  CHECK(r.rec.support_x_m[0] == Approx(60.0));
  CHECK(r.metrics.pantographs[0].max_support_uplift_m == Approx(F / (ks + 2 * T / L)).epsilon(0.002));
}

TEST_CASE("a run that diverges says so: the energy bound, and a number that is not finite") {
  for (const char* model : {"\"stiffness\"", "\"string_modal\"", "\"fe\""}) {
    INFO(model);
    const SceneDesc s = load_scene(wwtest::scene_path("en50318_2002_250.toml"), {{"run.model", model, ""}});
    const Model m = build_model(s);
    // a force on the head that doubles every step: the motion's energy passes the bound within
    // the first energy check (128 steps), long before the run's end
    State st = initial_state(m);
    double f = 1.0;
    try {
      for (int k = 0; k < 1000; ++k) {
        st.external_force_N = {{f}};
        f *= 2.0;
        step(m, st);
      }
      FAIL("no divergence reported");
    } catch (const RunError& e) {
      CHECK(std::string(e.what()).find("diverged") != std::string::npos);
      CHECK(std::string(e.what()).find("energy") != std::string::npos);
      CHECK(st.step < 200);
    }
    // a force that is not a number: caught at the step it enters
    State nan_state = initial_state(m);
    nan_state.external_force_N = {{std::nan("")}};
    CHECK_THROWS_AS(step(m, nan_state), RunError);
    CHECK(nan_state.step == 0);
    // and a healthy run is below the bound all along
    CHECK(std::abs(energy_J(m, initial_state(m))) < divergence_energy_J(m, initial_state(m)));
    // forces that do not fit the pantograph are refused, not ignored
    State wrong = initial_state(m);
    wrong.external_force_N = {{1.0, 2.0, 3.0}};  // two masses
    CHECK_THROWS_AS(step(m, wrong), std::invalid_argument);
    wrong.external_force_N = {{1.0}, {1.0}};  // one pantograph
    CHECK_THROWS_AS(step(m, wrong), std::invalid_argument);
  }
}
