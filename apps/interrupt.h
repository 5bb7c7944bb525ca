#pragma once
/// \file
/// SIGINT and SIGTERM during a command that runs simulations (run, compare, the studies): the command ends
/// after the step in progress, writes its outputs so far with status interrupted and exits 130
/// (docs/engine.md, "How a run ends").

namespace bagflow::apps {

/// Exit code of a command stopped by SIGINT or SIGTERM after writing its outputs.
inline constexpr int kInterruptedExitCode = 130;

/// Catches SIGINT and SIGTERM while it lives, restoring the previous handlers after. One at a time.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// Whether a signal arrived since the guard was made (safe to call from any place of the run).
  static bool Interrupted();

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace bagflow::apps
