// The configuration report: verdict, metrics, the paper's and the engineering figures, the
// catenary, the scene with every parameter and its provenance, and the run facts.
#include "wirewave/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>

#include "../scene/spec.h"
#include "wirewave/integrator.h"
#include "wirewave/output.h"
#include "wirewave/plots.h"
#include "wirewave/validation.h"
#include "wirewave/version.h"

namespace wirewave {

std::string html_escape(const std::string& t) {
  std::string o;
  for (char c : t) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::vector<QualityCheck> quality_checks(const Model& m, const Metrics& mt) {
  std::vector<QualityCheck> out;
  const double v = m.scene().run.speed_kmh;
  for (const auto& p : mt.pantographs) {
    const double fm_max = 0.00097 * v * v + 70.0;
    out.push_back({p.name, "mean contact force Fm",
                   "Fm <= 0.00097 v^2 + 70 N = " + std::to_string(std::lround(fm_max)) + " N (AC lines)",
                   "[S] reference/data.md section 5", p.mean_force_N, p.mean_force_N <= fm_max});
    out.push_back({p.name, "standard deviation",
                   "sd <= 0.3 Fm = " + std::to_string(std::lround(0.3 * p.mean_force_N)) + " N",
                   "[A] common acceptance check, reference/data.md section 5", p.std_force_N,
                   p.std_force_N <= 0.3 * p.mean_force_N});
    out.push_back({p.name, "statistical minimum Fm - 3 sd", "> 0 N",
                   "[A] common acceptance check, reference/data.md section 5", p.stat_min_force_N,
                   p.stat_min_force_N > 0});
    out.push_back({p.name, "contact loss", "0 % of the window", "[A] as the EN 50318 reference results",
                   p.contact_loss_percent, p.contact_loss_percent == 0.0});
  }
  return out;
}

namespace {
std::string num(double x, int digits = 4) {
  std::ostringstream o;
  o.precision(digits);
  o << x;
  return o.str();
}

const char* const kStyle = R"(
body{font-family:"DejaVu Sans",sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}th,td{border:1px solid #ccc;padding:.3em .6em;text-align:left}
th{background:#f2f6fa}td.n{text-align:right;font-variant-numeric:tabular-nums}
.verdict{border:3px solid;padding:.6em 1em;border-radius:6px}.pass{border-color:#009E73}.fail{border-color:#D55E00}
.ok{color:#007a58;font-weight:bold}.bad{color:#b34700;font-weight:bold}
figure{margin:1em 0}figure img{width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#555}
.mark{font-family:monospace;color:#555}td.u{white-space:nowrap}
.strip{display:flex;gap:.6em}.strip figure{flex:1;margin:.4em 0}
@media print{video{display:none}h2{page-break-after:avoid}figure{page-break-inside:avoid}}
)";

}  // namespace

const char* report_css() { return kStyle; }

std::string figure_html(const NamedFigure& f) {
  return "<figure><img src=\"" + f.name + ".png\" alt=\"" + html_escape(f.figure.title) + "\"><figcaption>" +
         html_escape(f.figure.title) + " (<a href=\"" + f.name + ".svg\">SVG</a>)</figcaption></figure>\n";
}

namespace {
// the animation: the video with its poster, the GIF where video does not play, the key frames
std::string animation_html(const ReportAnimation& a) {
  std::ostringstream o;
  o << "<section id=\"animation\"><h2>The run, animated</h2>\n";
  if (!a.video.empty())
    o << "<video controls loop muted playsinline preload=\"metadata\" poster=\"" << a.poster
      << "\" style=\"width:100%\"><source src=\"" << a.video << "\" type=\"video/mp4\"><img src=\"" << a.gif
      << "\" alt=\"animation of the run\" style=\"width:100%\"></video>\n<p>Also as <a href=\"" << a.gif
      << "\">a GIF preview</a>.</p>\n";
  if (!a.note.empty()) o << "<p class=\"bad\">" << html_escape(a.note) << "</p>\n";
  if (!a.remark.empty()) o << "<p>" << html_escape(a.remark) << "</p>\n";
  o << "<div class=\"strip\">";
  for (const auto& k : a.key_frames)
    o << "<figure><img src=\"" << k.file << "\" alt=\"" << html_escape(k.caption) << "\"><figcaption>"
      << html_escape(k.caption) << "</figcaption></figure>";
  o << "</div></section>\n";
  return o.str();
}
}  // namespace

ReportTiming write_report(const std::string& dir, const Model& m, const Recording& rec, const Evaluation& eval,
                          const std::vector<ComparedModel>& compared, const AnimationMaker& animation,
                          const std::vector<std::string>& inputs) {
  ReportTiming timing;
  const Metrics& mt = eval.metrics;
  const auto t0 = std::chrono::steady_clock::now();
  const auto figures = standard_figures(m, rec, eval);
  std::vector<LabelledForces> runs;
  for (const auto& c : compared)
    if (c.error.empty()) runs.push_back({c.model, &c.rec, &c.eval.filtered});
  const auto comparison = compared.empty() ? std::vector<NamedFigure>{} : overlaid_force_figures(m, runs);
  const SceneDesc& s = m.scene();
  const auto checks = quality_checks(m, mt);
  bool all_pass = true;
  for (const auto& c : checks) all_pass = all_pass && c.pass;

  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(s.name)
    << " - wirewave report</title><style>" << kStyle << "</style></head><body>\n";
  o << "<h1>" << html_escape(s.name) << "</h1>\n<p>" << html_escape(s.description) << "</p>\n";
  // verdict
  o << "<section id=\"verdict\"><h2>Verdict</h2><div class=\"verdict " << (all_pass ? "pass" : "fail") << "\"><p><b>"
    << (all_pass ? "Every quality check passes." : "Not every quality check passes.") << "</b> Statistics of the "
    << num(s.analysis.lowpass_hz) << " Hz low-passed contact force over " << num(s.analysis.window_start_m) << "-"
    << num(s.analysis.window_end_m)
    << " m.</p>\n<table><tr><th>pantograph</th><th>check</th><th>value</th><th>criterion</th><th>"
       "result</th><th>source</th></tr>\n";
  for (const auto& c : checks)
    o << "<tr><td>" << html_escape(c.pantograph) << "</td><td>" << html_escape(c.what) << "</td><td class=\"n\">"
      << num(c.value) << "</td><td>" << html_escape(c.criterion) << "</td><td class=\""
      << (c.pass ? "ok\">pass" : "bad\">fail") << "</td><td>" << html_escape(c.source) << "</td></tr>\n";
  o << "</table></div>\n";
  // a validation case: its acceptance ranges next to the verdict
  if (const auto vc = validation_case_of(s); vc && !mt.pantographs.empty()) {
    const auto checked = check_case(*vc, mt.pantographs[0]);
    const auto inside = std::count_if(checked.begin(), checked.end(), [](const CheckedStatistic& c) { return c.pass; });
    o << "<p id=\"validation\"><b>EN 50318:2002 validation:</b> " << inside << " of " << checked.size()
      << " statistics of the leading pantograph inside the reference ranges (" << html_escape(vc->source) << ").</p>\n";
    for (const auto& f : figures)
      if (f.group == FigureGroup::Verdict) o << figure_html(f);
  }
  o << "</section>\n";
  // metrics
  o << "<section id=\"metrics\"><h2>Contact force statistics</h2><table "
       "id=\"metrics-table\"><tr><th>pantograph</th><th>Fm [N]</th>"
       "<th>sd [N]</th><th>Fm+3sd [N]</th><th>Fm-3sd [N]</th><th>max [N]</th><th>min [N]</th><th>contact loss [%]</th>"
       "<th>support uplift [mm]</th></tr>\n";
  for (const auto& p : mt.pantographs)
    o << "<tr><td>" << html_escape(p.name) << "</td><td class=\"n\">" << num(p.mean_force_N) << "</td><td class=\"n\">"
      << num(p.std_force_N) << "</td><td class=\"n\">" << num(p.stat_max_force_N) << "</td><td class=\"n\">"
      << num(p.stat_min_force_N) << "</td><td class=\"n\">" << num(p.max_force_N) << "</td><td class=\"n\">"
      << num(p.min_force_N) << "</td><td class=\"n\">" << num(p.contact_loss_percent) << "</td><td class=\"n\">"
      << num(1000 * p.max_support_uplift_m) << "</td></tr>\n";
  o << "</table><p>Data: <a href=\"metrics.json\">metrics.json</a>, <a "
       "href=\"series.csv\">series.csv</a>.</p></section>\n";
  // the paper's figures, then the engineering ones
  o << "<section id=\"paper-figures\"><h2>The paper's figures</h2>\n";
  for (const auto& f : figures)
    if (f.group == FigureGroup::Paper) o << figure_html(f);
  o << "</section>\n";
  const std::string page_head = o.str();  // the animation section goes here, once it is made
  o.str("");
  o << "<section id=\"engineering-figures\"><h2>Engineering figures</h2>\n";
  for (const auto& f : figures)
    if (f.group == FigureGroup::Engineering) o << figure_html(f);
  o << "</section>\n";
  // the same scene with every model
  if (!compared.empty()) {
    o << "<section id=\"model-comparison\"><h2>Every model on this scene</h2><p>The scene as given, with only "
         "<span class=\"mark\">run.model</span> changed; statistics as above.</p><table id=\"comparison-table\">"
         "<tr><th>model</th><th>pantograph</th><th>Fm [N]</th><th>sd [N]</th><th>max [N]</th><th>min [N]</th>"
         "<th>contact loss [%]</th><th>support uplift [mm]</th><th>unknowns</th><th>wall time [s]</th>"
         "<th>real-time factor</th></tr>\n";
    for (const auto& c : compared) {
      if (!c.error.empty()) {
        o << "<tr><td>" << html_escape(c.model)
          << "</td><td colspan=\"10\" class=\"bad\">did not run: " << html_escape(c.error) << "</td></tr>\n";
        continue;
      }
      for (const auto& p : c.eval.metrics.pantographs)
        o << "<tr><td>" << html_escape(c.model) << (c.model == name_of(s.run.model) ? " (this report)" : "")
          << "</td><td>" << html_escape(p.name) << "</td><td class=\"n\">" << num(p.mean_force_N)
          << "</td><td class=\"n\">" << num(p.std_force_N) << "</td><td class=\"n\">" << num(p.max_force_N)
          << "</td><td class=\"n\">" << num(p.min_force_N) << "</td><td class=\"n\">" << num(p.contact_loss_percent)
          << "</td><td class=\"n\">" << num(1000 * p.max_support_uplift_m) << "</td><td class=\"n\">" << c.dofs
          << "</td><td class=\"n\">" << num(c.rec.wall_time_s, 3) << "</td><td class=\"n\">"
          << num(c.simulated_s / std::max(c.rec.wall_time_s, 1e-9), 3) << "</td></tr>\n";
    }
    o << "</table>\n";
    for (const auto& f : comparison) o << figure_html(f);
    o << "</section>\n";
  }
  // the catenary
  const WaveFacts& w = m.waves();
  o << "<section id=\"catenary\"><h2>The catenary</h2><table>"
    << "<tr><th>contact-wire wave speed</th><td class=\"n\">" << num(w.contact_wave_speed_m_s) << " m/s</td></tr>"
    << "<tr><th>speed ratio v/c</th><td class=\"n\">" << num(w.speed_ratio, 3)
    << (w.speed_ratio > 0.7 ? " (above 0.7!)" : "")
    << "</td></tr><tr><th>Doppler factor (c - v)/(c + v)</th><td class=\"n\">" << num(w.doppler_factor, 3)
    << "</td></tr><tr><th>reflection coefficient Z_m/(Z_c + Z_m)</th><td class=\"n\">"
    << num(w.reflection_coefficient, 3)
    << "</td></tr><tr><th>amplification coefficient r / Doppler</th><td class=\"n\">"
    << num(w.amplification_coefficient, 3) << "</td></tr><tr><th>elasticity max / min</th><td class=\"n\">"
    << num(1000 * mt.elasticity.max_m_N, 3) << " / " << num(1000 * mt.elasticity.min_m_N, 3)
    << " mm/N</td></tr><tr><th>elasticity uniformity</th><td class=\"n\">" << num(mt.elasticity.uniformity, 3)
    << "</td></tr></table>\n";
  for (const auto& f : figures)
    if (f.group == FigureGroup::Catenary) o << figure_html(f);
  if (m.line().form_found) {
    o << "<table><tr><th>span</th><th>position [m]</th><th>length [m]</th><th>static tension [N]</th></tr>\n";
    for (const auto& d : m.line().droppers)
      if (d.span == s.catenary.span_count / 2)
        o << "<tr><td>" << d.span << "</td><td class=\"n\">" << num(d.position_m) << "</td><td class=\"n\">"
          << num(d.length_m, 4) << "</td><td class=\"n\">" << num(d.static_tension_N) << "</td></tr>\n";
    o << "</table><p>Droppers of the central span from form-finding; all in <a "
         "href=\"droppers.csv\">droppers.csv</a>.</p>\n";
  }
  o << "</section>\n";
  // the scene
  o << "<section id=\"scene\"><h2>The scene</h2><p>Provenance marks: [P] peer-reviewed, [S] secondary source, [A] our "
       "assumption.</p><table><tr><th>key</th><th>value</th><th>unit</th><th>provenance</th></tr>\n";
  for (const auto& [key, value] : s.value_text) {
    int index = -1;
    const std::string norm = spec::normalize(key, &index);
    const spec::KeySpec* k = spec::find(norm);
    std::string prov;
    auto it = s.provenance.find(key);
    if (it == s.provenance.end() && index >= 0) it = s.provenance.find("pantograph." + norm.substr(13));
    if (it != s.provenance.end()) prov = it->second;
    const bool defaulted = std::find(s.defaulted_keys.begin(), s.defaulted_keys.end(), key) != s.defaulted_keys.end();
    o << "<tr><td class=\"mark\">" << html_escape(key) << "</td><td>" << html_escape(value)
      << (defaulted ? " (default)" : "") << "</td><td class=\"u\">" << html_escape(k ? k->unit : "") << "</td><td>"
      << html_escape(prov) << "</td></tr>\n";
  }
  o << "</table></section>\n";
  // run facts
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  o << "<section id=\"run\"><h2>Run facts</h2><table>"
    << "<tr><th>wirewave</th><td>" << version() << " (" << git_commit() << ")</td></tr>"
    << "<tr><th>model, integrator</th><td>" << html_escape(name_of(s.run.model)) << ", "
    << integrator_name(m.integrator()) << "</td></tr>"
    << "<tr><th>time step, steps</th><td>" << num(m.time_step_s()) << " s, " << rec.steps << "</td></tr>"
    << "<tr><th>unknowns</th><td>" << m.dofs() << "</td></tr>"
    << "<tr><th>simulated, wall time</th><td>" << num(m.duration_s()) << " s in " << num(rec.wall_time_s, 3)
    << " s (real-time factor " << num(m.duration_s() / std::max(rec.wall_time_s, 1e-9), 3) << ")</td></tr>"
    << "<tr><th>date</th><td>" << date << "</td></tr><tr><th>scene file</th><td>" << html_escape(s.source_path)
    << "</td></tr></table></section>\n</body></html>\n";
  // every figure drawn in memory, so the plots' time is apart from the writing
  std::vector<std::pair<std::string, std::string>> files;  // name, bytes
  for (const auto* group : {&figures, &comparison})
    for (const auto& f : *group) {
      files.emplace_back(f.name + ".png", figure_png(f.figure));
      files.emplace_back(f.name + ".svg", figure_svg(f.figure));
    }
  const auto t1 = std::chrono::steady_clock::now();

  // the folder: page, figures, data
  write_dir_atomically(
      dir,
      [&](const std::string& d) {
        std::string anim;
        if (animation) {
          const auto a0 = std::chrono::steady_clock::now();
          anim = animation_html(animation(d));
          timing.animation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a0).count();
        }
        write_text_file(d + "/index.html", page_head + anim + o.str());
        for (const auto& [name, bytes] : files) write_text_file(d + "/" + name, bytes);
        write_simulation_files(d, m, rec, eval);
      },
      inputs);
  const auto t2 = std::chrono::steady_clock::now();
  timing.plots_s = std::chrono::duration<double>(t1 - t0).count();
  timing.writing_s = std::chrono::duration<double>(t2 - t1).count() - timing.animation_s;
  return timing;
}

}  // namespace wirewave
