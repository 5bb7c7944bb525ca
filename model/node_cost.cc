#include "model/node_cost.h"

#include "core/error.h"

namespace bagflow::model {

using network::CartClass;
using network::LinkKind;
using network::StationKind;

NodeCost::NodeCost(const NodeModel& model) : model_(model), w_(model.scenario().controller.node) {
  const auto& nodes = model.graph().nodes();
  node_of_station_.assign(model.scenario().stations.size(), -1);
  for (int n = 0; n < static_cast<int>(nodes.size()); ++n) {
    if (nodes[n].station >= 0) node_of_station_[nodes[n].station] = n;
  }
  const auto ebs = model.scenario().StationsOfKind(StationKind::kStorage);
  if (!ebs.empty()) ebs_station_ = ebs.front();
}

int NodeCost::EbsNode() const {
  BAGFLOW_ASSERT(ebs_station_ >= 0, "the scenario has no EBS");
  return node_of_station_[ebs_station_];
}

double NodeCost::Cq(int k, int node, int z) const {
  const int k1 = model_.graph().RelativeOpenStep(node, z);
  const int k2 = model_.graph().RelativeCloseStep(node, z);
  if (k <= k1) return w_.r0;
  if (k <= k2) return w_.r0 + w_.m1 * (k - k1);
  return w_.r0 + w_.m1 * (k2 - k1) + w_.m2 * (k - k2);
}

double NodeCost::Cf(int k, int node, int z) const {
  const int k2 = model_.graph().RelativeCloseStep(node, z);
  return k <= k2 ? w_.s1 : w_.s1 + w_.n2 * (k - k2);
}

double NodeCost::CfEbsIn(int k, int z) const {
  const int k1 = model_.graph().RelativeOpenStep(EbsNode(), z);
  return k <= k1 ? 0.0 : w_.n1 * (k - k1);
}

double NodeCost::CfEbsOut(int k, int z) const {
  const int k1 = model_.graph().RelativeOpenStep(EbsNode(), z);
  return CfEbsIn(k, z) - w_.n1 * (k - k1);
}

double NodeCost::CfUnloading(int k, int z) const {
  const auto& d = model_.graph().destinations()[z];
  if (k < d.open_step) return w_.s0 - w_.n1 * (k - d.open_step);
  if (k <= d.close_step) return w_.s0;
  return w_.s0 + w_.n2 * (k - d.close_step);
}

Eigen::VectorXd NodeCost::StateWeights(int k) const {
  const auto& states = model_.states();
  const auto& graph = model_.graph();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<int>(states.size()));
  for (int i = 0; i < w.size(); ++i) {
    const NodeState& st = states[i];
    switch (st.kind) {
      case NodeStateKind::kBagQueue:  // (2.19)
        w[i] = Cq(k, node_of_station_[st.station], st.destination);
        break;
      case NodeStateKind::kEbsQueue:  // (2.21)
        w[i] = Cq(k, node_of_station_[st.station], st.destination) - w_.r0;
        break;
      case NodeStateKind::kTrackQueue:  // (2.20), loaded queues only
        if (graph.destinations()[st.destination].cart_class == CartClass::kLoaded) {
          w[i] = Cq(k, graph.links()[st.link].to_node, st.destination);
        }
        break;
      case NodeStateKind::kStack:
        break;
    }
  }
  return w;
}

Eigen::VectorXd NodeCost::InputWeights(int k) const {
  const auto& inputs = model_.inputs();
  const auto& graph = model_.graph();
  const auto& stations = model_.scenario().stations;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<int>(inputs.size()));
  for (int i = 0; i < w.size(); ++i) {
    const NodeInput& in = inputs[i];
    const bool loaded = graph.destinations()[in.destination].cart_class == CartClass::kLoaded;
    if (in.kind == NodeInputKind::kDispatch) {
      const StationKind kind = stations[in.station].kind;
      if (kind == StationKind::kLoading)
        w[i] = w_.alpha1 * Cf(k, node_of_station_[in.station], in.destination);
      if (kind == StationKind::kStorage) w[i] = w_.alpha1 * CfEbsOut(k, in.destination);  // (2.22)
      continue;
    }
    if (!loaded) {
      w[i] = w_.alpha2 * w_.t1;  // (2.24)
      continue;
    }
    // (2.20): J_L^flow over tracks and station out-links, weighted at the node the flow leaves from.
    w[i] = w_.alpha1 * Cf(k, graph.links()[in.from_link].to_node, in.destination);
    const network::Link& to = graph.links()[in.to_link];
    if (to.kind != LinkKind::kStationIn) continue;
    const int arrival = k + to.delay_steps;  // weighted when the flow reaches the stack
    if (stations[to.station].kind == StationKind::kStorage)
      w[i] += w_.alpha1 * CfEbsIn(arrival, in.destination);
    if (stations[to.station].kind == StationKind::kUnloading) {
      w[i] += w_.alpha1 * CfUnloading(arrival, in.destination);  // (2.23)
    }
  }
  return w;
}

}  // namespace bagflow::model
