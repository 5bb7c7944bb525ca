#include "model/link_plant.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::model {

using network::LinkRole;
using network::StationKind;

namespace {

// The factor in [0, 1] that scales `requested` down to `available` (1 when it fits).
double FitFactor(double available, double requested) {
  if (requested <= 0.0 || requested <= available) return 1.0;
  return std::max(0.0, available) / requested;
}

// A calibrated scenario's plant discharges no more than SUMO measured (docs/calibration.md, "What the
// models take"): the flows of each row of G u ≤ u_max above its bound are scaled down together, row by row
// (a later row only lowers flows, so earlier rows stay within theirs). Without a calibration the flows are
// the commanded ones: the thesis' plant has no discharge limit of its own.
Eigen::VectorXd WithinOutflowRows(const LinkModel& model, Eigen::VectorXd u) {
  if (model.scenario().calibration == nullptr) return u;
  const SparseMatrix& g = model.G();
  const Eigen::VectorXd& u_max = model.u_max();
  for (int r = 0; r < g.rows(); ++r) {
    const Eigen::VectorXd total = g * u;
    if (total[r] <= u_max[r]) continue;
    const double factor = u_max[r] / total[r];
    for (int i = 0; i < u.size(); ++i) {
      if (g.coeff(r, i) != 0.0) u[i] *= factor;
    }
  }
  return u;
}

}  // namespace

LinkPlant::LinkPlant(const LinkModel& model, LinkPlantOptions options) : model_(model), options_(options) {
  if (const std::string error = options_.Validate(); !error.empty()) {
    throw core::InputError("link plant options", error);
  }
  capacity_factor_.assign(model.graph().links().size(), 1.0);
  closed_.assign(model.graph().links().size(), false);
  outage_.assign(model.scenario().stations.size(), false);
  Reset();
}

void LinkPlant::Reset() {
  xi_ = model_.Augment(model_.InitialState(), {});
  waiting_ = Eigen::VectorXd::Zero(model_.num_disturbances());
  step_ = 0;
  delivered_ = 0.0;
  arrived_ = 0.0;
  // Initial bags beyond an origin link's capacity wait before it (docs/design.md, "Plants enforce capacity").
  const std::vector<double> occupancy = Occupancy();  // origin links: the initial bags on them
  const std::vector<double> empty(occupancy.size(), 0.0);
  for (int p = 0; p < model_.num_disturbances(); ++p) {
    const int q = model_.DemandState(p);
    const int o = model_.states()[q].link;
    const double keep = FitFactor(RoomOf(o, empty), occupancy[o]);
    arrived_ += xi_[q];
    waiting_[p] = (1.0 - keep) * xi_[q];
    xi_[q] *= keep;
  }
}

double LinkPlant::InTransit(int input) const {
  const int tau = model_.inputs()[input].delay_steps;
  double flow = 0.0;
  for (int lag = 1; lag <= tau; ++lag) flow += xi_[model_.DelayState(input, lag)];  // u(t−1) … u(t−τ)
  return model_.dt_s() * flow;
}

std::vector<double> LinkOccupancyOf(const LinkModel& model, const Observation& observation) {
  std::vector<double> occupancy(model.graph().links().size(), 0.0);
  for (int q = 0; q < model.num_queue_states(); ++q)
    occupancy[model.states()[q].link] += observation.state[q];
  for (int i = 0; i < model.num_inputs(); ++i) {
    double flow = 0.0;  // u(t−1) … u(t−τ) are on their way into the link
    for (int lag = 1; lag <= model.inputs()[i].delay_steps; ++lag)
      flow += observation.past_inputs[lag - 1][i];
    occupancy[model.inputs()[i].to_link] += model.dt_s() * flow;
  }
  return occupancy;
}

std::vector<double> LinkPlant::Occupancy() const { return LinkOccupancyOf(model_, Observe()); }

double LinkPlant::LinkOccupancy(int link) const { return Occupancy().at(link); }

// Room for new entries, taken at the start of the step as a cell-transmission receiving function does.
double LinkPlant::RoomOf(int link, const std::vector<double>& occupancy) const {
  if (closed_[link]) return 0.0;
  if (!options_.limit_link_occupancy) return std::numeric_limits<double>::infinity();
  return model_.LinkCapacityCarts(link) * capacity_factor_[link] - occupancy[link];
}

// Adds this step's bags to those waiting before the origin links and admits what fits (4.29); returns the
// admitted bags per disturbance entry.
Eigen::VectorXd LinkPlant::AdmitDemand(const Eigen::VectorXd& omega, const std::vector<double>& occupancy) {
  const double dt = model_.dt_s();
  waiting_ += dt * omega;
  arrived_ += dt * omega.sum();
  std::vector<double> waiting_at(occupancy.size(), 0.0);
  for (int p = 0; p < model_.num_disturbances(); ++p) {
    waiting_at[model_.states()[model_.DemandState(p)].link] += waiting_[p];
  }
  Eigen::VectorXd admitted(model_.num_disturbances());
  for (int p = 0; p < model_.num_disturbances(); ++p) {
    const int o = model_.states()[model_.DemandState(p)].link;
    admitted[p] = waiting_[p] * FitFactor(RoomOf(o, occupancy), waiting_at[o]);
  }
  waiting_ -= admitted;
  return admitted;
}

// Commanded flows clipped to what each queue holds this step: x + arrivals + admitted bags, so that
// x(t+1) ≥ 0; a route out of an origin link also needs its empty cart from the source link (4.34).
Eigen::VectorXd LinkPlant::Sendable(const Eigen::VectorXd& admitted, const Eigen::VectorXd& u) const {
  const double dt = model_.dt_s();
  const int n = model_.num_queue_states();
  Eigen::VectorXd supply = xi_.head(n);
  Eigen::VectorXd requested = Eigen::VectorXd::Zero(n);
  for (int p = 0; p < model_.num_disturbances(); ++p) supply[model_.DemandState(p)] += admitted[p];
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const LinkInput& in = model_.inputs()[i];
    supply[in.to_state] += dt * xi_[model_.DelayState(i, in.delay_steps)];  // u(t − t_y) arrives now
    requested[in.from_state] += dt * u[i];
    if (in.empty_state >= 0) requested[in.empty_state] += dt * u[i];
  }
  Eigen::VectorXd sendable(model_.num_inputs());
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const LinkInput& in = model_.inputs()[i];
    double factor = FitFactor(supply[in.from_state], requested[in.from_state]);
    if (in.empty_state >= 0)
      factor = std::min(factor, FitFactor(supply[in.empty_state], requested[in.empty_state]));
    sendable[i] = u[i] * factor;
  }
  return sendable;
}

// Sendable flows held back where the receiving link (queued + in transit) would exceed its capacity.
Eigen::VectorXd LinkPlant::Admissible(const Eigen::VectorXd& sendable,
                                      const std::vector<double>& occupancy) const {
  std::vector<double> claim(occupancy.size(), 0.0);
  for (int i = 0; i < model_.num_inputs(); ++i)
    claim[model_.inputs()[i].to_link] += model_.dt_s() * sendable[i];
  Eigen::VectorXd applied(model_.num_inputs());
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const int y = model_.inputs()[i].to_link;
    applied[i] = sendable[i] * FitFactor(RoomOf(y, occupancy), claim[y]);
  }
  return applied;
}

LinkStepResult LinkPlant::Advance(const Eigen::VectorXd& omega, const Eigen::VectorXd& commanded) {
  BAGFLOW_ASSERT(omega.size() == model_.num_disturbances(), "omega has {} entries, expected {}", omega.size(),
                 model_.num_disturbances());
  BAGFLOW_ASSERT(commanded.size() == model_.num_inputs(), "{} inputs commanded, expected {}",
                 commanded.size(), model_.num_inputs());
  BAGFLOW_ASSERT(omega.allFinite() && commanded.allFinite() && (omega.array() >= 0.0).all());
  const double dt = model_.dt_s();
  const Eigen::VectorXd requested = commanded.cwiseMax(0.0);
  const Eigen::VectorXd u = WithinOutflowRows(model_, requested);
  const std::vector<double> occupancy = Occupancy();
  LinkStepResult result;
  const Eigen::VectorXd admitted = AdmitDemand(omega, occupancy);
  const Eigen::VectorXd sendable = Sendable(admitted, u);
  result.applied = Admissible(sendable, occupancy);
  for (int i = 0; i < model_.num_inputs(); ++i) {
    if (Held(i)) result.applied[i] = 0.0;
  }
  result.admitted_demand = admitted / dt;
  result.clipped_carts = dt * (requested - sendable).sum();
  result.blocked_carts = dt * (sendable - result.applied).sum();  // includes what faults held
  result.blocked_bags = waiting_.sum();
  result.delivered_bags = Eigen::VectorXd::Zero(model_.graph().destinations().size());
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const LinkInput& in = model_.inputs()[i];
    if (in.kind == LinkInputKind::kUnload) result.delivered_bags[in.destination] += dt * result.applied[i];
  }
  delivered_ += result.delivered_bags.sum();
  xi_ = model_.AugmentedNext(xi_, result.admitted_demand, result.applied);  // (4.52a) with what was applied
  ++step_;
  return result;
}

void LinkPlant::SetTrackCapacityFactor(int link, double factor) {
  BAGFLOW_ASSERT(factor >= 0.0 && link >= 0 && link < static_cast<int>(capacity_factor_.size()));
  capacity_factor_[link] = factor;
}

void LinkPlant::SetTrackClosed(int link, bool closed) {
  BAGFLOW_ASSERT(link >= 0 && link < static_cast<int>(closed_.size()));
  closed_[link] = closed;
}

void LinkPlant::SetStationOutage(int station, bool out) {
  BAGFLOW_ASSERT(station >= 0 && station < static_cast<int>(outage_.size()));
  outage_[station] = out;
}

// Faults that hold an input back: its link is closed, or its station is out of service.
bool LinkPlant::Held(int i) const {
  const LinkInput& in = model_.inputs()[i];
  if (in.kind == LinkInputKind::kRoute && closed_[in.from_link]) return true;
  const network::Link& from = model_.graph().links()[in.from_link];
  const bool station_link = from.role == network::LinkRole::kOrigin ||
                            from.role == network::LinkRole::kDestination ||
                            from.role == network::LinkRole::kDepot;
  return station_link && from.station >= 0 && outage_[from.station];
}

LinkBalance LinkPlant::Balance() const {
  LinkBalance b;
  b.fleet_carts = model_.fleet_carts();
  for (int q = 0; q < model_.num_queue_states(); ++q) {
    const LinkStateKind kind = model_.states()[q].kind;
    if (q == model_.cds_state()) {
      b.cds_carts += xi_[q];
    } else if (kind == LinkStateKind::kEmpty) {
      b.source_carts += xi_[q];
    } else if (kind == LinkStateKind::kLoaded) {
      b.loaded_carts += xi_[q];
    } else {
      b.origin_bags += xi_[q];
    }
  }
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const double carts = InTransit(i);
    b.in_transit_carts += carts;
    if (model_.inputs()[i].kind == LinkInputKind::kRoute) b.loaded_in_transit_carts += carts;
  }
  b.arrived_bags = arrived_;
  b.waiting_bags = waiting_.sum();
  b.delivered_bags = delivered_;
  return b;
}

Observation LinkPlant::Observe() const {
  Observation obs;
  obs.view = network::View::kLink;
  obs.step = step_;
  obs.time_s = step_ * model_.dt_s();
  obs.state = Queues();
  obs.past_inputs = model_.PastInputs(xi_);
  return obs;
}

PlantStep LinkPlant::Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) {
  const LinkStepResult r = Advance(demand_bags_per_s, inputs);
  PlantStep step;
  step.blocked_carts = r.blocked_carts;
  step.unavailable_carts = r.clipped_carts;
  step.delivered_bags = r.delivered_bags;
  step.realised_inputs = r.applied;
  // Route inputs carry loaded carts, the others empties; each enters its link at its start.
  CountMovedCarts(
      model_.dt_s(), [&](int i) { return model_.graph().links()[model_.inputs()[i].to_link].length_m; },
      [&](int i) { return model_.inputs()[i].kind == LinkInputKind::kRoute; }, &step);
  return step;
}

std::vector<std::string> LinkPlant::RecordColumns() const { return LinkRecordColumns(model_.scenario()); }

PlantSnapshot LinkPlant::Snapshot() const {
  PlantSnapshot snap = LinkViewSnapshot(model_, Queues(), waiting_bags(), LinkOccupancyOf(model_, Observe()));
  const LinkBalance b = Balance();
  snap.carts_total = b.cds_carts + b.source_carts + b.loaded_carts + b.in_transit_carts;
  // Empties queued on source links wait for bags and stored carts are parked: neither has somewhere to go.
  snap.carts_to_move = b.in_transit_carts + b.loaded_carts - snap.ebs_carts;
  return snap;
}

std::vector<std::string> LinkRecordColumns(const network::Scenario& s) {
  std::vector<std::string> columns;
  for (int o : s.StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("bag[{}]", s.stations[o].id));
  for (int o : s.StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("stack[{}]", s.stations[o].id));
  for (int c : s.StationsOfKind(StationKind::kDepot))
    columns.push_back(fmt::format("stack[{}]", s.stations[c].id));
  for (int e : s.StationsOfKind(StationKind::kStorage))
    columns.push_back(fmt::format("ebs[{}]", s.stations[e].id));
  for (const network::Track& t : s.tracks) columns.push_back(fmt::format("track[{}]", t.id));
  return columns;
}

// bag[LS]: bags on the origin link and waiting before it; stack[LS]: empties on its source link; stack[CDS];
// ebs[EBS]: carts stored on the EBS link; track[id]: carts queued on each link.
PlantSnapshot LinkViewSnapshot(const LinkModel& model, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& waiting_bags, const std::vector<double>& occupancy) {
  const network::Scenario& s = model.scenario();
  const auto& links = model.graph().links();
  std::vector<double> per_link(links.size(), 0.0);
  for (int q = 0; q < model.num_queue_states(); ++q) per_link[model.states()[q].link] += x[q];
  std::vector<double> bags(s.stations.size(), 0.0);
  for (int p = 0; p < model.num_disturbances() && p < waiting_bags.size(); ++p) {
    bags[model.demand().pairs()[p].origin_station] += waiting_bags[p];
  }
  PlantSnapshot snap;
  const auto station_link = [&](int st, bool source) {
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (links[l].station == st &&
          (source ? links[l].role == LinkRole::kSource : links[l].role != LinkRole::kSource)) {
        return l;
      }
    }
    return -1;
  };
  for (int o : s.StationsOfKind(StationKind::kLoading))
    snap.values.push_back(bags[o] + per_link[station_link(o, false)]);
  for (int o : s.StationsOfKind(StationKind::kLoading))
    snap.values.push_back(per_link[station_link(o, true)]);
  for (int c : s.StationsOfKind(StationKind::kDepot)) snap.values.push_back(per_link[station_link(c, false)]);
  for (int e : s.StationsOfKind(StationKind::kStorage)) {
    snap.values.push_back(per_link[station_link(e, false)]);
    snap.ebs_carts += per_link[station_link(e, false)];
  }
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    snap.values.push_back(occupancy[l]);
    const bool storage = links[l].role == LinkRole::kStorage || links[l].role == LinkRole::kDepot ||
                         links[l].role == LinkRole::kOrigin;
    if (!storage && occupancy[l] > snap.max_track_carts)
      snap.max_track_carts = occupancy[l], snap.max_track = links[l].id;
    if (occupancy[l] > model.LinkCapacityCarts(l) + 1e-9) ++snap.tracks_over_capacity;
  }
  return snap;
}

}  // namespace bagflow::model
