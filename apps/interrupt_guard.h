#pragma once
// SIGINT and SIGTERM as a flag for the commands that stop cleanly on them (`bagflow run`: after the current
// step, outputs written; `bagflow stress`: no new runs, running children stopped and waited for).

#include <csignal>

namespace bagflow::apps {

/// Catches SIGINT and SIGTERM while it lives, restoring the previous handlers after. A signal is
/// process-wide, so is the flag: one guard at a time.
class InterruptGuard {
 public:
  InterruptGuard() {
    signal_ = 0;
    previous_int_ = std::signal(SIGINT, OnSignal);
    previous_term_ = std::signal(SIGTERM, OnSignal);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static bool Interrupted() { return signal_ != 0; }

 private:
  static void OnSignal(int signal) { signal_ = signal; }
  static inline volatile std::sig_atomic_t signal_ = 0;
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

}  // namespace bagflow::apps
