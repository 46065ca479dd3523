// series.csv, metrics.json, elasticity.csv and the other files of a simulate folder.
#include "wirewave/output.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "wirewave/integrator.h"
#include "wirewave/recording.h"
#include "wirewave/version.h"
#include "wirewave/wave.h"

namespace wirewave {

std::string output_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string json_number(double x) { return std::isfinite(x) ? output_number(x) : "null"; }

namespace {
std::string num(double x) { return json_number(x); }
}  // namespace

std::string validation_json(const std::vector<ValidatedCase>& cases) {
  std::ostringstream json;
  json << "{\n  \"schema_version\": 2,\n  \"standard\": \"EN 50318:2002\",\n  \"cases\": [\n";
  bool all_pass = true;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const ValidationCase& c = cases[ci].validation;
    const auto& checked = cases[ci].checked;
    json << "    {\"scene\": " << json_string(c.scene_file) << ", \"speed_kmh\": " << num(c.speed_kmh)
         << ", \"source\": " << json_string(c.source) << ",\n     \"statistics\": [\n";
    for (std::size_t i = 0; i < checked.size(); ++i) {
      const auto& s = checked[i];
      all_pass = all_pass && s.pass;
      json << "       {\"statistic\": " << json_string(s.range.statistic) << ", \"value\": " << num(s.value)
           << ", \"lo\": " << num(s.range.lo) << ", \"hi\": " << num(s.range.hi)
           << ", \"unit\": " << json_string(s.range.unit) << ", \"pass\": " << (s.pass ? "true" : "false") << "}"
           << (i + 1 < checked.size() ? "," : "") << "\n";
    }
    json << "     ]}" << (ci + 1 < cases.size() ? "," : "") << "\n";
  }
  json << "  ],\n  \"pass\": " << (all_pass ? "true" : "false") << "\n}\n";
  return json.str();
}

std::string json_string(const std::string& s) { return quoted_string(s); }

std::string series_csv(const Recording& rec, const std::vector<std::vector<double>>& filtered) {
  std::string out = "time_s";
  for (std::size_t i = 0; i < rec.pantographs.size(); ++i) {
    const std::string p = "p" + std::to_string(i) + "_";
    out += "," + p + "position_m," + p + "contact_force_N," + p + "contact_force_filtered_N," + p +
           "head_displacement_m," + p + "wire_uplift_m";
  }
  // each strip's force of a head of two, after every pantograph's own columns
  for (std::size_t i = 0; i < rec.pantographs.size(); ++i)
    if (!rec.pantographs[i].strip_contact_force_N[0].empty()) {
      const std::string p = "p" + std::to_string(i) + "_";
      out += "," + p + "strip1_contact_force_N," + p + "strip2_contact_force_N";
    }
  // each tension section's wire's share, after those (a line with overlaps)
  for (std::size_t i = 0; i < rec.pantographs.size(); ++i)
    for (std::size_t w = 0; w < rec.pantographs[i].section_contact_force_N.size(); ++w)
      out += ",p" + std::to_string(i) + "_section" + std::to_string(w + 1) + "_contact_force_N";
  out += "\n";
  out.reserve(rec.time_s.size() * (12 + 60 * rec.pantographs.size()));
  char buf[160];
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", rec.time_s[k]);
    out += buf;
    for (std::size_t i = 0; i < rec.pantographs.size(); ++i) {
      const auto& p = rec.pantographs[i];
      std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.7g,%.7g", p.position_m[k], p.contact_force_N[k], filtered[i][k],
                    p.head_displacement_m[k], p.wire_uplift_m[k]);
      out += buf;
    }
    for (const auto& p : rec.pantographs)
      if (!p.strip_contact_force_N[0].empty()) {
        std::snprintf(buf, sizeof buf, ",%.4f,%.4f", p.strip_contact_force_N[0][k], p.strip_contact_force_N[1][k]);
        out += buf;
      }
    for (const auto& p : rec.pantographs)
      for (const auto& share : p.section_contact_force_N) {
        std::snprintf(buf, sizeof buf, ",%.4f", share[k]);
        out += buf;
      }
    out += "\n";
  }
  return out;
}

std::string metrics_json(const Model& m, const Recording& rec, const Evaluation& eval) {
  const Metrics& mt = eval.metrics;
  const auto& w = m.waves();
  std::ostringstream o;
  o << "{\n  \"schema_version\": 1,\n  \"scene\": " << json_string(m.scene().name) << ",\n";
  o << "  \"run\": {\"model\": " << json_string(name_of(m.scene().run.model))
    << ", \"speed_kmh\": " << num(m.scene().run.speed_kmh) << ", \"simulated_time_s\": " << num(m.duration_s())
    << ", \"wall_time_s\": " << num(rec.wall_time_s) << ", \"steps\": " << rec.steps << ", \"dofs\": " << m.dofs()
    << ",\n          \"integrator\": " << json_string(integrator_name(m.integrator()))
    << ", \"time_step_s\": " << num(m.time_step_s()) << ", \"sample_interval_s\": " << num(m.sample_interval_s())
    << ", \"window_start_m\": " << num(m.scene().analysis.window_start_m)
    << ", \"window_end_m\": " << num(m.scene().analysis.window_end_m)
    << ", \"moving_window_s\": " << num(m.scene().run.moving_window_s)
    << ", \"moving_window_reach_m\": " << num(moving_window_reach_m(m.scene()))
    << ", \"moving_window_behind_m\": " << num(kMovingWindowBehindShare * moving_window_reach_m(m.scene()))
    << ",\n          \"lowpass\": {\"cutoff_hz\": " << num(m.scene().analysis.lowpass_hz)
    << ", \"filter\": \"Butterworth order 4, forward-backward (zero phase, -6 dB at cut-off)\"}},\n";
  o << "  \"catenary\": {\"wave_speed_m_s\": " << num(w.contact_wave_speed_m_s)
    << ", \"speed_ratio\": " << num(w.speed_ratio) << ", \"doppler_factor\": " << num(w.doppler_factor)
    << ",\n               "
    << "\"reflection_coefficient\": " << num(w.reflection_coefficient)
    << ", \"amplification_coefficient\": " << num(w.amplification_coefficient)
    << ",\n               \"elasticity_max_m_N\": " << num(mt.elasticity.max_m_N)
    << ", \"elasticity_min_m_N\": " << num(mt.elasticity.min_m_N)
    << ",\n               \"elasticity_uniformity\": " << num(mt.elasticity.uniformity) << "},\n  \"pantographs\": [\n";
  for (std::size_t i = 0; i < mt.pantographs.size(); ++i) {
    const auto& p = mt.pantographs[i];
    o << "    {\"name\": " << json_string(p.name);
    for (const auto& st : pantograph_statistics()) o << ", \"" << st.name << "\": " << num(st.value(p));
    o << ",\n     \"bands\": [";
    for (std::size_t b = 0; b < p.bands.size(); ++b)
      o << (b ? ", " : "") << "{\"lo_hz\": " << num(p.bands[b].lo_hz) << ", \"hi_hz\": " << num(p.bands[b].hi_hz)
        << ", \"band_std_force_N\": " << num(p.bands[b].std_force_N) << "}";
    o << "],\n     \"loss_events\": [";
    for (std::size_t e = 0; e < p.loss_events.size(); ++e) {
      const auto& ev = p.loss_events[e];
      o << (e ? ",\n       " : "") << "{\"start_m\": " << num(ev.start_m) << ", \"start_s\": " << num(ev.start_s)
        << ", \"duration_s\": " << num(ev.duration_s) << ", \"max_gap_m\": " << num(ev.max_gap_m) << "}";
    }
    o << "]}" << (i + 1 < mt.pantographs.size() ? "," : "") << "\n";
  }
  // the verdict: the criteria set and every check
  const Verdict& v = eval.verdict;
  o << "  ],\n  \"verdict\": {\"criteria\": " << json_string(v.set_name) << ", \"title\": " << json_string(v.set_title)
    << ", \"result\": " << json_string(v.word()) << ",\n    \"checks\": [\n";
  for (std::size_t c = 0; c < v.checks.size(); ++c) {
    const CheckResult& r = v.checks[c];
    o << "      {\"pantograph\": " << json_string(r.pantograph) << ", \"id\": " << json_string(r.criterion.id)
      << ", \"statistic\": " << json_string(r.criterion.statistic) << ", \"value\": " << num(r.value)
      << ", \"lower\": " << (r.has_lower ? num(r.lower) : "null")
      << ", \"upper\": " << (r.has_upper ? num(r.upper) : "null") << ", \"result\": " << json_string(name_of(r.status))
      << ", \"limit\": " << json_string(r.limit_text) << ", \"why_not\": " << json_string(r.why_not)
      << ", \"mark\": " << json_string(r.criterion.mark) << "}" << (c + 1 < v.checks.size() ? "," : "") << "\n";
  }
  o << "    ]},\n  \"validation\": {\"claim\": " << (eval.validation.holds() ? "true" : "false") << ", \"reference\": "
    << (eval.validation.reference ? json_string(eval.validation.reference->scene_file) : std::string("null"))
    << ", \"differing_keys\": [";
  for (std::size_t k = 0; k < eval.validation.differing_keys.size(); ++k)
    o << (k ? ", " : "") << json_string(eval.validation.differing_keys[k]);
  o << "]}\n}\n";
  return o.str();
}

std::string spans_csv(const Metrics& mt) {
  std::string out =
      "pantograph,span,start_m,end_m,mean_force_N,std_force_N,max_force_N,min_force_N,contact_loss_percent,samples\n";
  for (std::size_t i = 0; i < mt.pantographs.size(); ++i)
    for (const auto& sp : mt.pantographs[i].spans)
      out += std::to_string(i) + "," + std::to_string(sp.span) + "," + num(sp.start_m) + "," + num(sp.end_m) + "," +
             num(sp.mean_force_N) + "," + num(sp.std_force_N) + "," + num(sp.max_force_N) + "," + num(sp.min_force_N) +
             "," + num(sp.contact_loss_percent) + "," + std::to_string(sp.samples) + "\n";
  return out;
}

// the static contact-wire height at station i, as built and as designed: two cells, empty when
// the model has no static profile (string_modal; stiffness on the design line)
std::string static_height_cells(const Model& m, std::size_t i) {
  const auto& z = m.line().contact_height_m;
  const auto& zd = m.line().design_contact_height_m;
  if (!m.line().has_static_profiles() || i >= z.size()) return ",";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.7g,%.7g", z[i], zd[i]);
  return buf;
}

std::string elasticity_csv(const Model& m) {
  std::string out = "position_m,elasticity_m_N,static_height_m,design_static_height_m\n";
  const auto& x = m.statics().mesh().x_m;
  const auto& e = m.statics().elasticity();
  char buf[64];
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!m.scene().analysis.in_window(x[i])) continue;
    std::snprintf(buf, sizeof buf, "%.4f,%.6e,", x[i], e[i]);
    out += buf + static_height_cells(m, i) + "\n";
  }
  return out;
}

std::string droppers_csv(const Model& m) {
  if (!m.line().form_found) return "";
  // position_m is measured from the span's first support (span 0 starts at the line's start);
  // hangs_from says whether the dropper's upper end is on the messenger or a stitch wire
  // length_m is as built, design_length_m as form-found for the design, length_error_m as cut
  // (a line of several tension sections: each dropper's section, 1-based, last; an overlap's spans
  // have both sections' droppers)
  const bool sections = m.scene().catenary.overlaps.any();
  std::string out = "span,position_m,length_m,static_tension_N,hangs_from,design_length_m,length_error_m";
  out += sections ? ",section\n" : "\n";
  char buf[160];
  for (const auto& d : m.line().droppers) {
    std::snprintf(buf, sizeof buf, "%d,%.4f,%.5f,%.3f,%s,%.5f,%.5f", d.span, d.position_m, d.length_m,
                  d.static_tension_N, d.on_stitch_wire ? "stitch_wire" : "messenger", d.design_length_m,
                  d.length_error_m);
    out += buf;
    out += sections ? "," + std::to_string(d.section + 1) + "\n" : "\n";
  }
  return out;
}

std::string supports_csv(const Recording& rec) {
  std::string out = "time_s";
  char buf[64];
  for (double x : rec.support_x_m) {
    std::snprintf(buf, sizeof buf, ",support_at_%.3f_m_uplift_m", x);
    out += buf;
  }
  out += "\n";
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", rec.time_s[k]);
    out += buf;
    for (const auto& u : rec.support_uplift_m) {
      std::snprintf(buf, sizeof buf, ",%.7g", u[k]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

std::string wire_shapes_csv(const Model& m, const Recording& rec) {
  // each row also has the wire's static height there, as built and as designed (the uplift is
  // measured from the first)
  std::string out = "time_s,position_m,contact_uplift_m,messenger_uplift_m,static_contact_m,design_static_contact_m\n";
  char buf[96];
  for (const WireSnapshot* s : snapshots_at_steps(m, rec, steps_at_positions(m, wire_shape_positions(m)))) {
    const WireSnapshot& w = *s;
    for (std::size_t j = 0; j < rec.field_x_m.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.6f,%.4f,%.7g,", w.time_s, rec.field_x_m[j], w.contact_m[j]);
      out += buf;
      if (j < w.messenger_m.size()) {
        std::snprintf(buf, sizeof buf, "%.7g", w.messenger_m[j]);
        out += buf;
      }
      out += "," + static_height_cells(m, j) + "\n";
    }
  }
  return out;
}

std::string frames_bin(const Recording& rec) {
  const std::size_t n = rec.field_x_m.size();
  const std::size_t nd = rec.fields.empty() ? 0 : rec.fields[0].dropper_force_N.size();
  const bool mw = !rec.fields.empty() && rec.fields[0].messenger_m.size() == n;
  const bool sw = !rec.fields.empty() && rec.fields[0].stitch_m.size() == n;
  // (a line with overlaps: the other section's wires too, announced by an eighth field)
  const bool second = !rec.fields.empty() && rec.fields[0].second_contact_m.size() == n;
  std::string out = "wirewave-frames 1 " + std::to_string(n) + " " + std::to_string(rec.fields.size()) + " " +
                    std::to_string(nd) + " " + (mw ? "1" : "0") + " " + (sw ? "1" : "0") + (second ? " 1" : "") + "\n";
  auto put = [&](const void* p, std::size_t bytes) { out.append(static_cast<const char*>(p), bytes); };
  put(rec.field_x_m.data(), n * sizeof(double));
  auto floats = [&](const std::vector<double>& v, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const float f = static_cast<float>(i < v.size() ? v[i] : 0.0);
      put(&f, sizeof f);
    }
  };
  for (const auto& w : rec.fields) {
    put(&w.time_s, sizeof w.time_s);
    floats(w.contact_m, n);
    if (mw) floats(w.messenger_m, n);
    if (sw) floats(w.stitch_m, n);
    floats(w.dropper_force_N, nd);
    if (second) {
      floats(w.second_contact_m, n);
      floats(w.second_messenger_m, n);
    }
  }
  return out;
}

std::string run_toml(const Model& m, const Recording& rec) {
  std::ostringstream o;
  o << "# What made this folder; `wirewave report --from` and `render --from` read it back.\n[run]\nwirewave = "
    << json_string(version()) << "\ncommit = " << json_string(git_commit())
    << "\nmodel = " << json_string(name_of(m.scene().run.model)) << "\nsteps = " << rec.steps
    << "\nwall_time_s = " << num(rec.wall_time_s) << "\nmin_dropper_force_N = " << num(rec.min_dropper_force_N)
    << "\n\n# every resolved scene value\n[scene]\n";
  for (const auto& [key, value] : m.scene().value_text) o << json_string(key) << " = " << json_string(value) << "\n";
  return o.str();
}

void write_simulation_files(const std::string& dir, const Model& m, const Recording& rec, const Evaluation& eval,
                            bool frames) {
  write_text_file(dir + "/series.csv", series_csv(rec, eval.filtered));
  if (frames) write_text_file(dir + "/frames.bin", frames_bin(rec));
  write_text_file(dir + "/metrics.json", metrics_json(m, rec, eval));
  write_text_file(dir + "/spans.csv", spans_csv(eval.metrics));
  write_text_file(dir + "/elasticity.csv", elasticity_csv(m));
  if (m.line().form_found) write_text_file(dir + "/droppers.csv", droppers_csv(m));
  write_text_file(dir + "/supports.csv", supports_csv(rec));
  write_text_file(dir + "/wire_shapes.csv", wire_shapes_csv(m, rec));
  write_text_file(dir + "/run.toml", run_toml(m, rec));
  write_text_file(dir + "/" + kFolderSceneFile,
                  "# The scene this folder was made from (every value exact, --set values included): `wirewave "
                  "simulate` of it\n# gives the same run; `report`, `plot` and `render --from` this folder read it "
                  "when no scene is given.\n" +
                      scene_text(m.scene()));
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace wirewave
