#include "co_sim/link_flow_plant.h"

#include <fmt/format.h>

namespace bagflow::co_sim {

using model::LinkInputKind;
using model::LinkStateKind;
using network::LinkRole;
using network::StationKind;

PlantStep LinkFlowPlant::Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) {
  const model::LinkStepResult r = plant_.Step(demand_bags_per_s, inputs);
  PlantStep step;
  step.blocked_carts = r.blocked_carts;
  step.unavailable_carts = r.clipped_carts;
  step.delivered_bags = r.delivered_bags;
  step.realised_inputs = r.applied;
  const double dt = model_.dt_s();
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const double carts = r.applied[i] * dt;
    if (carts <= 0.0) continue;
    step.moved_carts += carts;
    const model::LinkInput& in = model_.inputs()[i];
    const double length = model_.graph().links()[in.to_link].length_m;
    (in.kind == LinkInputKind::kRoute ? step.cart_m_loaded : step.cart_m_empty) += carts * length;
  }
  return step;
}

std::vector<std::string> LinkFlowPlant::RecordColumns() const { return LinkRecordColumns(model_.scenario()); }

PlantSnapshot LinkFlowPlant::Snapshot() const {
  PlantSnapshot snap = LinkViewSnapshot(model_, plant_.Queues(), plant_.waiting_bags(),
                                        model::LinkOccupancyOf(model_, plant_.Observe()));
  const model::LinkBalance b = plant_.Balance();
  snap.carts_total = b.cds_carts + b.source_carts + b.loaded_carts + b.in_transit_carts;
  // Empties queued on source links wait for bags and stored carts are parked: neither has somewhere to go.
  snap.carts_to_move = b.in_transit_carts + b.loaded_carts - snap.ebs_carts;
  return snap;
}

std::vector<std::string> LinkRecordColumns(const network::Scenario& s) {
  std::vector<std::string> columns;
  for (int o : s.StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("bag[{}]", s.stations[o].id));
  for (int o : s.StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("stack[{}]", s.stations[o].id));
  for (int c : s.StationsOfKind(StationKind::kDepot))
    columns.push_back(fmt::format("stack[{}]", s.stations[c].id));
  for (int e : s.StationsOfKind(StationKind::kStorage))
    columns.push_back(fmt::format("ebs[{}]", s.stations[e].id));
  for (const network::Track& t : s.tracks) columns.push_back(fmt::format("track[{}]", t.id));
  return columns;
}

// bag[LS]: bags on the origin link and waiting before it; stack[LS]: empties on its source link; stack[CDS];
// ebs[EBS]: carts stored on the EBS link; track[id]: carts queued on each link.
PlantSnapshot LinkViewSnapshot(const model::LinkModel& model, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& waiting_bags, const std::vector<double>& occupancy) {
  const network::Scenario& s = model.scenario();
  const auto& links = model.graph().links();
  std::vector<double> per_link(links.size(), 0.0);
  for (int q = 0; q < model.num_queue_states(); ++q) per_link[model.states()[q].link] += x[q];
  std::vector<double> bags(s.stations.size(), 0.0);
  for (int p = 0; p < model.num_disturbances() && p < waiting_bags.size(); ++p) {
    bags[model.demand().pairs()[p].origin_station] += waiting_bags[p];
  }
  PlantSnapshot snap;
  const auto station_link = [&](int st, bool source) {
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (links[l].station == st &&
          (source ? links[l].role == LinkRole::kSource : links[l].role != LinkRole::kSource)) {
        return l;
      }
    }
    return -1;
  };
  for (int o : s.StationsOfKind(StationKind::kLoading))
    snap.values.push_back(bags[o] + per_link[station_link(o, false)]);
  for (int o : s.StationsOfKind(StationKind::kLoading))
    snap.values.push_back(per_link[station_link(o, true)]);
  for (int c : s.StationsOfKind(StationKind::kDepot)) snap.values.push_back(per_link[station_link(c, false)]);
  for (int e : s.StationsOfKind(StationKind::kStorage)) {
    snap.values.push_back(per_link[station_link(e, false)]);
    snap.ebs_carts += per_link[station_link(e, false)];
  }
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    snap.values.push_back(occupancy[l]);
    const bool storage = links[l].role == LinkRole::kStorage || links[l].role == LinkRole::kDepot ||
                         links[l].role == LinkRole::kOrigin;
    if (!storage && occupancy[l] > snap.max_track_carts)
      snap.max_track_carts = occupancy[l], snap.max_track = links[l].id;
    if (occupancy[l] > model.LinkCapacityCarts(l) + 1e-9) ++snap.tracks_over_capacity;
  }
  return snap;
}

}  // namespace bagflow::co_sim
