#pragma once
/// \file
/// Where the carts of a node-model state are: per link (queued at its end, in transit on it) and per station
/// (its stack or EBS queues plus the carts on its virtual links). Shared by the plant and the controllers so
/// that both count room the same way (docs/flow-models-node.md).

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "model/node_model.h"

namespace bagflow::model {

inline constexpr double kUnlimitedRoom = std::numeric_limits<double>::infinity();

class NodeOccupancy {
 public:
  /// `in_transit[j][pair]`: carts reaching the end of a LinkDest at the current step + j.
  NodeOccupancy(const NodeModel& model, const Eigen::VectorXd& state,
                const std::vector<Eigen::VectorXd>& in_transit);

  /// x_l = Σ_z x_{l,z}: carts queued at the end of a track (0 for virtual links).
  double Queue(int link) const { return queue_[link]; }
  /// Carts on a link in transit (all arrival steps).
  double InTransit(int link) const { return transit_[link]; }
  /// Carts on a link, queued and in transit.
  double Carts(int link) const { return queue_[link] + transit_[link]; }
  /// A stack's (or the EBS's) carts plus those on its in-link and out-link (which may return to it).
  double StationCarts(int station) const { return station_[station]; }
  /// Room for inflow into a link: a track's capacity × factor minus its carts; a station in-link's stack
  /// capacity minus the station's carts; out-links are unlimited. Never negative.
  double Room(int link, double capacity_factor = 1.0) const;

 private:
  const NodeModel& model_;
  std::vector<double> queue_, transit_, station_;
};

}  // namespace bagflow::model
