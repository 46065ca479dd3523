// simulate(): the one loop around step() for every model, with the recorder, progress and the
// interrupt check.
#include "wirewave/simulate.h"

#include <algorithm>
#include <chrono>

#include "wirewave/interrupt.h"
#include "wirewave/step.h"

namespace wirewave {

Recording simulate(const Model& m, const ProgressFn& progress, const std::vector<long>& field_steps) {
  const auto start = std::chrono::steady_clock::now();
  Recorder recorder(m, field_steps);
  State s = initial_state(m);
  recorder.record(s);
  // progress and SIGINT/SIGTERM now and then (Interrupted is thrown then)
  const long report_every = std::max(1L, m.steps() / 200);
  while (s.step < m.steps()) {
    step(m, s);
    recorder.record(s);
    if (s.step % report_every == 0) {
      check_interrupt();
      if (progress) progress(static_cast<double>(s.step) / static_cast<double>(m.steps()));
    }
  }
  Recording rec = recorder.finish(s);
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rec;
}

}  // namespace wirewave
