// The step API: one step() for every model, checked against simulate(), against itself after a
// checkpoint, and against momentum balance with a caller's force on the head.
#include <catch2/catch.hpp>
#include <cmath>

#include "../helpers.h"
#include "wirewave/metrics.h"
#include "wirewave/simulate.h"
#include "wirewave/step.h"

using namespace wirewave;

namespace {
// the EN 50318 250 km/h scene on one model, shortened to about 3 spans of travel
Model en50318_on(const char* model, std::vector<Override> more = {}) {
  std::vector<Override> ov = {{"run.model", model, ""},
                              {"run.start_m", "240.0", ""},
                              {"run.end_m", "420.0", ""},
                              {"analysis.window_start_m", "240.0", ""},
                              {"analysis.window_end_m", "420.0", ""}};
  ov.insert(ov.end(), more.begin(), more.end());
  return build_model(load_scene(wwtest::scene_path("en50318_2002_250.toml"), ov));
}
const char* const kModels[] = {"\"stiffness\"", "\"string_modal\"", "\"fe\""};

// two states hold the same value, bit for bit (the scratch is not part of it)
bool same_value(const State& a, const State& b) {
  bool same = a.step == b.step && a.time_s == b.time_s && a.contact_force_N == b.contact_force_N && a.wire == b.wire &&
              a.wire_rate == b.wire_rate && a.wire_effective_load == b.wire_effective_load &&
              a.contact_active == b.contact_active && a.dropper_slack == b.dropper_slack &&
              a.dropper_force_change_N == b.dropper_force_change_N && a.min_dropper_force_N == b.min_dropper_force_N &&
              a.chains.size() == b.chains.size();
  for (std::size_t i = 0; same && i < a.chains.size(); ++i)
    same = a.chains[i].y == b.chains[i].y && a.chains[i].v == b.chains[i].v && a.chains[i].a == b.chains[i].a &&
           a.chains[i].y_prev == b.chains[i].y_prev && a.chains[i].contact_force_N == b.chains[i].contact_force_N;
  return same;
}
}  // namespace

TEST_CASE("step: a hand-driven loop gives simulate()'s contact forces exactly, on every model") {
  for (const char* model : kModels) {
    INFO(model);
    const Model m = en50318_on(model);
    const Recording rec = simulate(m);
    State s = initial_state(m);
    std::size_t sample = 0;
    bool all_equal = true;
    while (true) {
      if (s.step % m.record_every() == 0) {
        all_equal = all_equal && s.contact_force_N[0] == rec.pantographs[0].contact_force_N[sample] &&
                    wire_uplift_at_head_m(m, s, 0) == rec.pantographs[0].wire_uplift_m[sample];
        ++sample;
      }
      if (s.step == m.steps()) break;
      step(m, s);
    }
    CHECK(all_equal);
    CHECK(sample == rec.time_s.size());
    CHECK(s.time_s == m.time_step_s() * static_cast<double>(m.steps()));
  }
}

TEST_CASE("step: a copied State resumes bit for bit (checkpoint and restart), on every model") {
  for (const char* model : kModels) {
    INFO(model);
    const Model m = en50318_on(model);
    State s = initial_state(m);
    for (int k = 0; k < 700; ++k) step(m, s);
    State checkpoint = s;  // its scratch starts empty: results must not depend on it
    for (int k = 0; k < 900; ++k) {
      step(m, s);
      step(m, checkpoint);
    }
    CHECK(same_value(s, checkpoint));
    // and a copy of the Model steps a State the same way (its parts are shared)
    const Model copy = m;
    State a = initial_state(m), b = initial_state(copy);
    for (int k = 0; k < 300; ++k) {
      step(m, a);
      step(copy, b);
    }
    CHECK(same_value(a, b));
  }
}

TEST_CASE("step: a copied State resumes bit for bit with the fe model's moving window") {
  // 16 spans of 60 m at 300 km/h, the window 0.75 x 273 m behind and 273 m ahead: it cuts the line
  // at both ends and moves every 27 m; the copy is taken between two moves and resumes there
  auto line = [](const char* window_s) {
    return build_model(
        load_scene(wwtest::scene_path("en50318_2002_300.toml"), {{"run.model", "\"fe\"", ""},
                                                                 {"catenary.span_count", "16", ""},
                                                                 {"run.start_m", "300.0", ""},
                                                                 {"run.end_m", "600.0", ""},
                                                                 {"analysis.window_start_m", "300.0", ""},
                                                                 {"analysis.window_end_m", "600.0", ""},
                                                                 {"run.moving_window_s", window_s, ""}}));
  };
  const Model m = line("7.0");
  State s = initial_state(m);
  for (int k = 0; k < 1000; ++k) step(m, s);
  State checkpoint = s;
  for (int k = 0; k < 1500; ++k) {
    step(m, s);
    step(m, checkpoint);
  }
  CHECK(same_value(s, checkpoint));
  // and the window did cut the line: the whole line's run differs
  const Model whole = line("0.0");
  State w = initial_state(whole);
  for (int k = 0; k < 2500; ++k) step(whole, w);
  CHECK(w.wire != s.wire);
}

TEST_CASE("step: a caller's force on the head acts exactly as the same aerodynamic uplift") {
  // two models that differ only in the aerodynamic force on the head (c0 + dF), stepped from the
  // same state: the one without it but with the caller's dF follows the other to round-off
  // (1e-9 relative: F0 + (a + dF) and (F0 + a) + dF differ in the last bit)
  const double dF = 25.0;
  for (const char* model : kModels) {
    INFO(model);
    const Model plain = en50318_on(model, {{"pantograph[0].aero_force_N", "[5.0, 0.0, 0.0]", ""}});
    const Model aero = en50318_on(model, {{"pantograph[0].aero_force_N", "[30.0, 0.0, 0.0]", ""}});
    State pushed = initial_state(aero), reference = pushed;
    pushed.external_force_N = {{dF}};
    double worst = 0, scale = 0;
    for (int k = 0; k < 3000; ++k) {
      step(plain, pushed);
      step(aero, reference);
      worst = std::max(worst, std::abs(pushed.contact_force_N[0] - reference.contact_force_N[0]));
      scale = std::max(scale, std::abs(reference.contact_force_N[0]));
    }
    INFO("largest difference " << worst << " N of forces up to " << scale << " N");
    CHECK(worst <= 1e-9 * scale);
    // and the force is felt: without it the run differs by far more than round-off
    State unpushed = initial_state(aero), again = initial_state(aero);
    double apart = 0;
    for (int k = 0; k < 3000; ++k) {
      step(plain, unpushed);
      step(aero, again);
      apart = std::max(apart, std::abs(unpushed.contact_force_N[0] - again.contact_force_N[0]));
    }
    CHECK(apart > 1.0);
  }
}

TEST_CASE("step: no external force is the same as an explicit zero, and forces on lower masses act too") {
  const Model m = en50318_on("\"fe\"");
  State a = initial_state(m), b = initial_state(m), c = initial_state(m);
  b.external_force_N = {{0.0, 0.0}};
  c.external_force_N = {{0.0, 10.0}};  // on the frame mass: it reaches the head through the chain
  for (int k = 0; k < 2000; ++k) {
    step(m, a);
    step(m, b);
    step(m, c);
  }
  CHECK(same_value(a, b));
  CHECK(c.contact_force_N[0] != a.contact_force_N[0]);
}

TEST_CASE("build_model: a constant Model; misuse of the Newmark-only chain calls is refused") {
  const Model m = en50318_on("\"stiffness\"");  // central difference by default
  State s = initial_state(m);
  REQUIRE(m.integrator() == IntegratorKind::CentralDifference);
  ContactPoint c;
  CHECK_THROWS_AS(m.chain(0)->predict(s.chains[0], c), std::logic_error);
}
