#pragma once
/// \file
/// What both SUMO plants share (SPEC §7, docs/sumo-plant.md): the scenario exported to SUMO, the fleet
/// driven in-process through libsumo (sumo_bridge/), single bags released from the realised demand and their
/// records, station handling on servers. libsumo is a process-wide singleton: at most one SUMO plant (one
/// SumoSession) exists at a time.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/demand.h"
#include "model/plant.h"
#include "sumo_bridge/export.h"
#include "sumo_bridge/fleet.h"
#include "sumo_bridge/gridlock.h"
#include "sumo_bridge/sumo_session.h"
#include "sumo_bridge/traversal.h"
#include "sumo_plant/bag_release.h"

namespace bagflow::sumo_plant {

struct SumoPlantOptions {
  std::string work_dir;          ///< where the SUMO files are exported (created when missing)
  int seed = 1;                  ///< SUMO's --seed
  double spawn_limit_s = 600.0;  ///< SUMO time allowed to fill the stacks before t = 0
  /// Export: station out-spurs have the right of way at their junctions (sumo_bridge::ExportOptions).
  bool station_exit_priority = true;
  /// The `sumo-reroute` baseline (docs/sumo-plant.md): SUMO's rerouting device routes every cart by current
  /// travel times (period `reroute_period_s`); the plant makes no routing decision (no next tracks, no EBS
  /// stops, no holds) and realises only the stations' dispatches.
  bool sumo_reroute = false;
  double reroute_period_s = 1.0;
  /// Link view: realise the plan's holds on links — where it sends less than a link has, carts leave only
  /// as planned and wait at the link's end (docs/sumo-plant.md). False: only stations and diverge shares.
  bool hold_on_links = true;
  /// Tests: the fleet checks every SUMO step that what it keeps without asking SUMO is SUMO's state
  /// (sumo_bridge::FleetOptions::verify_cached_state; SumoFleet::verify_mismatches()).
  bool verify_fleet_state = false;
};

/// One bag's life (bags.csv). Times are model times (s since t = 0); nullopt = did not happen.
struct BagRecord {
  int id = 0;
  int demand_pair = -1;  ///< DemandIndex position (origin, destination)
  double arrival_s = 0.0;
  std::string label;  ///< the manifest's bag id; "" for a bag from rates (bags.csv shows `id` then)
  std::string cart;   ///< the cart it was loaded onto; "" while waiting
  std::optional<double> load_s, ebs_in_s, ebs_out_s, delivery_s;
};

/// What both SUMO plants (node view: SumoNodePlant; link view: SumoLinkPlant, sumo_plant/sumo_link_plant.h)
/// share: the export, the session and the fleet (spawned before t = 0), single bags released from the
/// realised demand and their records, station handling on `servers` servers, the gridlock detector, the
/// traversal records (SPEC §7.5) and the faults' flags. libsumo is a process-wide singleton: at most one
/// SUMO plant exists at a time.
class SumoPlantBase : public model::Plant {
 public:
  ~SumoPlantBase() override;

  std::string kind() const override { return "sumo"; }
  /// One model step: bags released, the view's station decisions (Decide), then Δt / SUMO step SUMO steps
  /// of fleet, events and the view's per-SUMO-step logic (SubStep).
  model::PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) final;
  double bags_arrived() const override { return static_cast<double>(bags_.size()); }
  double bags_delivered() const override { return delivered_; }
  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  void SetStationOutage(int station, bool out) override;
  /// Teleports, collisions, refused commands, bag system times, the fleet check's violations, SUMO's step,
  /// the bags released per destination (whole bags) and where SUMO's carts halted at a gridlock.
  model::PlantReport Report() const override;
  /// bags.csv and traversals.csv (docs/outputs.md).
  void WriteOutputs(const std::string& dir) const override;

  /// Bag conservation: arrived = waiting + on carts (moving or handled) + stored (in an EBS) + delivered.
  int BagsWaiting() const;
  virtual int BagsOnCarts() const = 0;
  virtual int BagsStored() const = 0;
  /// Bags arrived per NetworkGraph destination (integers; for the KPIs).
  std::vector<int> BagsArrivedByDestination() const;

  const network::Scenario& scenario() const { return scenario_; }
  const network::NetworkGraph& graph() const { return graph_; }
  const model::DemandIndex& demand() const { return demand_; }
  const std::vector<BagRecord>& bags() const { return bags_; }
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
  /// Carts the Observation could not place; 0 in a healthy run.
  int unmapped_carts() const { return unmapped_; }

 protected:
  /// Exports the scenario, starts SUMO and spawns the fleet (before t = 0), releases the initial bags.
  /// Throws core::RuntimeError when SUMO fails or the fleet does not spawn within the limit.
  SumoPlantBase(const network::Scenario& scenario, const network::NetworkGraph& graph,
                const model::DemandIndex& demand, double dt_s, const SumoPlantOptions& options);

  double Now() const;  ///< model time: SUMO time − spawn time, rounded to 1e-6 s
  double dt_s() const { return dt_s_; }
  /// Single bags (BagRelease) join their pairs' queues.
  void AddBags(const std::vector<ReleasedBag>& released);
  /// The oldest waiting bag of a demand pair, taken off its queue and given to `cart`; -1 when none.
  int TakeBag(int pair, int cart);
  /// `servers` carts at a time per station and direction, first come first served; returns when the
  /// handling of a cart arriving now ends.
  double ReserveServer(int station, bool out);
  /// One SUMO step: the fleet, the traversal records, the gridlock detector; marks the carts that moved.
  sumo_bridge::StepEvents StepFleet(std::vector<bool>* moved);
  /// The graph link of the track cart `c` is on (or, between tracks, came from); -1 when parked or pending.
  int TrackLink(int c) const { return fleet_->cart(c).track; }
  /// The view's decisions at the start of a model step (dispatches, gates) and its work after each SUMO step.
  virtual void Decide(const Eigen::VectorXd& inputs, model::PlantStep* step) = 0;
  virtual void SubStep(model::PlantStep* step, std::vector<bool>* moved) = 0;
  /// Smooth weighted round robin over the inputs `open` with the plan's inputs `u_` as weights: each call
  /// adds u_i / Σu to every candidate's credit, picks the largest credit and takes 1 from it, so the realised
  /// shares follow the flows without drift. -1 when the plan has no flow over them.
  int RoundRobin(const std::vector<int>& open, std::vector<double>* credit) const;
  /// Fills the snapshot's carts_total and carts_to_move from the fleet.
  void FleetTotals(model::PlantSnapshot* snap) const;
  /// Counts a track entry and the cart-metres travelled (`loaded` carts apart).
  void CountEntry(const sumo_bridge::TrackEvent& e, bool loaded, model::PlantStep* step);
  void Deliver(int bag, int destination, model::PlantStep* step);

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
  double t0_s_ = 0.0;          ///< SUMO time at model t = 0 (after spawning)
  double spawn_wall_s_ = 0.0;  ///< SUMO's step wall time spent spawning the fleet
  double step_wall_s_ = 0.0;   ///< wall time in Step()
  int step_ = 0;
  int substeps_ = 1;
  Eigen::VectorXd u_;          ///< the inputs of the current step
  bool sumo_reroute_ = false;  ///< SumoPlantOptions::sumo_reroute

  std::vector<BagRecord> bags_;
  std::vector<std::vector<int>> waiting_;  ///< per demand pair: bag indices, oldest first
  BagRelease release_;                     ///< rates and manifest → single bags
  std::vector<std::vector<double>> server_free_in_, server_free_out_;  ///< per station, per server
  std::vector<bool> closed_;                                           ///< per link
  std::vector<bool> outage_;                                           ///< per station
  std::vector<double> capacity_factor_;                                ///< per link
  std::vector<double> edge_length_;                                    ///< per link (0: not exported)
  std::vector<int> track_entries_;                                     ///< per scenario track
  double delivered_ = 0.0;
  int command_refusals_ = 0;
  mutable int unmapped_ = 0;
};

/// bags.csv: one row per bag (docs/sumo-plant.md). Throws core::RuntimeError when it cannot be written.
void WriteBagsCsv(const SumoPlantBase& plant, const std::string& path);
/// The same text.
std::string BagsCsv(const SumoPlantBase& plant);

}  // namespace bagflow::sumo_plant
