#pragma once
/// \file
/// System times of fluid bags (the flow plants, whose bags have no identity): per destination the
/// cumulative arrival curve A(t) and delivery curve D(t), read first in, first out — the q-th bag arrives
/// when A reaches q and is delivered when D reaches q — give each delivered quantile of bags a system time
/// t_D(q) − t_A(q). Their mean is the area between the curves over the bags delivered (Little's law); the
/// order statistics assume FIFO per destination (docs/outputs.md, `kpi.system_time_s`).

#include <algorithm>
#include <vector>

namespace bagflow::co_sim {

/// Arrivals and deliveries of one destination, step by step: a step's amount comes in at a constant rate
/// over [kΔt, (k + 1)Δt); `initial` bags are there at t = 0.
class CumulativeCurves {
 public:
  CumulativeCurves(double dt_s, double initial_bags);
  /// Appends step k's amounts (≥ 0; steps in order, one call per step).
  void AddStep(double arrived, double delivered);
  double arrived() const { return arrived_.back(); }
  double delivered() const { return delivered_.back(); }
  /// Delivered in the first `steps` steps ([0, steps·Δt)); all of it when `steps` is beyond the last step.
  double DeliveredBy(int steps) const {
    return delivered_[static_cast<std::size_t>(
        std::clamp(steps, 0, static_cast<int>(delivered_.size()) - 1))];
  }
  /// The system times of `samples` evenly spaced quantiles (i + ½)/samples of the delivered bags, s; empty
  /// when nothing was delivered. A delivery beyond what arrived (rounding) counts as arriving at once.
  std::vector<double> SystemTimesS(int samples) const;

 private:
  static double TimeOf(const std::vector<double>& cumulative, double q, double dt_s, double at_zero);
  double dt_s_;
  std::vector<double> arrived_, delivered_;  ///< cumulative at the end of each step; [0] is t = 0
};

}  // namespace bagflow::co_sim
