#include "co_sim/node_flow_plant.h"

#include <fmt/format.h>

#include "core/error.h"
#include "model/node_occupancy.h"

namespace bagflow::co_sim {

using model::NodeStateKind;
using network::LinkKind;
using network::StationKind;

NodeFlowPlant::NodeFlowPlant(const model::NodeModel& model) : model_(model), plant_(model) {}

int NodeFlowPlant::LinkOfTrack(int track) const {
  const auto& links = model_.graph().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].track == track) return l;
  }
  BAGFLOW_ASSERT(false, "track {} has no link", track);
  return -1;
}

void NodeFlowPlant::SetTrackCapacityFactor(int track, double factor) {
  plant_.SetTrackCapacityFactor(LinkOfTrack(track), factor);
}

void NodeFlowPlant::SetTrackClosed(int track, bool closed) {
  plant_.SetTrackClosed(LinkOfTrack(track), closed);
}

PlantStep NodeFlowPlant::Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) {
  const model::NodeStepReport r = plant_.Step(inputs, demand_bags_per_s);
  PlantStep step;
  step.blocked_carts = r.blocked_carts;
  step.unavailable_carts = r.unavailable_carts;
  step.delivered_bags = r.delivered_bags;
  step.realised_inputs = r.realised_inputs;
  const double dt = model_.dt_s();
  const auto& graph = model_.graph();
  for (int i = 0; i < r.realised_inputs.size(); ++i) {
    const double carts = r.realised_inputs[i] * dt;
    if (carts <= 0.0) continue;
    step.moved_carts += carts;
    const model::NodeInput& in = model_.inputs()[i];
    const network::Link& to = graph.links()[in.to_link];
    if (to.kind != LinkKind::kTrack) continue;
    const bool loaded = graph.destinations()[in.destination].cart_class == network::CartClass::kLoaded;
    (loaded ? step.cart_m_loaded : step.cart_m_empty) += carts * to.length_m;
  }
  return step;
}

std::vector<std::string> NodeFlowPlant::RecordColumns() const {
  const network::Scenario& s = model_.scenario();
  std::vector<std::string> columns;
  for (int o : s.StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("bag[{}]", s.stations[o].id));
  for (int st = 0; st < static_cast<int>(s.stations.size()); ++st) {
    if (model_.StackState(st) >= 0) columns.push_back(fmt::format("stack[{}]", s.stations[st].id));
  }
  for (int e : s.StationsOfKind(StationKind::kStorage))
    columns.push_back(fmt::format("ebs[{}]", s.stations[e].id));
  for (const network::Track& t : s.tracks) columns.push_back(fmt::format("track[{}]", t.id));
  return columns;
}

PlantSnapshot NodeFlowPlant::Snapshot() const {
  const network::Scenario& s = model_.scenario();
  const Eigen::VectorXd& x = plant_.state();
  const model::NodeOccupancy occupancy(model_, x, plant_.in_transit());
  PlantSnapshot snap;
  std::vector<double> bags(s.stations.size(), 0.0), ebs(s.stations.size(), 0.0);
  for (int i = 0; i < static_cast<int>(model_.states().size()); ++i) {
    const model::NodeState& st = model_.states()[i];
    if (st.kind == NodeStateKind::kBagQueue) bags[st.station] += x[i];
    if (st.kind == NodeStateKind::kEbsQueue) ebs[st.station] += x[i];
  }
  for (int o : s.StationsOfKind(StationKind::kLoading)) snap.values.push_back(bags[o]);
  for (int st = 0; st < static_cast<int>(s.stations.size()); ++st) {
    if (model_.StackState(st) >= 0) snap.values.push_back(x[model_.StackState(st)]);
  }
  for (int e : s.StationsOfKind(StationKind::kStorage)) {
    snap.values.push_back(ebs[e]);
    snap.ebs_carts += ebs[e];
  }
  const auto& links = model_.graph().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].kind != LinkKind::kTrack) continue;
    const double carts = occupancy.Carts(l);
    snap.values.push_back(carts);
    if (carts > snap.max_track_carts) snap.max_track_carts = carts, snap.max_track = links[l].id;
    if (carts > links[l].capacity_carts + 1e-9) ++snap.tracks_over_capacity;
  }
  snap.carts_total = plant_.CartsTotal();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) snap.carts_to_move += occupancy.Carts(l);
  return snap;
}

}  // namespace bagflow::co_sim
