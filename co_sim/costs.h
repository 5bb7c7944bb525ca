#pragma once
/// \file
/// The closed-loop cost of each view on the realised trajectory (`closed_loop_cost`, docs/outputs.md).

#include "co_sim/engine.h"
#include "model/link_cost.h"
#include "model/node_cost.h"
#include "model/vertical_model.h"
#include "mpc/vertical_lp_mpc.h"

namespace bagflow::co_sim {

/// Node view: Σ_k [J₁(k+1) + α₁J₂(k) + α₂Jᵉ(k)] of (2.27) with the decisions of docs/lp-mpc.md.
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

/// Link view: Σ_k [w_z(k+1)ᵀx(k+1) + 12·w_u(k)ᵀu(k)] with the reference weights of docs/design.md, "Link-view
/// reference weights" (the thesis' J_cl).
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

/// Vertical view: Σ_k J(k) of (3.11) on the realised trajectory, J(k) = Σ C^tw(k+1)·x(k+1) +
/// Σ (α₁C^flow(k) + α₂)·q(k) + α₃Σ|q(k) − q(k−1)| with Table 3.1's weights (no detour tie-break).
/// Remembers the last realised inputs for the switching term, so the engine must call it once per step, in
/// order (it does).
class VerticalStageCost : public StageCost {
 public:
  VerticalStageCost(const model::VerticalModel& model, const network::VerticalCostWeights& weights)
      : cost_(model, weights), previous_(Eigen::VectorXd::Zero(model.num_inputs())) {}
  double Cost(int step, const model::Observation& after,
              const Eigen::VectorXd& realised_inputs) const override {
    const double stage = cost_.Stage(step, after.state, realised_inputs, previous_);
    previous_ = realised_inputs;
    return stage;
  }

 private:
  mpc::VerticalCost cost_;
  mutable Eigen::VectorXd previous_;  ///< q(k − 1) realised; q(−1) = 0
};

}  // namespace bagflow::co_sim
