#pragma once
/// \file
/// The `Plant` interface of the co-simulation engine (SPEC §2, §8): something that can be observed in a model
/// view's terms, advanced one model step with a control input and the realised demand, and faulted. The flow
/// plants wrap the thesis' models (model/); the SUMO plant (co_sim/sumo_plant.h) drives libsumo.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "network/network_graph.h"

namespace bagflow::co_sim {

/// What one plant step did.
struct PlantStep {
  double blocked_carts = 0.0;       ///< held back for lack of room (or by a fault)
  double unavailable_carts = 0.0;   ///< commanded beyond what was there
  double moved_carts = 0.0;         ///< carts that entered a link this step (gridlock detection)
  Eigen::VectorXd delivered_bags;   ///< per NetworkGraph destination, bags delivered during the step
  Eigen::VectorXd realised_inputs;  ///< the flows that moved, carts/s, in the model's input order
  double cart_m_loaded = 0.0;  ///< metres travelled by loaded carts entering tracks this step (flow plants:
                               ///< carts × track length at entry)
  double cart_m_empty = 0.0;
};

/// Per-step figures the engine records and turns into KPIs.
struct PlantSnapshot {
  std::vector<double> values;  ///< in the order of Plant::RecordColumns()
  double ebs_carts = 0.0;      ///< carts stored in all EBS
  double max_track_carts = 0.0;
  std::string max_track;  ///< where max_track_carts is
  int tracks_over_capacity = 0;
  double carts_total = 0.0;  ///< every cart the plant holds (equals the fleet)
  /// Carts that have somewhere to go (SPEC §8): on tracks or in transit, not parked in a stack, the EBS or
  /// the depot, and not waiting for a bag. Gridlock is when these exist and none moves.
  double carts_to_move = 0.0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual network::View view() const = 0;
  virtual std::string kind() const = 0;  ///< "flow" or "sumo"
  virtual model::Observation Observe() const = 0;
  /// Advances one model step (Δt).
  virtual PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) = 0;

  /// Faults (SPEC §8). Indices are the scenario's track / station indices.
  virtual void SetTrackCapacityFactor(int track, double factor) = 0;
  virtual void SetTrackClosed(int track, bool closed) = 0;
  virtual void SetStationOutage(int station, bool out) = 0;

  /// Column names of the plant's part of timeseries.csv (docs/outputs.md) and the current values.
  virtual std::vector<std::string> RecordColumns() const = 0;
  virtual PlantSnapshot Snapshot() const = 0;

  virtual double bags_arrived() const = 0;
  virtual double bags_delivered() const = 0;
};

}  // namespace bagflow::co_sim
