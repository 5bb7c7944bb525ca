#pragma once
/// \file
/// Bag demand in model terms: the demand pairs (loading station o, unloading station d) with d reachable from
/// o, and the nominal demand Q_{o,d}(k) per step in bags/s, averaged over [kΔt, (k+1)Δt) so that totals are
/// exact for any piecewise-constant profile. Manifest bags are known in advance and count as nominal demand;
/// bags waiting at t = 0 are initial state, not demand.

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/index_map.h"
#include "network/network_graph.h"
#include "network/scenario.h"

namespace bagflow::model {

struct DemandPair {
  int origin_station = -1;       ///< index into Scenario::stations (a loading station)
  int destination_station = -1;  ///< index into Scenario::stations (an unloading station)
  int destination = -1;          ///< index into NetworkGraph::destinations()
};

class DemandIndex {
 public:
  /// All (o, d) with d reachable from o, origin-major in station order; names "Q[L1, U1]".
  static DemandIndex Build(const network::Scenario& scenario, const network::NetworkGraph& graph);
  const std::vector<DemandPair>& pairs() const { return pairs_; }
  const IndexMap& names() const { return names_; }
  int size() const { return static_cast<int>(pairs_.size()); }
  /// The position of (origin station, destination station), or -1.
  int Find(int origin_station, int destination_station) const;

 private:
  std::vector<DemandPair> pairs_;
  IndexMap names_;
};

/// Q(k) in bags/s per demand pair: the nominal rates (and manifest bags) averaged over step k.
Eigen::VectorXd NominalDemandAtStep(const network::Scenario& scenario, const DemandIndex& index, int step);

/// The nominal forecast a controller sees (docs/design.md, "Controllers: common rules"): Q(k) … Q(k + steps −
/// 1), at least one step.
Forecast NominalForecast(const network::Scenario& scenario, const DemandIndex& index, int first_step,
                         int steps);

/// Bags waiting at t = 0 per demand pair.
Eigen::VectorXd InitialBags(const network::Scenario& scenario, const DemandIndex& index);

/// ∫ rate over [t0, t1) of one piecewise-constant profile, in bags.
double IntegrateSegments(const std::vector<network::RateSegment>& segments, double t0_s, double t1_s);

}  // namespace bagflow::model
