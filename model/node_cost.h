#pragma once
/// \file
/// The node view's cost (2.18)–(2.27) with the decisions of docs/lp-mpc.md, as weights on the node model's
/// states and inputs at an absolute step k. The MPCs use them as LP coefficients; the engine uses them for
/// the closed-loop cost of a run, Σ_{k=0}^{N_sim−1} [J₁(k+1) + α₁J₂(k) + α₂Jᵉ(k)].
///
/// Where each term applies (docs/flow-models-node.md, "Cost"):
///  - J₁ (2.25) on states: bag queues C^q(k, o, d) (2.19); track queues x_{l,d}, l = (v, w), C^q(k, w, d)
///  (2.20);
///    EBS queues C^q(k, v*, d) − r₀ (2.21); J_LS^DCV = 0.
///  - J₂ (2.26) on inputs: loading dispatches C^f(k, o, d); loaded routes from the end of a track or a
///  station
///    out-link l = (v, w), C^f(k, w, d); flows into the EBS in-link C^{f,in}_{v*}(k + k_in, d) and EBS
///    releases C^{f,out}_{v*}(k, d) (2.22); flows into an unloading station's in-link C^f(k + k_in, d) (2.23,
///    with (2.18e) as docs/lp-mpc.md decides). Flows entering an in-link are weighted at the step they arrive
///    at its end.
///  - Jᵉ (2.24) on inputs: t₁ on every empty routing flow q_{l,p,o}.
/// The normalisers J_{1,nom}, J_{2,nom}, J^e_nom are 1 (docs/lp-mpc.md).

#include <Eigen/Core>

#include "model/node_model.h"

namespace bagflow::model {

class NodeCost {
 public:
  /// `model` must outlive the cost.
  explicit NodeCost(const NodeModel& model);

  /// Weights of J₁(k) on the states: J₁(k) = StateWeights(k)ᵀ x(k).
  Eigen::VectorXd StateWeights(int step) const;
  /// Weights of α₁J₂(k) + α₂Jᵉ(k) on the inputs: their sum is InputWeights(k)ᵀ u(k).
  Eigen::VectorXd InputWeights(int step) const;

  double J1(int step, const Eigen::VectorXd& state) const { return StateWeights(step).dot(state); }
  double WeightedFlowCost(int step, const Eigen::VectorXd& inputs) const {
    return InputWeights(step).dot(inputs);
  }

  /// The weighting functions of (2.18), for a node v and an unloading destination z.
  double Cq(int step, int node, int destination) const;  ///< (2.18a)
  double Cf(int step, int node, int destination) const;  ///< (2.18b)
  double CfEbsIn(int step, int destination) const;       ///< (2.18c)
  double CfEbsOut(int step, int destination) const;      ///< (2.18d)
  double CfUnloading(int step, int destination) const;   ///< (2.18e)

 private:
  int EbsNode() const;

  const NodeModel& model_;
  network::NodeCostWeights w_;
  std::vector<int> node_of_station_;
  int ebs_station_ = -1;
};

}  // namespace bagflow::model
