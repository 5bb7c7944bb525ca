#pragma once
/// \file
/// Wall-clock helpers for solve-time figures (controller.csv, summary.json's controller_ms, benches) — never
/// for anything reproducible.

#include <chrono>

namespace bagflow::core {

using Clock = std::chrono::steady_clock;

/// Seconds of wall time since `start`.
inline double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace bagflow::core
