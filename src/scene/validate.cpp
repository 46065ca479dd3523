// Cross-checks between keys (scene-format.md) and the derived defaults of the run and window.
#include "validate.h"

#include "spec.h"

#include "../base/csv.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

namespace wirewave {

SourceLoc location_of(const SceneDesc& scene, const std::string& key) {
  auto it = scene.locations.find(key);
  if (it != scene.locations.end()) return it->second;
  // a key left to its default: the innermost of its tables the file has, else the file's first line
  for (std::string table = key; table.find('.') != std::string::npos;) {
    table.resize(table.rfind('.'));
    auto t = scene.table_locations.find(table);
    if (t != scene.table_locations.end()) return t->second;
  }
  return {scene.source_path, 1, 1};
}

namespace {
std::string fmt(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}
}  // namespace

namespace {
// a height-deviation profile: a header "position_m,deviation_m", then rows of two numbers, the
// positions strictly increasing; each problem located in the file (the first few), or one
// unlocated problem when the file cannot be read
std::vector<SceneProblem> read_height_profile(const std::string& path, const std::string& key, HeightDeviationDesc& h) {
  std::vector<SceneProblem> found;
  auto add = [&](const std::string& file, int line, int column, const std::string& msg) {
    SceneProblem p;
    p.loc.file = file;
    p.loc.line = line;
    p.loc.column = column;
    p.key = key;
    p.message = msg;
    found.push_back(std::move(p));
  };
  // a regular file of at most 4 MiB, read whole
  std::string bytes, why;
  if (!read_small_file(path, spec::kMaxSceneBytes, bytes, why)) {
    add("", 0, 0,
        why.rfind("cannot open", 0) == 0 ? "cannot open the profile " + path + " (a CSV file: position_m,deviation_m)"
                                         : "the profile " + why);
    return found;
  }
  auto at = [&](int line, int column, const std::string& msg) {
    if (found.size() < 10) add(path, line, column, msg);
  };
  std::istringstream lines(bytes);
  std::string text;
  int line_no = 0;
  bool header = true;  // the first line that is not empty
  h.profile_positions_m.clear();
  h.profile_deviations_m.clear();
  while (std::getline(lines, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    const CsvRecord r = csv_read_record(text);
    if (!r.ok) {
      at(line_no, r.problem_column, r.problem);
      continue;
    }
    if (header) {
      header = false;
      if (r.cells.size() != 2 || r.cells[0] != "position_m" || r.cells[1] != "deviation_m")
        at(line_no, 1, "the header must be position_m,deviation_m (it is " + spec::echo(text) + ")");
      continue;
    }
    if (r.cells.size() != 2) {
      at(line_no, 1,
         "a row has two cells, position_m and deviation_m (this one has " + std::to_string(r.cells.size()) + ")");
      continue;
    }
    double x = 0, dz = 0;
    const bool xn = parse_number(r.cells[0], &x) && std::isfinite(x);
    const bool zn = parse_number(r.cells[1], &dz) && std::isfinite(dz);
    if (!xn) at(line_no, r.columns[0], "position_m '" + spec::echo(r.cells[0]) + "' is not a finite number");
    if (!zn) at(line_no, r.columns[1], "deviation_m '" + spec::echo(r.cells[1]) + "' is not a finite number");
    if (!xn || !zn) continue;
    if (!h.profile_positions_m.empty() && x <= h.profile_positions_m.back())
      at(line_no, r.columns[0],
         "positions must be strictly increasing (" + fmt(h.profile_positions_m.back()) + " is followed by " + fmt(x) +
             ")");
    else if (std::abs(dz) > 0.5)
      at(line_no, r.columns[1], "a deviation of " + fmt(dz) + " m is not a height error (at most 0.5 m either way)");
    h.profile_positions_m.push_back(x);
    h.profile_deviations_m.push_back(dz);
  }
  if (found.empty() && h.profile_positions_m.size() < 2)
    add(path, std::max(line_no, 1), 1, "the profile needs at least two rows");
  return found;
}
}  // namespace

GradientLimits contact_wire_gradient_limits(double speed_kmh) {
  // [A] the table of EN 50119:2009 as secondary sources quote it (the standard is not public and
  // was not checked): the largest gradient, and half of it as the largest change from span to span;
  // none above 250 km/h
  struct Row {
    double up_to_kmh, gradient;
  };
  static const Row rows[] = {{10, 1.0 / 40},   {50, 1.0 / 40},   {60, 1.0 / 50},   {100, 1.0 / 167},
                             {120, 1.0 / 250}, {160, 1.0 / 300}, {200, 1.0 / 500}, {250, 1.0 / 1000}};
  GradientLimits g;
  g.source = "[A] after EN 50119:2009 as quoted";
  for (const Row& r : rows)
    if (speed_kmh <= r.up_to_kmh) {
      g.gradient = r.gradient;
      g.change = r.gradient / 2;
      return g;
    }
  return g;  // above 250 km/h: level
}

void cross_check(SceneDesc& s, std::vector<SceneProblem>& problems) {
  auto given = [&](const std::string& key) { return s.locations.count(key) > 0; };
  // a defaulted key is located at its table (or line 1), and says it holds the default
  auto problem = [&](const std::string& key, const std::string& msg) {
    problems.push_back({location_of(s, key), key, given(key) ? msg : msg + " (not in the file: the default)"});
  };
  // spans of their own lengths: their number is the span count (given or not); a stitch wire
  // longer than the shorter span beside its support would reach past the next one
  if (!s.catenary.span_lengths_m.empty()) {
    const int n = static_cast<int>(s.catenary.span_lengths_m.size());
    if (given("catenary.span_count") && s.catenary.span_count != n)
      problem("catenary.span_lengths_m", std::to_string(n) +
                                             " span lengths for span_count = " + std::to_string(s.catenary.span_count) +
                                             " (give one per span, or leave span_count out)");
    s.catenary.span_count = n;
  }
  const CatenaryDesc& c = s.catenary;
  const double L = c.span_length_m, line = c.line_length_m();

  // a hinged steady arm's pull-off comes from the spans on either side of it: taken as equal so far
  if (c.steady_arm_lever() && !c.uniform_spans())
    problem("catenary.supports.steady_arm_length_m",
            "a hinged steady arm's pull-off is computed for spans of one length (span_length_m) so far: give the "
            "arm's vertical stiffness as steady_arm_stiffness_N_m for spans of their own lengths");
  // the contact wire's heights at the supports: one per support (the anchors' too), each span's gradient and its change
  // at each interior support within the limits at the run's speed (contact_wire_gradient_limits, [A])
  if (!c.support_heights_m.empty()) {
    const auto& h = c.support_heights_m;
    if (h.size() != static_cast<std::size_t>(c.span_count) + 1) {
      problem("catenary.support_heights_m", std::to_string(h.size()) + " heights for " +
                                                std::to_string(c.span_count + 1) +
                                                " supports (give one per support, span_count + 1)");
    } else {
      const GradientLimits lim = contact_wire_gradient_limits(s.run.speed_kmh);
      auto per_mille = [](double g) { return fmt(std::round(g * 1e5) / 100) + " per mille"; };
      for (int j = 0; j < c.span_count; ++j) {
        const double g = (h[j + 1] - h[j]) / c.span_length(j);
        if (std::abs(g) > lim.gradient + 1e-12) {
          problem("catenary.support_heights_m", "span " + std::to_string(j) + " has a gradient of " + per_mille(g) +
                                                    ", beyond the " + per_mille(lim.gradient) + " allowed at " +
                                                    fmt(s.run.speed_kmh) + " km/h (" + lim.source + ")");
          break;
        }
        // the change at each interior support, from the span before
        const double before = j > 0 ? (h[j] - h[j - 1]) / c.span_length(j - 1) : g;
        if (std::abs(g - before) > lim.change + 1e-12) {
          problem("catenary.support_heights_m", "the gradient changes by " + per_mille(g - before) + " at support " +
                                                    std::to_string(j) + ", beyond the " + per_mille(lim.change) +
                                                    " allowed at " + fmt(s.run.speed_kmh) + " km/h (" + lim.source +
                                                    ")");
          break;
        }
      }
    }
  }

  // the fe model's moving window: long enough for the waves the heads meet again
  // (src/model/fe_window.h; docs/lines.md measures the error)
  if (s.run.moving_window_s > 0 && s.run.moving_window_s < kLeastMovingWindow_s)
    problem("run.moving_window_s", fmt(s.run.moving_window_s) + " s is shorter than the least moving window, " +
                                       fmt(kLeastMovingWindow_s) +
                                       " s [A] (6 s moved a statistic by more than 1 % against the whole line on "
                                       "the shipped lines: docs/lines.md); give at least that, or 0 for the whole "
                                       "line");

  // each section's own wires: one value per section
  for (const SectionWireList& l : kSectionWireLists) {
    const std::vector<double>& list = c.overlaps.*(l.list);
    if (!list.empty() && list.size() != c.overlaps.start_spans.size() + 1)
      problem(l.key, std::to_string(list.size()) + " " + l.values + " for " +
                         std::to_string(c.overlaps.start_spans.size() + 1) +
                         " tension sections (give one per section: overlaps + 1)");
  }
  // overlaps: whole span numbers, odd lengths, each section with a span of its own between its
  // overlaps (no three wires at one place) and the last overlap's anchor on the line
  if (c.overlaps.any()) {
    const auto& o = c.overlaps.start_spans;
    const int m = c.overlaps.span_count;
    const std::string key = "catenary.overlaps.start_spans";
    if (m % 2 == 0)
      problem("catenary.overlaps.span_count",
              std::to_string(m) + " spans: give an odd number (the wires cross at one height in the middle span)");
    // where a wire leaves the head's reach (sideways, towards its anchor) it must be clear above
    // the head: at least 0.1 m [A] above working height there (a wire that comes into reach below
    // an uplifted head would be met already pushed in)
    const double clearance = c.overlaps.raise_m * (m - m / 2);
    if (m % 2 == 1 && clearance < 0.1 - 1e-12)
      problem("catenary.overlaps.raise_m", "the wires leave the head's reach " + fmt(clearance) +
                                               " m above working height (raise_m times " + std::to_string(m - m / 2) +
                                               " at the overlap's ends): give at least 0.1 m there [A], so that an "
                                               "uplifted head does not meet a wire coming into reach below it");
    // a head's constant force has one running wire, and would jump to the other at the crossing
    for (std::size_t i = 0; i < s.pantographs.size(); ++i)
      if (s.pantographs[i].kind == PantographKind::ConstantForce) {
        problem("pantograph[" + std::to_string(i) + "].kind",
                "a constant-force pantograph (" + s.pantographs[i].name +
                    ") on a line with overlaps (catenary.overlaps.start_spans) would move its whole force from one "
                    "wire to the other at the crossing in one step: run a lumped pantograph there");
        break;
      }
    for (std::size_t k = 0; k < o.size(); ++k) {
      const std::string which = "overlap " + std::to_string(k + 1) + " (span " + fmt(o[k]) + ")";
      if (o[k] != std::floor(o[k])) {
        problem(key, which + ": give a whole span number");
        break;
      }
      if (k > 0 && o[k] <= o[k - 1]) {
        problem(key,
                which + " is not after the one before (span " + fmt(o[k - 1]) + "): give them in increasing order");
        break;
      }
      if (k > 0 && o[k] < o[k - 1] + m + 2) {
        problem(key, which + " starts " + fmt(o[k] - o[k - 1]) +
                         " spans after the one before: the section between "
                         "needs at least span_count + 2 = " +
                         std::to_string(m + 2) +
                         " (its overlaps and a span where only its own wire runs, the anchors one span beyond)");
        break;
      }
      if (o[k] + m + 1 > c.span_count) {
        problem(key, which + " ends at support " + fmt(o[k] + m) +
                         ": its leaving wire anchors one span beyond, "
                         "past the line's " +
                         std::to_string(c.span_count) + " spans (start it earlier, or give more spans)");
        break;
      }
    }
    // what the sections' lines do not carry yet: located at the key that asks for it
    const char* with[][2] = {{c.dropper_errors.key(), "dropper length errors"},
                             {c.height_deviation.key(), "height deviations"}};
    const bool present[] = {c.dropper_errors.any(), c.height_deviation.any()};
    for (std::size_t i = 0; i < 2; ++i)
      if (present[i])
        problem(with[i][0], std::string(with[i][1]) +
                                " on a line of several tension sections are not modelled yet "
                                "(run them on a line without catenary.overlaps)");
  }

  // droppers: inside the span, strictly increasing; one problem of each kind, naming the first
  if (c.kind != CatenaryKind::SingleWire) {
    const auto& p = c.droppers.positions_m;
    std::size_t outside = 0, unsorted = 0, first_outside = 0, first_unsorted = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i] >= L && outside++ == 0) first_outside = i;
      if (i > 0 && p[i] <= p[i - 1] && unsorted++ == 0) first_unsorted = i;
    }
    auto more = [](std::size_t n) { return n > 1 ? " and " + std::to_string(n - 1) + " more" : std::string(); };
    if (outside)
      problem("catenary.droppers.positions_m",
              "dropper at " + fmt(p[first_outside]) + " m" + (outside > 1 ? more(outside) + " are" : " is") +
                  " not inside the span (each must be > 0 and < span_length_m = " + fmt(L) + ")");
    if (unsorted)
      problem("catenary.droppers.positions_m", "positions must be strictly increasing (" + fmt(p[first_unsorted - 1]) +
                                                   " is followed by " + fmt(p[first_unsorted]) + more(unsorted) + ")");
  }

  // hard spots: on the line (not on its anchored ends), strictly increasing, a mass for each and
  // a spring for each or none
  {
    const HardSpotsDesc& h = c.hard_spots;
    for (std::size_t i = 0; i < h.positions_m.size(); ++i) {
      if (h.positions_m[i] <= 0 || h.positions_m[i] >= line) {
        problem("catenary.hard_spots.positions_m", "the hard spot at " + fmt(h.positions_m[i]) +
                                                       " m is off the line (each must be > 0 and < the line's " +
                                                       fmt(line) + " m)");
        break;
      }
      if (i > 0 && h.positions_m[i] <= h.positions_m[i - 1]) {
        problem("catenary.hard_spots.positions_m", "positions must be strictly increasing (" +
                                                       fmt(h.positions_m[i - 1]) + " is followed by " +
                                                       fmt(h.positions_m[i]) + ")");
        break;
      }
    }
    if (h.masses_kg.size() != h.positions_m.size())
      problem("catenary.hard_spots.masses_kg", std::to_string(h.masses_kg.size()) + " masses for " +
                                                   std::to_string(h.positions_m.size()) +
                                                   " positions (give one mass per hard spot)");
    if (!h.stiffnesses_N_m.empty() && h.stiffnesses_N_m.size() != h.positions_m.size())
      problem("catenary.hard_spots.stiffnesses_N_m", std::to_string(h.stiffnesses_N_m.size()) + " springs for " +
                                                         std::to_string(h.positions_m.size()) +
                                                         " positions (give one per hard spot, or none)");
  }

  // worn stretches: on the line, each ending after it starts, in order and apart, a share each
  {
    const WearDesc& w = c.wear;
    if (w.ends_m.size() != w.starts_m.size())
      problem("catenary.wear.ends_m", std::to_string(w.ends_m.size()) + " ends for " +
                                          std::to_string(w.starts_m.size()) + " starts (give one end per start)");
    if (w.section_fractions.size() != w.starts_m.size())
      problem("catenary.wear.section_fractions", std::to_string(w.section_fractions.size()) + " shares for " +
                                                     std::to_string(w.starts_m.size()) +
                                                     " worn stretches (give one per stretch)");
    for (std::size_t i = 0; i < std::min(w.starts_m.size(), w.ends_m.size()); ++i) {
      if (w.starts_m[i] >= w.ends_m[i] || w.ends_m[i] > line) {
        problem("catenary.wear.ends_m", "the worn stretch from " + fmt(w.starts_m[i]) + " to " + fmt(w.ends_m[i]) +
                                            " m is not a stretch of the line (start < end <= " + fmt(line) + " m)");
        break;
      }
      if (i > 0 && w.starts_m[i] < w.ends_m[i - 1]) {
        problem("catenary.wear.starts_m", "worn stretches must be in order and apart (" + fmt(w.starts_m[i]) +
                                              " m starts before the stretch before it ends, at " +
                                              fmt(w.ends_m[i - 1]) + " m)");
        break;
      }
    }
  }

  // dropper length errors: a list with one error per dropper of the line (random ones add to it)
  {
    const DropperErrorsDesc& d = c.dropper_errors;
    const std::size_t droppers =
        c.kind == CatenaryKind::SingleWire ? 0 : static_cast<std::size_t>(c.span_count) * c.droppers.positions_m.size();
    if (!d.lengths_m.empty() && d.lengths_m.size() != droppers)
      problem("catenary.dropper_errors.lengths_m",
              std::to_string(d.lengths_m.size()) + " errors for the line's " + std::to_string(droppers) +
                  " droppers (give one per dropper, span by span: span_count x droppers per span)");
  }

  // height deviations: a profile file (random ones add to it); a band that holds a wavelength of
  // the line (line_length / n for a whole n)
  {
    HeightDeviationDesc& h = s.catenary.height_deviation;
    if (h.sd_m > 0) {
      if (h.shortest_wavelength_m >= h.longest_wavelength_m)
        problem("catenary.height_deviation.longest_wavelength_m", "the band must be shortest < longest (" +
                                                                      fmt(h.shortest_wavelength_m) + " to " +
                                                                      fmt(h.longest_wavelength_m) + " m)");
      else if (h.harmonics(line).second < h.harmonics(line).first)
        problem("catenary.height_deviation.shortest_wavelength_m",
                "the band " + fmt(h.shortest_wavelength_m) + " to " + fmt(h.longest_wavelength_m) +
                    " m holds no wavelength of the line (its length " + fmt(line) +
                    " m divided by a whole number): widen it");
    }
    if (!h.profile_csv.empty()) {
      // a path from the scene file is relative to its folder, one from --set to the current folder;
      // it is kept absolute (run.toml and the folder's scene read it back)
      const std::string key = "catenary.height_deviation.profile_csv";
      const auto slash = s.source_path.find_last_of('/');
      const bool from_set = given(key) && s.locations.at(key).file == "--set";
      const std::string base =
          from_set || slash == std::string::npos ? std::string(".") : s.source_path.substr(0, slash);
      const std::string path = h.profile_csv.front() == '/' ? h.profile_csv : base + "/" + h.profile_csv;
      std::vector<SceneProblem> found = read_height_profile(path, key, h);
      if (found.empty() && (h.profile_positions_m.back() <= 0 || h.profile_positions_m.front() >= line))
        problem(key, "the profile (" + fmt(h.profile_positions_m.front()) + " to " + fmt(h.profile_positions_m.back()) +
                         " m) does not reach the line (0 to " + fmt(line) + " m)");
      else if (found.empty()) {
        std::error_code ec;
        const auto absolute = std::filesystem::weakly_canonical(path, ec);
        h.profile_csv = ec ? path : absolute.string();
      } else if (found.front().loc.file.empty()) {
        problem(key, found.front().message);
      } else {
        problems.insert(problems.end(), found.begin(), found.end());
      }
    }
  }

  // the hinged steady arm: its geometry or the spring, and a lever in form-finding exactly when
  // its geometry is given; a straight wire pulls no arm
  {
    const SupportDesc& sp = c.supports;
    const bool lever = sp.form_finding == SupportCondition::Lever;
    if (c.steady_arm_lever() && sp.steady_arm_stiffness_N_m > 0)
      problem("catenary.supports.steady_arm_length_m",
              "a lever's vertical stiffness follows from its geometry: give steady_arm_length_m or "
              "steady_arm_stiffness_N_m, not both");
    if (c.steady_arm_lever() && !lever)
      problem("catenary.supports.form_finding",
              "the steady arm is a lever (steady_arm_length_m > 0): its geometry gives its vertical force, so "
              "form_finding must be \"lever\"");
    if (lever && !c.steady_arm_lever())
      problem("catenary.supports.form_finding",
              "\"lever\" needs the arm's geometry: steady_arm_length_m > 0 (and steady_arm_angle_deg, stagger_m)");
    if (lever && c.steady_arm_lever() && sp.stagger_m <= 0)
      problem("catenary.supports.stagger_m",
              "a straight wire (stagger 0) pulls no steady arm, which then has no vertical stiffness (> 0 allowed)");
  }

  // stitch wire: shorter than every span, carries at least one dropper, ends away from droppers
  // (in every span, its layout stretched to the span's length)
  if (c.kind == CatenaryKind::Stitched) {
    const double half = c.stitch_wire.length_m / 2;
    double shortest = c.span_length(0);
    for (int j = 0; j < c.span_count; ++j) shortest = std::min(shortest, c.span_length(j));
    if (c.stitch_wire.length_m >= shortest)
      problem("catenary.stitch_wire.length_m", "must be shorter than the span (< " + fmt(shortest) + " m)");
    bool carries = false, on_dropper = false;
    for (int j = 0; j < c.span_count && !on_dropper; ++j) {
      const double Lj = c.span_length(j);
      for (std::size_t d = 0; d < c.droppers.positions_m.size() && !on_dropper; ++d) {
        const double p = c.dropper_position_m(j, d);
        carries = carries || p < half || p > Lj - half;
        if (std::abs(p - half) < 1e-6 || std::abs(p - (Lj - half)) < 1e-6) {
          on_dropper = true;
          problem("catenary.stitch_wire.length_m", "a stitch-wire end falls on the dropper at " + fmt(p) + " m" +
                                                       (c.uniform_spans() ? "" : " of span " + std::to_string(j)) +
                                                       " (move the end or the dropper)");
        }
      }
    }
    if (!carries)
      problem("catenary.stitch_wire.length_m", "no dropper lies within length_m/2 = " + fmt(half) +
                                                   " m of a support, so nothing hangs from the stitch wire");
    if (c.span_count < 2)
      problem("catenary.span_count", "a stitched catenary needs an interior support (span_count >= 2)");
  }

  // pantographs: chain arrays of equal length, leading first, unique names
  std::set<std::string> names;
  double max_offset = 0.0, strips_behind = 0.0, strips_ahead = 0.0;
  for (std::size_t i = 0; i < s.pantographs.size(); ++i) {
    const auto& p = s.pantographs[i];
    const std::string pre = "pantograph[" + std::to_string(i) + "]";
    if (p.kind == PantographKind::Lumped) {
      std::size_t n = p.masses_kg.size();
      if (p.stiffnesses_N_m.size() != n)
        problem(pre + ".stiffnesses_N_m", "has " + std::to_string(p.stiffnesses_N_m.size()) +
                                              " values but masses_kg has " + std::to_string(n) +
                                              " (one stiffness per mass)");
      if (p.dampings_Ns_m.size() != n)
        problem(pre + ".dampings_Ns_m", "has " + std::to_string(p.dampings_Ns_m.size()) + " values but masses_kg has " +
                                            std::to_string(n) + " (one damping per mass)");
      // two strips hang from a head frame: mass 2
      if (p.strips == 2 && n < 2)
        problem(pre + ".strips",
                "two strips need a head frame under them: masses_kg needs at least 2 masses (the "
                "first is each strip, the second the frame)");
      // nonlinear elements: empty, or one value per element; a stop needs a spring to hold its
      // element's working position (a free element has none)
      const std::pair<const char*, const std::vector<double>*> lists[] = {
          {"end_stop_gaps_up_m", &p.end_stop_gaps_up_m},
          {"end_stop_gaps_down_m", &p.end_stop_gaps_down_m},
          {"friction_N", &p.friction_N}};
      for (const auto& [key, values] : lists)
        if (!values->empty() && values->size() != n)
          problem(pre + "." + key, "has " + std::to_string(values->size()) + " values but masses_kg has " +
                                       std::to_string(n) + " (one per element, 0 for none, or an empty list)");
      for (int side = 0; side < 2 && p.stiffnesses_N_m.size() == n; ++side) {
        const auto& gaps = side == 0 ? p.end_stop_gaps_up_m : p.end_stop_gaps_down_m;
        for (std::size_t j = 0; j < gaps.size() && j < n; ++j)
          if (gaps[j] > 0.0 && j + 1 == n)
            problem(pre + "." + lists[side].first,
                    "element " + std::to_string(j + 1) +
                        " joins the last mass to the roof: its travel is the frame's height, which depends on the "
                        "line's height where the pantograph stands, not a working position of the pantograph's own "
                        "(stops are on the inner elements: the head's suspension, the frame's joints)");
          else if (gaps[j] > 0.0 && p.stiffnesses_N_m[j] <= 0.0)
            problem(pre + "." + lists[side].first,
                    "element " + std::to_string(j + 1) +
                        " has a stop but no stiffness (k = 0): its static working position, from which the gap "
                        "is measured, is not defined");
      }
    }
    if (i == 0 && p.offset_m != 0.0)
      problem(pre + ".offset_m", "the first pantograph is the leading one (offset_m must be 0)");
    if (!names.insert(p.name).second)
      problem(pre + ".name", "\"" + spec::echo(p.name) + "\" is used twice (names must be unique)");
    max_offset = std::max(max_offset, p.offset_m);
    // a head of two strips reaches half their spacing ahead of its position and behind it
    if (p.kind == PantographKind::Lumped && p.strips == 2) {
      strips_behind = std::max(strips_behind, p.offset_m + 0.5 * p.strip_spacing_m);
      strips_ahead = std::max(strips_ahead, 0.5 * p.strip_spacing_m - p.offset_m);
    }
  }

  // run range: defaults, and every pantograph stays on the line
  RunDesc& r = s.run;
  if (!given("run.start_m")) r.start_m = std::max(max_offset, strips_behind);
  if (!given("run.end_m")) r.end_m = line - std::max(0.0, strips_ahead);
  if (r.end_m > line) problem("run.end_m", fmt(r.end_m) + " m is beyond the last support (<= " + fmt(line) + " m)");
  if (r.start_m >= r.end_m)
    problem(given("run.start_m") ? "run.start_m" : "run.end_m",
            "the run must move forward (start_m = " + fmt(r.start_m) + " < end_m = " + fmt(r.end_m) + ")");
  if (r.start_m < max_offset)
    problem("run.start_m", "a trailing pantograph would start at " + fmt(r.start_m - max_offset) +
                               " m, before the first support (start_m >= largest offset_m = " + fmt(max_offset) + ")");
  else if (r.start_m < strips_behind - 1e-12)
    problem("run.start_m", "a head's second strip would start at " + fmt(r.start_m - strips_behind) +
                               " m, before the first support (start_m >= " + fmt(strips_behind) +
                               ": the offset plus half the strips' spacing)");
  if (r.end_m <= line && r.end_m > line - strips_ahead + 1e-12)
    problem("run.end_m", "a head's first strip would end at " + fmt(r.end_m + strips_ahead) +
                             " m, beyond the last support (end_m <= " + fmt(line - strips_ahead) +
                             ": half the strips' spacing before it)");

  // evaluation window: default the central two spans, inside what every pantograph covers
  AnalysisDesc& a = s.analysis;
  const double cover_lo = r.start_m, cover_hi = r.end_m - max_offset;
  // (spans of their own lengths: the spans on either side of the support nearest the middle)
  double middle = line / 2, before = L, after = L;
  if (!c.uniform_spans() && c.span_count >= 2) {
    const std::vector<double> xs = c.support_positions_m();
    std::size_t j = 1;
    for (std::size_t k = 1; k + 1 < xs.size(); ++k)
      if (std::abs(xs[k] - line / 2) < std::abs(xs[j] - line / 2)) j = k;
    middle = xs[j], before = xs[j] - xs[j - 1], after = xs[j + 1] - xs[j];
  }
  if (!given("analysis.window_start_m")) a.window_start_m = std::max(cover_lo, middle - before);
  if (!given("analysis.window_end_m")) a.window_end_m = std::min(cover_hi, middle + after);
  if (a.window_start_m >= a.window_end_m)
    problem(given("analysis.window_start_m") ? "analysis.window_start_m" : "analysis.window_end_m",
            "the window is empty (window_start_m = " + fmt(a.window_start_m) +
                " must be < window_end_m = " + fmt(a.window_end_m) + ")");
  if (a.window_start_m < cover_lo)
    problem("analysis.window_start_m", "the window starts before the run (>= run.start_m = " + fmt(cover_lo) + ")");
  if (a.window_end_m > cover_hi)
    problem("analysis.window_end_m",
            "the window ends after the last pantograph leaves it (<= run.end_m - "
            "largest offset_m = " +
                fmt(cover_hi) + ")");

  // speed below the contact wire's wave speed
  const double c_wave = std::sqrt(c.contact_wire.tension_N / c.contact_wire.mass_per_length_kg_m);
  if (r.speed_m_s() >= c_wave)
    problem("run.speed_kmh", fmt(r.speed_kmh) + " km/h is not below the contact-wire wave speed " +
                                 fmt(std::round(c_wave * 3.6 * 10) / 10) +
                                 " km/h (sqrt(T/m); lower the speed or "
                                 "raise the tension)");
  // each section's own contact wire: its wave speed above the run's speed too
  {
    const auto& tensions = c.overlaps.contact_wire_tensions_N;
    const auto& masses = c.overlaps.contact_wire_masses_kg_m;
    for (std::size_t k = 0; k < std::max(tensions.size(), masses.size()); ++k) {
      const double T = k < tensions.size() ? tensions[k] : c.contact_wire.tension_N;
      const double mass = k < masses.size() ? masses[k] : c.contact_wire.mass_per_length_kg_m;
      const double ck = std::sqrt(T / mass);
      if (r.speed_m_s() >= ck) {
        problem(k < tensions.size() ? "catenary.overlaps.contact_wire_tensions_N"
                                    : "catenary.overlaps.contact_wire_masses_kg_m",
                "section " + std::to_string(k + 1) + "'s contact wire has a wave speed of " +
                    fmt(std::round(ck * 3.6 * 10) / 10) + " km/h, not above the run's " + fmt(r.speed_kmh) +
                    " km/h (raise its tension, or lighten it)");
        break;
      }
    }
  }

  // mesh size: a bounded number of elements
  if (line / r.element_length_m > 2.0e5)
    problem("run.element_length_m", "gives " + fmt(std::ceil(line / r.element_length_m)) +
                                        " elements per wire (at most 200000: use a larger element)");

  // frequency bands: edges strictly increasing
  const auto& edges = a.band_edges_hz;
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (edges[i] <= edges[i - 1]) {
      problem("analysis.band_edges_hz",
              "edges must be strictly increasing (" + fmt(edges[i - 1]) + " is followed by " + fmt(edges[i]) + ")");
      break;
    }

  // the criteria set: the supply's when not given; a file is read here, so a bad one stops the
  // scene (its own problems located in it) and a path is kept absolute (run.toml reads it back)
  if (!given("analysis.criteria")) a.criteria = default_criteria_of(c.supply);
  try {
    // a path from the scene file is relative to its folder, one from --set to the current folder
    const auto slash = s.source_path.find_last_of('/');
    const bool from_set = given("analysis.criteria") && s.locations.at("analysis.criteria").file == "--set";
    const std::string base = from_set || slash == std::string::npos ? std::string(".") : s.source_path.substr(0, slash);
    s.criteria = load_criteria(a.criteria, base);
    if (s.criteria.name != a.criteria) {
      std::error_code ec;
      const auto absolute = std::filesystem::weakly_canonical(s.criteria.name, ec);
      a.criteria = ec ? s.criteria.name : absolute.string();
      s.criteria.name = a.criteria;
    }
  } catch (const SceneError& e) {
    for (const auto& p : e.problems())
      if (p.key == "analysis.criteria")
        problem("analysis.criteria", p.message);
      else
        problems.push_back(p);
  }

  // render: even frame sizes (H.264 needs them)
  if (s.render.width_px % 2) problem("render.width_px", "must be even (" + fmt(s.render.width_px) + ")");
  if (s.render.height_px % 2) problem("render.height_px", "must be even (" + fmt(s.render.height_px) + ")");
}

}  // namespace wirewave
