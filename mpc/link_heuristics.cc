#include "mpc/link_heuristics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/link_plant.h"

namespace bagflow::mpc {

using model::LinkInputKind;
using model::LinkStateKind;
using network::LinkRole;

LinkHeuristic::LinkHeuristic(const model::LinkModel& model) : model_(model) {
  routes_from_.assign(model.num_queue_states(), {});
  for (int i = 0; i < model.num_inputs(); ++i) {
    if (model.inputs()[i].kind == LinkInputKind::kRoute)
      routes_from_[model.inputs()[i].from_state].push_back(i);
  }
}

double LinkHeuristic::Room(const std::vector<double>& occupancy, int link) const {
  return model_.LinkCapacityCarts(link) - occupancy[link];
}

double LinkHeuristic::NominalSeconds(int link, int destination) const {
  return model_.graph().NominalStepsFromLink(link, destination) * model_.dt_s();
}

bool LinkHeuristic::IsEbs(int link) const { return model_.graph().links()[link].role == LinkRole::kStorage; }

bool LinkHeuristic::EbsMayRelease(int step, int ebs_link, int destination) const {
  const auto& dest = model_.graph().destinations()[destination];
  const double open_s = model_.scenario().stations[dest.station].window->open_s;
  const double remaining_s =
      NominalSeconds(ebs_link, destination) - model_.graph().links()[ebs_link].delay_steps * model_.dt_s();
  return step * model_.dt_s() + remaining_s >= open_s;
}

std::vector<double> LinkHeuristic::BagsByStation(const model::Observation& obs) const {
  std::vector<double> bags(model_.scenario().stations.size(), 0.0);
  for (int q = 0; q < model_.num_queue_states(); ++q) {
    const model::LinkState& st = model_.states()[q];
    if (st.kind == LinkStateKind::kBags) bags[model_.graph().links()[st.link].station] += obs.state[q];
  }
  return bags;
}

model::ControlPlan LinkHeuristic::Plan(const model::Observation& obs, const model::Forecast& /*forecast*/) {
  const double dt = model_.dt_s();
  const double u_max = model_.scenario().controller.u_max_carts_per_s;
  const std::vector<double> occupancy = model::LinkOccupancyOf(model_, obs);
  // What each queue can send this step: its carts plus the flows arriving now, u(k − τ) (4.35).
  Eigen::VectorXd available = obs.state;
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const model::LinkInput& in = model_.inputs()[i];
    available[in.to_state] += dt * obs.past_inputs[in.delay_steps - 1][i];
  }
  available = available.cwiseMax(0.0);  // rounding can leave −1e-17
  std::vector<double> per_link(model_.graph().links().size(), 0.0);
  for (int q = 0; q < model_.num_queue_states(); ++q) {
    if (!routes_from_[q].empty()) per_link[model_.states()[q].link] += available[q];
  }
  Eigen::VectorXd u = Eigen::VectorXd::Zero(model_.num_inputs());
  std::vector<int> dispatches;
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const model::LinkInput& in = model_.inputs()[i];
    if (in.kind == LinkInputKind::kUnload) u[i] = std::min(u_max, available[in.from_state] / dt);
    if (in.kind == LinkInputKind::kDispatch) dispatches.push_back(i);
  }
  for (int q = 0; q < model_.num_queue_states(); ++q) {
    const auto& routes = routes_from_[q];
    if (routes.empty() || available[q] <= 1e-12) continue;
    const model::LinkState& st = model_.states()[q];
    if (IsEbs(st.link) && !EbsMayRelease(obs.step, st.link, st.destination)) continue;
    // (4.43): the link's outflow u_max shared over its destinations by what they have.
    const double rate = std::min(available[q] / dt, u_max * available[q] / per_link[st.link]);
    const std::vector<double> shares = RouteShares(obs, occupancy, q, routes);
    for (std::size_t c = 0; c < routes.size(); ++c) u[routes[c]] = rate * shares[c];
  }
  const std::vector<double> rates = Dispatches(obs, occupancy, dispatches);
  for (std::size_t c = 0; c < dispatches.size(); ++c) u[dispatches[c]] = rates[c];
  model::ControlPlan plan;
  plan.first_step = obs.step;
  plan.inputs = {u};
  plan.info.objective = std::numeric_limits<double>::quiet_NaN();
  return plan;
}

double LinkSoaController::ClearanceTime(const model::Observation& obs, int link) const {
  const double q_max = model_.scenario().controller.u_max_carts_per_s;
  const double dt = model_.dt_s();
  double queue = 0.0, in_flight = 0.0, weighted = 0.0;
  for (int q = 0; q < model_.num_queue_states(); ++q) {
    if (model_.states()[q].link == link) queue += obs.state[q];
  }
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const model::LinkInput& in = model_.inputs()[i];
    if (in.to_link != link) continue;
    for (int lag = 1; lag <= in.delay_steps; ++lag) {
      const double carts = dt * obs.past_inputs[lag - 1][i];
      in_flight += carts;
      weighted += carts * (in.delay_steps - lag);  // steps still to travel
    }
  }
  // (2.33), the middle term in steps × Δt (docs/design.md, "SOA").
  return queue / q_max + (in_flight > 0.0 ? dt * weighted / in_flight : 0.0) + in_flight / q_max;
}

std::vector<double> LinkSoaController::RouteShares(const model::Observation& obs,
                                                   const std::vector<double>& occupancy, int from_state,
                                                   const std::vector<int>& routes) const {
  const double dt = model_.dt_s();
  const int d = model_.states()[from_state].destination;
  const double open_s = model_.scenario().stations[model_.graph().destinations()[d].station].window->open_s;
  std::vector<double> shares(routes.size(), 0.0);
  double sum = 0.0;
  for (std::size_t c = 0; c < routes.size(); ++c) {
    const int y = model_.inputs()[routes[c]].to_link;
    if (Room(occupancy, y) <= 1e-9) continue;  // admission control
    const double t_y = IsEbs(y) ? 0.0 : ClearanceTime(obs, y);
    const double deviation = std::abs(obs.step * dt + t_y + NominalSeconds(y, d) - open_s);
    shares[c] = 1.0 / std::max(deviation, dt / 2.0);
    sum += shares[c];
  }
  for (double& s : shares) s = sum > 0.0 ? s / sum : 0.0;
  return shares;
}

std::vector<double> LinkSoaController::Dispatches(const model::Observation& obs,
                                                  const std::vector<double>& occupancy,
                                                  const std::vector<int>& inputs) const {
  const std::vector<double> bags = BagsByStation(obs);
  double total = 0.0;
  for (double b : bags) total += b;
  std::vector<double> rates(inputs.size(), 0.0);
  if (total <= 0.0) return rates;  // none while no bags wait
  const double u_max = model_.scenario().controller.u_max_carts_per_s;
  const double cds = std::min(u_max, obs.state[model_.cds_state()] / model_.dt_s());
  for (std::size_t c = 0; c < inputs.size(); ++c) {
    const int s = model_.inputs()[inputs[c]].to_link;
    if (Room(occupancy, s) <= 1e-9) continue;
    rates[c] = cds * bags[model_.graph().links()[s].station] / total;
  }
  return rates;
}

LinkStaticController::LinkStaticController(const model::LinkModel& model) : LinkHeuristic(model) {
  // The way to the EBS: Bellman–Ford over the loaded successors, from each link to the EBS link.
  const auto& graph = model.graph();
  const int n = static_cast<int>(graph.links().size());
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  next_to_ebs_.assign(n, -1);
  for (int l = 0; l < n; ++l) {
    if (IsEbs(l)) dist[l] = 0.0;
  }
  for (int round = 0; round < n; ++round) {
    for (int l = 0; l < n; ++l) {
      for (int p : graph.Successors(l, network::CartClass::kLoaded)) {
        if (dist[p] + graph.links()[p].delay_steps < dist[l] && !IsEbs(l)) {
          dist[l] = dist[p] + graph.links()[p].delay_steps;
          next_to_ebs_[l] = p;
        }
      }
    }
  }
}

std::vector<double> LinkStaticController::RouteShares(const model::Observation& obs,
                                                      const std::vector<double>& occupancy, int from_state,
                                                      const std::vector<int>& routes) const {
  const auto& graph = model_.graph();
  const model::LinkState& st = model_.states()[from_state];
  const double open_s =
      model_.scenario().stations[graph.destinations()[st.destination].station].window->open_s;
  const std::vector<int> route = graph.ShortestRoute(st.link, st.destination);
  std::vector<double> shares(routes.size(), 0.0);
  if (route.size() < 2) return shares;
  int next = route[1];
  const bool early = obs.step * model_.dt_s() + NominalSeconds(next, st.destination) < open_s;
  if (early && !IsEbs(st.link) && next_to_ebs_[st.link] >= 0) next = next_to_ebs_[st.link];
  for (std::size_t c = 0; c < routes.size(); ++c) {
    if (model_.inputs()[routes[c]].to_link == next && Room(occupancy, next) > 1e-9) shares[c] = 1.0;
  }
  return shares;
}

std::vector<double> LinkStaticController::Dispatches(const model::Observation& obs,
                                                     const std::vector<double>& occupancy,
                                                     const std::vector<int>& inputs) const {
  const std::vector<double> bags = BagsByStation(obs);
  std::vector<double> rates(inputs.size(), 0.0);
  int best = -1;
  double best_ratio = 0.0;
  for (std::size_t c = 0; c < inputs.size(); ++c) {
    const int s = model_.inputs()[inputs[c]].to_link;
    const double b = bags[model_.graph().links()[s].station];
    const double ratio = b / std::max(occupancy[s], 1e-9);  // waiting bags per empty cart heading there
    if (b > 0.0 && Room(occupancy, s) > 1e-9 && (best < 0 || ratio > best_ratio))
      best = static_cast<int>(c), best_ratio = ratio;
  }
  const double u_max = model_.scenario().controller.u_max_carts_per_s;
  if (best >= 0) rates[best] = std::min(u_max, obs.state[model_.cds_state()] / model_.dt_s());
  return rates;
}

}  // namespace bagflow::mpc
