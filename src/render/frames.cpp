// From a recorded run to the frames' states: exact frame times t_k = k / fps, the wire field
// interpolated between the two recorded steps around each, and the line's rest geometry.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "drawing.h"
#include "wirewave/recording.h"
#include "wirewave/render.h"

namespace wirewave {

View parse_view(const std::string& name) {
  if (name == "follow") return View::Follow;
  if (name == "overview") return View::Overview;
  if (name == "perspective") return View::Perspective;
  throw std::invalid_argument("unknown view '" + name + "' (one of follow, overview, perspective)");
}

const char* view_name(View v) {
  switch (v) {
    case View::Follow:
      return "follow";
    case View::Overview:
      return "overview";
    case View::Perspective:
      return "perspective";
  }
  return "?";
}

namespace {

std::vector<double> blend(const std::vector<double>& a, const std::vector<double>& b, double w) {
  if (w == 0.0 || b.size() != a.size()) return a;
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = (1 - w) * a[i] + w * b[i];
  return out;
}

double at_time(const std::vector<double>& series, double sample_s, double t) {
  if (series.empty()) return 0.0;
  const double s = t / sample_s;
  const std::size_t i = std::min(series.size() - 1, static_cast<std::size_t>(std::max(0.0, std::floor(s + 1e-9))));
  if (i + 1 >= series.size()) return series.back();
  const double w = std::clamp(s - static_cast<double>(i), 0.0, 1.0);
  return (1 - w) * series[i] + w * series[i + 1];
}
}  // namespace

std::vector<FrameState> frame_states(const Model& m, const Recording& rec, double fps) {
  std::vector<FrameState> out;
  const long n = frame_count(m, fps);
  // the recorded snapshots by step
  auto snapshot = [&](long step) -> const WireSnapshot& {
    const WireSnapshot* w = snapshot_at_step(m, rec, step);
    if (!w)
      throw std::logic_error("the run did not keep the wire field at step " + std::to_string(step) +
                             " (simulate with frame_field_steps)");
    return *w;
  };
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fps;  // exact, never accumulated
    const auto [s, w] = step_at_time(m, t);
    const WireSnapshot& a = snapshot(s);
    const WireSnapshot& b = w > 0 ? snapshot(s + 1) : a;
    FrameState f;
    f.time_s = t;
    f.contact_m = blend(a.contact_m, b.contact_m, w);
    f.messenger_m = blend(a.messenger_m, b.messenger_m, w);
    f.stitch_m = blend(a.stitch_m, b.stitch_m, w);
    f.dropper_force_N = blend(a.dropper_force_N, b.dropper_force_N, w);
    f.second_contact_m = blend(a.second_contact_m, b.second_contact_m, w);
    f.second_messenger_m = blend(a.second_messenger_m, b.second_messenger_m, w);
    for (std::size_t i = 0; i < rec.pantographs.size(); ++i) {
      const auto& tr = rec.pantographs[i];
      PantographState p;
      p.name = m.pantographs()[i].name;
      p.position_m = m.position_at_time_m(i, t);
      p.head_displacement_m = at_time(tr.head_displacement_m, m.sample_interval_s(), t);
      p.contact_force_N = at_time(tr.contact_force_N, m.sample_interval_s(), t);
      p.wire_uplift_m = at_time(tr.wire_uplift_m, m.sample_interval_s(), t);
      const auto& model_p = m.pantographs()[i];
      if (model_p.strips == 2) p.strip_spacing_m = model_p.strip_offset_m[0] - model_p.strip_offset_m[1];
      f.pantographs.push_back(p);
    }
    out.push_back(std::move(f));
  }
  return out;
}

LineGeometry line_geometry(const Model& m, const std::vector<double>& stations) {
  const CatenaryDesc& c = m.scene().catenary;
  const Mesh& mesh = m.statics().mesh();
  if (mesh.x_m.size() != stations.size())
    throw std::logic_error("the wire field is not on the static model's stations");
  LineGeometry g;
  g.x_m = stations;
  g.encumbrance_m = c.kind == CatenaryKind::SingleWire ? 0.0 : c.encumbrance_m;
  g.span_m = c.span_length_m;
  g.window_start_m = m.scene().analysis.window_start_m;
  g.window_end_m = m.scene().analysis.window_end_m;
  for (int s : mesh.support_station) g.support_x_m.push_back(mesh.x_m[static_cast<std::size_t>(s)]);
  // what only the 3-D view draws: wire radii from their mass per length at copper's density (a
  // drawing's size, not the model's), the stagger and the steady arm's geometry (the scene's lever;
  // otherwise 1 m at 10 degrees, for the drawing), clamps where the droppers carry their mass
  auto radius = [](const WireDesc& w, double fallback) {
    const double copper_kg_m3 = 8900.0;
    return w.mass_per_length_kg_m > 0 ? std::sqrt(w.mass_per_length_kg_m / (copper_kg_m3 * M_PI)) : fallback;
  };
  g.contact_radius_m = radius(c.contact_wire, g.contact_radius_m);
  g.messenger_radius_m = radius(c.messenger_wire, g.messenger_radius_m);
  g.stitch_radius_m = radius(c.stitch_wire, g.stitch_radius_m);
  g.stagger_m = c.supports.stagger_m;
  if (c.steady_arm_lever()) {
    g.steady_arm_length_m = c.supports.steady_arm_length_m;
    g.steady_arm_angle_deg = c.supports.steady_arm_angle_deg;
  }
  g.contact_clamps = c.droppers.contact_clamp_mass_kg > 0;
  g.messenger_clamps = c.droppers.messenger_clamp_mass_kg > 0;
  // the design profile: contact wire at its presag, messenger on a parabola carrying both
  // wires' weight (the catenary's classic sag w L^2 / 8 T), never closer than 0.2 m
  const double g_m_s2 = 9.81;
  const double w = g_m_s2 * (c.contact_wire.mass_per_length_kg_m + c.messenger_wire.mass_per_length_kg_m);
  // in each span: its bump 4 u (1 - u) and the messenger's sag for its length
  auto bump = [&](double x) {
    const CatenaryDesc::SpanAt span = c.span_at(x);
    const double u = (x - span.start_m) / span.length_m;
    return 4 * u * (1 - u);
  };
  auto sag_at = [&](double x) {
    const double L = c.span_at(x).length_m;
    return c.messenger_wire.tension_N > 0
               ? std::min(w * L * L / (8 * c.messenger_wire.tension_N), c.encumbrance_m - 0.2)
               : 0.0;
  };
  for (double x : stations) {
    g.contact_z_m.push_back(-c.presag_m * bump(x));
    g.messenger_z_m.push_back(g.encumbrance_m - sag_at(x) * bump(x));
    g.stitch_z_m.push_back(std::nan(""));
  }
  // the static line the run had: fe's form-found heights as built, the messenger over the
  // design's (droppers cut to a deviation leave it nearly where it was); stiffness: the drawn
  // level line set off by the heights it ran on (its design's support heights, an overlap's rise,
  // an as-built deviation), the messenger over the design's
  const auto& built = m.line().contact_height_m;
  const auto& design = m.line().design_contact_height_m;
  if (m.line().has_static_profiles() && built.size() == stations.size()) {
    for (std::size_t i = 0; i < stations.size(); ++i) {
      if (m.line().form_found) {
        g.messenger_z_m[i] += design[i];
        g.contact_z_m[i] = built[i];
      } else {
        g.messenger_z_m[i] += design[i];
        g.contact_z_m[i] += built[i];
      }
    }
  }
  // stitch wires: a chord between the messenger at their ends, hanging a little below it
  if (c.kind == CatenaryKind::Stitched)
    for (std::size_t j = 1; j + 1 < g.support_x_m.size(); ++j) {
      const double xs = g.support_x_m[j], half = c.stitch_wire.length_m / 2;
      for (std::size_t i = 0; i < stations.size(); ++i) {
        const double x = stations[i];
        if (x < xs - half || x > xs + half) continue;
        const double u = (x - (xs - half)) / (2 * half);
        const double ends = g.encumbrance_m - sag_at(xs + half) * bump(xs + half);
        g.stitch_z_m[i] = ends - 0.08 * g.encumbrance_m * 4 * u * (1 - u);
      }
    }
  // a line with overlaps: the other section's wires beside the running one, its messenger as far
  // above it as the running wire's is. Sideways (the 3-D view; drawing only, the model has no
  // lateral positions): in an overlap the leaving section 0.15 m to the left of the stagger, the
  // arriving one 0.15 m to the right, each moving there over the span before the overlap (or
  // back after it) while it runs, and leaving the track towards its anchor, 2.5 m out, past its reach
  const auto& second = m.line().second_contact_height_m;
  const std::vector<double> supports = c.support_positions_m();
  const auto sections = c.tension_sections();
  if (second.size() == stations.size()) {
    for (std::size_t i = 0; i < stations.size(); ++i) {
      // (heights on the running wire's footing: fe's absolute, stiffness's set off the drawn level line)
      const bool absolute = m.line().form_found || built.size() != stations.size();
      g.second_contact_z_m.push_back(absolute ? second[i] : g.contact_z_m[i] + (second[i] - built[i]));
      g.second_messenger_z_m.push_back(second[i] + g.messenger_z_m[i] - g.contact_z_m[i]);
      // (the wire beside: the section that is not the running one there, between its anchors)
      const double x = stations[i];
      const std::size_t running = running_section(sections, x);
      double run_y = 0, other_y = 0;
      for (std::size_t k = 0; k < sections.size(); ++k) {
        const TensionSection& t = sections[k];
        const double end = supports[static_cast<std::size_t>(t.last_support)];
        if (x < t.start_m || x > end) continue;
        // the overlap it is in here (arriving: the one before it, leaving: the one after), its side
        const bool arriving = t.overlap_before >= 0 && x <= sections[k - 1].reach_to_m + g.span_m;
        const bool leaving = t.overlap_after >= 0 && x >= sections[k + 1].reach_from_m - g.span_m;
        if (!arriving && !leaving) continue;
        const double side = arriving ? -1.0 : 1.0;
        const double in_overlap = arriving ? x - sections[k - 1].reach_to_m : sections[k + 1].reach_from_m - x;
        const double beyond = std::max({0.0, t.reach_from_m - x, x - t.reach_to_m});
        if (k == running)  // over the span beside the overlap to 0.15 m, and 0.15 m in it
          run_y = side * 0.15 * std::clamp(1.0 - in_overlap / g.span_m, 0.0, 1.0);
        else
          other_y = side * (0.15 + 2.35 * std::clamp(beyond / g.span_m, 0.0, 1.0));
      }
      g.running_lateral_m.push_back(run_y);
      g.second_lateral_m.push_back(other_y);
      // (where the running wire changes section, the drawn lines change wires)
      g.running_changes.push_back(i > 0 && running != running_section(sections, stations[i - 1]));
    }
    auto station = [&](int support) {
      return static_cast<int>(drawing::station_at(stations, supports[static_cast<std::size_t>(support)]));
    };
    for (const TensionSection& t : sections) {
      if (t.overlap_before >= 0) g.inner_anchors.push_back({station(t.first_support), 1});
      if (t.overlap_after >= 0) g.inner_anchors.push_back({station(t.last_support), -1});
    }
  }
  // the droppers: the mesh's, or on a line with overlaps each section's (in the model's order,
  // those of the section beside the running wire hanging in its wires)
  const auto& line_droppers = m.line().droppers;
  if (!second.empty() && !line_droppers.empty()) {
    for (const auto& d : line_droppers) {
      LineGeometry::Dropper dr;
      const double x = supports[static_cast<std::size_t>(d.span)] + d.position_m;
      dr.station = static_cast<int>(drawing::station_at(stations, x));
      dr.x_m = stations[static_cast<std::size_t>(dr.station)];
      dr.on_stitch = d.on_stitch_wire;
      dr.second = running_section(sections, x) != static_cast<std::size_t>(d.section);
      dr.static_tension_N = d.static_tension_N;
      g.droppers.push_back(dr);
    }
    return g;
  }
  for (std::size_t d = 0; d < mesh.dropper_station.size(); ++d) {
    LineGeometry::Dropper dr;
    dr.station = mesh.dropper_station[d];
    dr.x_m = mesh.x_m[static_cast<std::size_t>(dr.station)];
    dr.on_stitch = mesh.dropper_on_stitch[d];
    if (d < m.line().droppers.size()) dr.static_tension_N = m.line().droppers[d].static_tension_N;
    g.droppers.push_back(dr);
  }
  return g;
}

std::size_t poster_frame(const std::vector<FrameState>& frames, const SceneDesc& scene, std::size_t follow) {
  const double middle = 0.5 * (scene.analysis.window_start_m + scene.analysis.window_end_m);
  for (std::size_t k = 0; k < frames.size(); ++k)
    if (follow < frames[k].pantographs.size() && frames[k].pantographs[follow].position_m >= middle) return k;
  return frames.empty() ? 0 : frames.size() - 1;
}

}  // namespace wirewave
