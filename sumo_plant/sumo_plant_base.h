#pragma once
/// \file
/// What both SUMO plants share (docs/sumo-plant.md): the scenario exported to SUMO, the fleet
/// driven in-process through libsumo (sumo_bridge/), single bags released from the realised demand and their
/// records, station handling on servers. libsumo is a process-wide singleton: at most one SUMO plant (one
/// SumoSession) exists at a time.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/demand.h"
#include "model/plant.h"
#include "sumo_bridge/export.h"
#include "sumo_bridge/fleet.h"
#include "sumo_bridge/gridlock.h"
#include "sumo_bridge/sumo_session.h"
#include "sumo_bridge/traversal.h"
#include "sumo_plant/bag_ledger.h"
#include "sumo_plant/bag_release.h"
#include "sumo_plant/handling_servers.h"
#include "sumo_plant/input_realisation.h"
#include "sumo_plant/sumo_plant_options.h"

namespace bagflow::sumo_plant {

/// What both SUMO plants (node view: SumoNodePlant, sumo_plant/sumo_node_plant.h; link view: SumoLinkPlant,
/// sumo_plant/sumo_link_plant.h) share: the export, the session and the fleet (spawned before t = 0), single
/// bags and their records, station handling on `servers` servers, the gridlock detector, the traversal
/// records (docs/travel-time.md) and the faults' flags.
///
/// Its data is private; a view's plant reaches it through the small protected methods below. So the step
/// counter moves only in Step, a bag changes only through the ledger (waiting, on a cart, stored or
/// delivered, never two of them), refusals are only counted up, and the faults change only through the
/// Plant interface.
class SumoPlantBase : public model::Plant {
 public:
  ~SumoPlantBase() override;

  std::string kind() const override { return "sumo"; }
  /// One model step: bags released, the view's station decisions (Decide), then Δt / SUMO step SUMO steps
  /// of fleet, events and the view's per-SUMO-step logic (SubStep).
  model::PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) final;
  double bags_arrived() const override { return static_cast<double>(ledger_.records().size()); }
  double bags_delivered() const override { return ledger_.delivered(); }
  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  void SetStationOutage(int station, bool out) override;
  /// Teleports, collisions, refused commands, bag system times, the fleet check's violations, SUMO's step,
  /// the bags released per destination (whole bags) and where SUMO's carts halted at a gridlock.
  model::PlantReport Report() const override;
  /// bags.csv and traversals.csv (docs/outputs.md).
  void WriteOutputs(const std::string& dir) const override;

  /// Bag conservation: arrived = waiting + on carts (moving or handled) + stored (in an EBS) + delivered.
  int BagsWaiting() const { return ledger_.Waiting(); }
  virtual int BagsOnCarts() const = 0;
  virtual int BagsStored() const = 0;
  /// Bags arrived per NetworkGraph destination (integers; for the KPIs).
  std::vector<int> BagsArrivedByDestination() const;
  /// Carts the last Observation could not place; 0 in a healthy run.
  virtual int unmapped_carts() const = 0;

  const network::Scenario& scenario() const { return scenario_; }
  const network::NetworkGraph& graph() const { return graph_; }
  const model::DemandIndex& demand() const { return demand_; }
  const SumoPlantOptions& options() const { return options_; }
  const std::vector<BagRecord>& bags() const { return ledger_.records(); }
  const sumo_bridge::SumoFleet& fleet() const { return *fleet_; }
  const sumo_bridge::ExportResult& exported() const { return exported_; }
  int command_refusals() const { return command_refusals_; }  ///< dispatch / resume / park refused by SUMO
  /// Carts that entered `track` (scenario index) since t = 0.
  int TrackEntries(int track) const { return track_entries_[track]; }
  const sumo_bridge::GridlockReport& last_gridlock() const { return gridlock_; }
  double sumo_step_s() const { return session_.step_length_s(); }
  /// Wall time inside SUMO's simulation steps, and inside Step() as a whole (SUMO + bridge + station logic),
  /// since t = 0, in seconds: the bridge benchmark's figures (never in reproducible outputs).
  double sumo_wall_s() const { return session_.step_wall_s() - spawn_wall_s_; }
  double step_wall_s() const { return step_wall_s_; }
  const std::vector<sumo_bridge::Traversal>& traversals() const { return traversals_.traversals(); }

 protected:
  /// Validates `options` (core::InputError naming the option, its value and the rule), exports the
  /// scenario, starts SUMO and spawns the fleet (before t = 0), releases the initial bags. `num_inputs` is
  /// the model's. Throws core::RuntimeError when SUMO fails or the fleet does not spawn within the limit.
  SumoPlantBase(const network::Scenario& scenario, const network::NetworkGraph& graph,
                const model::DemandIndex& demand, double dt_s, int num_inputs,
                const SumoPlantOptions& options);

  // Time.
  double Now() const;  ///< model time: SUMO time − spawn time, rounded to 1e-6 s
  double dt_s() const { return dt_s_; }
  int step_index() const { return step_; }  ///< the model step being realised (in Observe: the next one)
  const Eigen::VectorXd& plan_inputs() const { return u_; }  ///< the inputs of the current step

  // The fleet.
  sumo_bridge::SumoFleet& mutable_fleet() { return *fleet_; }  ///< for commands
  /// One SUMO step: the fleet, the traversal records, the gridlock detector; marks the carts that moved.
  sumo_bridge::StepEvents StepFleet(std::vector<bool>* moved);
  /// SUMO has the connection from link `from` to link `to` (the export's; the graph may allow more).
  bool Connected(int from, int to) const;
  double EdgeLengthM(int link) const { return edge_length_[link]; }  ///< 0: not exported
  /// Counts a command libsumo refused (route_changes_refused).
  void CountRefusal(const sumo_bridge::CommandResult& result);
  /// Counts a track entry and the cart-metres travelled (`loaded` carts apart).
  void CountEntry(const sumo_bridge::TrackEvent& e, bool loaded, model::PlantStep* step);
  /// Fills the snapshot's carts_total and carts_to_move from the fleet.
  void FleetTotals(model::PlantSnapshot* snap) const;

  // Bags and stations.
  const BagLedger& ledger() const { return ledger_; }
  BagLedger& ledger() { return ledger_; }
  /// The oldest waiting bag of a demand pair, taken off its queue and given to `cart`; -1 when none.
  int TakeBag(int pair, int cart);
  void Deliver(int bag, int destination, model::PlantStep* step);
  /// `servers` carts at a time per station and direction, first come first served; returns when the
  /// handling of a cart arriving now ends.
  double ReserveServer(int station, bool out) { return servers_.Reserve(station, out, Now()); }
  /// The station's servers; also how many of its carts may be leaving at once (docs/sumo-plant.md).
  int Servers(int station) const { return servers_.count(station); }

  // Faults (SetTrackClosed, SetTrackCapacityFactor, SetStationOutage).
  bool closed(int link) const { return link_faults_[link].closed; }
  double capacity_factor(int link) const { return link_faults_[link].capacity_factor; }
  bool AnyCapacityDrop() const;
  bool station_out(int station) const { return station_out_[station]; }

  /// Smooth weighted round robin over the inputs `open` with the plan's inputs as weights: each call adds
  /// u_i / Σu to every candidate's share credit, picks the largest credit and takes 1 from it, so the
  /// realised shares follow the flows without drift. -1 when the plan has no flow over them.
  int RoundRobin(const std::vector<int>& open, std::vector<InputRealisation>* inputs) const;

  /// The view's decisions at the start of a model step (dispatches, gates) and its work after each SUMO step.
  virtual void Decide(const Eigen::VectorXd& inputs, model::PlantStep* step) = 0;
  virtual void SubStep(model::PlantStep* step, std::vector<bool>* moved) = 0;

 private:
  struct LinkFault {
    bool closed = false;
    double capacity_factor = 1.0;
  };

  SumoPlantOptions options_;  ///< validated; first, as the export depends on it
  const network::Scenario& scenario_;
  const network::NetworkGraph& graph_;
  const model::DemandIndex& demand_;
  double dt_s_;
  sumo_bridge::ExportResult exported_;
  sumo_bridge::SumoSession session_;
  std::unique_ptr<sumo_bridge::SumoFleet> fleet_;
  sumo_bridge::GridlockDetector detector_;
  sumo_bridge::GridlockReport gridlock_;
  sumo_bridge::TraversalRecorder traversals_;
  BagLedger ledger_;
  BagRelease release_;  ///< rates and manifest → single bags
  HandlingServers servers_;
  std::vector<LinkFault> link_faults_;  ///< per link
  std::vector<bool> station_out_;       ///< per station: in outage
  std::vector<double> edge_length_;     ///< per link (0: not exported)
  std::vector<int> track_entries_;      ///< per scenario track
  double t0_s_ = 0.0;                   ///< SUMO time at model t = 0 (after spawning)
  double spawn_wall_s_ = 0.0;           ///< SUMO's step wall time spent spawning the fleet
  double step_wall_s_ = 0.0;            ///< wall time in Step()
  int step_ = 0;
  int substeps_ = 1;
  Eigen::VectorXd u_;  ///< the inputs of the current step
  int command_refusals_ = 0;
};

/// The version of SUMO the SUMO plants run on (libsumo's own, e.g. "1.15.0"), for a run's provenance
/// (docs/outputs.md).
std::string SumoVersion();

}  // namespace bagflow::sumo_plant
