#pragma once
/// \file
/// The SUMO plant of the link view (docs/sumo-plant.md, "Link view"): the link-density model's
/// network (thesis ch. 4) exported to SUMO with the stations on their links — loading stations' stacks on
/// their source links (the origin links are bag conveyors, no edges), unloading stations on their
/// destination links, the EBS on its storage link, the depot (CDS) on its link — and the fleet driven
/// through libsumo (SumoPlantBase).
///
/// Observe() maps the fleet into the link model's Observation: queues x of (4.29)–(4.41) and the delay
/// states u(k − j) of (4.52), rebuilt from each cart's entry into its link. Step() realises the first step
/// of a plan: the flows out of the stations' links (loading onto the origin link's successors, dispatching
/// empties from the CDS, releasing stored carts from the EBS, unloading) by deficit counters, and the
/// shares at every diverge by smooth weighted round robin. Flows along a link with one successor are
/// SUMO's own.

#include <limits>
#include <vector>

#include "model/link_model.h"
#include "sumo_plant/deficit_counter.h"
#include "sumo_plant/sumo_plant_base.h"

namespace bagflow::sumo_plant {

class SumoLinkPlant : public SumoPlantBase {
 public:
  /// Exports the scenario, starts SUMO and spawns the fleet (before t = 0). `model` must outlive the plant.
  /// Throws core::InputError for invalid options, core::RuntimeError when SUMO fails or the fleet does not
  /// spawn within the limit.
  SumoLinkPlant(const model::LinkModel& model, const SumoPlantOptions& options);

  network::View view() const override { return network::View::kLink; }
  model::Observation Observe() const override;
  std::vector<std::string> RecordColumns() const override;
  model::PlantSnapshot Snapshot() const override;

  int BagsOnCarts() const override;
  int BagsStored() const override;
  int unmapped_carts() const override { return unmapped_; }
  const model::LinkModel& model() const { return model_; }

 private:
  enum class Phase { kParked, kOutHandling, kDeparting, kMoving, kInHandling };
  /// One cart, keyed by its fleet index (its place on the network is the fleet's CartState).
  struct Cart {
    Phase phase = Phase::kParked;
    int station = -1;  ///< parked / handling / departing: the station
    int dest = -1;     ///< NetworkGraph destination of a loaded cart; -1 when empty
    int bag = -1;      ///< index into the ledger, or -1
    double ready_s = 0.0;
    /// The model link the cart is on and how it got there: the input that moved it onto `link` during
    /// step `entry_step` (-1: none known — it counts as queued). A cart being loaded, released or unloaded
    /// is already on the link the input sends it to.
    int link = -1;
    int entry_input = -1;
    int entry_step = 0;
    int decided_link = -1;     ///< the link whose successor was last chosen
    int next_link = -1;        ///< the successor chosen for decided_link
    bool next_applied = true;  ///< SetNextTrack done (else retried every SUMO step)
    int ebs_check_link = -1;   ///< dispatched loaded onto this link: check for the EBS once on a track
    bool held = false;         ///< waiting at the end of its link for a permit
    int queued_step = -1;      ///< the last step whose Observation had it in its link's queue (Decide)
  };

  void GateDecisions(const Eigen::VectorXd& inputs, model::PlantStep* step);
  int RealiseGated(int input, int count);
  void Decide(const Eigen::VectorXd& inputs, model::PlantStep* step) override;
  void SubStep(model::PlantStep* step, std::vector<bool>* moved) override;
  void HandleEvents(const sumo_bridge::StepEvents& events, model::PlantStep* step);
  void FinishHandling(model::PlantStep* step);
  bool Depart(int cart);
  std::vector<int> DepartingByStation();
  void RouteDecisions(model::PlantStep* step);
  int ChooseSuccessor(int link, int dest, model::PlantStep* step);
  void IssuePermits(const Eigen::VectorXd& inputs);
  int PairOf(int link, int dest) const;  ///< the (link, destination) pair with routes, or -1
  /// The route inputs leaving `link` for `dest` (-1: empties); empty when none.
  const std::vector<int>& RoutesFrom(int link, int dest) const;
  int PermitOnLink(int link) const;  ///< a pair of `link` with a permit (or free with carts to send), or -1
  void ParkAtEbsWhenPassing(int cart, int next_link);
  int QueueStateOf(const Cart& cart) const;
  /// Moving on its model link, which it leaves by a route input, within a model step plus its braking
  /// distance of the end (where RouteDecisions gives it its next link).
  bool NearLinkEnd(int cart) const;
  int TransitLag(int cart) const;   ///< j of its delay state u(k − j), or -1 when in its link's queue
  int CartsOnLink(int link) const;  ///< carts whose model link is `link` (parked, handled or moving)
  void CountDropLoad();             ///< drop_load_, once per SUMO step
  bool RoomOn(int link) const;      ///< room for one more cart (capacity drops)
  bool RoomAfter(int link, int dest) const;  ///< some open successor with room

  /// A (link, destination) with route inputs leaving it: where its carts choose a successor, and how many
  /// of them the plan lets leave (docs/sumo-plant.md, "Holding on links").
  struct RoutePair {
    std::vector<int> routes;    ///< the route inputs leaving the link for the destination
    double permits = -1.0;      ///< carts that may leave this step; -1 = no limit
    DeficitCounter permit_due;  ///< the planned outflow, as whole permits
    /// Without a limit: the carts it sends this step that a front cart of another destination of the link
    /// may leave in place of (it has them queued behind it on the lane).
    int free_out = 0;
  };

  const model::LinkModel& model_;
  std::vector<Cart> carts_;
  std::vector<InputRealisation> inputs_;  ///< per input: gated at a station, or a share at a diverge
  std::vector<int> station_of_link_;      ///< per link: the station on it (its stack / storage), or -1
  std::vector<int> parking_link_;         ///< per station: the link its parking area is on, or -1
  std::vector<RoutePair> pairs_;
  std::vector<std::vector<int>> pair_of_;  ///< [link][destination + 1] → index into pairs_, or -1
  std::vector<int> drop_load_;  ///< per link under a capacity drop: its carts and those on their way to it
  /// The earliest end of a handling under way (+inf: none); FinishHandling has nothing to do before it.
  double next_ready_s_ = std::numeric_limits<double>::infinity();
  std::vector<int> handling_;       ///< the carts in in- or out-handling, by index
  std::vector<int> departing_;      ///< the carts that were departing at the last count (and may still be)
  std::vector<double> held_front_;  ///< per link: position of its held cart this SUMO step, or -1
  int ebs_station_ = -1;
  int cds_station_ = -1;
  mutable int unmapped_ = 0;  ///< carts the last Observation could not place
};

}  // namespace bagflow::sumo_plant
