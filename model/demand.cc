#include "model/demand.h"

#include <algorithm>

#include <fmt/format.h>

namespace bagflow::model {

DemandIndex DemandIndex::Build(const network::Scenario& scenario, const network::NetworkGraph& graph) {
  DemandIndex index;
  for (int o : scenario.StationsOfKind(network::StationKind::kLoading)) {
    for (int d : scenario.StationsOfKind(network::StationKind::kUnloading)) {
      const int z = graph.DestinationIndex(scenario.stations[d].id);
      if (z < 0 || graph.NominalStepsFromStation(o, z) == network::kUnreachable) continue;
      index.pairs_.push_back({o, d, z});
      index.names_.Add(fmt::format("Q[{}, {}]", scenario.stations[o].id, scenario.stations[d].id));
    }
  }
  return index;
}

int DemandIndex::Find(int origin_station, int destination_station) const {
  for (int i = 0; i < size(); ++i) {
    if (pairs_[i].origin_station == origin_station && pairs_[i].destination_station == destination_station)
      return i;
  }
  return -1;
}

double IntegrateSegments(const std::vector<network::RateSegment>& segments, double t0_s, double t1_s) {
  double bags = 0.0;
  for (const network::RateSegment& s : segments) {
    const double overlap = std::min(t1_s, s.end_s) - std::max(t0_s, s.start_s);
    if (overlap > 0.0) bags += overlap * s.bags_per_s;
  }
  return bags;
}

Eigen::VectorXd NominalDemandAtStep(const network::Scenario& scenario, const DemandIndex& index, int step) {
  const double dt = scenario.time.dt_s;
  const double t0 = step * dt;
  const double t1 = (step + 1) * dt;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(index.size());
  for (const network::OdDemand& od : scenario.demand.nominal) {
    const int i = index.Find(scenario.StationIndex(od.origin), scenario.StationIndex(od.destination));
    if (i >= 0) q[i] += IntegrateSegments(od.segments, t0, t1) / dt;
  }
  const auto& bags = scenario.demand.manifest;  // sorted by arrival
  const auto first = std::lower_bound(
      bags.begin(), bags.end(), t0, [](const network::ManifestBag& b, double t) { return b.arrival_s < t; });
  for (auto it = first; it != bags.end() && it->arrival_s < t1; ++it) {
    const network::ManifestBag& bag = *it;
    const int i = index.Find(scenario.StationIndex(bag.origin), scenario.StationIndex(bag.destination));
    if (i >= 0) q[i] += 1.0 / dt;
  }
  return q;
}

Forecast NominalForecast(const network::Scenario& scenario, const DemandIndex& index, int first_step,
                         int steps) {
  Forecast f;
  f.first_step = first_step;
  for (int j = 0; j < std::max(1, steps); ++j)
    f.demand.push_back(NominalDemandAtStep(scenario, index, first_step + j));
  return f;
}

Eigen::VectorXd InitialBags(const network::Scenario& scenario, const DemandIndex& index) {
  Eigen::VectorXd bags = Eigen::VectorXd::Zero(index.size());
  for (const network::InitialBags& b : scenario.demand.initial_bags) {
    const int i = index.Find(scenario.StationIndex(b.origin), scenario.StationIndex(b.destination));
    if (i >= 0) bags[i] += b.bags;
  }
  return bags;
}

}  // namespace bagflow::model
