#pragma once
/// \file
/// The SUMO plant of the node view (docs/sumo-plant.md): the station logic ("Station logic") on top of
/// SumoPlantBase — bag queues, loading with load time and servers, EBS storage, unloading, per-bag records.
/// Observe() maps the fleet into the node model's Observation ("Carts", sumo_node_plant_observe.cc) and
/// Step() realises the first step of a plan as integer decisions with deficit counters ("Actuation").
///
/// libsumo is a process-wide singleton: at most one SumoNodePlant (one SumoSession) exists at a time.

#include <string>
#include <vector>

#include "model/node_model.h"
#include "sumo_plant/sumo_plant_base.h"

namespace bagflow::sumo_plant {

class SumoNodePlant : public SumoPlantBase {
 public:
  /// Exports the scenario, starts SUMO and spawns the fleet (before t = 0). `model` must outlive the plant.
  /// Throws core::InputError for invalid options, core::RuntimeError when SUMO fails or the fleet does not
  /// spawn within the limit.
  SumoNodePlant(const model::NodeModel& model, const SumoPlantOptions& options);

  network::View view() const override { return network::View::kNode; }
  model::Observation Observe() const override;
  std::vector<std::string> RecordColumns() const override;
  model::PlantSnapshot Snapshot() const override;

  int BagsOnCarts() const override;
  int BagsStored() const override;
  int unmapped_carts() const override { return unmapped_; }

  /// A station's carts as the Observation counts them (stack or EBS + carts on its in- and out-spur).
  int StationCarts(int station) const;
  const model::NodeModel& model() const { return model_; }

 private:
  enum class Phase { kStack, kOutHandling, kDeparting, kMoving, kInHandling, kEbs };
  /// One cart, keyed by its fleet index (its place on the network is the fleet's CartState).
  struct Cart {
    Phase phase = Phase::kStack;
    int station = -1;          ///< stack / handling / EBS: the station
    int dest = -1;             ///< NetworkGraph destination while dispatched or stored; -1 in a stack
    int bag = -1;              ///< index into the ledger, or -1
    double ready_s = 0.0;      ///< handling: when it ends (model time)
    int decided_link = -1;     ///< the link whose successor was last chosen
    bool to_ebs = false;       ///< moving: heading for the EBS parking area (Park issued)
    bool from_ebs = false;     ///< out-handling: leaves the EBS (Resume) rather than a stack (Dispatch)
    int next_link = -1;        ///< the successor chosen for decided_link
    bool next_applied = true;  ///< SetNextTrack for next_link done (else retried every SUMO step)
    bool held = false;         ///< holding at the end of decided_link: every successor closed or full
    bool diverted = false;     ///< next_link was chosen with its station's in-spur left out for lack of room
    int prev_link = -1;        ///< the track it left last (-1: it came from a parking area since)
    double last_pos_m = 0.0;   ///< on a track: its position at the last SUMO step
    double lot_m = 0.0;  ///< parked: where along its parking area's edge it stands (see the constructor)
  };
  /// A station's virtual links (-1 when none).
  struct StationSpurs {
    int in = -1;
    int out = -1;
  };

  void DispatchDecisions(const Eigen::VectorXd& inputs, model::PlantStep* step);
  int RealiseDispatch(int input, int count);
  void StartHandling(int cart, int station, bool out);
  void FinishHandling(model::PlantStep* step);
  bool Depart(int cart, model::PlantStep* step);
  int DepartingFrom(int station) const;
  void Decide(const Eigen::VectorXd& inputs, model::PlantStep* step) override {
    DispatchDecisions(inputs, step);
  }
  void SubStep(model::PlantStep* step, std::vector<bool>* moved) override;
  void HandleEvents(const sumo_bridge::StepEvents& events, model::PlantStep* step);
  void RouteDecisions(model::PlantStep* step);
  /// `*full`: a station's in-spur was left out for lack of room while flow was commanded into it (or it was
  /// the only way).
  int ChooseSuccessor(int pair, int link, model::PlantStep* step, bool* full);
  /// sumo-reroute: keeps a cart out of its station's in-spur before the window opens (EBS, else a hold).
  void KeepOutOfRefusingStation(int cart, model::PlantStep* step);
  void RefreshStationLoad();
  bool Admits(int station) const;
  bool RoomOn(int link) const;
  /// False: the cart has no LinkDest there (unmapped).
  bool MapMovingCart(int index, model::Observation* o, bool straddling, double sign) const;
  void MapStraddlingCarts(const std::vector<int>& candidates, model::Observation* o) const;

  const model::NodeModel& model_;
  std::vector<Cart> carts_;
  std::vector<InputRealisation> inputs_;     ///< per input: dispatches gated, routes shared at diverges
  std::vector<StationSpurs> spurs_;          ///< per station
  std::vector<std::vector<int>> ebs_state_;  ///< [station][destination]: the EBS queue state, or -1
  /// Per station: its carts in the Observation + carts committed to its in-spur not yet on it (admission).
  std::vector<int> station_load_;
  std::vector<int> track_load_;  ///< per link under a capacity drop: its carts and those committed to it
  mutable int unmapped_ = 0;     ///< carts the last Observation could not place
};

}  // namespace bagflow::sumo_plant
