#include "mpc/node_heuristics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/node_occupancy.h"

namespace bagflow::mpc {
namespace {

using model::NodeInput;
using model::NodeInputKind;
using model::NodeModel;
using model::NodeStateKind;
using model::Observation;
using network::CartClass;
using network::LinkKind;
using network::StationKind;

// Waiting bags per loading station (Σ_d x^bag_{o,d}) and their sum.
std::vector<double> BagsByStation(const NodeModel& m, const Eigen::VectorXd& x, double* total) {
  std::vector<double> bags(m.scenario().stations.size(), 0.0);
  *total = 0.0;
  for (int i = 0; i < static_cast<int>(m.states().size()); ++i) {
    if (m.states()[i].kind != NodeStateKind::kBagQueue) continue;
    bags[m.states()[i].station] += x[i];
    *total += x[i];
  }
  return bags;
}

int NodeOfStation(const NodeModel& m, int station) {
  const auto& nodes = m.graph().nodes();
  for (int n = 0; n < static_cast<int>(nodes.size()); ++n) {
    if (nodes[n].station == station) return n;
  }
  return -1;
}

// Station policies shared by SOA and static (docs/design.md, "SOA"; docs/design.md, "Static baseline"):
// loading stations load whenever a bag and an empty cart are there (the stack shared over destinations in
// proportion to their bags); the EBS releases a cart once its nominal remaining time reaches the window's
// opening.
void LoadingAndEbsDispatches(const NodeModel& m, const Observation& obs, const model::Forecast& forecast,
                             Eigen::VectorXd* u) {
  const double dt = m.dt_s();
  const auto& inputs = m.inputs();
  const Eigen::VectorXd& x = obs.state;
  std::vector<double> bags_at(m.scenario().stations.size(), 0.0);
  std::vector<double> wanted(inputs.size(), 0.0);
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    const NodeInput& in = inputs[i];
    if (in.kind != NodeInputKind::kDispatch) continue;
    const StationKind kind = m.scenario().stations[in.station].kind;
    if (kind == StationKind::kLoading) {
      const int pair = m.demand().Find(in.station, m.graph().destinations()[in.destination].station);
      const double arriving = forecast.demand.empty() ? 0.0 : forecast.demand.front()[pair] * dt;
      wanted[i] = x[m.BagQueueState(pair)] + arriving;
      bags_at[in.station] += wanted[i];
    } else if (kind == StationKind::kStorage) {
      const int steps = m.graph().NominalStepsFromNode(NodeOfStation(m, in.station), in.destination);
      if (obs.step + steps >= m.DueStep(in.destination)) (*u)[i] = x[in.from_state] / dt;
    }
  }
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    if (wanted[i] <= 0.0) continue;
    const double carts = x[inputs[i].from_state];
    const double share = bags_at[inputs[i].station] > carts ? carts / bags_at[inputs[i].station] : 1.0;
    (*u)[i] = wanted[i] * share / dt;
  }
  for (int i = 0; i < u->size(); ++i) (*u)[i] = std::min((*u)[i], m.u_max_carts_per_s());
}

// The input of `leaving` that enters `link`, or -1.
int InputInto(const NodeModel& m, const std::vector<int>& leaving, int link) {
  for (int i : leaving) {
    if (m.inputs()[i].to_link == link) return i;
  }
  return -1;
}

}  // namespace

double NodeSoaController::ClearanceTime(const Observation& obs, int link) const {
  const network::Link& l = model_.graph().links()[link];
  if (l.kind != LinkKind::kTrack) return 0.0;  // station in-links have no waiting (docs/design.md, "SOA")
  const double q_max = model_.u_max_carts_per_s();
  const double dt = model_.dt_s();
  double queue = 0.0, in_flight = 0.0, weighted = 0.0;
  for (int z = 0; z < static_cast<int>(model_.graph().destinations().size()); ++z) {
    const int p = model_.PairIndex(link, z);
    if (p < 0) continue;
    const int st = model_.link_dests()[p].queue_state;
    if (st >= 0) queue += obs.state[st];
    for (int j = 0; j < static_cast<int>(obs.in_transit.size()); ++j) {
      in_flight += obs.in_transit[j][p];
      weighted += obs.in_transit[j][p] * j;
    }
  }
  // (2.33): the queue's clearance, the mean remaining travel of the flows on the link (steps, × Δt:
  // docs/design.md, "SOA"), and their clearance once they arrive. The in-transit pipeline holds exactly those
  // flows with their arrival.
  const double travelling = in_flight > 0.0 ? dt * weighted / in_flight : 0.0;
  return queue / q_max + travelling + in_flight / q_max;
}

std::vector<double> NodeSoaController::Shares(const Observation& obs, int pair) const {
  return SharesWith(obs, model::NodeOccupancy(model_, obs.state, obs.in_transit), pair);
}

std::vector<double> NodeSoaController::SharesWith(const Observation& obs,
                                                  const model::NodeOccupancy& occupancy, int pair) const {
  const auto& leaving = model_.InputsLeaving(pair);
  const int z = model_.link_dests()[pair].destination;
  const auto& dest = model_.graph().destinations()[z];
  const double dt = model_.dt_s();
  const double t = obs.step * dt;
  std::vector<double> shares(leaving.size(), 0.0);
  double sum = 0.0;
  for (std::size_t c = 0; c < leaving.size(); ++c) {
    const int p = model_.inputs()[leaving[c]].to_link;
    if (occupancy.Room(p) <= 1e-12) continue;  // admission control: nothing into a link without room
    if (model_.Refuses(leaving[c], obs.step)) continue;  // docs/design.md, "Early unloading"
    const double t_lpz = ClearanceTime(obs, p) + model_.graph().NominalStepsFromLink(p, z) * dt;
    const double deviation =
        dest.cart_class == CartClass::kLoaded ? std::abs(t + t_lpz - model_.DueStep(z) * dt) : t_lpz;
    shares[c] = 1.0 / std::max(deviation, dt / 2.0);
    sum += shares[c];
  }
  for (double& s : shares) s = sum > 0.0 ? s / sum : 0.0;
  return shares;
}

model::ControlPlan NodeSoaController::Plan(const Observation& obs, const model::Forecast& forecast) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<int>(model_.inputs().size()));
  LoadingAndEbsDispatches(model_, obs, forecast, &u);
  const double dt = model_.dt_s();
  double total_bags = 0.0;
  const std::vector<double> bags = BagsByStation(model_, obs.state, &total_bags);
  for (int i = 0; i < u.size(); ++i) {  // empties leave by the bag-queue shares, none while no bags wait
    const NodeInput& in = model_.inputs()[i];
    if (in.kind != NodeInputKind::kDispatch || total_bags <= 0.0) continue;
    const StationKind kind = model_.scenario().stations[in.station].kind;
    if (kind != StationKind::kUnloading && kind != StationKind::kDepot) continue;
    const int o = model_.graph().destinations()[in.destination].station;
    u[i] = std::min(model_.u_max_carts_per_s(), obs.state[in.from_state] * bags[o] / total_bags / dt);
  }
  const model::NodeOccupancy occupancy(model_, obs.state, obs.in_transit);
  for (int p = 0; p < static_cast<int>(model_.link_dests().size()); ++p) {
    const auto& leaving = model_.InputsLeaving(p);
    if (leaving.empty()) continue;
    const std::vector<double> shares = SharesWith(obs, occupancy, p);
    for (std::size_t c = 0; c < leaving.size(); ++c) u[leaving[c]] = shares[c] * model_.u_max_carts_per_s();
  }
  model::ControlPlan plan;
  plan.first_step = obs.step;
  plan.inputs = {u};
  plan.info.objective = std::numeric_limits<double>::quiet_NaN();
  return plan;
}

model::ControlPlan NodeStaticController::Plan(const Observation& obs, const model::Forecast& forecast) {
  const auto& graph = model_.graph();
  const double dt = model_.dt_s();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<int>(model_.inputs().size()));
  LoadingAndEbsDispatches(model_, obs, forecast, &u);
  const model::NodeOccupancy occupancy(model_, obs.state, obs.in_transit);

  // Empties: to the loading station with the most waiting bags per empty cart already heading there.
  double total_bags = 0.0;
  const std::vector<double> bags = BagsByStation(model_, obs.state, &total_bags);
  std::vector<double> heading(model_.scenario().stations.size(), 0.0);
  for (int p = 0; p < static_cast<int>(model_.link_dests().size()); ++p) {
    const auto& ld = model_.link_dests()[p];
    if (graph.destinations()[ld.destination].cart_class != CartClass::kEmpty) continue;
    double carts = ld.queue_state >= 0 ? obs.state[ld.queue_state] : 0.0;
    for (const auto& slot : obs.in_transit) carts += slot[p];
    heading[graph.destinations()[ld.destination].station] += carts;
  }
  int best = -1;
  double best_ratio = 0.0;
  for (int o : model_.scenario().StationsOfKind(StationKind::kLoading)) {
    const double ratio = bags[o] / std::max(heading[o], 1e-9);
    if (bags[o] > 0.0 && (best < 0 || ratio > best_ratio)) best = o, best_ratio = ratio;
  }
  for (int i = 0; i < u.size(); ++i) {
    const NodeInput& in = model_.inputs()[i];
    if (in.kind != NodeInputKind::kDispatch || best < 0) continue;
    const StationKind kind = model_.scenario().stations[in.station].kind;
    if ((kind == StationKind::kUnloading || kind == StationKind::kDepot) &&
        graph.destinations()[in.destination].station == best) {
      u[i] = std::min(model_.u_max_carts_per_s(), obs.state[in.from_state] / dt);
    }
  }

  // Routes: the shortest route's next link; into the EBS instead when the cart would arrive before the
  // window.
  for (int p = 0; p < static_cast<int>(model_.link_dests().size()); ++p) {
    const auto& leaving = model_.InputsLeaving(p);
    if (leaving.empty()) continue;
    const auto& ld = model_.link_dests()[p];
    const auto& dest = graph.destinations()[ld.destination];
    const std::vector<int> route = graph.ShortestRoute(ld.link, ld.destination);
    if (route.size() < 2) continue;
    int chosen = InputInto(model_, leaving, route[1]);
    if (dest.cart_class == CartClass::kLoaded &&
        obs.step + graph.NominalStepsFromLink(route[1], ld.destination) < model_.DueStep(ld.destination)) {
      for (int i : leaving) {
        const network::Link& to = graph.links()[model_.inputs()[i].to_link];
        if (to.kind == LinkKind::kStationIn &&
            model_.scenario().stations[to.station].kind == StationKind::kStorage) {
          chosen = i;
        }
      }
    }
    if (chosen >= 0 && model_.Refuses(chosen, obs.step)) {
      // docs/design.md, "Early unloading": the station refuses the cart; the EBS, else round again.
      std::vector<int> candidates;
      for (int i : leaving) {
        if (!model_.Refuses(i, obs.step) && occupancy.Room(model_.inputs()[i].to_link) > 1e-12)
          candidates.push_back(i);
      }
      chosen = model::EarlyDetour(model_, candidates);
    }
    if (chosen >= 0 && occupancy.Room(model_.inputs()[chosen].to_link) > 1e-12) {
      u[chosen] = model_.u_max_carts_per_s();
    }
  }
  model::ControlPlan plan;
  plan.first_step = obs.step;
  plan.inputs = {u};
  plan.info.objective = std::numeric_limits<double>::quiet_NaN();
  return plan;
}

}  // namespace bagflow::mpc
