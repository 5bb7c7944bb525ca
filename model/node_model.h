#pragma once
/// \file
/// The queue-dependent node model (thesis §2.2, (2.1)–(2.17)): its structure, built once from a scenario
/// in the node view. The plant that steps it is model/node_plant.h; the MPCs (mpc/) build their LPs from this
/// structure.
///
/// Variables (docs/flow-models-node.md):
///  - states x: bag queues x^bag_{o,d} (2.4), stacks of empty carts x_o (2.3), x_d (2.8) and of the depot,
///    EBS queues x_{v*,d} (2.12), partial queues x_{l,z} at the end of every real track l ∈ L_z (2.16);
///  - link-destination pairs (l, z) for every link (tracks and virtual links) a cart for z may be on: the
///  carts
///    in transit are kept per pair and per arrival step (the pipeline of (2.5), (2.9), (2.13), (2.15));
///  - inputs u (carts/s): station dispatches (a stack or the EBS into its virtual out-link, for z) and
///  routing
///    flows q_{l,p,z} from the end of a track or a virtual out-link into a successor p ∈ L_z (2.14).
/// Flows into stacks at the end of virtual in-links follow from the pipeline ((2.5), (2.9), (2.13)) and are
/// not inputs.

#include <string>
#include <vector>

#include "model/demand.h"
#include "model/index_map.h"
#include "network/network_graph.h"
#include "network/scenario.h"

namespace bagflow::model {

enum class NodeStateKind { kBagQueue, kStack, kEbsQueue, kTrackQueue };

struct NodeState {
  NodeStateKind kind = NodeStateKind::kStack;
  int station = -1;      ///< bag queue, stack, EBS queue: the station
  int link = -1;         ///< track queue: the track's link index
  int destination = -1;  ///< bag queue, EBS queue, track queue: z (NetworkGraph destination); -1 for stacks
  int demand_pair = -1;  ///< bag queue: its DemandIndex position
  double capacity =
      0.0;  ///< stacks and EBS (shared by its queues): carts; track queues: the track's capacity
};

/// A link a cart for destination z may be on.
struct LinkDest {
  int link = -1;
  int destination = -1;
  int queue_state = -1;  ///< real tracks: the state x_{l,z}; virtual links: -1 (no queue)
};

enum class NodeInputKind {
  kDispatch,  ///< from a station's stack (or the EBS queue) into its virtual out-link
  kRoute,     ///< from the end of link `from_link` into link `to_link`
};

struct NodeInput {
  NodeInputKind kind = NodeInputKind::kRoute;
  int destination = -1;  ///< z
  int station = -1;      ///< dispatch: the station
  int from_link = -1;    ///< route: the link whose end the flow leaves
  int to_link = -1;      ///< route: the link entered; dispatch: the station's out-link
  int from_state =
      -1;              ///< dispatch: the stack / EBS queue it draws from; route from a track: x_{from_link,z}
  int to_pair = -1;    ///< the LinkDest entered
  int from_pair = -1;  ///< route: the LinkDest left
};

/// The structure of the node model of one scenario. Immutable once built.
class NodeModel {
 public:
  /// Throws core::InputError when the scenario is not in the node view. The model keeps references: the
  /// scenario and the graph must outlive it.
  static NodeModel Build(const network::Scenario& scenario, const network::NetworkGraph& graph);

  const network::Scenario& scenario() const { return *scenario_; }
  const network::NetworkGraph& graph() const { return *graph_; }
  const DemandIndex& demand() const { return demand_; }

  const std::vector<NodeState>& states() const { return states_; }
  const std::vector<LinkDest>& link_dests() const { return link_dests_; }
  const std::vector<NodeInput>& inputs() const { return inputs_; }
  const IndexMap& state_names() const { return state_names_; }
  const IndexMap& pair_names() const { return pair_names_; }
  const IndexMap& input_names() const { return input_names_; }

  /// The LinkDest position of (link, destination), or -1 when a cart for z cannot be on the link.
  int PairIndex(int link, int destination) const { return pair_of_[link][destination]; }
  /// The stack state of a station (loading, unloading, depot), or -1.
  int StackState(int station) const { return stack_of_[station]; }
  /// Inputs that leave a LinkDest (routes from its end), and inputs that enter it.
  const std::vector<int>& InputsLeaving(int pair) const { return leaving_[pair]; }
  const std::vector<int>& InputsEntering(int pair) const { return entering_[pair]; }
  /// Dispatch inputs drawing on a state (a stack or EBS queue).
  const std::vector<int>& DispatchesFrom(int state) const { return dispatches_from_[state]; }
  /// The bag queue x^bag_{o,d} of a demand pair (bag queues come first, in demand order).
  int BagQueueState(int demand_pair) const { return demand_pair; }
  /// For a LinkDest on a station's virtual in-link: the stack or EBS queue its arrivals enter; else -1.
  int ReceivingState(int pair) const { return receiving_state_[pair]; }

  double dt_s() const { return scenario_->time.dt_s; }
  double u_max_carts_per_s() const { return scenario_->controller.u_max_carts_per_s; }
  /// l_DCV of (2.15): the space a queued cart takes, m.
  double cart_space_m() const { return scenario_->carts.SpaceM(); }
  /// The largest delay of any link in steps (free flow for tracks): the pipeline's length.
  int max_delay_steps() const { return max_delay_steps_; }

  /// k_l(k) = ⌈(s_l − x_l(k)·l_DCV) / (v_DCV·Δt)⌉, at least 1 (2.15), for a real track with `queue_carts`
  /// carts queued; the fixed delay for a virtual link.
  int TravelSteps(int link, double queue_carts) const;

  /// The first step at which input `input` may carry flow: with `early_unloading: refuse`, k_d^open for a
  /// route into unloading station d's own in-link (docs/design.md, "Early unloading"); 0 for every other
  /// input.
  int AcceptsFromStep(int input) const { return accepts_from_step_[input]; }
  /// True when `input` refuses flow at step `step` (step < AcceptsFromStep(input)).
  bool Refuses(int input, int step) const { return step < accepts_from_step_[input]; }
  /// The step from which a loaded cart for unloading destination z can be delivered in its window: k_z^open,
  /// or with `early_unloading: refuse` k_z^open plus the in-link's delay (the in-link takes it from k_z^open
  /// on). What the heuristics aim at and hold early carts for (docs/design.md, "Early unloading").
  int DueStep(int destination) const;

 private:
  const network::Scenario* scenario_ = nullptr;
  const network::NetworkGraph* graph_ = nullptr;
  DemandIndex demand_;
  std::vector<NodeState> states_;
  std::vector<LinkDest> link_dests_;
  std::vector<NodeInput> inputs_;
  IndexMap state_names_, pair_names_, input_names_;
  std::vector<std::vector<int>> pair_of_;
  std::vector<int> stack_of_;
  std::vector<std::vector<int>> leaving_, entering_, dispatches_from_;
  std::vector<int> receiving_state_;
  std::vector<int> accepts_from_step_;  ///< per input
  int max_delay_steps_ = 1;

  friend class NodeModelBuilder;
};

/// docs/design.md, "Early unloading": where a cart for a station that refuses it goes instead — among
/// `candidates` (inputs leaving one LinkDest that have room and do not refuse), the EBS's in-link when one is
/// there, else the successor with the shortest nominal route back to the destination; -1 when `candidates`
/// is empty.
int EarlyDetour(const NodeModel& model, const std::vector<int>& candidates);

}  // namespace bagflow::model
