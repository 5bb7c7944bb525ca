#pragma once
/// \file
/// The `Plant` interface (docs/architecture.md, docs/engine.md): something that can be observed in a model
/// view's terms, advanced one model step with a control input and the realised demand, and faulted. It sits
/// next to `Controller`: the engine (co_sim/) couples any plant with any controller. The flow plants of this
/// folder step the thesis' models (NodePlant, LinkPlant, VerticalPlant); the SUMO plants (sumo_plant/) drive
/// libsumo. A plant also reports what only it can measure (PlantReport) and writes its own files.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "network/scenario.h"

namespace bagflow::model {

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

/// Counts what a flow plant's realised inputs moved in a step of `dt_s` (carts/s × Δt): every input i that
/// moved carts adds them to step->moved_carts, and carts × `entry_m(i)` (the length of the track they enter;
/// 0 for a virtual link) to cart_m_loaded or cart_m_empty as `loaded(i)` says. step->realised_inputs is set.
void CountMovedCarts(double dt_s, const std::function<double(int)>& entry_m,
                     const std::function<bool(int)>& loaded, PlantStep* step);

/// Per-step figures the engine records and turns into KPIs.
struct PlantSnapshot {
  std::vector<double> values;  ///< in the order of Plant::RecordColumns()
  double ebs_carts = 0.0;      ///< carts stored in all EBS
  double max_track_carts = 0.0;
  std::string max_track;  ///< where max_track_carts is
  int tracks_over_capacity = 0;
  double carts_total = 0.0;  ///< every cart the plant holds (equals the fleet)
  /// Carts that have somewhere to go (docs/engine.md, "Gridlock"): on tracks or in transit, not parked in a
  /// stack, the EBS or the depot, and not waiting for a bag. Gridlock is when these exist and none moves.
  double carts_to_move = 0.0;
};

/// What a plant measures beyond the engine's accounts, for summary.json (docs/outputs.md). The flow plants
/// report nothing: every field keeps its default and the keys stay null.
struct PlantReport {
  std::optional<int> teleports;              ///< SUMO's teleports, summed over the run
  std::optional<int> collisions;             ///< SUMO's colliding vehicles, summed
  std::optional<int> route_changes_refused;  ///< commands the microscopic plant refused
  int fleet_violations = 0;                  ///< steps where the plant's own fleet check failed
  /// Per delivered bag, its system time (delivery − arrival), s; nullopt: the plant has no single bags.
  std::optional<std::vector<double>> bag_system_times_s;
  std::optional<double> sumo_step_s;  ///< the microscopic plant's step, s
  /// Bags arrived per NetworkGraph destination as the plant counts them (whole bags on SUMO); empty: the
  /// engine's count of the demand (real numbers) stands.
  std::vector<double> bags_arrived_by_destination;
  /// Appended to gridlock_where when the run stopped in gridlock ("" = nothing to add).
  std::string gridlock_detail;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual network::View view() const = 0;
  virtual std::string kind() const = 0;  ///< "flow" or "sumo"
  virtual Observation Observe() const = 0;
  /// Advances one model step (Δt) with `inputs` (carts/s, the model's input order) and the realised demand
  /// (bags/s per demand pair, nominal plus disturbance).
  virtual PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) = 0;

  /// Faults (docs/engine.md, "Faults"). Indices are the scenario's track / station indices.
  virtual void SetTrackCapacityFactor(int track, double factor) = 0;
  virtual void SetTrackClosed(int track, bool closed) = 0;
  virtual void SetStationOutage(int station, bool out) = 0;

  /// Column names of the plant's part of timeseries.csv (docs/outputs.md) and the current values.
  virtual std::vector<std::string> RecordColumns() const = 0;
  virtual PlantSnapshot Snapshot() const = 0;

  virtual double bags_arrived() const = 0;
  virtual double bags_delivered() const = 0;

  /// What the plant measured beyond the engine's accounts (default: nothing).
  virtual PlantReport Report() const { return {}; }
  /// Writes the plant's own files into the run directory `dir` (default: none; the SUMO plants write
  /// bags.csv and traversals.csv). Throws core::RuntimeError when a file cannot be written.
  virtual void WriteOutputs(const std::string& dir) const { (void)dir; }
};

}  // namespace bagflow::model
