#pragma once
// The carts an Observation holds (stacks, EBS, track queues, in transit), for the SUMO node plant tests.

#include <Eigen/Core>

#include "model/controller.h"
#include "model/node_model.h"

namespace bagflow::test {

/// Every state but the bag queues, plus the carts in transit.
inline double ObservedNodeCarts(const model::NodeModel& m, const model::Observation& o) {
  double carts = 0.0;
  for (int i = 0; i < static_cast<int>(m.states().size()); ++i) {
    if (m.states()[i].kind != model::NodeStateKind::kBagQueue) carts += o.state[i];
  }
  for (const Eigen::VectorXd& slot : o.in_transit) carts += slot.sum();
  return carts;
}

}  // namespace bagflow::test
