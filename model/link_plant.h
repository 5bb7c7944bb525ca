#pragma once
/// \file
/// The link-density model as a flow plant (docs/design.md, "Plants enforce capacity";
/// docs/flow-models-vertical-link.md): commanded flows are clipped to what is there and to the room
/// downstream, and the state then evolves exactly by (4.52a) with the flows applied. Bags that cannot enter a
/// full origin link wait before it, still counted. Carts and bags are conserved exactly:
///   fleet   = CDS + source links + loaded carts queued + carts in transit,
///   arrived = waiting + on origin links + on loaded carts (queued and in transit) + delivered.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/link_model.h"
#include "model/plant.h"

namespace bagflow::model {

struct LinkPlantOptions {
  /// Accept inflow into a link only while its carts queued and in transit stay within its capacity
  /// (LinkModel::LinkCapacityCarts; bags on origin links likewise). Off: only what is there limits flows.
  bool limit_link_occupancy = true;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const { return ""; }
};

/// What one plant step did.
struct LinkStepResult {
  Eigen::VectorXd applied;          ///< inputs actually applied, carts/s (n_u)
  Eigen::VectorXd admitted_demand;  ///< bags/s that entered the origin links, per disturbance entry (n_w)
  double clipped_carts =
      0.0;  ///< commanded flow that was not there to send (carts or empties missing), carts
  double blocked_carts = 0.0;      ///< flow held back by a full link downstream, carts
  double blocked_bags = 0.0;       ///< bags waiting before full origin links after this step
  Eigen::VectorXd delivered_bags;  ///< unloaded during this step, per NetworkGraph destination
};

/// Where the carts and the bags are.
struct LinkBalance {
  double fleet_carts = 0.0;
  double cds_carts = 0.0;
  double source_carts = 0.0;             ///< empties queued on source links
  double loaded_carts = 0.0;             ///< loaded carts queued on network, EBS and destination links
  double in_transit_carts = 0.0;         ///< every flow still on its way into a link (loaded and empty)
  double loaded_in_transit_carts = 0.0;  ///< the loaded part of in_transit_carts
  double arrived_bags = 0.0;             ///< initial bags + all demand so far
  double waiting_bags = 0.0;             ///< before full origin links
  double origin_bags = 0.0;              ///< on origin links
  double delivered_bags = 0.0;
  /// fleet − (CDS + sources + loaded + in transit); 0 up to rounding.
  double CartResidual() const {
    return fleet_carts - cds_carts - source_carts - loaded_carts - in_transit_carts;
  }
  /// arrived − (waiting + origin + loaded + loaded in transit + delivered); 0 up to rounding.
  double BagResidual() const {
    return arrived_bags - waiting_bags - origin_bags - loaded_carts - loaded_in_transit_carts -
           delivered_bags;
  }
};

/// Carts on each link (bags on origin links), queued and in transit, as seen in an observation (queues x and
/// past inputs); index by NetworkGraph link. The plant counts room the same way.
std::vector<double> LinkOccupancyOf(const LinkModel& model, const Observation& observation);

class LinkPlant : public Plant {
 public:
  /// Throws core::InputError when the options are invalid.
  explicit LinkPlant(const LinkModel& model, LinkPlantOptions options = {});

  network::View view() const override { return network::View::kLink; }
  std::string kind() const override { return "flow"; }
  /// Back to the model's x(0) (initial bags beyond an origin link's capacity wait before it), step 0.
  void Reset();
  /// One step: `omega` in bags/s per disturbance entry, `commanded` in carts/s per input (negatives count as
  /// 0), with the step's details.
  LinkStepResult Advance(const Eigen::VectorXd& omega, const Eigen::VectorXd& commanded);
  /// Advance as the engine sees it: cart-metres counted at entry into a link (carts × its length; route
  /// inputs carry loaded carts, the others empties).
  PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) override;

  int step() const { return step_; }
  /// The augmented state ξ = [x; u(t−1); …; u(t−d)] of (4.52), with the inputs as applied.
  const Eigen::VectorXd& state() const { return xi_; }
  Eigen::VectorXd Queues() const { return xi_.head(model_.num_queue_states()); }
  /// Bags waiting before each origin link, per disturbance entry.
  const Eigen::VectorXd& waiting_bags() const { return waiting_; }
  /// Carts (bags on origin links) queued on a link plus those in transit into it.
  double LinkOccupancy(int link) const;
  LinkBalance Balance() const;
  /// The controller's view: the queues x and the applied inputs u(k−1 … k−d).
  Observation Observe() const override;

  /// Faults (docs/engine.md, "Faults"); in the link view a scenario track is the link of the same index:
  /// capacity × factor (≥ 0); a closed link takes no inflow and its carts wait.
  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  /// Station outage: a loading station loads nothing (no flow leaves its origin link), an unloading station
  /// unloads nothing, the depot dispatches nothing.
  void SetStationOutage(int station, bool out) override;

  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;
  double bags_arrived() const override { return Balance().arrived_bags; }
  double bags_delivered() const override { return Balance().delivered_bags; }

 private:
  std::vector<double> Occupancy() const;
  double RoomOf(int link, const std::vector<double>& occupancy) const;
  Eigen::VectorXd AdmitDemand(const Eigen::VectorXd& omega, const std::vector<double>& occupancy);
  Eigen::VectorXd Sendable(const Eigen::VectorXd& admitted, const Eigen::VectorXd& u) const;
  Eigen::VectorXd Admissible(const Eigen::VectorXd& sendable, const std::vector<double>& occupancy) const;
  double InTransit(int input) const;
  bool Held(int input) const;

  const LinkModel& model_;
  LinkPlantOptions options_;
  Eigen::VectorXd xi_;
  Eigen::VectorXd waiting_;
  std::vector<double> capacity_factor_;  ///< per link
  std::vector<bool> closed_;             ///< per link
  std::vector<bool> outage_;             ///< per station
  int step_ = 0;
  double arrived_ = 0.0;
  double delivered_ = 0.0;
};

/// The link view's timeseries.csv columns (both link-view plants): bag[LS], stack[LS], stack[CDS], ebs[EBS],
/// track[id].
std::vector<std::string> LinkRecordColumns(const network::Scenario& scenario);
/// Their values from the queues x, the bags held before the origin links (per demand pair; may be empty) and
/// the carts on each link queued and in transit (LinkOccupancyOf). carts_total and carts_to_move are the
/// caller's.
PlantSnapshot LinkViewSnapshot(const LinkModel& model, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& waiting_bags, const std::vector<double>& occupancy);

}  // namespace bagflow::model
