// SIGINT/SIGTERM recorded in a flag, turned into an exception where the work can stop cleanly.
#include "wirewave/interrupt.h"

#include <csignal>
#include <string>

namespace wirewave {

namespace {
volatile std::sig_atomic_t received = 0;

extern "C" void on_signal(int sig) { received = sig; }
}  // namespace

Interrupted::Interrupted(int signal_number)
    : std::runtime_error(std::string("interrupted by ") + (signal_number == SIGINT   ? "SIGINT"
                                                           : signal_number == SIGHUP ? "SIGHUP"
                                                                                     : "SIGTERM")),
      signal_(signal_number) {}

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll, waitpid and write return EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);  // a closed terminal or a dropped ssh session
}

int interrupt_signal() { return received; }

void check_interrupt() {
  if (received) throw Interrupted(received);
}

void default_interrupt_handlers() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGHUP, SIG_DFL);
}

}  // namespace wirewave
