#include "network/scenario.h"

#include <algorithm>

namespace bagflow::network {
namespace {

template <typename T>
int IndexById(const std::vector<T>& items, const std::string& id) {
  const auto it = std::find_if(items.begin(), items.end(), [&](const T& item) { return item.id == id; });
  return it == items.end() ? -1 : static_cast<int>(it - items.begin());
}

}  // namespace

const char* ToString(View view) {
  switch (view) {
    case View::kNode:
      return "node";
    case View::kVertical:
      return "vertical";
    case View::kLink:
      return "link";
  }
  return "?";
}

const char* ToString(StationKind kind) {
  switch (kind) {
    case StationKind::kLoading:
      return "loading";
    case StationKind::kUnloading:
      return "unloading";
    case StationKind::kStorage:
      return "storage";
    case StationKind::kDepot:
      return "depot";
  }
  return "?";
}

const char* ToString(EarlyUnloading mode) { return mode == EarlyUnloading::kRefuse ? "refuse" : "accept"; }

const char* ToString(NodeCostKind kind) { return kind == NodeCostKind::kOperator ? "operator" : "thesis"; }

const char* ToString(FaultKind kind) {
  switch (kind) {
    case FaultKind::kTrackClosure:
      return "track_closure";
    case FaultKind::kCapacityDrop:
      return "capacity_drop";
    case FaultKind::kStationOutage:
      return "station_outage";
    case FaultKind::kDemandSurge:
      return "demand_surge";
    case FaultKind::kControllerBudget:
      return "controller_budget";
  }
  return "?";
}

double OdDemand::TotalBags() const {
  double total = 0.0;
  for (const RateSegment& s : segments) total += s.bags_per_s * (s.end_s - s.start_s);
  return total;
}

int Scenario::JunctionIndex(const std::string& id) const { return IndexById(junctions, id); }
int Scenario::TrackIndex(const std::string& id) const { return IndexById(tracks, id); }
int Scenario::StationIndex(const std::string& id) const { return IndexById(stations, id); }

std::vector<int> Scenario::StationsOfKind(StationKind kind) const {
  std::vector<int> result;
  for (int i = 0; i < static_cast<int>(stations.size()); ++i) {
    if (stations[i].kind == kind) result.push_back(i);
  }
  return result;
}

double Scenario::TrackSpeedMps(const Track& track) const {
  return track.speed_limit_mps ? std::min(*track.speed_limit_mps, carts.max_speed_mps) : carts.max_speed_mps;
}

}  // namespace bagflow::network
