// One validated path to a scene: finish_scene() runs a SceneDesc built in code through the loader
// itself, and build_model() takes nothing else.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "../helpers.h"
#include "scene/spec.h"
#include "wirewave/model.h"
#include "wirewave/simulate.h"

using namespace wirewave;

namespace {
// a simple catenary written in code, as an embedder would (values of the EN 50318 scene)
SceneDesc scene_in_code() {
  SceneDesc s;
  s.name = "in code";
  s.catenary.span_count = 6;
  s.catenary.contact_wire = {20000.0, 1.35, 195.0, 0.0};
  s.catenary.messenger_wire = {16000.0, 1.07, 131.0, 0.0};
  s.catenary.droppers.positions_m = {4.5, 10.25, 16.0, 21.75, 27.5, 33.25, 39.0, 44.75, 50.5, 55.5};
  s.catenary.droppers.stiffness_N_m = 1e5;
  s.catenary.supports.steady_arm_stiffness_N_m = 0.0;
  PantographDesc p;
  p.masses_kg = {7.2, 15.0};
  p.stiffnesses_N_m = {4200.0, 50.0};
  p.dampings_Ns_m = {10.0, 90.0};
  s.pantographs.push_back(p);
  return s;
}
}  // namespace

TEST_CASE("finish_scene: a scene built in code runs as its file would, with the derived defaults") {
  const SceneDesc raw = scene_in_code();
  // not through the loader: refused, instead of a silent one-step run over an empty window
  CHECK_THROWS_AS(build_model(raw), std::invalid_argument);
  const SceneDesc s = finish_scene(raw);
  CHECK(is_finished(s));
  CHECK(s.run.end_m > s.run.start_m);
  CHECK(s.analysis.window_end_m > s.analysis.window_start_m);
  CHECK(s.pantographs[0].name == "leading");
  const Model m = build_model(s);
  CHECK(m.steps() > 1000);
  // the same as loading its text from a file
  const SceneDesc from_file = load_scene_text(scene_text(raw), "in-code.toml");
  CHECK(scene_text(from_file) == scene_text(s));
  CHECK(s.defaulted_keys == from_file.defaulted_keys);
}

TEST_CASE("finish_scene: the loader's checks and messages, located in the scene's text") {
  SceneDesc raw = scene_in_code();
  raw.catenary.contact_wire.tension_N = -5.0;
  raw.pantographs[0].masses_kg = {7.2};  // one mass, two springs
  std::vector<SceneProblem> in_code, in_file;
  try {
    finish_scene(raw, "probe");
  } catch (const SceneError& e) {
    in_code = e.problems();
  }
  try {
    load_scene_text(scene_text(raw), "probe");
  } catch (const SceneError& e) {
    in_file = e.problems();
  }
  REQUIRE(!in_code.empty());
  REQUIRE(in_code.size() == in_file.size());
  for (std::size_t i = 0; i < in_code.size(); ++i) {
    CHECK(in_code[i].str() == in_file[i].str());
    CHECK(in_code[i].loc.file == "probe");
    CHECK(in_code[i].loc.line > 0);
  }
  CHECK(in_code[0].key == "catenary.contact_wire.tension_N");
}

TEST_CASE("finish_scene: a scene changed after validation is refused until validated again") {
  SceneDesc s = load_scene(wwtest::scene_path("en50318_2002_250.toml"));
  CHECK_NOTHROW(build_model(s));
  s.run.speed_kmh = 320.0;
  CHECK_THROWS_AS(build_model(s), std::invalid_argument);
  CHECK_NOTHROW(build_model(finish_scene(s)));
  // derived keys follow a change: a longer line ends on its own last support
  SceneDesc longer = load_scene(wwtest::scene_path("paper_simple_single_250.toml"));
  const double old_end = longer.run.end_m;
  longer.catenary.span_count += 4;
  const SceneDesc refinished = finish_scene(longer);
  CHECK(refinished.run.end_m > old_end);
  CHECK(refinished.run.end_m ==
        Approx(load_scene(wwtest::scene_path("paper_simple_single_250.toml"),
                          {{"catenary.span_count", std::to_string(longer.catenary.span_count), ""}})
                   .run.end_m));
  // a shipped scene passes through unchanged: finish_scene is the loader's fixed point
  const SceneDesc a = load_scene(wwtest::scene_path("paper_stitched_single_250.toml"));
  CHECK(scene_text(finish_scene(a)) == scene_text(a));
}

TEST_CASE("SceneDesc's initial values are the spec table's defaults (one place for each default)") {
  SceneDesc s;
  s.pantographs.resize(1);
  std::vector<std::string> differ;
  for (const auto& k : spec::keys()) {
    if (!k.default_value) continue;
    const spec::Value v = k.get(s, 0);
    const bool same = k.type == spec::ValueType::String       ? v.text == k.default_value->text
                      : k.type == spec::ValueType::FloatArray ? v.array == k.default_value->array
                                                              : v.number == k.default_value->number;
    if (!same) differ.push_back(k.key);
  }
  INFO("keys whose C++ initial value is not the spec default: " << wwtest::join_lines(differ));
  CHECK(differ.empty());
}

TEST_CASE("quoted_string: one escaper whose text reads back the same in TOML (JSON uses it too)") {
  // quotes, backslashes, newlines, DEL (which TOML refuses raw) and HTML's < > &
  const std::string name = std::string("a\"b\\c\nd\te") + '\x7f' + "<&>\x01";
  SceneDesc raw = scene_in_code();
  raw.name = name;
  const SceneDesc s = finish_scene(raw);
  CHECK(s.name == name);
  const std::string q = quoted_string(name);
  CHECK(q.find('\x7f') == std::string::npos);
  CHECK(q.find('<') == std::string::npos);
  CHECK(q.find('\n') == std::string::npos);
}
