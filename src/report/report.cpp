// The configuration report: verdict, metrics, the paper's and the engineering figures, the
// catenary, the scene with every parameter and its provenance, and the run facts.
#include "wirewave/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <future>
#include <sstream>
#include <utility>

#include "../scene/spec.h"
#include "wirewave/integrator.h"
#include "wirewave/output.h"
#include "wirewave/plots.h"
#include "wirewave/validation.h"
#include "wirewave/version.h"
#include "wirewave/wave.h"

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

std::string report_number(double x, int digits) {
  std::ostringstream o;
  o.precision(digits);
  o << x;
  return o.str();
}

namespace {
std::string num(double x, int digits = 4) { return report_number(x, digits); }

const char* const kStyle = R"(
body{font-family:"DejaVu Sans",sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}th,td{border:1px solid #ccc;padding:.3em .6em;text-align:left}
th{background:#f2f6fa}td.n{text-align:right;font-variant-numeric:tabular-nums}
.verdict{border:3px solid;padding:.6em 1em;border-radius:6px}.pass{border-color:#009E73}.fail{border-color:#D55E00}
.none{border-color:#999}.ok{color:#007a58;font-weight:bold}.bad{color:#b34700;font-weight:bold}.na{color:#666}
.note{font-size:.9em;color:#555}
#verdict-table{width:100%;table-layout:fixed}#verdict-table td.n{white-space:nowrap}#verdict-table td{overflow-wrap:break-word}#verdict-table td.src{font-size:.8em;color:#555}
figure{margin:1em 0}figure img{width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#555}
.mark{font-family:monospace;color:#555}td.u{white-space:nowrap}
.wide{overflow-x:auto;max-width:100%}#cases-table td{overflow-wrap:anywhere}#cases-table td.bad{min-width:16em}
.strip{display:flex;gap:.6em}.strip figure{flex:1;margin:.4em 0}
@media print{video{display:none}h2{page-break-after:avoid}figure{page-break-inside:avoid}}
)";

}  // namespace

const char* report_css() { return kStyle; }

std::string figure_html(const NamedFigure& f) {
  // the figure's caption is drawn under its plot, so the page's caption is its title alone
  return "<figure><img src=\"" + f.name + ".png\" alt=\"" + html_escape(f.figure.title) +
         (f.figure.caption.empty() ? "" : ". " + html_escape(f.figure.caption)) + "\"><figcaption>" +
         html_escape(f.figure.title) + " (<a href=\"" + f.name + ".svg\">SVG</a>)</figcaption></figure>\n";
}

namespace {
// the animation: the video with its poster, the GIF where video does not play, the key frames
std::string animation_html(const ReportAnimation& a) {
  std::ostringstream o;
  o << "<section id=\"animation\"><h2>The run, animated</h2>\n";
  if (!a.video.empty()) {
    // where H.264 does not play: the GIF when there is one, else the poster and a link
    const std::string fallback = a.gif.empty()
                                     ? "<img src=\"" + a.poster +
                                           "\" alt=\"the run's poster frame (this browser does not play MP4)\" " +
                                           "style=\"width:100%\">"
                                     : "<img src=\"" + a.gif + "\" alt=\"animation of the run\" style=\"width:100%\">";
    o << "<video controls loop muted playsinline preload=\"metadata\" poster=\"" << a.poster
      << "\" style=\"width:100%\"><source src=\"" << a.video << "\" type=\"video/mp4\">" << fallback << "</video>\n<p>"
      << html_escape(a.caption);
    if (!a.gif.empty()) o << " Also as <a href=\"" << a.gif << "\">a GIF preview</a>.";
    o << "</p>\n";
  }
  if (!a.note.empty()) o << "<p class=\"bad\">" << html_escape(a.note) << "</p>\n";
  if (!a.remark.empty()) o << "<p>" << html_escape(a.remark) << "</p>\n";
  o << "<div class=\"strip\">";
  for (const auto& k : a.key_frames)
    o << "<figure><img src=\"" << k.file << "\" alt=\"" << html_escape(k.caption) << "\"><figcaption>"
      << html_escape(k.caption) << "</figcaption></figure>";
  o << "</div></section>\n";
  return o.str();
}

// a line of several tension sections: each section's supports, each overlap's stretch, where its
// wires cross and the rise [A] (nothing for a line of one section)
std::string tension_sections_row(const CatenaryDesc& cat) {
  if (!cat.overlaps.any()) return "";
  const auto sections = cat.tension_sections();
  const std::vector<double> x = cat.support_positions_m();
  std::string text = std::to_string(sections.size()) + ": ";
  for (std::size_t k = 0; k < sections.size(); ++k)
    text += (k ? ", " : "") + std::to_string(k + 1) + " from support " + std::to_string(sections[k].first_support) +
            " to " + std::to_string(sections[k].last_support);
  text += "; overlaps of " + std::to_string(cat.overlaps.span_count) + " spans at ";
  for (std::size_t k = 0; k + 1 < sections.size(); ++k) {
    const auto o = static_cast<std::size_t>(cat.overlap_start(k));
    text += (k ? ", " : "") + num(x[o]) + "-" + num(x[o + static_cast<std::size_t>(cat.overlaps.span_count)]) +
            " m (the wires cross at " + num(sections[k].owns_to_m) + " m)";
  }
  text += ", rising " + num(1000 * cat.overlaps.raise_m) +
          " mm per span [A]; each section anchored one span beyond its overlap, out of the pantograph's path";
  return "<tr><th>tension sections</th><td>" + text + "</td></tr>";
}
}  // namespace

ReportTiming write_report(const std::string& dir, const Model& m, const Recording& rec, const Evaluation& eval,
                          const std::vector<ComparedModel>& compared, const AnimationMaker& animation,
                          const std::vector<std::string>& inputs, const ReportProgress& progress,
                          const MeasuredRun* measured) {
  ReportTiming timing;
  const Metrics& mt = eval.metrics;
  const auto t0 = std::chrono::steady_clock::now();
  if (progress) progress("figures", 0.0);
  const auto figures = standard_figures(m, rec, eval);
  std::vector<LabelledForces> runs;
  for (const auto& c : compared)
    if (c.error.empty()) runs.push_back({c.model, &c.rec, &c.eval.filtered});
  auto comparison = compared.empty() ? std::vector<NamedFigure>{} : overlaid_force_figures(m, runs);
  const SceneDesc& s = m.scene();
  const Verdict& verdict = eval.verdict;

  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(s.name)
    << " - wirewave report</title><style>" << kStyle << "</style></head><body>\n";
  o << "<h1>" << html_escape(s.name) << "</h1>\n<p>" << html_escape(s.description) << "</p>\n";
  // verdict: every check of the criteria set, with its limit at this speed and its source
  const std::string word = verdict.word();
  const std::string failed = verdict.failed_text();
  o << "<section id=\"verdict\"><h2>Verdict</h2><div class=\"verdict "
    << (word == "pass"   ? "pass"
        : word == "fail" ? "fail"
                         : "none")
    << "\"><p><b>"
    << (word == "pass"   ? "Every applicable check passes."
        : word == "fail" ? "Not every check passes (" + html_escape(failed) + ")."
                         : "No check of the criteria set applies to this run.")
    << "</b> Criteria set <b>" << html_escape(verdict.set_title) << "</b> (<span class=\"mark\">"
    << html_escape(verdict.set_name) << "</span>, "
    << (verdict.set_given ? "given by analysis.criteria"
                          : std::string("the default of catenary.supply = ") + name_of(s.catenary.supply))
    << "). Statistics of the " << num(s.analysis.lowpass_hz) << " Hz low-passed contact force over "
    << num(s.analysis.window_start_m) << "-" << num(s.analysis.window_end_m) << " m at " << num(s.run.speed_kmh)
    << " km/h.</p>\n<table id=\"verdict-table\"><colgroup><col style=\"width:11%\"><col style=\"width:18%\"><col "
       "style=\"width:9%\"><col style=\"width:17%\"><col style=\"width:12%\"><col style=\"width:6%\"><col "
       "style=\"width:27%\"></colgroup><tr><th>pantograph</th><th>check</th><th>value</th><th>limit at "
    << num(s.run.speed_kmh) << " km/h</th><th>result</th><th>mark</th><th>source</th></tr>\n";
  for (const auto& c : verdict.checks) {
    const char* cls = c.status == CheckStatus::Pass ? "ok" : c.status == CheckStatus::Fail ? "bad" : "na";
    o << "<tr><td>" << html_escape(c.pantograph) << "</td><td>" << html_escape(c.criterion.what)
      << "</td><td class=\"n\">" << html_escape(statistic_text(c.value, c.criterion.statistic)) << "</td><td>"
      << html_escape(c.limit_text) << "</td><td class=\"" << cls << "\">" << name_of(c.status)
      << (c.why_not.empty() ? "" : " (" + html_escape(c.why_not) + ")") << "</td><td class=\"mark\">["
      << html_escape(c.criterion.mark) << "]</td><td class=\"src\">" << html_escape(c.criterion.source)
      << "</td></tr>\n";
  }
  o << "</table><p class=\"note\">Marks: [S] read in a secondary public source that cites the standard (named); [A] "
       "assumed, not read in a standard; [P] peer-reviewed. The sets and their format: wirewave's criteria notes "
       "(docs/criteria.md of its source; the shipped sets are in share/wirewave/criteria of an install).</p></div>\n";
  for (const auto& f : figures)
    if (f.name == "mean_force_speed") o << figure_html(f);
  // the EN 50318 ranges only for the reference case unchanged
  const ValidationClaim& vc = eval.validation;
  if (vc.holds() && !mt.pantographs.empty()) {
    const auto checked = check_case(*vc.reference, mt.pantographs[0]);
    const auto inside = std::count_if(checked.begin(), checked.end(), [](const CheckedStatistic& c) { return c.pass; });
    o << "<p id=\"validation\"><b>EN 50318:2002 validation:</b> the scene is the reference case "
      << html_escape(vc.reference->scene_file) << " unchanged; " << inside << " of " << checked.size()
      << " statistics of the leading pantograph inside the reference ranges (" << html_escape(vc.reference->source)
      << ").</p>\n";
    for (const auto& f : figures)
      if (f.name == "en50318_ranges") o << figure_html(f);
  } else if (vc.reference) {
    std::string keys;
    for (const auto& k : vc.differing_keys) keys += (keys.empty() ? "" : ", ") + k;
    o << "<p id=\"validation\">Scene differs from the EN 50318 reference case ("
      << html_escape(vc.reference->scene_file) << ") in " << html_escape(keys) << ": no validation claim.</p>\n";
  } else if (!vc.note.empty()) {
    o << "<p id=\"validation\">" << html_escape(vc.note) << ": no validation claim.</p>\n";
  }
  o << "</section>\n";
  // metrics
  o << "<section id=\"metrics\"><h2>Contact force statistics</h2><table "
       "id=\"metrics-table\"><tr><th>pantograph</th><th>Fm [N]</th>"
       "<th>sd [N]</th>";
  const auto& bands = s.analysis.band_edges_hz;
  for (std::size_t b = 0; b + 1 < bands.size(); ++b)
    o << "<th>sd " << num(bands[b]) << "-" << num(bands[b + 1]) << " Hz [N]</th>";
  o << "<th>Fm+3sd [N]</th><th>Fm-3sd [N]</th><th>max [N]</th><th>min [N]</th><th>contact loss [%]</th>"
       "<th>arcing [%]</th><th>support uplift [mm]</th></tr>\n";
  for (const auto& p : mt.pantographs) {
    o << "<tr><td>" << html_escape(p.name) << "</td><td class=\"n\">" << num(p.mean_force_N) << "</td><td class=\"n\">"
      << num(p.std_force_N) << "</td>";
    for (const auto& b : p.bands) o << "<td class=\"n\">" << num(b.std_force_N) << "</td>";
    o << "<td class=\"n\">" << num(p.stat_max_force_N) << "</td><td class=\"n\">" << num(p.stat_min_force_N)
      << "</td><td class=\"n\">" << num(p.max_force_N) << "</td><td class=\"n\">" << num(p.min_force_N)
      << "</td><td class=\"n\">" << num(p.contact_loss_percent) << "</td><td class=\"n\">" << num(p.arcing_percent)
      << "</td><td class=\"n\">" << num(1000 * p.max_support_uplift_m) << "</td></tr>\n";
  }
  o << "</table><p>The band columns: the sd of the raw force band-passed between the edges of analysis.band_edges_hz "
       "(zero-phase low-pass at the upper edge minus at the lower). Arcing: the share of window time in contact "
       "losses of at least "
    << num(1000 * s.analysis.arcing_min_duration_s)
    << " ms (analysis.arcing_min_duration_s, assumed, not read in a standard).</p>\n";
  // a head of two strips: each strip's share of the raw force in the window, and how often it
  // alone lost contact
  for (std::size_t i = 0; i < rec.pantographs.size(); ++i) {
    const auto& tr = rec.pantographs[i];
    if (tr.strip_contact_force_N[0].empty()) continue;
    o << "<h3>The strips of " << html_escape(mt.pantographs[i].name)
      << "</h3><table class=\"strips\"><tr><th>strip</th><th>mean [N]</th><th>sd [N]</th><th>max [N]</th><th>share of "
         "the head's mean [%]</th><th>alone without contact [% of the window]</th></tr>\n";
    double head_sum = 0;
    long n = 0;
    for (std::size_t k = 0; k < tr.position_m.size(); ++k)
      if (s.analysis.in_window(tr.position_m[k])) {
        head_sum += tr.contact_force_N[k];
        ++n;
      }
    for (std::size_t c = 0; c < 2; ++c) {
      const auto& f = tr.strip_contact_force_N[c];
      const auto& other = tr.strip_contact_force_N[1 - c];
      double sum = 0, sum2 = 0, most = -1e300;
      long alone = 0;
      for (std::size_t k = 0; k < f.size(); ++k)
        if (s.analysis.in_window(tr.position_m[k])) {
          sum += f[k];
          sum2 += f[k] * f[k];
          most = std::max(most, f[k]);
          alone += f[k] <= 0.0 && other[k] > 0.0 ? 1 : 0;
        }
      const double mean = n ? sum / static_cast<double>(n) : 0.0;
      const double sd = n ? std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean)) : 0.0;
      o << "<tr><td>" << (c == 0 ? "1 (ahead)" : "2 (behind)") << "</td><td class=\"n\">" << num(mean)
        << "</td><td class=\"n\">" << num(sd) << "</td><td class=\"n\">" << num(most) << "</td><td class=\"n\">"
        << num(head_sum != 0 ? 100 * sum / head_sum : 0.0) << "</td><td class=\"n\">"
        << num(n ? 100.0 * static_cast<double>(alone) / static_cast<double>(n) : 0.0) << "</td></tr>\n";
    }
    o << "</table><p class=\"note\">The raw forces of each strip (series.csv's strip columns), not low-passed: the "
         "statistics above are of the head's whole force.</p>\n";
  }
  // contact losses, per pantograph
  o << "<h3>Contact losses</h3><table id=\"loss-table\"><tr><th>pantograph</th><th>events</th><th>longest "
       "[ms]</th><th>share of the window [%]</th><th>arcing share [%]</th><th>first events: start [m], duration "
       "[ms], largest gap [mm]</th></tr>\n";
  for (const auto& p : mt.pantographs) {
    o << "<tr><td>" << html_escape(p.name) << "</td><td class=\"n\">" << p.loss_events.size() << "</td><td class=\"n\">"
      << num(1000 * p.longest_loss_s) << "</td><td class=\"n\">" << num(p.contact_loss_percent)
      << "</td><td class=\"n\">" << num(p.arcing_percent) << "</td><td>";
    const std::size_t shown = std::min<std::size_t>(p.loss_events.size(), 10);
    for (std::size_t e = 0; e < shown; ++e) {
      const auto& ev = p.loss_events[e];
      o << (e ? "; " : "") << num(ev.start_m, 5) << " m, " << num(1000 * ev.duration_s, 3) << " ms, "
        << num(1000 * ev.max_gap_m, 3) << " mm";
    }
    if (p.loss_events.size() > shown) o << "; and " << p.loss_events.size() - shown << " more (metrics.json)";
    if (p.loss_events.empty()) o << "none";
    o << "</td></tr>\n";
  }
  o << "</table>\n";
  // per span
  o << "<h3>Per span</h3><table id=\"span-table\"><tr><th>pantograph</th><th>span</th><th>from-to [m]</th><th>Fm "
       "[N]</th><th>sd [N]</th><th>max [N]</th><th>min [N]</th><th>contact loss [%]</th></tr>\n";
  for (const auto& p : mt.pantographs)
    for (const auto& sp : p.spans)
      o << "<tr><td>" << html_escape(p.name) << "</td><td class=\"n\">" << sp.span << "</td><td class=\"n\">"
        << num(sp.start_m, 6) << "-" << num(sp.end_m, 6) << "</td><td class=\"n\">" << num(sp.mean_force_N)
        << "</td><td class=\"n\">" << num(sp.std_force_N) << "</td><td class=\"n\">" << num(sp.max_force_N)
        << "</td><td class=\"n\">" << num(sp.min_force_N) << "</td><td class=\"n\">" << num(sp.contact_loss_percent)
        << "</td></tr>\n";
  o << "</table><p>Data: <a href=\"metrics.json\">metrics.json</a>, <a href=\"spans.csv\">spans.csv</a>, <a "
       "href=\"series.csv\">series.csv</a>.</p></section>\n";
  // several pantographs: each against the leading one, and their forces overlaid at the same place
  if (mt.pantographs.size() > 1) {
    std::vector<StatisticsColumn> columns;
    std::vector<ForceTrace> traces;
    for (std::size_t i = 0; i < mt.pantographs.size(); ++i) {
      columns.push_back({mt.pantographs[i].name, &mt.pantographs[i]});
      traces.push_back({mt.pantographs[i].name, &rec.pantographs[i].position_m, &eval.filtered[i]});
    }
    o << "<section id=\"pantographs\"><h2>Leading against trailing</h2><p>Each pantograph's statistics beside the "
         "leading one's, the differences in percent of the leading one's value. A trailing pantograph runs in the "
         "wave the leading one leaves in the wire; at the same place its force shows the difference.</p>\n"
      << statistics_comparison_html("pantographs-table", columns, s.analysis.band_edges_hz, false);
    comparison.push_back(
        {"pantographs_force",
         force_overlay_figure("Low-passed contact force of each pantograph at the same place", s.analysis, traces),
         FigureGroup::Engineering});
    o << figure_html(comparison.back()) << "</section>\n";
  }
  // a measurement beside a pantograph
  std::string measured_csv;
  if (measured) o << measurement_section_html(m, rec, eval, *measured, "", comparison, measured_csv);
  // the paper's figures, then the engineering ones
  o << "<section id=\"paper-figures\"><h2>The paper's figures</h2><p class=\"note\">The figures of the paper this "
       "model follows, \u201cOverhead catenary system-pantograph coupled system dynamics modelling and "
       "analysis\u201d (Fig. 3-8: head displacement and contact force against position, the contact wire's "
       "uplift), drawn for this scene; the copy of the paper the project works from names no authors or "
       "venue.</p>\n";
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
  // its spans: one length, or each its own
  std::string spans;
  const CatenaryDesc& cat = s.catenary;
  if (cat.uniform_spans()) {
    spans = std::to_string(cat.span_count) + " &times; " + num(cat.span_length_m) + " m";
  } else {
    for (int j = 0; j < cat.span_count; ++j) spans += (j ? ", " : "") + num(cat.span_length(j));
    spans = std::to_string(cat.span_count) + " spans of " + spans + " m (droppers stretched from the " +
            num(cat.span_length_m) + " m layout)";
  }
  // the contact wire's heights at the supports: each, and the steepest gradient and change of
  // gradient against the limits at the run's speed the scene was checked with
  std::string heights;
  if (!cat.support_heights_m.empty()) {
    double steepest = 0, change = 0;
    for (int j = 0; j < cat.span_count; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double g = (cat.support_heights_m[k + 1] - cat.support_heights_m[k]) / cat.span_length(j);
      steepest = std::max(steepest, std::abs(g));
      if (j > 0)
        change = std::max(
            change, std::abs(g - (cat.support_heights_m[k] - cat.support_heights_m[k - 1]) / cat.span_length(j - 1)));
    }
    for (std::size_t k = 0; k < cat.support_heights_m.size(); ++k)
      heights += (k ? ", " : "") + num(1000 * cat.support_heights_m[k]);
    const GradientLimits lim = contact_wire_gradient_limits(s.run.speed_kmh);
    heights = "<tr><th>contact-wire heights at the supports</th><td>" + heights +
              " mm above the nominal; steepest gradient " + num(1000 * steepest, 3) + " per mille (limit " +
              num(1000 * lim.gradient, 3) + "), largest change " + num(1000 * change, 3) + " per mille (limit " +
              num(1000 * lim.change, 3) + ") at " + num(s.run.speed_kmh) + " km/h, " + html_escape(lim.source) +
              " (docs/lines.md)</td></tr>";
  }
  o << "<section id=\"catenary\"><h2>The catenary</h2><table>"
    << "<tr><th>spans</th><td>" << spans << ", " << num(cat.line_length_m()) << " m in all</td></tr>" << heights
    << tension_sections_row(cat) << "<tr><th>contact-wire wave speed</th><td class=\"n\">"
    << num(w.contact_wave_speed_m_s) << " m/s</td></tr>"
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
    // as built beside the design, when they differ
    const bool differs = s.catenary.as_built_differs();
    o << "<table><tr><th>span</th><th>position [m]</th><th>length" << (differs ? " as built" : "")
      << " [m]</th><th>static tension [N]</th>"
      << (differs ? "<th>length as designed [m]</th><th>as built - designed [mm]</th><th>length error as cut [mm]</th>"
                  : "")
      << "</tr>\n";
    for (const auto& d : m.line().droppers)
      if (d.span == s.catenary.span_count / 2) {
        o << "<tr><td>" << d.span << "</td><td class=\"n\">" << num(d.position_m) << "</td><td class=\"n\">"
          << num(d.length_m, differs ? 5 : 4) << "</td><td class=\"n\">" << num(d.static_tension_N) << "</td>";
        if (differs)
          o << "<td class=\"n\">" << num(d.design_length_m, 5) << "</td><td class=\"n\">"
            << num(1000 * (d.length_m - d.design_length_m), 3) << "</td><td class=\"n\">"
            << num(1000 * d.length_error_m, 3) << "</td>";
        o << "</tr>\n";
      }
    o << "</table><p>Droppers of the central span from form-finding; all in <a "
         "href=\"droppers.csv\">droppers.csv</a>.</p>\n";
  }
  // the line as built: hard spots and worn stretches, where the scene has them
  const HardSpotsDesc& spots = s.catenary.hard_spots;
  const WearDesc& wear = s.catenary.wear;
  const auto& built = m.line().contact_height_m;
  const auto& design = m.line().design_contact_height_m;
  const bool as_built = s.catenary.as_built_differs() && m.line().has_static_profiles();
  if (!spots.positions_m.empty() || !wear.starts_m.empty() || as_built) {
    o << "<h3 id=\"irregularities\">Irregularities of the line</h3><table><tr><th>what</th><th>where [m]</th>"
         "<th>in the window</th><th>size</th></tr>\n";
    const auto window_text = [&] { return num(s.analysis.window_start_m) + "-" + num(s.analysis.window_end_m); };
    // installed errors: what the scene asks for, and what the droppers got (computed from them)
    const DropperErrorsDesc& de = s.catenary.dropper_errors;
    if (de.any()) {
      std::size_t cut = 0;
      double largest = 0, sq = 0;
      for (const auto& d : m.line().droppers) {
        cut += d.length_error_m != 0.0;
        largest = std::max(largest, std::abs(d.length_error_m));
        sq += d.length_error_m * d.length_error_m;
      }
      const double rms =
          m.line().droppers.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(m.line().droppers.size()));
      std::string asked;
      if (!de.lengths_m.empty()) asked = "listed per dropper";
      if (de.sd_m > 0)
        asked += std::string(asked.empty() ? "" : ", plus ") + "random: sd " + num(1000 * de.sd_m, 3) + " mm, " +
                 name_of(de.distribution) + ", seed " + std::to_string(de.seed);
      o << "<tr><td>dropper length errors</td><td class=\"n\">whole line</td><td>yes</td><td>" << html_escape(asked)
        << "; " << cut << " of " << m.line().droppers.size() << " droppers off their length, rms " << num(1000 * rms, 3)
        << " mm, largest " << num(1000 * largest, 3) << " mm</td></tr>\n";
    }
    const HeightDeviationDesc& hd = s.catenary.height_deviation;
    if (hd.any()) {
      std::string asked;
      if (!hd.profile_csv.empty())
        asked = "profile " + hd.profile_csv + " (" + std::to_string(hd.profile_positions_m.size()) + " rows, " +
                num(hd.profile_positions_m.front()) + "-" + num(hd.profile_positions_m.back()) + " m)";
      if (hd.sd_m > 0)
        asked += std::string(asked.empty() ? "" : ", plus ") + "random: sd " + num(1000 * hd.sd_m, 3) +
                 " mm, wavelengths " + num(hd.shortest_wavelength_m) + "-" + num(hd.longest_wavelength_m) +
                 " m, seed " + std::to_string(hd.seed);
      o << "<tr><td>contact-wire height deviations</td><td class=\"n\">whole line</td><td>yes</td><td>"
        << html_escape(asked) << ", set at every dropper and steady arm (faded in over the end spans)</td></tr>\n";
    }
    if (as_built) {
      // the static line as built against the design, over the window's stations
      double sq = 0, largest = 0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < built.size() && k < m.line().station_x_m.size(); ++k)
        if (s.analysis.in_window(m.line().station_x_m[k])) {
          const double dz = built[k] - design[k];
          sq += dz * dz;
          largest = std::max(largest, std::abs(dz));
          ++n;
        }
      o << "<tr><td>static line as built</td><td class=\"n\">" << window_text()
        << "</td><td>yes</td><td>off the design by rms " << num(1000 * std::sqrt(sq / std::max<std::size_t>(n, 1)), 3)
        << " mm, largest " << num(1000 * largest, 3) << " mm (figure: static contact-wire height)</td></tr>\n";
    }
    for (std::size_t j = 0; j < spots.positions_m.size(); ++j) {
      const double k = j < spots.stiffnesses_N_m.size() ? spots.stiffnesses_N_m[j] : 0.0;
      o << "<tr><td>hard spot</td><td class=\"n\">" << num(spots.positions_m[j]) << "</td><td>"
        << (s.analysis.in_window(spots.positions_m[j]) ? "yes" : "no") << "</td><td>"
        << num(j < spots.masses_kg.size() ? spots.masses_kg[j] : 0.0) << " kg"
        << (k > 0 ? ", spring " + num(k) + " N/m" : std::string()) << "</td></tr>\n";
    }
    for (std::size_t j = 0; j < wear.starts_m.size() && j < wear.ends_m.size(); ++j) {
      const bool inside = wear.ends_m[j] > s.analysis.window_start_m && wear.starts_m[j] < s.analysis.window_end_m;
      o << "<tr><td>worn stretch</td><td class=\"n\">" << num(wear.starts_m[j]) << "-" << num(wear.ends_m[j])
        << "</td><td>" << (inside ? "yes" : "no") << "</td><td>"
        << num(100 * (j < wear.section_fractions.size() ? wear.section_fractions[j] : 1.0), 3)
        << " % of the section left</td></tr>\n";
    }
    o << "</table><p>Hard spots are point masses (and springs to ground) on the contact wire; a worn stretch has "
         "the contact wire's mass times the share of its section left and its bending stiffness times the share "
         "squared [A], at the same tension (catenary.hard_spots and catenary.wear in the scene table). The line as "
         "built is form-found for the heights as installed, then its droppers are cut with their errors and the "
         "statics of the whole line are solved again (catenary.dropper_errors, catenary.height_deviation; "
         "docs/irregularities.md).</p>\n";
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
    << (s.run.moving_window_s > 0
            ? "<tr><th>moving window</th><td>the line computed from " +
                  num(kMovingWindowBehindShare * moving_window_reach_m(s), 4) + " m behind the heads to " +
                  num(moving_window_reach_m(s), 4) + " m ahead of them ((c - v) x " + num(s.run.moving_window_s) +
                  " s, c the fastest wire's wave speed), the line outside at rest: an approximation whose error "
                  "depends on the line (wirewave's docs/lines.md measures it on the shipped lines and on a long "
                  "line of one section); its scripts/window_accuracy.py --scene compares a scene with its whole "
                  "line (run.moving_window_s = 0)</td></tr>"
            : std::string())
    << "<tr><th>simulated, wall time</th><td>" << num(m.duration_s()) << " s in " << num(rec.wall_time_s, 3)
    << " s (real-time factor " << num(m.duration_s() / std::max(rec.wall_time_s, 1e-9), 3) << ")</td></tr>"
    << "<tr><th>date</th><td>" << date << "</td></tr><tr><th>scene file</th><td>" << html_escape(s.source_path)
    << "</td></tr></table></section>\n</body></html>\n";
  // every figure drawn in memory (PNG and SVG), so the plots' time is apart from the writing; with
  // an animation on a thread of its own while the frames are drawn (a tenth of a second less on
  // the default scene), else here, with the progress bar
  using Files = std::vector<std::pair<std::string, std::string>>;  // name, bytes
  const double figure_count = static_cast<double>(figures.size() + comparison.size());
  double drawing_s = 0.0;
  auto draw_figures = [&](bool show_progress) {
    const auto d0 = std::chrono::steady_clock::now();
    Files files;
    for (const std::vector<NamedFigure>* group : {&figures, &std::as_const(comparison)})
      for (const auto& f : *group) {
        files.emplace_back(f.name + ".png", figure_png(f.figure));
        files.emplace_back(f.name + ".svg", figure_svg(f.figure));
        if (progress && show_progress) progress("figures", 0.5 * static_cast<double>(files.size()) / figure_count);
      }
    drawing_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - d0).count();
    return files;
  };
  std::future<Files> drawn;
  Files files;
  if (animation)
    drawn = std::async(std::launch::async, draw_figures, false);
  else
    files = draw_figures(true);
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
          files = drawn.get();
        }
        write_text_file(d + "/index.html", page_head + anim + o.str());
        for (const auto& [name, bytes] : files) write_text_file(d + "/" + name, bytes);
        write_simulation_files(d, m, rec, eval);
        if (measured) write_text_file(d + "/measured_comparison.csv", measured_csv);
      },
      inputs);
  const auto t2 = std::chrono::steady_clock::now();
  timing.plots_s = std::chrono::duration<double>(t1 - t0).count() + (animation ? drawing_s : 0.0);
  timing.writing_s = std::chrono::duration<double>(t2 - t1).count() - timing.animation_s;
  return timing;
}

}  // namespace wirewave
