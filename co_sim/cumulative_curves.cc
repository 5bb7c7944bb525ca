#include "co_sim/cumulative_curves.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace bagflow::co_sim {

CumulativeCurves::CumulativeCurves(double dt_s, double initial_bags)
    : dt_s_(dt_s), arrived_{initial_bags}, delivered_{0.0} {
  BAGFLOW_ASSERT(dt_s > 0.0 && initial_bags >= 0.0, "CumulativeCurves: dt {} initial {}", dt_s, initial_bags);
}

void CumulativeCurves::AddStep(double arrived, double delivered) {
  BAGFLOW_ASSERT(arrived >= 0.0 && delivered >= 0.0, "CumulativeCurves: step amounts {} {}", arrived,
                 delivered);
  arrived_.push_back(arrived_.back() + arrived);
  delivered_.push_back(delivered_.back() + delivered);
}

// The time at which `cumulative` reaches q: within the step that reaches it, linearly (constant rate over
// the step). `at_zero` is what the curve holds at t = 0 (arrivals: the initial bags, there at once).
double CumulativeCurves::TimeOf(const std::vector<double>& cumulative, double q, double dt_s,
                                double at_zero) {
  if (q <= at_zero) return 0.0;
  const auto it = std::lower_bound(cumulative.begin() + 1, cumulative.end(), q);
  if (it == cumulative.end()) return static_cast<double>(cumulative.size() - 1) * dt_s;
  const std::size_t k = static_cast<std::size_t>(it - cumulative.begin());  // step k − 1 reaches q
  const double before = cumulative[k - 1], in_step = cumulative[k] - before;
  const double fraction = in_step > 0.0 ? (q - before) / in_step : 1.0;
  return (static_cast<double>(k - 1) + fraction) * dt_s;
}

std::vector<double> CumulativeCurves::SystemTimesS(int samples) const {
  std::vector<double> times;
  const double total = delivered();
  if (total <= 0.0 || samples < 1) return times;
  times.reserve(samples);
  for (int i = 0; i < samples; ++i) {
    const double q = (i + 0.5) / samples * total;
    const double t_delivered = TimeOf(delivered_, q, dt_s_, 0.0);
    const double t_arrived = q <= arrived() ? TimeOf(arrived_, q, dt_s_, arrived_.front()) : t_delivered;
    times.push_back(std::max(0.0, t_delivered - t_arrived));
  }
  return times;
}

}  // namespace bagflow::co_sim
