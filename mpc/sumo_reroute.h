#pragma once
/// \file
/// The `sumo-reroute` baseline's station side (docs/sumo-plant.md): the static controller's station
/// decisions — loading first come first served, empties to the loading station with the most waiting bags
/// per cart heading there, unloading what arrives — with every routing input set to zero, because on the
/// SUMO plant in `sumo-reroute` mode SUMO's own travel-time rerouting chooses the tracks.

#include <memory>
#include <string>
#include <vector>

#include "model/controller.h"
#include "model/link_model.h"
#include "model/node_model.h"

namespace bagflow::mpc {

class SumoRerouteController : public model::Controller {
 public:
  /// Node view: the static controller's plan without its kRoute inputs.
  explicit SumoRerouteController(const model::NodeModel& model);
  /// Link view: the static controller's plan without its route inputs between network links (loading onto
  /// the origin link's successor, EBS releases, unloading and CDS dispatches stay).
  explicit SumoRerouteController(const model::LinkModel& model);

  std::string name() const override { return "sumo-reroute"; }
  network::View view() const override { return inner_->view(); }
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

 private:
  std::unique_ptr<model::Controller> inner_;
  std::vector<int> routes_;  ///< the inputs zeroed
};

}  // namespace bagflow::mpc
