#pragma once
/// \file
/// The SUMO plant of the node view (SPEC §7, docs/sumo-plant.md): the scenario exported to SUMO, the fleet
/// driven in-process through libsumo (sumo_bridge/), and the station logic of SPEC §7.2 on top — single bags
/// released from the realised demand, bag queues, loading with load time and servers, EBS storage, unloading,
/// per-bag records. Observe() maps the fleet into the node model's Observation (SPEC §7.3) and Step()
/// realises the first step of a plan as integer decisions with deficit counters (SPEC §7.4).
///
/// libsumo is a process-wide singleton: at most one SumoNodePlant (one SumoSession) exists at a time.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "co_sim/plant.h"
#include "co_sim/run_result.h"
#include "model/node_model.h"
#include "sumo_bridge/export.h"
#include "sumo_bridge/fleet.h"
#include "sumo_bridge/gridlock.h"
#include "sumo_bridge/sumo_session.h"

namespace bagflow::co_sim {

struct SumoPlantOptions {
  std::string work_dir;          ///< where the SUMO files are exported (created when missing)
  int seed = 1;                  ///< SUMO's --seed
  double spawn_limit_s = 600.0;  ///< SUMO time allowed to fill the stacks before t = 0
  /// Export: station out-spurs have the right of way at their junctions (sumo_bridge::ExportOptions).
  bool station_exit_priority = true;
};

/// One bag's life (bags.csv). Times are model times (s since t = 0); nullopt = did not happen.
struct BagRecord {
  int id = 0;
  int demand_pair = -1;  ///< DemandIndex position (origin, destination)
  double arrival_s = 0.0;
  std::string cart;  ///< the cart it was loaded onto; "" while waiting
  std::optional<double> load_s, ebs_in_s, ebs_out_s, delivery_s;
};

class SumoNodePlant : public Plant {
 public:
  /// Exports the scenario, starts SUMO and spawns the fleet (before t = 0). `model` must outlive the plant.
  /// Throws core::RuntimeError when SUMO fails or the fleet does not spawn within the limit.
  SumoNodePlant(const model::NodeModel& model, const SumoPlantOptions& options);
  ~SumoNodePlant() override;

  network::View view() const override { return network::View::kNode; }
  std::string kind() const override { return "sumo"; }
  model::Observation Observe() const override;
  PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) override;

  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  void SetStationOutage(int station, bool out) override;

  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;

  double bags_arrived() const override { return static_cast<double>(bags_.size()); }
  double bags_delivered() const override { return delivered_; }

  /// Bag conservation: arrived = waiting + on carts (moving or handled) + stored (in the EBS) + delivered.
  int BagsWaiting() const;
  int BagsOnCarts() const;
  int BagsStored() const;
  /// Bags arrived per NetworkGraph destination (integers; for the KPIs).
  std::vector<int> BagsArrivedByDestination() const;

  const std::vector<BagRecord>& bags() const { return bags_; }
  const sumo_bridge::SumoFleet& fleet() const { return *fleet_; }
  int command_refusals() const { return command_refusals_; }  ///< dispatch / resume / park refused by SUMO
  /// Carts that entered `track` (scenario index) since t = 0.
  int TrackEntries(int track) const { return track_entries_[track]; }
  const sumo_bridge::GridlockReport& last_gridlock() const { return gridlock_; }
  double sumo_step_s() const { return session_.step_length_s(); }
  /// A station's carts as the Observation counts them (stack or EBS + carts on its in- and out-spur).
  int StationCarts(int station) const;
  /// Carts on a link the model has no pair for (not in the Observation); 0 in a healthy run.
  int unmapped_carts() const { return unmapped_; }
  const model::NodeModel& model() const { return model_; }

 private:
  enum class Phase { kStack, kOutHandling, kDeparting, kMoving, kInHandling, kEbs };
  struct Cart {
    Phase phase = Phase::kStack;
    int station = -1;          ///< stack / handling / EBS: the station
    int dest = -1;             ///< NetworkGraph destination while dispatched or stored; -1 in a stack
    int bag = -1;              ///< index into bags_, or -1
    double ready_s = 0.0;      ///< handling: when it ends (model time)
    int decided_link = -1;     ///< the link whose successor was last chosen
    bool to_ebs = false;       ///< moving: heading for the EBS parking area (Park issued)
    bool from_ebs = false;     ///< out-handling: leaves the EBS (Resume) rather than a stack (Dispatch)
    int next_link = -1;        ///< the successor chosen for decided_link
    bool next_applied = true;  ///< SetNextTrack for next_link done (else retried every SUMO step)
    bool held = false;         ///< holding at the end of decided_link: every successor closed or full
  };

  double Now() const;
  void ReleaseBags(const Eigen::VectorXd& demand_bags_per_s);
  void DispatchDecisions(const Eigen::VectorXd& inputs, PlantStep* step);
  int RealiseDispatch(int input, int count);
  void StartHandling(int cart, int station, bool out);
  void FinishHandling(PlantStep* step);
  bool Depart(int cart, PlantStep* step);
  int DepartingFrom(int station) const;
  int Servers(int station) const;
  void SubStep(PlantStep* step, std::vector<bool>* moved);
  void HandleEvents(const sumo_bridge::StepEvents& events, PlantStep* step);
  void RouteDecisions(PlantStep* step);
  /// `*full`: a station's in-spur was left out for lack of room while flow was commanded into it (or it was
  /// the only way).
  int ChooseSuccessor(int pair, int link, PlantStep* step, bool* full);
  void RefreshStationLoad();
  bool Admits(int station) const;
  void MapMovingCart(int index, model::Observation* o) const;

  const model::NodeModel& model_;
  const network::Scenario& scenario_;
  const network::NetworkGraph& graph_;
  sumo_bridge::ExportResult exported_;
  sumo_bridge::SumoSession session_;
  std::unique_ptr<sumo_bridge::SumoFleet> fleet_;
  sumo_bridge::GridlockDetector detector_;
  sumo_bridge::GridlockReport gridlock_;
  double t0_s_ = 0.0;  ///< SUMO time at model t = 0 (after spawning)
  int step_ = 0;
  int substeps_ = 1;

  std::vector<Cart> carts_;
  std::vector<BagRecord> bags_;
  std::vector<std::vector<int>> waiting_;  ///< per demand pair: bag indices, oldest first
  std::vector<double> demand_integral_;    ///< per demand pair: bags released in exact arithmetic
  std::vector<int> released_;              ///< per demand pair
  std::vector<double> dispatch_credit_;    ///< per input (dispatches): the deficit counter, carts
  std::vector<bool> exported_route_;       ///< per input: a route SUMO has (dispatches: true)
  std::vector<double> route_credit_;       ///< per input (routes): the smooth round-robin credit
  Eigen::VectorXd u_;                      ///< the inputs of the current step
  std::vector<std::vector<double>> server_free_in_, server_free_out_;  ///< per station, per server
  std::vector<bool> closed_;                                           ///< per link
  std::vector<bool> outage_;                                           ///< per station
  std::vector<double> capacity_factor_;
  std::vector<double> edge_length_;  ///< per link (spurs from the export)
  std::vector<int> track_entries_;   ///< per scenario track
  double delivered_ = 0.0;
  int command_refusals_ = 0;
  mutable int unmapped_ = 0;
  std::vector<int> in_link_, out_link_;      ///< per station: its virtual links (-1 when none)
  std::vector<std::vector<int>> ebs_state_;  ///< [station][destination]: the EBS queue state, or -1
  /// Per station: its carts in the Observation + carts committed to its in-spur not yet on it (admission).
  std::vector<int> station_load_;
};

/// Fills the SUMO-only KPIs of `result` (teleports, collisions, refused route changes, bag system time,
/// fleet violations seen by the fleet check) and makes the bag counts the plant's integers.
void ApplySumoKpis(const SumoNodePlant& plant, RunResult* result);

/// bags.csv: one row per bag (docs/sumo-plant.md). Throws core::RuntimeError when it cannot be written.
void WriteBagsCsv(const SumoNodePlant& plant, const std::string& path);
/// The same text.
std::string BagsCsv(const SumoNodePlant& plant);

}  // namespace bagflow::co_sim
