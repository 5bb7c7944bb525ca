#pragma once
/// \file
/// The closed-loop cost of each view on the realised trajectory (SPEC §9 `closed_loop_cost`).

#include "co_sim/engine.h"
#include "model/link_cost.h"
#include "model/node_cost.h"

namespace bagflow::co_sim {

/// Node view: Σ_k [J₁(k+1) + α₁J₂(k) + α₂Jᵉ(k)] of (2.27) with SPEC §5.2's decisions.
class NodeStageCost : public StageCost {
 public:
  explicit NodeStageCost(const model::NodeModel& model) : cost_(model) {}
  double Cost(int step, const model::Observation& after,
              const Eigen::VectorXd& realised_inputs) const override {
    return cost_.J1(step + 1, after.state) + cost_.WeightedFlowCost(step, realised_inputs);
  }

 private:
  model::NodeCost cost_;
};

/// Link view: Σ_k [w_z(k+1)ᵀx(k+1) + 12·w_u(k)ᵀu(k)] with SPEC §10.3's reference weights (the thesis' J_cl).
class LinkStageCost : public StageCost {
 public:
  explicit LinkStageCost(const model::LinkModel& model) : cost_(model) {}
  double Cost(int step, const model::Observation& after,
              const Eigen::VectorXd& realised_inputs) const override {
    return cost_.StateWeights(step + 1).dot(after.state) + cost_.InputWeights(step).dot(realised_inputs);
  }

 private:
  model::LinkCost cost_;
};

}  // namespace bagflow::co_sim
