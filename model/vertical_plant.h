#pragma once
/// \file
/// The vertical-queue model (model/vertical_model.h) stepped as a flow plant. Carts appear at the origin
/// with their bags and leave at the destination (§3.2, A2), so there is no fleet to conserve.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/plant.h"
#include "model/vertical_model.h"

namespace bagflow::model {

/// How the vertical plant enforces capacities (docs/design.md, "Plants enforce capacity"). Chapter 3's nodes
/// and tracks have none (A4), so everything is unlimited by default.
struct VerticalPlantOptions {
  /// Capacity [carts] of a node's vertical queues (all destinations together, carts in transit to the node
  /// included), by node id. Nodes not listed are unlimited; destination nodes always are.
  std::map<std::string, double> node_capacity_carts;
  /// Also keep the carts in transit on each track within the track's capacity_carts.
  bool limit_track_occupancy = false;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// What one plant step did.
struct VerticalStepResult {
  Eigen::VectorXd applied;          ///< inputs actually applied, carts/s (n_u)
  Eigen::VectorXd admitted_demand;  ///< bags/s that entered the origin queues, per demand pair
  double clipped_carts = 0.0;  ///< commanded flow not there to send (outflow clipped to the queue), carts
  double blocked_carts = 0.0;  ///< flow held back by a full node or track downstream, carts
  double blocked_bags = 0.0;   ///< bags left waiting before a full origin after this step
  Eigen::VectorXd delivered_carts;  ///< per destination, during this step
};

/// Where the bags are; arrived = waiting + queued + in_transit + delivered.
struct VerticalBalance {
  double arrived_bags = 0.0;  ///< initial bags + all demand so far
  double waiting_bags = 0.0;  ///< before a full origin (0 without origin capacities)
  double queued_carts = 0.0;  ///< Σ x_{v,d}
  double in_transit_carts = 0.0;
  double delivered_carts = 0.0;
};

/// The vertical model as a flow plant: applies commanded flows clipped to the carts there and to the room
/// downstream, and otherwise evolves exactly by (3.4a).
class VerticalPlant : public Plant {
 public:
  /// Throws core::InputError when the options are invalid or name an unknown node.
  explicit VerticalPlant(const VerticalModel& model, VerticalPlantOptions options = {});

  network::View view() const override { return network::View::kVertical; }
  std::string kind() const override { return "flow"; }
  /// Back to x(0) (initial bags; those beyond an origin's capacity wait before it), step 0.
  void Reset();
  /// One step: `demand` in bags/s per demand pair, `commanded` in carts/s per input (negatives count as 0),
  /// with the step's details.
  VerticalStepResult Advance(const Eigen::VectorXd& demand, const Eigen::VectorXd& commanded);
  /// Advance as the engine sees it: every applied flow moves its carts along its whole track (carts × length,
  /// all loaded: carts carry their bags from origin to destination, A2).
  PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) override;

  /// The vertical view has no track capacities and no stations to fault (thesis §3.2): faults are refused
  /// (core::InputError).
  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  void SetStationOutage(int station, bool out) override;

  /// timeseries.csv: queue[node, destination] per vertical queue.
  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;
  double bags_arrived() const override { return arrived_; }
  double bags_delivered() const override { return delivered_; }

  int step() const { return step_; }
  /// The full state [queues; delay states] of the model.
  const Eigen::VectorXd& state() const { return x_; }
  Eigen::VectorXd Queues() const { return x_.head(model_.num_queues()); }
  /// Bags waiting before each origin, per demand pair.
  const Eigen::VectorXd& waiting_bags() const { return waiting_; }
  VerticalBalance Balance() const;
  /// The controller's view: queues and carts in transit (Observation::in_transit).
  Observation Observe() const override;

 private:
  void ComputeOccupancy();
  Eigen::VectorXd AdmitDemand(const Eigen::VectorXd& demand);
  Eigen::VectorXd SupplyFactors(const Eigen::VectorXd& admitted, const Eigen::VectorXd& commanded) const;
  Eigen::VectorXd RoomFactors(const Eigen::VectorXd& admitted, const Eigen::VectorXd& sendable) const;

  const VerticalModel& model_;
  VerticalPlantOptions options_;
  std::vector<double> node_capacity_;   ///< per node; +inf when unlimited
  std::vector<double> node_occupancy_;  ///< per node at the start of the step: queued + in transit to it
  std::vector<double> track_transit_;  ///< per track at the start of the step, excluding this step's arrivals
  Eigen::VectorXd x_;
  Eigen::VectorXd waiting_;
  int step_ = 0;
  double arrived_ = 0.0;
  double delivered_ = 0.0;
};

}  // namespace bagflow::model
