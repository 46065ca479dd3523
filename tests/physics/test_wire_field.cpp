// The wire field each model keeps at the steps it is asked for: at the head it must agree with
// the uplift the model records at the contact point, it is kept at exactly those steps, and it
// is quiet far ahead of the pantograph.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "../helpers.h"
#include "wirewave/simulate.h"

using namespace wirewave;

namespace {
double interpolate_at(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto r = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double a = (at - x[r - 1]) / (x[r] - x[r - 1]);
  return (1 - a) * y[r - 1] + a * y[r];
}
}  // namespace

TEST_CASE("wire field: every model's snapshot agrees at the head with the recorded contact-point uplift") {
  // tolerance: 3 % of the peak uplift. The snapshot is linear between stations (0.5 m) while the
  // fe contact point uses the Hermite shape, and string_modal's snapshot leaves out the
  // truncated modes' static answer under the head (about 1 % of the uplift at 1200 modes).
  for (const char* model : {"stiffness", "string_modal", "fe"}) {
    const SceneDesc s = load_scene_text(
        wwtest::simple_scene(6, std::string("[run]\nmodel = \"") + model +
                                    "\"\nspeed_kmh = 200.0\nstart_m = 90.0\nend_m = 270.0\nmodes = 600\n"),
        "field.toml", {});
    const Model m = build_model(s);
    REQUIRE(m.record_every() >= 1);
    // steps that are also record steps, so the recorded uplift is at the same instant
    std::vector<long> steps;
    for (long k = m.record_every() * 200; k < m.steps(); k += m.record_every() * 300) steps.push_back(k);
    const Recording rec = simulate(m, {}, steps);
    INFO(model);
    REQUIRE(rec.fields.size() == steps.size());
    REQUIRE(rec.field_x_m.size() == rec.fields[0].contact_m.size());
    double peak = 0;
    for (double u : rec.pantographs[0].wire_uplift_m) peak = std::max(peak, std::abs(u));
    REQUIRE(peak > 0.01);
    for (std::size_t j = 0; j < steps.size(); ++j) {
      const std::size_t sample = static_cast<std::size_t>(steps[j] / m.record_every());
      CHECK(rec.fields[j].time_s == Approx(m.time_step_s() * steps[j]).epsilon(1e-12));
      const double x = rec.pantographs[0].position_m[sample];
      const double at_head = interpolate_at(rec.field_x_m, rec.fields[j].contact_m, x);
      CHECK(std::abs(at_head - rec.pantographs[0].wire_uplift_m[sample]) < 0.03 * peak);
      // the line ahead of the wave front from the start (wave speed plus a span of margin) has not
      // moved yet,
      // except through the quasi-static line of the stiffness model, which reaches a span or so
      if (std::string(model) != "stiffness") {
        const double front =
            rec.pantographs[0].position_m[0] + m.waves().contact_wave_speed_m_s * rec.fields[j].time_s + 60.0;
        for (std::size_t st = 0; st < rec.field_x_m.size(); ++st)
          if (rec.field_x_m[st] > front && rec.field_x_m[st] < s.catenary.line_length_m())
            CHECK(std::abs(rec.fields[j].contact_m[st]) < 0.02 * peak);
      }
    }
  }
}
