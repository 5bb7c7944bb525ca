/// \file
/// The operator cost of the node-view LP (docs/lp-mpc.md, "Operator cost"): every bag is charged each step
/// until it is delivered, more after its window has closed; bags still in a check-in queue, carts on tracks
/// and empties in an unloading station's stack are charged too; what is left undelivered at the horizon's end
/// is charged for the steps its shortest remaining trip takes. The charge on undelivered bags is a constant
/// minus a reward on each delivery, so the LP sees it as a weight on the flows into the terminal links.

#include "mpc/node_lp_problem.h"

#include <algorithm>

#include "core/error.h"

namespace bagflow::mpc {
namespace {

using model::NodeStateKind;
using network::CartClass;
using network::LinkKind;
using network::StationKind;

}  // namespace

double NodeLpProblem::UndeliveredWeight(int destination, int step) const {
  const network::Destination& d = model_.graph().destinations()[destination];
  const network::OperatorCostWeights& w = model_.scenario().controller.operator_weights;
  if (step < d.open_step) return 0.0;  // not deliverable yet: where the bag waits is charged apart
  return step <= d.close_step ? w.on_time : w.late;
}

Eigen::VectorXd NodeLpProblem::OperatorCosts(int k, const FrozenDelays& delays) const {
  const network::NetworkGraph& graph = model_.graph();
  const network::OperatorCostWeights& w = model_.scenario().controller.operator_weights;
  const int n = horizon_;
  const double dt = model_.dt_s();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(num_cols());
  // reward[z][a]: what delivering a bag for z into state x(a) saves, Σ_{t=a}^{N} ω_z(k + t); a = 1 … N.
  const int num_dest = static_cast<int>(graph.destinations().size());
  std::vector<std::vector<double>> reward(num_dest, std::vector<double>(n + 2, 0.0));
  for (int z = 0; z < num_dest; ++z) {
    if (graph.destinations()[z].cart_class != CartClass::kLoaded) continue;
    for (int a = n; a >= 1; --a) reward[z][a] = reward[z][a + 1] + UndeliveredWeight(z, k + a);
  }
  for (int i = 0; i < num_inputs_; ++i) {
    const model::NodeInput& in = model_.inputs()[i];
    const network::Destination& dest = graph.destinations()[in.destination];
    if (dest.cart_class != CartClass::kLoaded) continue;
    const bool terminal = std::find(dest.terminal_links.begin(), dest.terminal_links.end(), in.to_link) !=
                          dest.terminal_links.end();
    // Beyond the horizon: the steps after N until its shortest trip delivers it.
    const int rest = std::max(
        graph.NominalStepsFromLink(in.to_link, in.destination) - graph.links()[in.to_link].delay_steps, 0);
    for (int j = 0; j < n; ++j) {
      const int arrival = j + delays[j][in.to_link] + 1;  // x(arrival) first holds the carts at its end
      if (arrival > n) {
        c[U(i, j)] += dt * UndeliveredWeight(in.destination, k + n) * (arrival - 1 - n + rest);
      } else if (terminal) {  // (not terminal: still on the way inside the horizon, its next move decides)
        c[U(i, j)] -= dt * reward[in.destination][arrival];
        if (k + arrival < dest.open_step) c[U(i, j)] += dt * w.early * (dest.open_step - k - arrival);
      }
    }
  }
  for (int s = 0; s < num_states_; ++s) {
    const model::NodeState& st = model_.states()[s];
    const bool unloading_stack = st.kind == NodeStateKind::kStack &&
                                 model_.scenario().stations[st.station].kind == StationKind::kUnloading;
    const double per_step = st.kind == NodeStateKind::kBagQueue ? w.waiting
                            : unloading_stack                   ? w.blocking
                                                                : 0.0;
    for (int j = 1; j <= n; ++j) c[X(s, j)] += per_step;
  }
  for (int u = 0; u < num_units_; ++u) {
    if (units_[u].station >= 0) continue;  // a track: its carts, queued and in transit
    for (int j = 1; j < n; ++j) c[C(u, j)] = w.moving;
  }
  // At the horizon's end: each bag still on its way is charged the steps of its shortest remaining trip.
  for (int s = 0; s < num_states_; ++s) {
    const model::NodeState& st = model_.states()[s];
    int steps = network::kUnreachable;
    if (st.kind == NodeStateKind::kBagQueue || st.kind == NodeStateKind::kEbsQueue)
      steps = graph.NominalStepsFromStation(st.station, st.destination);
    if (st.kind == NodeStateKind::kTrackQueue &&
        graph.destinations()[st.destination].cart_class == CartClass::kLoaded)
      steps = graph.NominalStepsFromNode(graph.links()[st.link].to_node, st.destination);
    if (steps != network::kUnreachable) c[X(s, n)] += UndeliveredWeight(st.destination, k + n) * steps;
  }
  c.segment(r0_, horizon_ * num_returns_).setConstant(return_penalty_);
  for (int o = 0; o < static_cast<int>(supplies_.size()); ++o) c[s0_ + o] = -supplies_[o].value;
  return c;
}

}  // namespace bagflow::mpc
