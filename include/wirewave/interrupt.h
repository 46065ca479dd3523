#pragma once
// SIGINT/SIGTERM (and SIGHUP) as an exception: the handler only records the signal; long loops (the time
// loop, the study's worker loop, frame writing) call check_interrupt(), which throws Interrupted,
// so the stack unwinds through the all-or-nothing folder writer and its temporary folder goes.
#include <stdexcept>

namespace wirewave {

/// A run stopped by SIGINT or SIGTERM; the CLI exits with 128 + signal().
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number);
  /// The signal that stopped the run.
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Install the SIGINT, SIGTERM and SIGHUP handlers (once, by the command line; library code never does).
/// They interrupt blocking calls (no SA_RESTART), so a waiting loop sees EINTR and checks.
void install_interrupt_handlers();

/// The signal received since the handlers were installed, 0 if none.
int interrupt_signal();

/// Throw Interrupted when a signal has been received.
void check_interrupt();

/// Put SIGINT, SIGTERM and SIGHUP back to their defaults (in a forked worker: it dies on them at once).
void default_interrupt_handlers();

}  // namespace wirewave
