#include "model/node_occupancy.h"

#include <algorithm>

namespace bagflow::model {

NodeOccupancy::NodeOccupancy(const NodeModel& model, const Eigen::VectorXd& state,
                             const std::vector<Eigen::VectorXd>& in_transit)
    : model_(model) {
  const auto& links = model.graph().links();
  queue_.assign(links.size(), 0.0);
  transit_.assign(links.size(), 0.0);
  station_.assign(model.scenario().stations.size(), 0.0);
  for (int p = 0; p < static_cast<int>(model.link_dests().size()); ++p) {
    const LinkDest& ld = model.link_dests()[p];
    if (ld.queue_state >= 0) queue_[ld.link] += state[ld.queue_state];
    for (const Eigen::VectorXd& slot : in_transit) transit_[ld.link] += slot[p];
  }
  for (int i = 0; i < static_cast<int>(model.states().size()); ++i) {
    const NodeState& st = model.states()[i];
    if (st.kind == NodeStateKind::kStack || st.kind == NodeStateKind::kEbsQueue)
      station_[st.station] += state[i];
  }
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].kind != network::LinkKind::kTrack) station_[links[l].station] += transit_[l];
  }
}

double NodeOccupancy::Room(int link, double capacity_factor) const {
  const network::Link& l = model_.graph().links()[link];
  switch (l.kind) {
    case network::LinkKind::kTrack:
      return std::max(0.0, l.capacity_carts * capacity_factor - Carts(link));
    case network::LinkKind::kStationIn:
      return std::max(0.0, model_.scenario().stations[l.station].capacity_carts - StationCarts(l.station));
    case network::LinkKind::kStationOut:
      return kUnlimitedRoom;
  }
  return kUnlimitedRoom;
}

}  // namespace bagflow::model
