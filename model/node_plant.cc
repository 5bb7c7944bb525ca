#include "model/node_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "model/node_limits.h"
#include "model/node_occupancy.h"

namespace bagflow::model {
namespace {

using network::LinkKind;
using network::StationKind;

// Scales the entries `indices` of `amounts` down so that their sum is at most `limit`; returns what was cut.
double CapSum(const std::vector<int>& indices, double limit, Eigen::VectorXd* amounts) {
  double sum = 0.0;
  for (int i : indices) sum += (*amounts)[i];
  if (sum <= limit || sum <= 0.0) return 0.0;
  const double f = std::max(0.0, limit) / sum;
  for (int i : indices) (*amounts)[i] *= f;
  return sum - std::max(0.0, limit);
}

}  // namespace

int NodePlant::DemandPairOf(int station, int destination) const {
  const int pair = model_.demand().Find(station, model_.graph().destinations()[destination].station);
  BAGFLOW_ASSERT(pair >= 0, "station {} has no demand pair for destination {}", station, destination);
  return pair;
}

NodePlant::NodePlant(const NodeModel& model) : model_(model), limits_(NodeLimitsOf(model)) {
  const network::Scenario& s = model.scenario();
  x_ = Eigen::VectorXd::Zero(static_cast<int>(model.states().size()));
  for (const auto& [id, carts] : s.carts.initial_by_station) {
    const int st = model.StackState(s.StationIndex(id));
    BAGFLOW_ASSERT(st >= 0, "station '{}' has no stack for its initial carts", id);
    x_[st] += carts;
  }
  const Eigen::VectorXd bags = InitialBags(s, model.demand());
  for (int i = 0; i < static_cast<int>(model.states().size()); ++i) {
    if (model.states()[i].kind == NodeStateKind::kBagQueue) x_[i] = bags[model.states()[i].demand_pair];
  }
  bags_arrived_ = bags.sum();
  transit_.assign(model.max_delay_steps() + 1,
                  Eigen::VectorXd::Zero(static_cast<int>(model.link_dests().size())));
  capacity_factor_.assign(model.graph().links().size(), 1.0);
  closed_.assign(model.graph().links().size(), false);
  outage_.assign(s.stations.size(), false);
}

Observation NodePlant::Observe() const {
  Observation o;
  o.view = network::View::kNode;
  o.step = step_;
  o.time_s = step_ * model_.dt_s();
  o.state = x_;
  o.in_transit = transit_;
  return o;
}

int NodePlant::LinkOfTrack(int track) const {
  const auto& links = model_.graph().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].track == track) return l;
  }
  BAGFLOW_ASSERT(false, "track {} has no link", track);
  return -1;
}

void NodePlant::SetTrackCapacityFactor(int track, double factor) {
  BAGFLOW_ASSERT(factor >= 0.0);
  capacity_factor_[LinkOfTrack(track)] = factor;
}

void NodePlant::SetTrackClosed(int track, bool closed) { closed_[LinkOfTrack(track)] = closed; }

void NodePlant::SetStationOutage(int station, bool out) {
  BAGFLOW_ASSERT(station >= 0 && station < static_cast<int>(outage_.size()));
  outage_[station] = out;
}

double NodePlant::TrackQueue(int link) const { return NodeOccupancy(model_, x_, transit_).Queue(link); }

double NodePlant::TrackCarts(int link) const { return NodeOccupancy(model_, x_, transit_).Carts(link); }

double NodePlant::CartsTotal() const {
  double carts = 0.0;
  for (int i = 0; i < static_cast<int>(model_.states().size()); ++i) {
    if (model_.states()[i].kind != NodeStateKind::kBagQueue) carts += x_[i];
  }
  for (const Eigen::VectorXd& slot : transit_) carts += slot.sum();
  return carts;
}

double NodePlant::BagsInSystem() const {
  const auto& dests = model_.graph().destinations();
  double bags = 0.0;
  for (int i = 0; i < static_cast<int>(model_.states().size()); ++i) {
    const NodeState& st = model_.states()[i];
    const bool loaded_cart =
        st.destination >= 0 && dests[st.destination].cart_class == network::CartClass::kLoaded;
    if (st.kind == NodeStateKind::kBagQueue || (st.kind != NodeStateKind::kStack && loaded_cart))
      bags += x_[i];
  }
  for (int p = 0; p < static_cast<int>(model_.link_dests().size()); ++p) {
    if (dests[model_.link_dests()[p].destination].cart_class != network::CartClass::kLoaded) continue;
    for (const Eigen::VectorXd& slot : transit_) bags += slot[p];
  }
  return bags;
}

// Carts arriving at the end of virtual in-links enter their stack ((2.5), (2.9)) or EBS queue (2.13); at an
// unloading station that is the delivery of the bag.
void NodePlant::ReceiveAtStations(const Eigen::VectorXd& arrivals, PlantStep* report) {
  for (int p = 0; p < static_cast<int>(model_.link_dests().size()); ++p) {
    if (arrivals[p] == 0.0) continue;
    const LinkDest& ld = model_.link_dests()[p];
    const network::Link& link = model_.graph().links()[ld.link];
    if (link.kind != LinkKind::kStationIn) continue;
    const StationKind kind = model_.scenario().stations[link.station].kind;
    x_[model_.ReceivingState(p)] += arrivals[p];
    if (kind == StationKind::kUnloading) {
      report->delivered_bags[ld.destination] += arrivals[p];
      bags_delivered_ += arrivals[p];
    }
  }
}

// Requested amounts (carts this step) per input, clipped to [0, u_max], to what is there, and to each track's
// discharge limit (docs/lp-mpc.md). Flows arriving at the end of a virtual out-link must go on: they are
// split by the commanded shares (the shortest route when none is commanded).
Eigen::VectorXd NodePlant::Requests(const Eigen::VectorXd& u, const Eigen::VectorXd& arrivals,
                                    const Eigen::VectorXd& demand_bags_per_s, PlantStep* report) const {
  const double dt = model_.dt_s();
  const double u_max = model_.u_max_carts_per_s();
  const auto& inputs = model_.inputs();
  Eigen::VectorXd r(static_cast<int>(inputs.size()));
  for (int i = 0; i < r.size(); ++i) {
    r[i] = std::clamp(u[i], 0.0, u_max) * dt;
    report->unavailable_carts += std::max(0.0, u[i] - u_max) * dt;
  }
  // docs/design.md, "Early unloading": a refusing station's in-link takes none of its carts before the
  // window opens; they wait at the track's end (what an out-link's end cannot pass on returns to its stack).
  const auto refuse_early = [&] {
    for (int i = 0; i < r.size(); ++i) {
      if (!model_.Refuses(i, step_)) continue;
      report->unavailable_carts += r[i];
      r[i] = 0.0;
    }
  };
  refuse_early();
  // Dispatches: a loading station's per destination are bounded by its bags (2.4); all of a stack's or EBS
  // queue's by its carts ((2.3), (2.8), (2.12)).
  for (int i = 0; i < r.size(); ++i) {
    if (inputs[i].kind != NodeInputKind::kDispatch) continue;
    if (model_.scenario().stations[inputs[i].station].kind != StationKind::kLoading) continue;
    const int pair = DemandPairOf(inputs[i].station, inputs[i].destination);
    const double bags = x_[model_.BagQueueState(pair)] + dt * demand_bags_per_s[pair];
    report->unavailable_carts += std::max(0.0, r[i] - bags);
    r[i] = std::min(r[i], bags);
  }
  for (int s = 0; s < static_cast<int>(model_.states().size()); ++s) {
    const auto& from = model_.DispatchesFrom(s);
    if (!from.empty()) report->unavailable_carts += CapSum(from, x_[s], &r);
  }
  // Routes from track ends: bounded by the queue plus this step's arrivals (2.16), and in total by u_max.
  std::vector<std::vector<int>> by_track(model_.graph().links().size());
  for (int p = 0; p < static_cast<int>(model_.link_dests().size()); ++p) {
    const LinkDest& ld = model_.link_dests()[p];
    const auto& leaving = model_.InputsLeaving(p);
    if (ld.queue_state >= 0) {
      report->unavailable_carts += CapSum(leaving, x_[ld.queue_state] + arrivals[p], &r);
      by_track[ld.link].insert(by_track[ld.link].end(), leaving.begin(), leaving.end());
      continue;
    }
    if (leaving.empty()) continue;
    double shares = 0.0;
    for (int i : leaving) shares += r[i];
    for (int i : leaving) r[i] = shares > 0.0 ? arrivals[p] * r[i] / shares : 0.0;
    if (shares <= 0.0 && arrivals[p] > 0.0) {
      const std::vector<int> route = model_.graph().ShortestRoute(ld.link, ld.destination);
      for (int i : leaving) {
        if (route.size() > 1 && inputs[i].to_link == route[1]) r[i] = arrivals[p];
      }
    }
  }
  refuse_early();  // the shortest route of an out-link's arrivals may be the refusing in-link
  // Each track's end within its discharge limit (u_max; with a calibration its saturation flow), and the
  // calibration's groups and yields within theirs (model/node_limits.h): what they cut from an out-link's
  // end returns to its stack in Apply, as blocked flow there does.
  const NodeLimits& limits = limits_;
  for (std::size_t l = 0; l < by_track.size(); ++l) {
    if (!by_track[l].empty())
      report->unavailable_carts += CapSum(by_track[l], limits.discharge_carts_per_s[l] * dt, &r);
  }
  for (const NodeInputGroup& group : limits.groups)
    report->unavailable_carts += CapSum(group.inputs, group.limit_carts_per_s * dt, &r);
  // A priority merge's minor passes what its major leaves it (the major keeps its flow: it has the right of
  // way).
  for (const NodeYieldRow& yield : limits.yields) {
    double major = 0.0;
    for (int i : yield.major) major += r[i];
    report->unavailable_carts += CapSum(yield.minor, yield.MinorLimit(major / dt) * dt, &r);
  }
  // Faults: a closed track's carts wait; a station out of service dispatches nothing.
  for (int i = 0; i < r.size(); ++i) {
    const NodeInput& in = inputs[i];
    if ((in.kind == NodeInputKind::kDispatch && outage_[in.station]) ||
        (in.kind == NodeInputKind::kRoute && closed_[in.from_link])) {
      report->blocked_carts += r[i];
      r[i] = 0.0;
    }
  }
  return r;
}

// Scales the requests into each link down to its room; the cut is blocked flow.
void NodePlant::Admit(const std::vector<double>& room, Eigen::VectorXd* amounts, PlantStep* report) const {
  std::vector<std::vector<int>> into(room.size());
  for (int i = 0; i < amounts->size(); ++i) into[model_.inputs()[i].to_link].push_back(i);
  for (int l = 0; l < static_cast<int>(room.size()); ++l) {
    if (!into[l].empty() && std::isfinite(room[l]))
      report->blocked_carts += CapSum(into[l], room[l], amounts);
  }
}

void NodePlant::Apply(const Eigen::VectorXd& admitted, const Eigen::VectorXd& arrivals,
                      const std::vector<int>& delays, const Eigen::VectorXd& demand_bags_per_s) {
  const auto& inputs = model_.inputs();
  const auto& pairs = model_.link_dests();
  const double dt = model_.dt_s();
  // (2.4): bags arrive.
  for (int i = 0; i < static_cast<int>(model_.states().size()); ++i) {
    const NodeState& st = model_.states()[i];
    if (st.kind != NodeStateKind::kBagQueue) continue;
    x_[i] += dt * demand_bags_per_s[st.demand_pair];
    bags_arrived_ += dt * demand_bags_per_s[st.demand_pair];
  }
  // (2.16): a track queue gains this step's arrivals.
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    if (pairs[p].queue_state >= 0) x_[pairs[p].queue_state] += arrivals[p];
  }
  Eigen::VectorXd left_out_link = arrivals;  // what remains at out-link ends returns to its stack
  for (int i = 0; i < admitted.size(); ++i) {
    const NodeInput& in = inputs[i];
    const double a = admitted[i];
    if (a == 0.0) continue;
    if (in.kind == NodeInputKind::kDispatch) {
      x_[in.from_state] -= a;
      const auto& st = model_.scenario().stations[in.station];
      if (st.kind == StationKind::kLoading)
        x_[model_.BagQueueState(DemandPairOf(in.station, in.destination))] -= a;
    } else if (in.from_state >= 0) {
      x_[in.from_state] -= a;
    } else {
      left_out_link[in.from_pair] -= a;
    }
    // (2.15): the flow enters with the travel time fixed at entry.
    transit_[delays[in.to_link]][in.to_pair] += a;
  }
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    const network::Link& link = model_.graph().links()[pairs[p].link];
    if (link.kind != LinkKind::kStationOut || left_out_link[p] <= 1e-15) continue;
    // No room after the out-link: the cart waits in the stack it came from (docs/design.md, "Plants enforce
    // capacity").
    const auto& st = model_.scenario().stations[link.station];
    const double back = left_out_link[p];
    for (int i : model_.InputsEntering(p)) {
      if (inputs[i].kind != NodeInputKind::kDispatch) continue;
      x_[inputs[i].from_state] += back;
      if (st.kind == StationKind::kLoading) {
        x_[model_.BagQueueState(DemandPairOf(link.station, pairs[p].destination))] += back;
      }
      break;  // one dispatch per (out-link, destination)
    }
  }
}

PlantStep NodePlant::Step(const Eigen::VectorXd& u, const Eigen::VectorXd& demand_bags_per_s) {
  const int num_inputs = static_cast<int>(model_.inputs().size());
  BAGFLOW_ASSERT(u.size() == num_inputs, "input size {} != {}", u.size(), num_inputs);
  BAGFLOW_ASSERT(demand_bags_per_s.size() == model_.demand().size(), "demand size {} != {}",
                 demand_bags_per_s.size(), model_.demand().size());
  BAGFLOW_ASSERT(u.allFinite() && demand_bags_per_s.allFinite() && demand_bags_per_s.minCoeff() >= 0.0,
                 "inputs and demand must be finite and demand non-negative");
  PlantStep report;
  report.delivered_bags = Eigen::VectorXd::Zero(static_cast<int>(model_.graph().destinations().size()));

  // Room and travel times are fixed by the state at the start of the step.
  const NodeOccupancy occupancy(model_, x_, transit_);
  const int num_links = static_cast<int>(model_.graph().links().size());
  std::vector<double> room(num_links);
  std::vector<int> delays(num_links);
  for (int l = 0; l < num_links; ++l) {
    const network::Link& link = model_.graph().links()[l];
    const bool out_of_service =
        closed_[l] || (link.kind == network::LinkKind::kStationIn && outage_[link.station]);
    room[l] = out_of_service ? 0.0 : occupancy.Room(l, capacity_factor_[l]);
    delays[l] = model_.TravelSteps(l, occupancy.Queue(l));
  }

  const Eigen::VectorXd arrivals = transit_.front();
  ReceiveAtStations(arrivals, &report);
  Eigen::VectorXd amounts = Requests(u, arrivals, demand_bags_per_s, &report);
  Admit(room, &amounts, &report);
  Apply(amounts, arrivals, delays, demand_bags_per_s);
  report.realised_inputs = amounts / model_.dt_s();
  CountMovedCarts(&report);

  transit_.erase(transit_.begin());
  transit_.push_back(Eigen::VectorXd::Zero(static_cast<int>(model_.link_dests().size())));
  ++step_;
  return report;
}

// Carts that entered a link (gridlock detection), and the metres of those entering tracks, loaded apart.
void NodePlant::CountMovedCarts(PlantStep* report) const {
  const auto& graph = model_.graph();
  const auto to = [&](int i) -> const network::Link& { return graph.links()[model_.inputs()[i].to_link]; };
  model::CountMovedCarts(
      model_.dt_s(), [&](int i) { return to(i).kind == LinkKind::kTrack ? to(i).length_m : 0.0; },
      [&](int i) {
        return graph.destinations()[model_.inputs()[i].destination].cart_class == network::CartClass::kLoaded;
      },
      report);
}

std::vector<std::string> NodePlant::RecordColumns() const {
  const network::Scenario& s = model_.scenario();
  std::vector<std::string> columns;
  for (int o : s.StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("bag[{}]", s.stations[o].id));
  for (int st = 0; st < static_cast<int>(s.stations.size()); ++st) {
    if (model_.StackState(st) >= 0) columns.push_back(fmt::format("stack[{}]", s.stations[st].id));
  }
  for (int e : s.StationsOfKind(StationKind::kStorage))
    columns.push_back(fmt::format("ebs[{}]", s.stations[e].id));
  for (const network::Track& t : s.tracks) columns.push_back(fmt::format("track[{}]", t.id));
  return columns;
}

PlantSnapshot NodePlant::Snapshot() const {
  const network::Scenario& s = model_.scenario();
  const NodeOccupancy occupancy(model_, x_, transit_);
  PlantSnapshot snap;
  std::vector<double> bags(s.stations.size(), 0.0), ebs(s.stations.size(), 0.0);
  for (int i = 0; i < static_cast<int>(model_.states().size()); ++i) {
    const NodeState& st = model_.states()[i];
    if (st.kind == NodeStateKind::kBagQueue) bags[st.station] += x_[i];
    if (st.kind == NodeStateKind::kEbsQueue) ebs[st.station] += x_[i];
  }
  for (int o : s.StationsOfKind(StationKind::kLoading)) snap.values.push_back(bags[o]);
  for (int st = 0; st < static_cast<int>(s.stations.size()); ++st) {
    if (model_.StackState(st) >= 0) snap.values.push_back(x_[model_.StackState(st)]);
  }
  for (int e : s.StationsOfKind(StationKind::kStorage)) {
    snap.values.push_back(ebs[e]);
    snap.ebs_carts += ebs[e];
  }
  const auto& links = model_.graph().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].kind != LinkKind::kTrack) continue;
    const double carts = occupancy.Carts(l);
    snap.values.push_back(carts);
    if (carts > snap.max_track_carts) snap.max_track_carts = carts, snap.max_track = links[l].id;
    if (carts > links[l].capacity_carts + 1e-9) ++snap.tracks_over_capacity;
  }
  snap.carts_total = CartsTotal();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) snap.carts_to_move += occupancy.Carts(l);
  return snap;
}

}  // namespace bagflow::model
