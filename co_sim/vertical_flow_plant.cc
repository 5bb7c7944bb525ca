#include "co_sim/vertical_flow_plant.h"

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::co_sim {

PlantStep VerticalFlowPlant::Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) {
  const model::VerticalStepResult r = plant_.Step(demand_bags_per_s, inputs);
  PlantStep step;
  step.blocked_carts = r.blocked_carts;
  step.unavailable_carts = r.clipped_carts;
  step.delivered_bags = r.delivered_carts;
  step.realised_inputs = r.applied;
  const double dt = model_.graph().dt_s();
  for (int i = 0; i < r.applied.size(); ++i) {
    const double carts = r.applied[i] * dt;
    step.moved_carts += carts;
    step.cart_m_loaded += carts * model_.graph().links()[model_.inputs()[i].link].length_m;
  }
  return step;
}

namespace {
[[noreturn]] void NoFaults(const char* what) {
  throw core::InputError("faults", fmt::format("{} faults do not apply to the vertical view", what));
}
}  // namespace

void VerticalFlowPlant::SetTrackCapacityFactor(int, double) { NoFaults("capacity_drop"); }
void VerticalFlowPlant::SetTrackClosed(int, bool) { NoFaults("track_closure"); }
void VerticalFlowPlant::SetStationOutage(int, bool) { NoFaults("station_outage"); }

std::vector<std::string> VerticalFlowPlant::RecordColumns() const {
  std::vector<std::string> columns;
  for (const model::VerticalQueue& q : model_.queues()) {
    columns.push_back(fmt::format("queue[{}, {}]", model_.graph().nodes()[q.node].id,
                                  model_.graph().destinations()[q.destination].id));
  }
  return columns;
}

PlantSnapshot VerticalFlowPlant::Snapshot() const {
  PlantSnapshot snap;
  const Eigen::VectorXd x = plant_.Queues();
  snap.values.assign(x.data(), x.data() + x.size());
  const model::VerticalBalance b = plant_.Balance();
  snap.carts_total = b.queued_carts + b.in_transit_carts;
  snap.carts_to_move = snap.carts_total;
  return snap;
}

}  // namespace bagflow::co_sim
