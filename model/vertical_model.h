#pragma once
/// \file
/// The vertical-queue node model (thesis §3.2, (3.1)–(3.4)); its flow plant is model/vertical_plant.h.
///
/// Structure (docs/flow-models-vertical-link.md):
///  - queues x_{v,d} [carts] at every node v ∈ V_d that is not a destination node (A4: destinations absorb);
///  - inputs q_{v,w,d} [carts/s], one per track (v, w) in L_d leaving a non-destination node;
///  - demand Q_{o,d} [bags/s] per DemandIndex pair, entering the origin's queue x_{o,d} (A2: bag = cart);
///  - delay states q_i(k−j), j = 1 … k_i, per input i, where k_i is its track's delay (A5).
/// The state is [queues; delay states], and (3.4a) reads x(k+1) = A x(k) + B₁ d(k) + B₂ u(k):
///   x_{v,d}(k+1) = x_{v,d}(k) + Δt (Q_{v,d}(k) + Σ_w q_{w,v,d}(k − k_{w,v}) − Σ_w q_{v,w,d}(k)).
/// A flow reaching a destination node is delivered (absorbed) in the step it arrives.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "model/controller.h"
#include "model/demand.h"
#include "model/index_map.h"
#include "network/network_graph.h"
#include "network/scenario.h"

namespace bagflow::model {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// A vertical queue x_{v,d}.
struct VerticalQueue {
  int node = -1;         ///< v, index into NetworkGraph::nodes()
  int destination = -1;  ///< d, index into NetworkGraph::destinations()
};

/// A control input q_{v,w,d} on one track.
struct VerticalInput {
  int link = -1;               ///< the track (v, w)
  int destination = -1;        ///< d
  int from_queue = -1;         ///< x_{v,d}
  int to_queue = -1;           ///< x_{w,d}, or -1 when w is the destination node d (the flow is delivered)
  int delay_steps = 1;         ///< k_{w,v} ≥ 1
  int first_delay_state = -1;  ///< state position of q(k−1); q(k−j) is at first_delay_state + j − 1
};

/// The structure and matrices of the vertical-queue model of one scenario. Immutable once built; keeps
/// pointers to the scenario and graph, which must outlive it.
class VerticalModel {
 public:
  /// Throws core::InputError when the scenario is not in the vertical view.
  static VerticalModel Build(const network::Scenario& scenario, const network::NetworkGraph& graph);

  const network::Scenario& scenario() const { return *scenario_; }
  const network::NetworkGraph& graph() const { return *graph_; }
  const DemandIndex& demand() const { return demand_; }
  double dt_s() const { return scenario_->time.dt_s; }

  int num_queues() const { return static_cast<int>(queues_.size()); }   ///< n_x
  int num_delay_states() const { return num_states() - num_queues(); }  ///< n_d = Σ_i k_i
  int num_states() const { return state_names_.size(); }                ///< n = n_x + n_d
  int num_inputs() const { return static_cast<int>(inputs_.size()); }   ///< n_u
  int max_delay_steps() const { return max_delay_steps_; }

  const std::vector<VerticalQueue>& queues() const { return queues_; }
  const std::vector<VerticalInput>& inputs() const { return inputs_; }
  /// Names of the state ("x[2, 5]", "q[1 → 2, 5](k-3)"), input ("q[1 → 2, 5]") and demand ("Q[1, 5]")
  /// entries.
  const IndexMap& state_names() const { return state_names_; }
  const IndexMap& input_names() const { return input_names_; }
  const IndexMap& demand_names() const { return demand_.names(); }

  /// The queue position of x_{node,destination}, or -1 when there is none.
  int QueueIndex(int node, int destination) const;
  /// The queue that demand pair `pair` enters.
  int DemandQueue(int pair) const { return demand_queue_[pair]; }

  /// (3.4a): n × n, n × n_demand, n × n_u.
  const SparseMatrix& A() const { return a_; }
  const SparseMatrix& B1() const { return b1_; }
  const SparseMatrix& B2() const { return b2_; }
  /// n_dest × n: the carts delivered at each destination during step k are `arrivals() * x(k)`.
  const SparseMatrix& arrivals() const { return arrivals_; }

  /// x(k+1) of (3.4a) for state x (n), demand d (bags/s, n_demand) and inputs u (carts/s, n_u).
  Eigen::VectorXd Next(const Eigen::VectorXd& x, const Eigen::VectorXd& demand,
                       const Eigen::VectorXd& u) const;
  /// x(0): the bags waiting at t = 0 in their origins' queues, nothing in transit.
  Eigen::VectorXd InitialState() const;
  /// in_transit[j][i], j = 0 … max delay: the carts of input i's track that reach its end during step k + j
  /// (Observation::in_transit, per input = per (track, destination) pair); the last entry is zero.
  std::vector<Eigen::VectorXd> InTransit(const Eigen::VectorXd& x) const;

 private:
  const network::Scenario* scenario_ = nullptr;
  const network::NetworkGraph* graph_ = nullptr;
  DemandIndex demand_;
  std::vector<VerticalQueue> queues_;
  std::vector<VerticalInput> inputs_;
  std::vector<int> demand_queue_;
  std::vector<std::vector<int>> queue_of_;  ///< [node][destination] → queue or -1
  IndexMap state_names_, input_names_;
  SparseMatrix a_, b1_, b2_, arrivals_;
  int max_delay_steps_ = 0;

  friend class VerticalModelBuilder;
};

/// A node where an unloading station sits: it absorbs the carts reaching it (A4).
bool IsDestinationNode(const network::Scenario& scenario, const network::Node& node);

}  // namespace bagflow::model
