#pragma once
/// \file
/// The node model stepped as a plant (docs/design.md, "Plants enforce capacity"): flows are realised as
/// commanded where the carts are there and the room downstream allows; capacities are enforced physically, as
/// SUMO does. A track accepts inflow only while its carts (queued and in transit) stay within capacity; a
/// stack (or the EBS) only while its carts, those on its in-link and those on its out-link (which may come
/// back) stay within capacity. What cannot move waits upstream: at a track's end it stays in the queue; at
/// the end of a station's virtual out-link it returns to the stack it came from (a loaded cart back to the
/// stack with its bag back in the bag queue). Carts and bags are conserved exactly.

#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/node_limits.h"
#include "model/node_model.h"
#include "model/plant.h"

namespace bagflow::model {

class NodePlant : public Plant {
 public:
  /// Starts from the scenario's initial carts and waiting bags. `model` must outlive the plant.
  explicit NodePlant(const NodeModel& model);

  network::View view() const override { return network::View::kNode; }
  std::string kind() const override { return "flow"; }
  int step() const { return step_; }
  const Eigen::VectorXd& state() const { return x_; }
  /// in_transit()[j][pair]: carts reaching the end of a LinkDest at step() + j.
  const std::vector<Eigen::VectorXd>& in_transit() const { return transit_; }
  Observation Observe() const override;

  /// Advances one step with inputs `u` (carts/s, model input order) and realised demand Q(k) (bags/s per
  /// demand pair, nominal plus disturbance). Preconditions (internal errors otherwise): sizes match, entries
  /// finite. Cart-metres are counted at entry into a track: carts × its length.
  PlantStep Step(const Eigen::VectorXd& u, const Eigen::VectorXd& demand_bags_per_s) override;

  /// Multiplies a track's capacity (fault "capacity_drop"; scenario track index). Factor ≥ 0.
  void SetTrackCapacityFactor(int track, double factor) override;
  /// Fault "track_closure": no inflow and no outflow (the carts on it wait).
  void SetTrackClosed(int track, bool closed) override;
  /// Fault "station_outage": the station neither dispatches nor accepts carts.
  void SetStationOutage(int station, bool out) override;

  /// timeseries.csv: bag[loading station], stack[station], ebs[storage], track[id].
  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;

  /// Carts in stacks, the EBS, track queues and in transit: equals the fleet at every step.
  double CartsTotal() const;
  /// Bags that have arrived (waiting at t = 0 plus demand so far).
  double bags_arrived() const override { return bags_arrived_; }
  double bags_delivered() const override { return bags_delivered_; }
  /// Bags waiting at loading stations plus bags on loaded carts: bags_arrived − bags_delivered.
  double BagsInSystem() const;
  /// Carts on a track, queued and in transit.
  double TrackCarts(int link) const;
  /// Carts queued at a track's end, x_l = Σ_z x_{l,z}.
  double TrackQueue(int link) const;

 private:
  void ReceiveAtStations(const Eigen::VectorXd& arrivals, PlantStep* report);
  Eigen::VectorXd Requests(const Eigen::VectorXd& u, const Eigen::VectorXd& arrivals,
                           const Eigen::VectorXd& demand_bags_per_s, PlantStep* report) const;
  void Admit(const std::vector<double>& room, Eigen::VectorXd* amounts, PlantStep* report) const;
  void CountMovedCarts(PlantStep* report) const;
  int LinkOfTrack(int track) const;
  void Apply(const Eigen::VectorXd& admitted, const Eigen::VectorXd& arrivals, const std::vector<int>& delays,
             const Eigen::VectorXd& demand_bags_per_s);
  int DemandPairOf(int station, int destination) const;

  const NodeModel& model_;
  NodeLimits limits_;  ///< NodeLimitsOf(model_): fixed for the run, so built once
  int step_ = 0;
  Eigen::VectorXd x_;
  std::vector<Eigen::VectorXd> transit_;
  std::vector<double> capacity_factor_;  ///< per link
  std::vector<bool> closed_;             ///< per link
  std::vector<bool> outage_;             ///< per station
  double bags_arrived_ = 0.0;
  double bags_delivered_ = 0.0;
};

}  // namespace bagflow::model
