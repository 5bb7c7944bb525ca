#include "model/vertical_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::model {
namespace {

constexpr double kUnlimited = std::numeric_limits<double>::infinity();

// The factor in [0, 1] that scales `requested` down to `available` (1 when it fits).
double FitFactor(double available, double requested) {
  if (requested <= available) return 1.0;
  return std::max(0.0, available) / requested;
}

}  // namespace

std::string VerticalPlantOptions::Validate() const {
  for (const auto& [node, capacity] : node_capacity_carts) {
    if (!(capacity >= 0.0)) {
      return fmt::format("node_capacity_carts['{}'] = {} must be >= 0", node, capacity);
    }
  }
  return "";
}

VerticalPlant::VerticalPlant(const VerticalModel& model, VerticalPlantOptions options)
    : model_(model), options_(std::move(options)) {
  if (const std::string error = options_.Validate(); !error.empty()) {
    throw core::InputError("vertical plant options", error);
  }
  const network::NetworkGraph& graph = model_.graph();
  node_capacity_.assign(graph.nodes().size(), kUnlimited);
  for (const auto& [id, capacity] : options_.node_capacity_carts) {
    const int node = graph.NodeIndex(id);
    if (node < 0) {
      throw core::InputError("vertical plant options",
                             fmt::format("node_capacity_carts: node '{}' is not defined", id));
    }
    if (!IsDestinationNode(model_.scenario(), graph.nodes()[node])) node_capacity_[node] = capacity;
  }
  Reset();
}

void VerticalPlant::Reset() {
  x_ = model_.InitialState();
  waiting_ = Eigen::VectorXd::Zero(model_.demand().size());
  step_ = 0;
  delivered_ = 0.0;
  arrived_ = x_.head(model_.num_queues()).sum();
  // Initial bags beyond an origin's capacity wait before it (docs/design.md, "Plants enforce capacity").
  std::vector<double> bags_at(node_capacity_.size(), 0.0);
  for (int p = 0; p < model_.demand().size(); ++p) {
    bags_at[model_.queues()[model_.DemandQueue(p)].node] += x_[model_.DemandQueue(p)];
  }
  for (int p = 0; p < model_.demand().size(); ++p) {
    const int q = model_.DemandQueue(p);
    const int node = model_.queues()[q].node;
    const double keep = FitFactor(node_capacity_[node], bags_at[node]);
    waiting_[p] = (1.0 - keep) * x_[q];
    x_[q] *= keep;
  }
}

void VerticalPlant::ComputeOccupancy() {
  const double dt = model_.dt_s();
  node_occupancy_.assign(node_capacity_.size(), 0.0);
  track_transit_.assign(model_.graph().links().size(), 0.0);
  for (int q = 0; q < model_.num_queues(); ++q) node_occupancy_[model_.queues()[q].node] += x_[q];
  for (const VerticalInput& in : model_.inputs()) {
    const double all = dt * x_.segment(in.first_delay_state, in.delay_steps).sum();
    const double arriving = dt * x_[in.first_delay_state + in.delay_steps - 1];
    if (in.to_queue >= 0) node_occupancy_[model_.queues()[in.to_queue].node] += all;
    // Carts arriving this step leave the track: they free its room for this step's entries.
    track_transit_[in.link] += all - arriving;
  }
}

// Adds this step's demand to the bags waiting before the origins and admits what fits; returns the admitted
// bags per pair. Demand takes the origin's room before routed inflows do.
Eigen::VectorXd VerticalPlant::AdmitDemand(const Eigen::VectorXd& demand) {
  const double dt = model_.dt_s();
  waiting_ += dt * demand;
  arrived_ += dt * demand.sum();
  std::vector<double> waiting_at(node_capacity_.size(), 0.0);
  for (int p = 0; p < model_.demand().size(); ++p) {
    waiting_at[model_.queues()[model_.DemandQueue(p)].node] += waiting_[p];
  }
  Eigen::VectorXd admitted(model_.demand().size());
  for (int p = 0; p < model_.demand().size(); ++p) {
    const int node = model_.queues()[model_.DemandQueue(p)].node;
    admitted[p] = waiting_[p] * FitFactor(node_capacity_[node] - node_occupancy_[node], waiting_at[node]);
  }
  waiting_ -= admitted;
  return admitted;
}

// Per input: the factor that keeps each queue's outflow within what is there, x + arrivals + admitted bags
// (so that x(k+1) ≥ 0, (3.1b)).
Eigen::VectorXd VerticalPlant::SupplyFactors(const Eigen::VectorXd& admitted,
                                             const Eigen::VectorXd& commanded) const {
  const double dt = model_.dt_s();
  Eigen::VectorXd supply = x_.head(model_.num_queues());
  Eigen::VectorXd requested = Eigen::VectorXd::Zero(model_.num_queues());
  for (int p = 0; p < model_.demand().size(); ++p) supply[model_.DemandQueue(p)] += admitted[p];
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const VerticalInput& in = model_.inputs()[i];
    if (in.to_queue >= 0) supply[in.to_queue] += dt * x_[in.first_delay_state + in.delay_steps - 1];
    requested[in.from_queue] += dt * commanded[i];
  }
  Eigen::VectorXd factor(model_.num_inputs());
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const int q = model_.inputs()[i].from_queue;
    factor[i] = FitFactor(supply[q], requested[q]);
  }
  return factor;
}

// Per input: the factor that keeps the receiving node (queued + in transit) and, optionally, the track
// within capacity. Room is taken at the start of the step, as a cell-transmission receiving function does.
Eigen::VectorXd VerticalPlant::RoomFactors(const Eigen::VectorXd& admitted,
                                           const Eigen::VectorXd& sendable) const {
  const double dt = model_.dt_s();
  const auto& links = model_.graph().links();
  std::vector<double> node_room(node_capacity_.size()), node_claim(node_capacity_.size(), 0.0);
  std::vector<double> track_claim(links.size(), 0.0);
  for (size_t v = 0; v < node_room.size(); ++v) node_room[v] = node_capacity_[v] - node_occupancy_[v];
  for (int p = 0; p < model_.demand().size(); ++p) {
    node_room[model_.queues()[model_.DemandQueue(p)].node] -= admitted[p];
  }
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const VerticalInput& in = model_.inputs()[i];
    if (in.to_queue >= 0) node_claim[model_.queues()[in.to_queue].node] += dt * sendable[i];
    track_claim[in.link] += dt * sendable[i];
  }
  Eigen::VectorXd factor = Eigen::VectorXd::Ones(model_.num_inputs());
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const VerticalInput& in = model_.inputs()[i];
    if (in.to_queue >= 0) {
      const int w = model_.queues()[in.to_queue].node;
      factor[i] = FitFactor(node_room[w], node_claim[w]);
    }
    if (options_.limit_track_occupancy) {
      const double room = links[in.link].capacity_carts - track_transit_[in.link];
      factor[i] = std::min(factor[i], FitFactor(room, track_claim[in.link]));
    }
  }
  return factor;
}

VerticalStepResult VerticalPlant::Advance(const Eigen::VectorXd& demand, const Eigen::VectorXd& commanded) {
  BAGFLOW_ASSERT(demand.size() == model_.demand().size(), "demand has {} entries, expected {}", demand.size(),
                 model_.demand().size());
  BAGFLOW_ASSERT(commanded.size() == model_.num_inputs(), "{} inputs commanded, expected {}",
                 commanded.size(), model_.num_inputs());
  BAGFLOW_ASSERT(demand.allFinite() && commanded.allFinite() && (demand.array() >= 0.0).all());
  const double dt = model_.dt_s();
  const Eigen::VectorXd u = commanded.cwiseMax(0.0);
  ComputeOccupancy();
  VerticalStepResult result;
  const Eigen::VectorXd admitted = AdmitDemand(demand);
  const Eigen::VectorXd sendable = u.cwiseProduct(SupplyFactors(admitted, u));
  result.applied = sendable.cwiseProduct(RoomFactors(admitted, sendable));
  result.admitted_demand = admitted / dt;
  result.clipped_carts = dt * (u - sendable).sum();
  result.blocked_carts = dt * (sendable - result.applied).sum();
  result.blocked_bags = waiting_.sum();
  result.delivered_carts = model_.arrivals() * x_;
  delivered_ += result.delivered_carts.sum();
  x_ = model_.Next(x_, result.admitted_demand, result.applied);  // (3.4a) with what was applied
  ++step_;
  return result;
}

VerticalBalance VerticalPlant::Balance() const {
  VerticalBalance b;
  b.arrived_bags = arrived_;
  b.waiting_bags = waiting_.sum();
  b.queued_carts = x_.head(model_.num_queues()).sum();
  b.in_transit_carts = model_.dt_s() * x_.tail(model_.num_delay_states()).sum();
  b.delivered_carts = delivered_;
  return b;
}

Observation VerticalPlant::Observe() const {
  Observation obs;
  obs.view = network::View::kVertical;
  obs.step = step_;
  obs.time_s = step_ * model_.dt_s();
  obs.state = Queues();
  obs.in_transit = model_.InTransit(x_);
  return obs;
}

PlantStep VerticalPlant::Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) {
  const VerticalStepResult r = Advance(demand_bags_per_s, inputs);
  PlantStep step;
  step.blocked_carts = r.blocked_carts;
  step.unavailable_carts = r.clipped_carts;
  step.delivered_bags = r.delivered_carts;
  step.realised_inputs = r.applied;
  // Every cart carries its bag (A2) along its input's whole track.
  CountMovedCarts(
      model_.graph().dt_s(), [&](int i) { return model_.graph().links()[model_.inputs()[i].link].length_m; },
      [](int) { return true; }, &step);
  return step;
}

namespace {
[[noreturn]] void NoFaults(const char* what) {
  throw core::InputError("faults", fmt::format("{} faults do not apply to the vertical view", what));
}
}  // namespace

void VerticalPlant::SetTrackCapacityFactor(int, double) { NoFaults("capacity_drop"); }
void VerticalPlant::SetTrackClosed(int, bool) { NoFaults("track_closure"); }
void VerticalPlant::SetStationOutage(int, bool) { NoFaults("station_outage"); }

std::vector<std::string> VerticalPlant::RecordColumns() const {
  std::vector<std::string> columns;
  for (const VerticalQueue& q : model_.queues()) {
    columns.push_back(fmt::format("queue[{}, {}]", model_.graph().nodes()[q.node].id,
                                  model_.graph().destinations()[q.destination].id));
  }
  return columns;
}

PlantSnapshot VerticalPlant::Snapshot() const {
  PlantSnapshot snap;
  const Eigen::VectorXd x = Queues();
  snap.values.assign(x.data(), x.data() + x.size());
  const VerticalBalance b = Balance();
  snap.carts_total = b.queued_carts + b.in_transit_carts;
  snap.carts_to_move = snap.carts_total;
  return snap;
}

}  // namespace bagflow::model
