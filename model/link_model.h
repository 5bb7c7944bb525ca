#pragma once
/// \file
/// The link-density model (thesis §4.5, (4.25)–(4.52)) of a scenario in the link view: its states,
/// inputs and disturbances, the compact form without delay states and the augmented linear positive system
/// (4.52) with the delayed inputs as explicit states, and the capacity data (4.43)–(4.51). The flow plant
/// that steps it is model/link_plant.h.
///
/// Queue states x [carts; bags on origin links] (docs/flow-models-vertical-link.md), in link order:
///  - origin link o: x_{o,d} bags for d with o ∈ P_d (4.29);
///  - source link s: x_s empty carts (4.32);
///  - network links n, the EBS link included, and destination links d₁: x_{n,d} loaded carts for n ∈ P_d
///    ((4.35), (4.39); (4.37) with d₂ = d₁, the only destination a destination link's carts can have);
///  - the CDS link: x_CDS empty carts (4.41).
/// Inputs u [carts/s], grouped by the link they leave, in link order: q_{x→y,d} for x ∈ O ∪ N, y a
/// successor of x with y ∈ P_d (4.25); q^out_{d,d} unloading destination link d into the CDS (4.26); q_s^in
/// from the CDS to source link s (4.28). Disturbance ω = q^in_{o,d} [bags/s] per DemandIndex pair (4.27).
/// A flow into link y takes y's travel time t_y = delay_steps to join y's queue; outflows act at once, and
/// a loaded cart leaving origin link o takes one empty cart from o's source link s (4.34).
///
/// Compact form:   x(t+1) = x(t) + Δt (B_u u(t) + Σ_{τ=1..d} A_τ u(t−τ) + B_ω ω(t)),
/// augmented form: ξ = [x; u(t−1); …; u(t−d)], ξ(t+1) = A ξ(t) + B₁ ω(t) + B₂ u(t), z = C ξ (4.52),
/// with d the largest delay and n_d = d·n_u delay states, as in (4.52).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "model/demand.h"
#include "model/index_map.h"
#include "network/network_graph.h"
#include "network/scenario.h"

namespace bagflow::model {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// The most negative entry of a matrix, or 0 when it has none: A ≥ 0 iff MostNegativeEntry(A) == 0.
double MostNegativeEntry(const SparseMatrix& matrix);

enum class LinkStateKind {
  kBags,    ///< bags waiting on an origin link for one destination
  kEmpty,   ///< empty carts on a source link or in the CDS
  kLoaded,  ///< loaded carts for one destination on a network, EBS or destination link
};

struct LinkState {
  LinkStateKind kind = LinkStateKind::kLoaded;
  int link = -1;         ///< index into NetworkGraph::links()
  int destination = -1;  ///< NetworkGraph destination (an unloading station); -1 for empty carts
};

enum class LinkInputKind {
  kRoute,     ///< q_{x→y,d}: loaded carts from link x into successor y (4.25)
  kUnload,    ///< q^out_{d,d}: unloading at destination link d, the empties go to the CDS (4.26)
  kDispatch,  ///< q_s^in: empty carts from the CDS into source link s (4.28)
};

struct LinkInput {
  LinkInputKind kind = LinkInputKind::kRoute;
  int from_link = -1;
  int to_link = -1;      ///< y; the CDS for kUnload; s for kDispatch
  int destination = -1;  ///< d; -1 for kDispatch
  int from_state = -1;   ///< the queue the flow leaves: x_{x,d}, x_{d,d} or x_CDS
  int empty_state = -1;  ///< kRoute from an origin link: its source link's x_s (4.34); else -1
  int to_state = -1;     ///< the queue it joins after delay_steps: x_{y,d}, x_CDS or x_s
  int delay_steps = 1;   ///< t_y, the travel time of to_link in steps (≥ 1)
};

/// The structure and matrices of the link-density model of one scenario. Immutable once built; keeps
/// pointers to the scenario and graph, which must outlive it.
class LinkModel {
 public:
  /// Throws core::InputError when the scenario is not in the link view or its stations do not form the
  /// §4.5 structure (one CDS link; every destination link feeding the CDS; every source link fed by it).
  static LinkModel Build(const network::Scenario& scenario, const network::NetworkGraph& graph);

  const network::Scenario& scenario() const { return *scenario_; }
  const network::NetworkGraph& graph() const { return *graph_; }
  const DemandIndex& demand() const { return demand_; }
  double dt_s() const { return scenario_->time.dt_s; }

  int num_queue_states() const { return static_cast<int>(states_.size()); }   ///< n
  int num_inputs() const { return static_cast<int>(inputs_.size()); }         ///< n_u
  int num_disturbances() const { return demand_.size(); }                     ///< n_w
  int delay_depth() const { return delay_depth_; }                            ///< d, the largest delay
  int num_delay_states() const { return delay_depth_ * num_inputs(); }        ///< n_d = d·n_u
  int num_states() const { return num_queue_states() + num_delay_states(); }  ///< n + n_d

  const std::vector<LinkState>& states() const { return states_; }
  const std::vector<LinkInput>& inputs() const { return inputs_; }
  /// Names of the augmented state ("x[15, US1]", "x[26]", then "q[1 → 2, US1](t-3)"; the first n are the
  /// queues), of the inputs ("q[1 → 2, US1]", "q_out[18, US1]", "q_in[27]") and of ω ("Q[LS1, US1]").
  const IndexMap& state_names() const { return state_names_; }
  const IndexMap& input_names() const { return input_names_; }
  const IndexMap& disturbance_names() const { return demand_.names(); }

  /// The queue state of (link, destination), or of an empty-cart link with destination -1; -1 when none.
  int StateIndex(int link, int destination) const;
  /// The origin-link state x_{o,d} that disturbance entry `pair` joins.
  int DemandState(int pair) const { return demand_state_[pair]; }
  int cds_link() const { return cds_link_; }
  int cds_state() const { return cds_state_; }
  /// Position of u(t − lag) entry `input` in the augmented state, lag = 1 … d.
  int DelayState(int input, int lag) const { return num_queue_states() + (lag - 1) * num_inputs() + input; }

  /// Compact form: n × n_u, n × n_w, and A_τ (n × n_u) for τ = 1 … d (zero for delays no input has).
  const SparseMatrix& Bu() const { return bu_; }
  const SparseMatrix& Bw() const { return bw_; }
  const SparseMatrix& Atau(int tau) const;
  /// (4.52): (n+n_d)², (n+n_d) × n_w, (n+n_d) × n_u and C = [I_n 0] (n × (n+n_d)), z in carts (and bags on
  /// origin links); link densities are z / length_m (4.30)–(4.42).
  const SparseMatrix& A() const { return a_; }
  const SparseMatrix& B1() const { return b1_; }
  const SparseMatrix& B2() const { return b2_; }
  const SparseMatrix& C() const { return c_; }
  /// Length [m] of each queue state's link, for densities ρ = x / l.
  const Eigen::VectorXd& state_length_m() const { return length_m_; }

  /// Capacity [carts] of a link: its capacity_carts, or the station's capacity for the EBS and the CDS.
  double LinkCapacityCarts(int link) const { return link_capacity_[link]; }
  /// (4.46)–(4.51) in carts: H x ≤ h, one row per link with queue states ("cap[15]").
  const SparseMatrix& H() const { return h_; }
  const Eigen::VectorXd& h() const { return h_max_; }
  const IndexMap& capacity_row_names() const { return capacity_row_names_; }
  /// The box form used in §4.6.1: each queue state ≤ its link's capacity (n).
  const Eigen::VectorXd& x_max() const { return x_max_; }
  /// x_max for the augmented state: queues as x_max(), delay states ≤ u_max (n + n_d).
  Eigen::VectorXd AugmentedXMax() const;
  /// (4.43)–(4.45): G u ≤ u_max, one row per link with outflows ("out[2]", "out[18]", "out[26]").
  const SparseMatrix& G() const { return g_; }
  const Eigen::VectorXd& u_max() const { return u_max_; }
  const IndexMap& outflow_row_names() const { return outflow_row_names_; }

  /// x(0) (n): the fleet in the CDS and at the loading stations' source links, initial bags on origin links.
  Eigen::VectorXd InitialState() const;
  /// Carts in the fleet (the scenario's initial carts).
  double fleet_carts() const { return fleet_carts_; }

  /// Compact step; history[τ] = u(t − τ), τ = 0 … d (history.size() == d + 1).
  Eigen::VectorXd CompactNext(const Eigen::VectorXd& x, const std::vector<Eigen::VectorXd>& history,
                              const Eigen::VectorXd& omega) const;
  /// (4.52a) step of the augmented state ξ.
  Eigen::VectorXd AugmentedNext(const Eigen::VectorXd& xi, const Eigen::VectorXd& omega,
                                const Eigen::VectorXd& u) const;
  /// ξ = [x; u(t−1); …; u(t−d)] from x and past[j] = u(t−1−j) (missing entries are zero).
  Eigen::VectorXd Augment(const Eigen::VectorXd& x, const std::vector<Eigen::VectorXd>& past) const;
  /// past[j] = u(t−1−j), j = 0 … d−1, read from ξ (Observation::past_inputs).
  std::vector<Eigen::VectorXd> PastInputs(const Eigen::VectorXd& xi) const;

 private:
  const network::Scenario* scenario_ = nullptr;
  const network::NetworkGraph* graph_ = nullptr;
  DemandIndex demand_;
  std::vector<LinkState> states_;
  std::vector<LinkInput> inputs_;
  std::vector<std::vector<int>> state_of_;  ///< [link][destination + 1] → state or -1
  std::vector<int> source_of_origin_;       ///< [link] → the source link paired with an origin link, or -1
  std::vector<int> demand_state_;           ///< [pair] → x_{o,d}
  std::vector<double> link_capacity_;
  int cds_link_ = -1;
  int cds_state_ = -1;
  int delay_depth_ = 1;
  double fleet_carts_ = 0.0;
  IndexMap state_names_, input_names_, capacity_row_names_, outflow_row_names_;
  SparseMatrix bu_, bw_, a_, b1_, b2_, c_, h_, g_;
  std::vector<SparseMatrix> a_tau_;  ///< a_tau_[τ − 1]
  Eigen::VectorXd length_m_, x_max_, h_max_, u_max_;

  friend class LinkModelBuilder;
};

}  // namespace bagflow::model
