#pragma once
/// \file
/// The link view's reference stage cost (docs/design.md, "ch4-robust"; after the thesis' Fig. 4.62): Σ w_z·x
/// + 12·Σ w_u·u with x in carts and u in carts/s, the weights depending on the absolute time t = k·Δt:
///  - w_z for a loaded queue x_{n,d} (origin links' bags included): with τ = t + (seconds from entering n to
///    leaving d on the shortest route), 0.05 for the EBS and 1 elsewhere while τ < open; 1 + (τ − open)/30
///    inside the window; 1 + (close − open)/30 + 2(τ − close)/30 after it. Empty carts: 0.
///  - w_u: 50 for a flow into destination link d while it would arrive before the window opens
///    (t + t_d < open), 0 for other flows into d, 0.01 for CDS dispatches, 0.02 for every other loaded flow,
///    0 for unloading.
/// The MPCs use the same weights as LP coefficients; the engine uses them for the closed-loop cost.

#include <Eigen/Core>

#include "model/link_model.h"

namespace bagflow::model {

class LinkCost {
 public:
  /// `model` must outlive the cost.
  explicit LinkCost(const LinkModel& model);

  /// w_z(k) over the queue states x (n entries).
  Eigen::VectorXd StateWeights(int step) const;
  /// 12·w_u(k) over the inputs (n_u entries).
  Eigen::VectorXd InputWeights(int step) const;

  static constexpr double kInputScale = 12.0;

 private:
  double QueueWeight(int step, int state) const;

  const LinkModel& model_;
  std::vector<int> ebs_links_;
};

}  // namespace bagflow::model
