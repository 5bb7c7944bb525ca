#pragma once
/// \file
/// The two heuristic baselines on the node view (docs/design.md, "SOA"; docs/design.md, "Static baseline"):
/// the SOA heuristic of the thesis (§2.4 a–b, (2.33)) and static shortest-path routing. Both plan one step
/// from the observed state.

#include <string>

#include "model/controller.h"
#include "model/node_model.h"
#include "model/node_occupancy.h"

namespace bagflow::mpc {

/// SOA (§2.4): at each diverge, loaded flows for d split ∝ 1/max(|t + t_{l,p,d} − t_d^open|, Δt/2) and empty
/// flows for o ∝ 1/t_{l,p,o}, with t_{l,p,z} = t_p(k) + t*_{l,p,z} ((2.33), seconds), each times u_max;
/// candidates without room get nothing. Station policies (docs/design.md, "SOA"): load whenever a bag and an
/// empty cart are there; the EBS releases a cart once its nominal remaining time reaches its window's
/// opening; an unloading station (and the depot) releases empties split by the loading stations' bag-queue
/// shares, none while no bags wait.
class NodeSoaController : public model::Controller {
 public:
  explicit NodeSoaController(const model::NodeModel& model) : model_(model) {}
  std::string name() const override { return "soa"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

  /// The split shares of the routing inputs leaving LinkDest `pair` (sum 1 over the inputs with room, 0 when
  /// no candidate has room), in the order of NodeModel::InputsLeaving(pair). Exposed for tests.
  std::vector<double> Shares(const model::Observation& observation, int pair) const;
  /// (2.33) in seconds: the estimated clearance time of link p's queue and of the flows travelling on it.
  double ClearanceTime(const model::Observation& observation, int link) const;

 private:
  std::vector<double> SharesWith(const model::Observation& observation, const model::NodeOccupancy& occupancy,
                                 int pair) const;
  const model::NodeModel& model_;
};

/// Static shortest-path routing (docs/design.md, "Static baseline"): each destination's carts take the
/// shortest route; empties go to the loading station with the most waiting bags per cart already heading
/// there; the EBS is used only when a cart would otherwise arrive before its window opens. Nothing is sent
/// into a link without room.
class NodeStaticController : public model::Controller {
 public:
  explicit NodeStaticController(const model::NodeModel& model) : model_(model) {}
  std::string name() const override { return "static"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

 private:
  const model::NodeModel& model_;
};

}  // namespace bagflow::mpc
