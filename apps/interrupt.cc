#include "apps/interrupt.h"

#include <csignal>

namespace bagflow::apps {
namespace {

// Set by the signal handler; a signal is process-wide, so is the flag.
volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" void OnInterruptSignal(int signal) { interrupt_signal = signal; }

}  // namespace

InterruptGuard::InterruptGuard() {
  interrupt_signal = 0;
  previous_int_ = std::signal(SIGINT, OnInterruptSignal);
  previous_term_ = std::signal(SIGTERM, OnInterruptSignal);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

bool InterruptGuard::Interrupted() { return interrupt_signal != 0; }

}  // namespace bagflow::apps
