#pragma once
// The time loops of the catenary models, behind simulate(), and the loop they share.
#include <algorithm>
#include <sstream>
#include <string>

#include "wirewave/error.h"
#include "wirewave/interrupt.h"
#include "wirewave/simulate.h"

namespace wirewave {

/// The stiffness model: pantographs on k_w(x) = 1/e(x).
Recording simulate_stiffness(const Model& model, const ProgressFn& progress, const std::vector<long>& field_steps);
/// The paper's taut-string modal model.
Recording simulate_string_modal(const Model& model, const ProgressFn& progress, const std::vector<long>& field_steps);
/// The finite-element catenary with every pantograph solved together.
Recording simulate_fe(const Model& model, const ProgressFn& progress, const std::vector<long>& field_steps);

/// The loop every model runs: record t_0, then for k = 0 .. steps-1 advance from t_k to t_{k+1},
/// record every `record_every` steps (t = k dt, never accumulated), keep the wire field at each
/// of `field_steps` (`snapshot(k)`, after the record of that step), report progress now and then
/// (and throw Interrupted then, after SIGINT/SIGTERM).
template <typename Advance, typename Record, typename Snapshot>
void run_time_loop(const Model& m, const ProgressFn& progress, Recording& rec, const std::vector<long>& field_steps,
                   Advance&& advance, Record&& record, Snapshot&& snapshot) {
  std::size_t next_field = 0;
  auto snapshots_at = [&](long k) {
    while (next_field < field_steps.size() && field_steps[next_field] <= k) {
      if (field_steps[next_field] == k) snapshot(k);
      ++next_field;
    }
  };
  record(0L);
  snapshots_at(0L);
  const long report_every = std::max(1L, m.steps / 200);
  for (long k = 0; k < m.steps; ++k) {
    advance(k);
    if ((k + 1) % m.record_every == 0) record(k + 1);
    snapshots_at(k + 1);
    // now and then: stop on SIGINT/SIGTERM, report progress
    if ((k + 1) % report_every == 0) {
      check_interrupt();
      if (progress) progress(static_cast<double>(k + 1) / static_cast<double>(m.steps));
    }
  }
  rec.steps = m.steps;
}

/// The error of a run that diverged at t: what went wrong and what to do.
inline RunError diverged(const std::string& model, double t_s, const std::string& what, const std::string& remedy) {
  std::ostringstream o;
  o << "the " << model << " run diverged at t = " << t_s << " s (" << what << "); " << remedy;
  return RunError(o.str());
}

}  // namespace wirewave
