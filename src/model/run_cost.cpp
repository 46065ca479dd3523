// The cost of a run from its scene alone (before the meshes, factorisations and modes are built),
// and the refusals of runs that cannot be meaningful or finish.
#include "wirewave/run_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../scene/validate.h"
#include "wirewave/model.h"
#include "wirewave/wave.h"

namespace wirewave {

namespace {
// seconds per step and unknown of each model's time loop on a slow core: about three times what
// the default scene measures on this project's 2-core CI machine (fe 8.8e-9 s, string_modal
// 7e-9 s per unknown and step; stiffness 3.3e-6 s per step). A core shared with other work can
// be slower still (fe 4.3e-8 s measured during a CI build): a guard against hours, not a forecast
constexpr double kFeStep_s = 2.5e-8;       // per unknown and step
constexpr double kStringStep_s = 2.0e-8;   // per mode and step
constexpr double kStiffnessStep_s = 1e-5;  // per pantograph and step
// bytes held per unknown by the solvers (block-tridiagonal matrices, factors, work vectors;
// the string model's mode-shape and grouped-sine tables), generous
constexpr double kFeBytes = 600, kStringBytes = 4000, kStaticBytes = 400;
// the program itself with its libraries (OSMesa and LLVM, Cairo): 69 MB resident on the default scene
constexpr double kProgramBytes = 80e6;

// the key a cost comes from, for the message's location: the first of these set by --set (the
// change just made), else the speed
std::string cost_key(const SceneDesc& s) {
  for (const char* k : {"run.speed_kmh", "run.time_step_s", "run.element_length_m", "run.modes", "catenary.span_count",
                        "run.end_m", "run.start_m"})
    if (auto it = s.locations.find(k); it != s.locations.end() && it->second.file == "--set") return k;
  return "run.speed_kmh";
}

std::string count_text(double x) {
  char b[32];
  std::snprintf(b, sizeof b, x < 1e6 ? "%.0f" : "%.3g", x);
  return b;
}
}  // namespace

std::string cost_text(double v, bool bytes) {
  char b[48];
  if (bytes)
    std::snprintf(b, sizeof b,
                  v >= 1e9   ? "%.3g GB"
                  : v >= 1e6 ? "%.3g MB"
                             : "%.3g kB",
                  v >= 1e9   ? v / 1e9
                  : v >= 1e6 ? v / 1e6
                             : v / 1e3);
  else
    std::snprintf(b, sizeof b,
                  v >= 3600  ? "%.3g h"
                  : v >= 120 ? "%.3g min"
                             : "%.2g s",
                  v >= 3600  ? v / 3600
                  : v >= 120 ? v / 60
                             : v);
  return b;
}

RunCost estimate_run_cost(const SceneDesc& s) {
  RunCost c;
  const RunDesc& r = s.run;
  const double dt = r.time_step_s > 0 ? r.time_step_s : default_time_step_s(r.model);
  const double v = r.speed_m_s();
  c.steps = (r.end_m - r.start_m) / v / dt;
  const double record_every = std::max(1.0, std::floor(1.0e-3 / dt + 1e-9));
  c.sample_s = dt * record_every;
  c.samples = c.steps / record_every + 1;
  c.window_samples = (s.analysis.window_end_m - s.analysis.window_start_m) / v / c.sample_s;

  // unknowns: the wire mesh (4 per station, 6 with a stitch wire) or the modes of both strings
  const double line = s.catenary.line_length_m();
  const double stations = line / r.element_length_m + 1;
  const double per_station = s.catenary.kind == CatenaryKind::Stitched ? 6 : 4;
  double masses = 0;
  for (const auto& p : s.pantographs) masses += static_cast<double>(p.masses_kg.size());
  const double mesh = stations * per_station;
  const double pans = static_cast<double>(std::max<std::size_t>(1, s.pantographs.size()));
  if (r.model == ModelKind::Fe) {
    c.unknowns = mesh + masses;
    // a moving window steps its share of the line only (0.75 of the reach behind, the reach and
    // the tenth it moves by ahead, the heads' spread between)
    double share = 1.0;
    if (r.moving_window_s > 0) {
      double spread = 0;
      for (const auto& p : s.pantographs) spread = std::max(spread, std::abs(p.offset_m));
      share = std::min(1.0, ((1.1 + kMovingWindowBehindShare) * moving_window_reach_m(s) + spread) / line);
    }
    c.cpu_s = c.steps * c.unknowns * share * kFeStep_s;
  } else if (r.model == ModelKind::StringModal) {
    c.unknowns = 2.0 * r.modes + masses;
    c.cpu_s = c.steps * c.unknowns * kStringStep_s;
  } else {
    c.unknowns = masses;
    c.cpu_s = c.steps * pans * kStiffnessStep_s;
  }

  // memory: the recording (time, 5 traces per pantograph and the filtered force, the window's
  // supports), the files' text, the solvers; output: series.csv, supports.csv, the rest
  const double supports = (s.analysis.window_end_m - s.analysis.window_start_m) / s.catenary.mean_span_m() + 2;
  const double recording = c.samples * 8 * (1 + 6 * pans + supports);
  const double series_text = c.samples * (12 + 52 * pans), supports_text = c.samples * (10 + 12 * supports);
  const double solver = mesh * kStaticBytes + (r.model == ModelKind::Fe ? mesh * kFeBytes : 0) +
                        (r.model == ModelKind::StringModal ? 2.0 * r.modes * kStringBytes : 0);
  c.output_bytes = series_text + supports_text + stations * 200;  // wire shapes, elasticity, droppers
  c.memory_bytes = kProgramBytes + recording + std::max(series_text, supports_text) + solver;
  return c;
}

void check_run_cost(const SceneDesc& s, const RunBudget& budget, std::vector<SceneProblem>& problems) {
  const RunCost c = estimate_run_cost(s);
  const std::string key = cost_key(s);
  auto problem = [&](const std::string& k, const std::string& msg) { problems.push_back({location_of(s, k), k, msg}); };

  // a run is at least two steps, and its window holds what the low-pass filter needs
  if (c.steps > 1e12)
    return problem(key, "the run is " + count_text(c.steps) + " time steps long (at most 1e12, whatever the budget)");
  if (!(c.steps >= 2))
    problem(s.locations.count("run.end_m") ? "run.end_m" : key,
            "the run is " + count_text(c.steps) + " time step(s) long (at least 2: a longer run or a smaller step)");
  // the filter's edge: 3 fs / fc samples (metrics/filter.cpp), three periods of the cut-off
  const double needed = std::ceil(3.0 / (c.sample_s * s.analysis.lowpass_hz));
  if (!(c.window_samples >= needed))
    problem(s.locations.count("analysis.window_end_m") ? "analysis.window_end_m" : "analysis.window_start_m",
            "the evaluation window holds " + count_text(std::floor(c.window_samples)) + " samples, fewer than the " +
                count_text(needed) + " the " + count_text(s.analysis.lowpass_hz) +
                " Hz low-pass filter needs (three periods of the cut-off: a longer window, a slower train or a "
                "higher analysis.lowpass_hz)");
  if (budget.lifted) return;

  // the budget: computing time, memory, output
  const std::string lift = "; lift the budget with --no-budget to run it anyway";
  if (!(c.cpu_s <= budget.cpu_s))
    problem(key, "the run would need about " + cost_text(c.cpu_s, false) + " of computing (" + count_text(c.steps) +
                     " steps x " + count_text(c.unknowns) + " unknowns, " + std::string(name_of(s.run.model)) +
                     " model; budget " + cost_text(budget.cpu_s, false) +
                     "): shorten it (a larger time step or element, fewer spans, "
                     "a shorter run)" +
                     lift);
  if (!(c.memory_bytes <= budget.memory_bytes))
    problem(key, "the run would need about " + cost_text(c.memory_bytes, true) + " of memory (" +
                     count_text(c.samples) + " samples, " + count_text(c.unknowns) + " unknowns; budget " +
                     cost_text(budget.memory_bytes, true) + ")" + lift);
  if (!(c.output_bytes <= budget.output_bytes))
    problem(key, "the run would write about " + cost_text(c.output_bytes, true) + " (" + count_text(c.samples) +
                     " samples; budget " + cost_text(budget.output_bytes, true) + ")" + lift);
}

}  // namespace wirewave
