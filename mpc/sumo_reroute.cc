#include "mpc/sumo_reroute.h"

#include "mpc/link_heuristics.h"
#include "mpc/node_heuristics.h"

namespace bagflow::mpc {

SumoRerouteController::SumoRerouteController(const model::NodeModel& model)
    : inner_(std::make_unique<NodeStaticController>(model)) {
  for (int i = 0; i < static_cast<int>(model.inputs().size()); ++i) {
    if (model.inputs()[i].kind == model::NodeInputKind::kRoute) routes_.push_back(i);
  }
}

SumoRerouteController::SumoRerouteController(const model::LinkModel& model)
    : inner_(std::make_unique<LinkStaticController>(model)) {
  const auto& links = model.graph().links();
  for (int i = 0; i < model.num_inputs(); ++i) {
    const model::LinkInput& in = model.inputs()[i];
    const network::LinkRole from = links[in.from_link].role;
    if (in.kind == model::LinkInputKind::kRoute && from != network::LinkRole::kOrigin &&
        from != network::LinkRole::kStorage)
      routes_.push_back(i);
  }
}

model::ControlPlan SumoRerouteController::Plan(const model::Observation& observation,
                                               const model::Forecast& forecast) {
  model::ControlPlan plan = inner_->Plan(observation, forecast);
  for (Eigen::VectorXd& u : plan.inputs) {
    for (int i : routes_) u[i] = 0.0;
  }
  return plan;
}

}  // namespace bagflow::mpc
