#pragma once
// A node-view controller that sends every loaded cart straight to its unloading station, however early
// (dispatch, and every route into the station's in-link, at u_max), and releases the EBS from `release_step`
// on: what a plant with `early_unloading: refuse` must stop (docs/design.md, "Early unloading").

#include <limits>
#include <vector>

#include "model/controller.h"
#include "model/node_model.h"

namespace bagflow::test {

class InsistentController : public model::Controller {
 public:
  InsistentController(const model::NodeModel& model, int release_step)
      : model_(model), release_step_(release_step) {}
  std::string name() const override { return "insistent"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast&) override {
    const auto& g = model_.graph();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<int>(model_.inputs().size()));
    for (int i = 0; i < u.size(); ++i) {
      const model::NodeInput& in = model_.inputs()[i];
      if (g.destinations()[in.destination].cart_class != network::CartClass::kLoaded) continue;
      if (in.kind == model::NodeInputKind::kDispatch) {
        const bool ebs = model_.scenario().stations[in.station].kind == network::StationKind::kStorage;
        u[i] = !ebs || obs.step >= release_step_ ? model_.u_max_carts_per_s() : 0.0;
        continue;
      }
      // Routes: along the shortest route, which ends in the station's in-link.
      const std::vector<int> route = g.ShortestRoute(in.from_link, in.destination);
      if (route.size() > 1 && route[1] == in.to_link) u[i] = model_.u_max_carts_per_s();
    }
    model::ControlPlan plan;
    plan.first_step = obs.step;
    plan.inputs = {u};
    plan.info.objective = std::numeric_limits<double>::quiet_NaN();
    return plan;
  }

 private:
  const model::NodeModel& model_;
  int release_step_;
};

}  // namespace bagflow::test
