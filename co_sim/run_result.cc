#include "co_sim/run_result.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>

#include "core/error.h"

namespace bagflow::co_sim {

std::optional<Stats> ComputeStats(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  for (const double v : values) BAGFLOW_ASSERT(!std::isnan(v), "ComputeStats: a sample value is NaN");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  Stats stats;
  stats.min = values.front();
  stats.max = values.back();
  stats.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(n);
  stats.median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  // Nearest rank: the smallest value with at least 95 % of the sample at or below it, rank ⌈0.95 n⌉
  // (1-based). Integer arithmetic keeps ⌈95 n / 100⌉ exact (0.95 * 20 is 19.000000000000004 in doubles).
  const std::size_t rank = (95 * n + 99) / 100;
  stats.p95 = values[rank - 1];
  return stats;
}

std::string_view ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kGridlock:
      return "gridlock";
  }
  return "unknown";
}

std::optional<RunStatus> ParseRunStatus(std::string_view text) {
  for (RunStatus s :
       {RunStatus::kCompleted, RunStatus::kInterrupted, RunStatus::kFailed, RunStatus::kGridlock})
    if (ToString(s) == text) return s;
  return std::nullopt;
}

}  // namespace bagflow::co_sim
