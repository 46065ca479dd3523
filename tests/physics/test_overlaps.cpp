// Tension sections and overlaps (catenary.overlaps, docs/lines.md): the sections' supports and
// heights where the geometry puts them, a wire out of reach changing nothing, two wires of one
// height sharing a head's force equally, the shares summing to the head's force, the whole line
// conserving energy, the elasticity continuous through an overlap, and the located errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "../helpers.h"
#include "fe_free_run.h"
#include "model/fe_line.h"
#include "model/fe_stepper.h"
#include "wirewave/catenary_model.h"
#include "wirewave/evaluation.h"
#include "wirewave/render.h"
#include "wirewave/simulate.h"

using namespace wirewave;

namespace {
// the EN 50318:2002 line (60 m spans, nine droppers symmetric in the span) with overrides
SceneDesc en50318(std::vector<Override> ov) { return load_scene(wwtest::scene_path("en50318_2002_250.toml"), ov); }

// a line of `spans` spans with overlaps of three spans starting at `starts` (a TOML array)
std::vector<Override> line_of(int spans, const std::string& starts, double raise_m, double speed_kmh) {
  const double length = 60.0 * spans;
  return {{"catenary.span_count", std::to_string(spans), ""},
          {"catenary.overlaps.start_spans", starts, ""},
          {"catenary.overlaps.raise_m", std::to_string(raise_m), ""},
          {"run.speed_kmh", std::to_string(speed_kmh), ""},
          {"run.start_m", "30.0", ""},
          {"run.end_m", std::to_string(length - 30.0), ""},
          {"analysis.window_start_m", "120.0", ""},
          {"analysis.window_end_m", std::to_string(length - 120.0), ""}};
}

}  // namespace

TEST_CASE("overlaps: the sections' supports, reach and heights are where the geometry puts them") {
  // 16 spans, overlaps of 3 spans from span 3 and span 9: three sections
  const CatenaryDesc c = en50318(line_of(16, "[3.0, 9.0]", 0.2, 250)).catenary;
  const auto t = c.tension_sections();
  REQUIRE(t.size() == 3);
  // section 0 from the line's anchor to one span beyond overlap 0 (supports 3..6), section 1 from
  // one span before it to one beyond overlap 1 (9..12), section 2 to the line's end
  CHECK(t[0].first_support == 0);
  CHECK(t[0].last_support == 7);
  CHECK(t[1].first_support == 2);
  CHECK(t[1].last_support == 13);
  CHECK(t[2].first_support == 8);
  CHECK(t[2].last_support == 16);
  // in reach over the overlap (its supports 180..360 m), out of it in the anchor spans; the running
  // wire changes in the middle of the overlap's middle span (270 m)
  CHECK(t[0].reach_to_m == 360.0);
  CHECK(t[1].reach_from_m == 180.0);
  CHECK(t[0].owns_to_m == 270.0);
  CHECK(t[1].owns_from_m == 270.0);
  CHECK(t[1].owns_to_m == 630.0);
  // heights: the leaving wire working up to the middle span, r and 2 r at the overlap's last two
  // supports, its anchor at 3 r; the arriving one mirrored; a section between two overlaps both
  const std::vector<double> h0 = c.section_catenary(t[0]).support_heights_m;
  const std::vector<double> h1 = c.section_catenary(t[1]).support_heights_m;
  CHECK(h0 == std::vector<double>{0, 0, 0, 0, 0, 0.2, 0.4, 0.6000000000000001});
  REQUIRE(h1.size() == 12);
  CHECK(h1.front() == Approx(0.6));  // its anchor at support 2
  CHECK(h1[1] == Approx(0.4));       // support 3
  CHECK(h1[2] == Approx(0.2));       // support 4
  CHECK(h1[3] == 0.0);               // support 5: working
  CHECK(h1[7] == 0.0);               // support 9: working
  CHECK(h1[9] == Approx(0.2));       // support 11
  CHECK(h1.back() == Approx(0.6));   // its anchor at support 13
  // and a line without overlaps is one section, the catenary itself
  const CatenaryDesc one = en50318({}).catenary;
  REQUIRE(one.tension_sections().size() == 1);
  CHECK(one.tension_sections()[0].last_support == 10);
  CHECK(one.section_catenary(one.tension_sections()[0]).support_heights_m.empty());
}

TEST_CASE("overlaps: a second wire out of reach changes nothing; the shares sum to the head's force", "[slow]") {
  // the line with an overlap from span 3 against its first section alone, as a line of one
  // section with the same raised heights and anchor: until the head first touches the second
  // wire the runs are the same arithmetic (the sections' blocks do not couple), so the same to
  // the heights' round-off (2 r and 3 r against the literal 0.3 and 0.45: 2e-9 N measured, 1e-6 N
  // allowed, 1e-8 of the force); 100 km/h keeps the raised heights within the gradient limits [A]
  const SceneDesc two = en50318(line_of(8, "[3.0]", 0.15, 100));
  std::vector<Override> alone_ov = line_of(7, "[]", 0.15, 100);
  alone_ov.push_back({"catenary.support_heights_m", "[0.0, 0.0, 0.0, 0.0, 0.0, 0.15, 0.3, 0.45]", ""});
  alone_ov.push_back({"run.end_m", "390.0", ""});
  alone_ov.push_back({"analysis.window_end_m", "360.0", ""});
  const SceneDesc alone = en50318(alone_ov);
  const Model m2 = build_model(two), m1 = build_model(alone);
  // (the one-section line holds its raised anchor where it is given)
  CHECK(m1.line().contact_height_m.back() == Approx(0.45).margin(1e-12));
  CHECK(m1.line().contact_height_m.front() == Approx(0.0).margin(1e-12));
  const Recording r2 = simulate(m2), r1 = simulate(m1);
  const auto& p2 = r2.pantographs[0];
  const auto& p1 = r1.pantographs[0];
  REQUIRE(p2.section_contact_force_N.size() == 2);
  REQUIRE(p1.section_contact_force_N.empty());
  std::size_t first = 0;
  while (first < p2.contact_force_N.size() && p2.section_contact_force_N[1][first] == 0.0) ++first;
  INFO("the head first touches the second wire at x = " << p2.position_m[first] << " m");
  // it does so in the overlap's middle span (240-300 m), before the wires' crossing at 270 m
  REQUIRE(first < p2.contact_force_N.size());
  CHECK(p2.position_m[first] > 240.0);
  CHECK(p2.position_m[first] < 270.0);
  double worst = 0;
  for (std::size_t k = 0; k < first; ++k)
    worst = std::max(worst, std::abs(p2.contact_force_N[k] - p1.contact_force_N[k]));
  CHECK(worst <= 1e-6);
  // each sample: the sections' shares are the head's force; past the overlap, all on the second
  double sum_error = 0;
  for (std::size_t k = 0; k < p2.contact_force_N.size(); ++k)
    sum_error = std::max(sum_error, std::abs(p2.section_contact_force_N[0][k] + p2.section_contact_force_N[1][k] -
                                             p2.contact_force_N[k]));
  CHECK(sum_error <= 1e-9);
  for (std::size_t k = 0; k < p2.contact_force_N.size(); ++k)
    if (p2.position_m[k] > 300.0) CHECK(p2.section_contact_force_N[0][k] == 0.0);
}

TEST_CASE("overlaps: a head at the crossing of two mirrored sections shares its force equally") {
  // nine spans, the overlap from span 3: the line mirrored about the middle of its middle span
  // (270 m) is the same line with the sections swapped; the head starts there at rest
  std::vector<Override> ov = line_of(9, "[3.0]", 0.2, 250);
  for (const auto& [key, value] : {std::pair<const char*, const char*>{"run.start_m", "270.0"},
                                   {"run.end_m", "282.0"},
                                   {"analysis.window_start_m", "270.0"},
                                   {"analysis.window_end_m", "282.0"}})
    ov.push_back({key, value, ""});
  const Model m = build_model(en50318(ov));
  const FeLine line(m.scene());
  CHECK(line.contact_height_at(0, 270.0) == Approx(line.contact_height_at(1, 270.0)).margin(1e-12));
  CHECK(line.contact_height_at(0, 270.0) > 0.05);  // both raised by about r / 2 there
  const Recording r = simulate(m);
  const auto& p = r.pantographs[0];
  REQUIRE(p.section_contact_force_N.size() == 2);
  const double f0 = p.section_contact_force_N[0][0], f1 = p.section_contact_force_N[1][0];
  INFO("shares " << f0 << " N and " << f1 << " N of " << p.contact_force_N[0] << " N");
  CHECK(f0 > 40.0);
  // (printed to 1e-4 N in series.csv; in memory the mirror is exact to round-off)
  CHECK(f0 == Approx(f1).epsilon(1e-9));
  CHECK(f0 + f1 == Approx(p.contact_force_N[0]).epsilon(1e-12));
}

TEST_CASE("overlaps: the undamped line of three sections conserves energy under average acceleration") {
  const SceneDesc s = en50318(line_of(16, "[3.0, 9.0]", 0.2, 250));
  const FeLine line(s);
  REQUIRE(line.sections().size() == 3);
  FeStepper<4> st(line, 1e-3, 0.0, 0.0);
  REQUIRE(st.ok());
  State w;
  st.rest(w);
  // released from the static deflection under 50 N on both wires in the first overlap's middle
  // span, and on the middle section alone
  std::vector<double> f(w.wire.size(), 0.0);
  auto load = [&](std::size_t k, double x) {
    const WireShape sh = line.contact_shape(k, x);
    f[4 * sh.element + CW_W] += 50.0 * sh.weight[0];
    f[4 * sh.element + CW_T] += 50.0 * sh.weight[1];
    f[4 * (sh.element + 1) + CW_W] += 50.0 * sh.weight[2];
    f[4 * (sh.element + 1) + CW_T] += 50.0 * sh.weight[3];
  };
  load(0, 265.0);
  load(1, 265.0);
  load(1, 450.0);
  w.wire = f;
  st.statics().solve(w.wire.data());
  st.start(w, {});
  const double e0 = st.energy(w);
  const double drift = free_run_energy_drift(st, w, 3000);
  INFO("initial energy " << e0 << " J, largest drift " << drift << " J");
  CHECK(e0 > 0.1);
  // the trapezoidal rule conserves a linear system's energy exactly; 1e-9 leaves round-off room
  CHECK(drift < 1e-9 * e0);
  // the third section was never loaded and nothing reaches it but through a head: at rest
  double third = 0;
  for (int i = line.sections()[2].first_station * 4; i < st.size(); ++i) third = std::max(third, std::abs(w.wire[i]));
  CHECK(third == 0.0);
}

TEST_CASE("overlaps: the line's elasticity is continuous through an overlap and as mid-section at its centre") {
  const Model m = build_model(en50318(line_of(9, "[3.0]", 0.2, 250)));
  const auto& x = m.statics().mesh().x_m;
  const auto& e = m.statics().elasticity();
  // the largest step between neighbouring stations: in the overlap (180-360 m) no larger than in
  // the spans of one wire (60-180 m), so no jump where the running wire changes (270 m)
  double step_overlap = 0, step_plain = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double d = std::abs(e[i] - e[i - 1]);
    if (x[i] > 180.0 && x[i] <= 360.0) step_overlap = std::max(step_overlap, d);
    if (x[i] > 60.0 && x[i] <= 180.0) step_plain = std::max(step_plain, d);
  }
  INFO("largest step " << step_overlap << " m/N in the overlap, " << step_plain << " m/N elsewhere");
  CHECK(step_overlap <= 1.05 * step_plain);
  // at the overlap's centre within 3 % of a mid-span of the second span (the sections' ends are
  // as far from it as the line's anchor is from that span)
  const double centre = m.statics().elasticity_at(270.0), mid = m.statics().elasticity_at(90.0);
  INFO("centre " << centre << " m/N, mid-span " << mid << " m/N");
  CHECK(centre == Approx(mid).epsilon(0.03));
}

TEST_CASE("overlaps: bad overlaps, and what runs one section only, are located errors") {
  const std::string dir = wwtest::temp_dir("overlaps_bad");
  auto scene = [](const std::string& overlaps, const std::string& extra = "") {
    return wwtest::simple_scene(16, "[run]\nmodel = \"fe\"\n" + extra) + "[catenary.overlaps]\n" + overlaps + "\n";
  };
  struct Bad {
    std::string text, key, says;
  };
  for (const Bad& b : {
           Bad{scene("start_spans = [3.0]\nspan_count = 4"), "catenary.overlaps.span_count", "give an odd number"},
           Bad{scene("start_spans = [3.5]"), "catenary.overlaps.start_spans", "give a whole span number"},
           Bad{scene("start_spans = [3.0, 7.0]"), "catenary.overlaps.start_spans",
               "overlap 2 (span 7) starts 4 spans after the one before: the section between needs at least"},
           Bad{scene("start_spans = [13.0]"), "catenary.overlaps.start_spans",
               "its leaving wire anchors one span beyond, past the line's 16 spans"},
           Bad{scene("start_spans = [9.0, 3.0]"), "catenary.overlaps.start_spans",
               "overlap 2 (span 3) is not after the one before (span 9)"},
           // a wire leaving the reach 0.05 m above working height: met pushed in by an uplifted head
           Bad{scene("start_spans = [3.0]\nspan_count = 1\nraise_m = 0.05"), "catenary.overlaps.raise_m",
               "the wires leave the head's reach 0.05 m above working height"},
           Bad{wwtest::simple_scene(16,
                                    "[run]\nmodel = \"fe\"\n[[pantograph]]\nname = \"load\"\nkind = "
                                    "\"constant_force\"\noffset_m = 20.0\n") +
                   "[catenary.overlaps]\nstart_spans = [3.0]\n",
               "pantograph[1].kind", "a constant-force pantograph (load) on a line with overlaps"},
           Bad{scene("start_spans = [3.0]", "[catenary.dropper_errors]\nsd_m = 0.01\n"), "catenary.dropper_errors.sd_m",
               "not modelled yet"},
           Bad{wwtest::simple_scene(16, "[run]\nmodel = \"string_modal\"\n") +
                   "[catenary.overlaps]\nstart_spans = [3.0]\n",
               "catenary.overlaps.start_spans",
               "a line of several sections with overlaps runs with \"fe\" or \"stiffness\""},
       }) {
    INFO(b.text);
    const auto r = wwtest::check_scene_text(b.text, dir, "bad");
    CHECK(r.code == 2);
    CHECK(r.err.find(b.key + ": ") != std::string::npos);
    CHECK(r.err.find(b.says) != std::string::npos);
  }
}

TEST_CASE("overlaps: the shipped three-section line has no anchor spike and its overlaps vary more", "[slow]") {
  // scenes/three_sections_300.toml: overlaps over spans 6-8 and 17-19, the window spans 4-25;
  // raw contact force per span (every sample inside it)
  const Model m = build_model(wwtest::shipped_scene("three_sections_300.toml"));
  const Recording r = simulate(m);
  const auto& p = r.pantographs[0];
  std::vector<double> sd(26, 0.0), peak(26, 0.0);
  for (int j = 4; j < 26; ++j) {
    double n = 0, sum = 0, sq = 0;
    for (std::size_t k = 0; k < p.position_m.size(); ++k)
      if (p.position_m[k] >= 60.0 * j && p.position_m[k] < 60.0 * (j + 1)) {
        const double f = p.contact_force_N[k];
        n += 1;
        sum += f;
        sq += f * f;
        peak[static_cast<std::size_t>(j)] = std::max(peak[static_cast<std::size_t>(j)], f);
      }
    sd[static_cast<std::size_t>(j)] = std::sqrt(sq / n - (sum / n) * (sum / n));
  }
  // the spans of one wire (not an overlap's, nor the one after it)
  double plain_sd = 0, plain_peak = 0, window_peak = 0;
  for (int j = 4; j < 26; ++j) {
    const auto i = static_cast<std::size_t>(j);
    window_peak = std::max(window_peak, peak[i]);
    if ((j >= 6 && j <= 9) || (j >= 17 && j <= 20)) continue;
    plain_sd = std::max(plain_sd, sd[i]);
    plain_peak = std::max(plain_peak, peak[i]);
  }
  INFO("sd: plain spans up to " << plain_sd << " N, overlaps' middle spans " << sd[7] << " and " << sd[18]
                                << " N, the spans after " << sd[8] << " and " << sd[19] << " N; peaks " << plain_peak
                                << " and " << window_peak << " N");
  // the transfer spans and the spans after them vary more than any span of one wire
  for (int j : {7, 8, 18, 19}) CHECK(sd[static_cast<std::size_t>(j)] > plain_sd);
  // no spike: the window's largest force within 25 % of the spans of one wire's (a head running
  // onto an anchor, as on a line of one section, meets several times the static force)
  CHECK(window_peak < 1.25 * plain_peak);
  CHECK(window_peak < 3.0 * 120.0);
  // the head ends on the third section's wire alone
  REQUIRE(p.section_contact_force_N.size() == 3);
  CHECK(p.section_contact_force_N[2].back() == Approx(p.contact_force_N.back()));
}

TEST_CASE("overlaps: simulate writes each section's share and droppers; report --from reads them back", "[slow]") {
  const std::string dir = wwtest::temp_dir("overlaps_cli");
  // nine spans with an overlap from span 3 (sections 0-7 and 2-9)
  std::string text = wwtest::simple_scene(9, "[run]\nmodel = \"fe\"\nstart_m = 30.0\nend_m = 510.0\n");
  text += "[analysis]\nwindow_start_m = 120.0\nwindow_end_m = 420.0\n[catenary.overlaps]\nstart_spans = [3.0]\n";
  std::ofstream(dir + "/line.toml") << text;
  REQUIRE(wwtest::run_cli("simulate '" + dir + "/line.toml' -o '" + dir + "/run' --quiet").code == 0);
  const std::string series = wwtest::read_file(dir + "/run/series.csv");
  CHECK(series.substr(0, series.find('\n')).find(",p0_section1_contact_force_N,p0_section2_contact_force_N") !=
        std::string::npos);
  // droppers.csv: both sections' droppers in the overlap's spans, each naming its section
  const auto rows = wwtest::lines_of(wwtest::read_file(dir + "/run/droppers.csv"));
  REQUIRE(!rows.empty());
  CHECK(rows[0] == "span,position_m,length_m,static_tension_N,hangs_from,design_length_m,length_error_m,section");
  int span4[3] = {0, 0, 0};
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].rfind("4,", 0) == 0) ++span4[rows[i].back() - '0'];
  CHECK(span4[1] == 9);  // nine droppers of each section in span 4
  CHECK(span4[2] == 9);
  // the stiffness model's run of the same line: its frames (both sections' wires) read back
  REQUIRE(wwtest::run_cli("simulate '" + dir + "/line.toml' -o '" + dir + "/stiff' --frames --quiet --set " +
                          "'run.model=\"stiffness\"'")
              .code == 0);
  const auto drawn = wwtest::run_cli("render --from '" + dir + "/stiff' -o '" + dir +
                                     "/stiff_frames' --fps 1 --width 320 --height 180");
  INFO(drawn.err);
  CHECK(drawn.code == 0);
  // the report of that folder: the sections named, the figures marked
  const auto r = wwtest::run_cli("report --from '" + dir + "/run' -o '" + dir + "/report' --quiet");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string html = wwtest::read_file(dir + "/report/index.html");
  CHECK(html.find("<th>tension sections</th><td>2: 1 from support 0 to 7, 2 from support 2 to 9; overlaps of 3 "
                  "spans at 180-360 m (the wires cross at 270 m), rising 200 mm per span [A]") != std::string::npos);
}

TEST_CASE("overlaps: hard spots and worn stretches go to the running wire where they are") {
  // 16 spans, overlaps from spans 3 and 9: the first crossing at 270 m (the middle of span 4)
  std::vector<Override> ov = line_of(16, "[3.0, 9.0]", 0.2, 250);
  ov.push_back({"catenary.hard_spots.positions_m", "[100.0, 250.0, 290.0]", ""});
  ov.push_back({"catenary.hard_spots.masses_kg", "[1.0, 2.0, 4.0]", ""});
  ov.push_back({"catenary.wear.starts_m", "[260.0]", ""});
  ov.push_back({"catenary.wear.ends_m", "[280.0]", ""});
  ov.push_back({"catenary.wear.section_fractions", "[0.8]", ""});
  const SceneDesc s = en50318(ov);
  const CatenaryDesc& c = s.catenary;
  const auto t = c.tension_sections();
  REQUIRE(t.size() == 3);
  // section 1 runs to the crossing, section 2 from it, each in its own coordinates
  const CatenaryDesc c0 = c.section_catenary(t[0]), c1 = c.section_catenary(t[1]), c2 = c.section_catenary(t[2]);
  CHECK(c0.hard_spots.positions_m == std::vector<double>{100.0 - t[0].start_m, 250.0 - t[0].start_m});
  CHECK(c0.hard_spots.masses_kg == std::vector<double>{1.0, 2.0});
  CHECK(c1.hard_spots.positions_m == std::vector<double>{290.0 - t[1].start_m});
  CHECK(c2.hard_spots.positions_m.empty());
  REQUIRE(c0.wear.starts_m.size() == 1);
  REQUIRE(c1.wear.starts_m.size() == 1);
  CHECK(c0.wear.starts_m[0] + t[0].start_m == Approx(260.0));
  CHECK(c0.wear.ends_m[0] + t[0].start_m == Approx(270.0));
  CHECK(c1.wear.starts_m[0] + t[1].start_m == Approx(270.0));
  CHECK(c1.wear.ends_m[0] + t[1].start_m == Approx(280.0));
  CHECK(c2.wear.starts_m.empty());
  // in the finite elements: each section's mass grows by its hard spots' (the Hermite weights of a
  // point's w sum to one, so a point mass adds exactly itself to 1' M 1 over the w unknowns); the
  // wear takes 20 % of the contact wire's mass over 10 m of each: 0.2 x 1.35 kg/m x 10 m = 2.7 kg
  auto masses = [](const SceneDesc& scene) {
    const FeLine line(scene);
    std::vector<double> total;
    for (std::size_t k = 0; k < line.sections().size(); ++k) {
      const int a = line.sections()[k].first_station,
                b = k + 1 < line.sections().size() ? line.sections()[k + 1].first_station : line.stations();
      double sum = 0;
      for (int i = a; i < b; ++i)
        for (int p : {CW_W, MW_W})
          for (int q : {CW_W, MW_W}) {
            sum += line.mass().D[static_cast<std::size_t>(i)](p, q);
            if (i + 1 < b) sum += 2 * line.mass().U[static_cast<std::size_t>(i)](p, q);
          }
      total.push_back(sum);
    }
    return total;
  };
  std::vector<Override> plain = line_of(16, "[3.0, 9.0]", 0.2, 250);
  const std::vector<double> with = masses(s), without = masses(en50318(plain));
  const double worn = 0.2 * 1.35 * 10.0;
  CHECK(with[0] - without[0] == Approx(3.0 - worn).margin(1e-9));
  CHECK(with[1] - without[1] == Approx(4.0 - worn).margin(1e-9));
  CHECK(with[2] - without[2] == Approx(0.0).margin(1e-9));
}

TEST_CASE("overlaps: the stiffness model runs a line of sections on the wires in the head's reach") {
  // the shipped 300 km/h line on the stiffness model: each wire's share, the force through the
  // crossings, the overlaps' spans against the plain ones, the wire field of both wires
  const Model m = build_model(
      wwtest::shipped_scene("three_sections_300.toml", {"run.model=\"stiffness\"", "run.moving_window_s=0"}));
  REQUIRE(m.catenary().contact_wires() == 3);
  std::vector<long> snapshots;
  for (long k = 0; k <= m.steps(); k += 2000) snapshots.push_back(k);
  const Recording r = simulate(m, {}, snapshots);
  const auto& p = r.pantographs[0];
  REQUIRE(p.section_contact_force_N.size() == 3);
  double worst_sum = 0, worst_jump = 0, both = 0;
  // the samples nearest the crossings (the middles of spans 7 and 18: 450 and 1110 m)
  std::size_t at_1 = 0, at_2 = 0;
  for (std::size_t k = 0; k < p.position_m.size(); ++k) {
    const double a = p.section_contact_force_N[0][k], b = p.section_contact_force_N[1][k],
                 c = p.section_contact_force_N[2][k];
    worst_sum = std::max(worst_sum, std::abs(a + b + c - p.contact_force_N[k]));
    if (k > 0) worst_jump = std::max(worst_jump, std::abs(p.contact_force_N[k] - p.contact_force_N[k - 1]));
    if ((a > 0 && b > 0) || (b > 0 && c > 0)) both += 1;
    if (std::abs(p.position_m[k] - 450.0) < std::abs(p.position_m[at_1] - 450.0)) at_1 = k;
    if (std::abs(p.position_m[k] - 1110.0) < std::abs(p.position_m[at_2] - 1110.0)) at_2 = k;
  }
  const auto& sec = p.section_contact_force_N;
  const double crossing_1 = std::abs(sec[0][at_1] - sec[1][at_1]) / (sec[0][at_1] + sec[1][at_1]);
  const double crossing_2 = std::abs(sec[1][at_2] - sec[2][at_2]) / (sec[1][at_2] + sec[2][at_2]);
  const double metres_on_both = both * 1e-3 * 300.0 / 3.6 / 2;  // per overlap
  INFO("shares off the force by " << worst_sum << " N; largest change between samples " << worst_jump
                                  << " N; on two wires over " << metres_on_both
                                  << " m of each overlap; at the crossings the shares differ by " << crossing_1
                                  << " and " << crossing_2 << " of their sum");
  REQUIRE(std::abs(p.position_m[at_1] - 450.0) < 0.1);
  REQUIRE(std::abs(p.position_m[at_2] - 1110.0) < 0.1);
  // the shares are the force (the piecewise law solved exactly: round-off)
  CHECK(worst_sum < 1e-9 * 200);
  // no jump where the running wire changes: a sample's change stays that of plain spans (a
  // pantograph at 300 km/h moves 8 cm per sample; measured under 3 N)
  CHECK(worst_jump < 10.0);
  // both wires carry over a stretch of each middle span (measured 28 m: where the lower wire's
  // uplift under the force reaches the other's height), and equally at the crossing, where the
  // two mirrored wires have one height and, by symmetry, one elasticity (1e-3 of room)
  CHECK(metres_on_both > 10.0);
  CHECK(metres_on_both < 60.0);
  CHECK(crossing_1 < 1e-3);
  CHECK(crossing_2 < 1e-3);
  // the transfer spans vary more than the plain ones, as on fe
  const Evaluation e = evaluate(m, r);
  double plain = 0, middle = 1e300;
  for (const auto& s : e.metrics.pantographs[0].spans) {
    if (s.span == 7 || s.span == 18)
      middle = std::min(middle, s.std_force_N);
    else if (s.span < 6 || (s.span > 9 && s.span < 17) || s.span > 20)
      plain = std::max(plain, s.std_force_N);
  }
  INFO("sd: plain spans up to " << plain << " N, the overlaps' middle spans from " << middle << " N");
  CHECK(middle > 1.2 * plain);
  // the run ends on the third section's wire alone
  CHECK(p.section_contact_force_N[2].back() == Approx(p.contact_force_N.back()));
  // the wire field: the other section's wire beside the running one, lifted where the head is on
  // it (the snapshot nearest the first crossing), and at rest far from the heads
  REQUIRE(!r.fields.empty());
  const auto& line = m.line();
  REQUIRE(line.second_contact_height_m.size() == line.station_x_m.size());
  std::size_t near = 0;
  for (std::size_t f = 0; f < r.fields.size(); ++f)
    if (std::abs(r.fields[f].time_s * 300.0 / 3.6 + 30.0 - 450.0) <
        std::abs(r.fields[near].time_s * 300.0 / 3.6 + 30.0 - 450.0))
      near = f;
  const auto& field = r.fields[near];
  REQUIRE(field.second_contact_m.size() == line.station_x_m.size());
  double lifted = 0;
  for (std::size_t j = 0; j < line.station_x_m.size(); ++j)
    if (std::abs(line.station_x_m[j] - 450.0) < 5.0) lifted = std::max(lifted, field.second_contact_m[j]);
  INFO("the snapshot at " << field.time_s << " s: the other wire lifted " << lifted << " m near the crossing");
  CHECK(lifted > 0.01);
  // and the supports' uplift is there, the largest under the passing head
  CHECK(e.metrics.pantographs[0].max_support_uplift_m > 0.01);
}

TEST_CASE("overlaps: the renderer draws the other section's wires where two run side by side") {
  const Model m = build_model(en50318(line_of(9, "[3.0]", 0.2, 250)));
  const auto& x = m.statics().mesh().x_m;
  const LineGeometry g = line_geometry(m, x);
  REQUIRE(g.second_contact_z_m.size() == x.size());
  // the other wire between the arriving section's anchor (support 2, 120 m) and the leaving one's
  // (support 7, 420 m), nowhere else; at the crossing (270 m) at the running wire's height
  for (std::size_t i = 0; i < x.size(); ++i) {
    INFO("x = " << x[i]);
    CHECK(std::isnan(g.second_contact_z_m[i]) == (x[i] < 120.0 - 1e-9 || x[i] > 420.0 + 1e-9));
    if (std::abs(x[i] - 270.0) < 1e-9) CHECK(g.second_contact_z_m[i] == Approx(g.contact_z_m[i]).margin(1e-12));
  }
  // every dropper of both sections, the other section's hanging in the wires beside
  REQUIRE(g.droppers.size() == m.line().droppers.size());
  std::size_t beside = 0;
  for (const auto& d : g.droppers)
    if (d.second) {
      ++beside;
      CHECK(d.x_m > 120.0);
      CHECK(d.x_m < 420.0);
    }
  // the leaving section's from the crossing on (5 in span 4, the one at 270 m too: the running
  // wire there is the arriving one's, 9 in each of spans 5 and 6) and the arriving one's before it
  // (9 in each of spans 2 and 3, 4 in span 4)
  CHECK(beside == 45);
  // the side view shows them with the head in the overlap, not with it two spans before
  FrameState st;
  st.contact_m = st.messenger_m = st.second_contact_m = st.second_messenger_m = std::vector<double>(x.size(), 0.0);
  st.dropper_force_N.assign(g.droppers.size(), 100.0);
  RenderOptions o;
  o.view = View::Follow;
  o.width_px = 320;
  o.height_px = 180;
  for (const auto& [head, drawn] : {std::pair<double, bool>{270.0, true}, {30.0, false}}) {
    st.pantographs = {{"leading", head, 0.0, 120.0}};
    const DrawList dl = build_draw_list(g, st, o);
    const auto* part = dl.part("second wires");
    REQUIRE(part);
    CHECK((part->end > part->begin) == drawn);
  }
}

TEST_CASE("overlaps: a step over the sections reached is the whole line's step there, to the bit") {
  // fe steps only the sections some head has reached (the rest is decoupled and at rest); the
  // right-hand side and the solve over those stations are the whole line's numbers there
  const SceneDesc s = en50318(line_of(16, "[3.0, 9.0]", 0.2, 250));
  const FeLine line(s);
  FeStepper<4> st(line, 5e-4, 0.0125, 1e-4);
  REQUIRE(st.ok());
  const int reached = line.sections()[2].first_station, used = 4 * reached;
  State w;
  st.rest(w);
  for (int i = 0; i < used; ++i) {
    w.wire[i] = 1e-3 * std::sin(0.37 * i);
    w.wire_rate[i] = 1e-2 * std::cos(0.11 * i);
  }
  st.start(w, {});
  std::vector<double> whole(w.wire.size()), part(w.wire.size(), 0.0), scratch;
  st.rhs(w, whole, scratch);
  st.rhs(w, part, scratch, reached);
  std::vector<double> whole_u = whole, part_u = part;
  st.effective().solve(whole_u.data());
  st.effective().solve(part_u.data(), reached);
  int differ = 0;
  for (int i = 0; i < used; ++i) differ += whole[i] != part[i] || whole_u[i] != part_u[i];
  CHECK(differ == 0);
  // and the whole line's step leaves the sections not reached at rest, exactly
  for (std::size_t i = static_cast<std::size_t>(used); i < whole.size(); ++i) CHECK(whole_u[i] == 0.0);
}

TEST_CASE("overlaps: each section can have its own wires") {
  // the middle one of three sections with a contact wire 1.5 times as heavy (another wire type:
  // its bending stiffness doubled) and a lighter messenger: its wires and nothing else
  std::vector<Override> ov = line_of(16, "[3.0, 9.0]", 0.2, 250);
  ov.push_back({"catenary.overlaps.contact_wire_masses_kg_m", "[1.35, 2.025, 1.35]", ""});
  ov.push_back({"catenary.overlaps.contact_wire_bending_stiffnesses_Nm2", "[195.0, 390.0, 195.0]", ""});
  ov.push_back({"catenary.overlaps.messenger_wire_masses_kg_m", "[1.07, 0.9, 1.07]", ""});
  const SceneDesc s = en50318(ov);
  const auto t = s.catenary.tension_sections();
  const CatenaryDesc c1 = s.catenary.section_catenary(t[1]);
  CHECK(c1.contact_wire.mass_per_length_kg_m == 2.025);
  CHECK(c1.contact_wire.bending_stiffness_Nm2 == 390.0);
  CHECK(c1.messenger_wire.mass_per_length_kg_m == 0.9);
  CHECK(s.catenary.section_catenary(t[0]).contact_wire.mass_per_length_kg_m == 1.35);
  // in the finite elements: the consistent mass of a wire's w unknowns sums to rho L (its shape
  // functions for w sum to one), less at each anchor, whose w is fixed, 22/35 of its element's
  // (1 - the 13/35 h the free end keeps; h = 0.5 m there): the middle section's contact wire gains
  // 0.675 kg/m over that, its messenger loses 0.17 kg/m, the point masses the same; the others
  // unchanged
  auto wire_mass = [](const FeLine& line, std::size_t k, int w) {
    const int a = line.sections()[k].first_station,
              b = k + 1 < line.sections().size() ? line.sections()[k + 1].first_station : line.stations();
    double sum = 0;
    for (int i = a; i < b; ++i) {
      sum += line.mass().D[static_cast<std::size_t>(i)](w, w);
      if (i + 1 < b) sum += 2 * line.mass().U[static_cast<std::size_t>(i)](w, w);
    }
    return sum;
  };
  const FeLine own(s), plain(en50318(line_of(16, "[3.0, 9.0]", 0.2, 250)));
  const double length = 60.0 * (t[1].last_support - t[1].first_support) - 2 * 22.0 / 35.0 * 0.5;
  CHECK(wire_mass(own, 1, CW_W) - wire_mass(plain, 1, CW_W) == Approx(0.675 * length).epsilon(1e-9));
  CHECK(wire_mass(own, 1, MW_W) - wire_mass(plain, 1, MW_W) == Approx(-0.17 * length).epsilon(1e-9));
  CHECK(wire_mass(own, 0, CW_W) == Approx(wire_mass(plain, 0, CW_W)).epsilon(1e-14));
  CHECK(wire_mass(own, 2, MW_W) == Approx(wire_mass(plain, 2, MW_W)).epsilon(1e-14));
  // a section whose contact wire is too heavy for the run's speed is refused at its list; a list
  // of the wrong length too
  const std::string dir = wwtest::temp_dir("overlaps_wires");
  const std::string base = wwtest::simple_scene(16, "[run]\nmodel = \"fe\"\nspeed_kmh = 300.0\n") +
                           "[catenary.overlaps]\nstart_spans = [3.0]\n";
  const auto heavy = wwtest::check_scene_text(base + "contact_wire_masses_kg_m = [1.35, 3.0]\n", dir, "heavy");
  CHECK(heavy.code == 2);
  CHECK(heavy.err.find("catenary.overlaps.contact_wire_masses_kg_m: section 2's contact wire has a wave speed of") !=
        std::string::npos);
  const auto count =
      wwtest::check_scene_text(base + "messenger_wire_bending_stiffnesses_Nm2 = [131.7]\n", dir, "count");
  CHECK(count.code == 2);
  CHECK(count.err.find("catenary.overlaps.messenger_wire_bending_stiffnesses_Nm2: 1 bending stiffnesses for 2 "
                       "tension sections") != std::string::npos);
}

TEST_CASE("overlaps: each section can have its own tensions") {
  // the middle one of three sections at 1.5 times the contact and messenger tensions: its wires
  // and nothing else; its mid-span elasticity lower (the wires' geometric stiffness up by 1.5)
  std::vector<Override> ov = line_of(16, "[3.0, 9.0]", 0.2, 250);
  ov.push_back({"catenary.overlaps.contact_wire_tensions_N", "[20000.0, 30000.0, 20000.0]", ""});
  ov.push_back({"catenary.overlaps.messenger_wire_tensions_N", "[16000.0, 24000.0, 16000.0]", ""});
  const SceneDesc s = en50318(ov);
  const auto t = s.catenary.tension_sections();
  CHECK(s.catenary.section_catenary(t[1]).contact_wire.tension_N == 30000.0);
  CHECK(s.catenary.section_catenary(t[1]).messenger_wire.tension_N == 24000.0);
  CHECK(s.catenary.section_catenary(t[2]).contact_wire.tension_N == 20000.0);
  const Model stiff = build_model(s), plain = build_model(en50318(line_of(16, "[3.0, 9.0]", 0.2, 250)));
  // mid-span of span 6 (390 m): the middle section's own running span
  const double e1 = stiff.statics().elasticity_at(390.0), e0 = plain.statics().elasticity_at(390.0);
  INFO("mid-span elasticity " << e1 << " m/N at 1.5 times the tensions, " << e0 << " m/N at the catenary's");
  // the wires' strings in parallel, L / 4 T each: 1/1.5 of it, less what the droppers and bending
  // keep (within 10 %)
  CHECK(e1 / e0 == Approx(1 / 1.5).epsilon(0.1));
  // the first section's own spans untouched (span 1, 90 m: beyond the reach of the middle one)
  CHECK(stiff.statics().elasticity_at(90.0) == Approx(plain.statics().elasticity_at(90.0)).epsilon(1e-12));
  // one tension per section, or a located error
  const std::string dir = wwtest::temp_dir("overlaps_tensions");
  const auto r = wwtest::check_scene_text(wwtest::simple_scene(16, "[run]\nmodel = \"fe\"\n") +
                                              "[catenary.overlaps]\nstart_spans = [3.0]\ncontact_wire_tensions_N = "
                                              "[20000.0]\n",
                                          dir, "count");
  CHECK(r.code == 2);
  CHECK(r.err.find("catenary.overlaps.contact_wire_tensions_N: 1 tensions for 2 tension sections") !=
        std::string::npos);
}
