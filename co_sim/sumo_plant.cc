#include "co_sim/sumo_plant.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "model/demand.h"
#include "model/node_occupancy.h"

namespace bagflow::co_sim {
namespace {

using model::NodeInputKind;
using model::NodeStateKind;
using network::LinkKind;
using network::StationKind;
using sumo_bridge::CartPlace;
using sumo_bridge::CommandStatus;

constexpr double kEps = 1e-9;

sumo_bridge::ExportResult ExportFor(const model::NodeModel& model, const SumoPlantOptions& options) {
  sumo_bridge::ExportOptions o;
  o.output_dir = options.work_dir;
  o.station_exit_priority = options.station_exit_priority;
  std::filesystem::create_directories(options.work_dir);
  return sumo_bridge::ExportSumo(model.scenario(), model.graph(), o);
}

sumo_bridge::SumoSession StartSession(const sumo_bridge::ExportResult& exported, int seed) {
  sumo_bridge::SumoSessionOptions o;
  o.config_path = exported.config_path;
  o.seed = seed;
  return sumo_bridge::SumoSession::Start(o);
}

sumo_bridge::GridlockOptions DetectorOptions(const network::Scenario& s) {
  sumo_bridge::GridlockOptions o;
  o.timeout_s = s.plant.gridlock_s;
  return o;
}

}  // namespace

SumoNodePlant::SumoNodePlant(const model::NodeModel& model, const SumoPlantOptions& options)
    : model_(model),
      scenario_(model.scenario()),
      graph_(model.graph()),
      exported_(ExportFor(model, options)),
      session_(StartSession(exported_, options.seed)),
      detector_(DetectorOptions(model.scenario())) {
  fleet_ = std::make_unique<sumo_bridge::SumoFleet>(session_, scenario_, exported_);
  if (!fleet_->StepUntilSpawned(options.spawn_limit_s)) {
    throw core::RuntimeError(
        fmt::format("SUMO plant: the fleet of {} carts did not spawn within {} s of SUMO time",
                    fleet_->size(), options.spawn_limit_s));
  }
  t0_s_ = session_.time_s();
  substeps_ = std::max(1, static_cast<int>(std::lround(model.dt_s() / session_.step_length_s())));
  const int num_links = static_cast<int>(graph_.links().size());
  const int num_stations = static_cast<int>(scenario_.stations.size());
  const int num_dest = static_cast<int>(graph_.destinations().size());
  carts_.resize(fleet_->size());
  for (int c = 0; c < fleet_->size(); ++c)
    carts_[c].station = scenario_.StationIndex(fleet_->carts()[c].station);
  for (int st = 0; st < num_stations; ++st) {
    in_link_.push_back(graph_.LinkIndex(scenario_.stations[st].id + ".in"));
    out_link_.push_back(graph_.LinkIndex(scenario_.stations[st].id + ".out"));
    server_free_in_.emplace_back(std::max(1, scenario_.stations[st].servers), 0.0);
    server_free_out_.emplace_back(std::max(1, scenario_.stations[st].servers), 0.0);
  }
  ebs_state_.assign(num_stations, std::vector<int>(num_dest, -1));
  for (int i = 0; i < static_cast<int>(model.states().size()); ++i) {
    const model::NodeState& st = model.states()[i];
    if (st.kind == NodeStateKind::kEbsQueue) ebs_state_[st.station][st.destination] = i;
  }
  edge_length_.assign(num_links, 0.0);
  for (const sumo_bridge::ExportedEdge& e : exported_.edges) {
    if (const int l = graph_.LinkIndex(e.id); l >= 0) edge_length_[l] = e.length_m;
  }
  closed_.assign(num_links, false);
  capacity_factor_.assign(num_links, 1.0);
  outage_.assign(num_stations, false);
  track_entries_.assign(scenario_.tracks.size(), 0);
  const int num_inputs = static_cast<int>(model.inputs().size());
  dispatch_credit_.assign(num_inputs, 0.0);
  route_credit_.assign(num_inputs, 0.0);
  // Route inputs SUMO can realise: the export's connections (the graph may allow more, e.g. a U-turn).
  exported_route_.assign(num_inputs, true);
  for (int i = 0; i < num_inputs; ++i) {
    const model::NodeInput& in = model.inputs()[i];
    if (in.kind != NodeInputKind::kRoute) continue;
    const sumo_bridge::ExportedConnection con{graph_.links()[in.from_link].id, graph_.links()[in.to_link].id};
    exported_route_[i] = std::binary_search(exported_.connections.begin(), exported_.connections.end(), con);
  }
  u_ = Eigen::VectorXd::Zero(num_inputs);
  const int num_pairs = model.demand().size();
  waiting_.assign(num_pairs, {});
  demand_integral_.assign(num_pairs, 0.0);
  released_.assign(num_pairs, 0);
  // Bags waiting at t = 0: the whole bags of the initial amounts (the fraction counts towards the demand).
  const Eigen::VectorXd initial = model::InitialBags(scenario_, model.demand());
  ReleaseBags(initial / model.dt_s());
  for (BagRecord& b : bags_) b.arrival_s = 0.0;
}

SumoNodePlant::~SumoNodePlant() {
  fleet_.reset();
  session_.Close();
}

double SumoNodePlant::Now() const { return std::round((session_.time_s() - t0_s_) * 1e6) / 1e6; }

// Rates → single bags (SPEC §7.2): the per-pair integral of the demand releases a bag each time it passes a
// whole number (within 1e-9), at the time within the step it does so.
void SumoNodePlant::ReleaseBags(const Eigen::VectorXd& demand_bags_per_s) {
  const double dt = model_.dt_s();
  const double t_k = step_ * dt;
  for (int i = 0; i < demand_bags_per_s.size(); ++i) {
    const double q = std::max(0.0, demand_bags_per_s[i]);
    const double before = demand_integral_[i];
    demand_integral_[i] += q * dt;
    while (released_[i] + 1 <= demand_integral_[i] + kEps) {
      const int n = ++released_[i];
      const double at = q > 0.0 ? std::clamp(t_k + (n - before) / q, t_k, t_k + dt) : t_k;
      BagRecord bag;
      bag.id = static_cast<int>(bags_.size());
      bag.demand_pair = i;
      bag.arrival_s = std::round(at * 1e6) / 1e6;
      waiting_[i].push_back(bag.id);
      bags_.push_back(bag);
    }
  }
}

PlantStep SumoNodePlant::Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) {
  BAGFLOW_ASSERT(inputs.size() == static_cast<int>(model_.inputs().size()), "input size {}", inputs.size());
  PlantStep step;
  step.delivered_bags = Eigen::VectorXd::Zero(static_cast<int>(graph_.destinations().size()));
  step.realised_inputs = Eigen::VectorXd::Zero(inputs.size());
  u_ = inputs;
  ReleaseBags(demand_bags_per_s);
  DispatchDecisions(inputs, &step);
  std::vector<bool> moved(carts_.size(), false);
  for (int s = 0; s < substeps_; ++s) SubStep(&step, &moved);
  step.moved_carts = static_cast<double>(std::count(moved.begin(), moved.end(), true));
  ++step_;
  return step;
}

void SumoNodePlant::SubStep(PlantStep* step, std::vector<bool>* moved) {
  const sumo_bridge::StepEvents events = fleet_->Step();
  HandleEvents(events, step);
  RefreshStationLoad();
  FinishHandling(step);
  RouteDecisions(step);
  gridlock_ = detector_.Update(*fleet_);
  for (int c = 0; c < fleet_->size(); ++c) {
    const sumo_bridge::CartState& cs = fleet_->carts()[c];
    const bool on_network = cs.place == CartPlace::kOnTrack || cs.place == CartPlace::kBetween;
    if (on_network && cs.speed_mps >= 0.1) (*moved)[c] = true;
  }
}

// SPEC §7.4: per dispatch input a deficit counter gains u·Δt carts; its whole part is commanded and the
// fraction carried. What cannot be realised (no cart, no bag) is counted unavailable, not carried.
void SumoNodePlant::DispatchDecisions(const Eigen::VectorXd& inputs, PlantStep* step) {
  const double dt = model_.dt_s();
  const double u_max = model_.u_max_carts_per_s();
  for (int i = 0; i < inputs.size(); ++i) {
    const model::NodeInput& in = model_.inputs()[i];
    if (in.kind != NodeInputKind::kDispatch) continue;
    dispatch_credit_[i] += std::clamp(inputs[i], 0.0, u_max) * dt;
    const int n = static_cast<int>(std::floor(dispatch_credit_[i] + kEps));
    if (n <= 0) continue;
    dispatch_credit_[i] = std::max(0.0, dispatch_credit_[i] - n);
    if (outage_[in.station]) {
      step->blocked_carts += n;
      continue;
    }
    const int done = RealiseDispatch(i, n);
    step->unavailable_carts += n - done;
    step->realised_inputs[i] += done / dt;
  }
}

// Takes up to `count` carts of the input's stack (lowest cart index first) or EBS queue, with the oldest
// bags of its pair at a loading station, into out-handling (loading or release).
int SumoNodePlant::RealiseDispatch(int input, int count) {
  const model::NodeInput& in = model_.inputs()[input];
  const bool from_ebs = model_.states()[in.from_state].kind == NodeStateKind::kEbsQueue;
  const bool loading = scenario_.stations[in.station].kind == StationKind::kLoading;
  const int pair =
      loading ? model_.demand().Find(in.station, graph_.destinations()[in.destination].station) : -1;
  int done = 0;
  for (int c = 0; c < static_cast<int>(carts_.size()) && done < count; ++c) {
    Cart& cart = carts_[c];
    if (cart.station != in.station) continue;
    if (from_ebs ? (cart.phase != Phase::kEbs || cart.dest != in.destination) : cart.phase != Phase::kStack)
      continue;
    if (loading) {
      if (pair < 0 || waiting_[pair].empty()) break;
      cart.bag = waiting_[pair].front();
      waiting_[pair].erase(waiting_[pair].begin());
      bags_[cart.bag].cart = fleet_->carts()[c].id;
    }
    cart.dest = in.destination;
    cart.from_ebs = from_ebs;
    StartHandling(c, in.station, /*out=*/true);
    ++done;
  }
  return done;
}

// `servers` carts at a time per station and direction, first come first served.
void SumoNodePlant::StartHandling(int cart, int station, bool out) {
  std::vector<double>& free = out ? server_free_out_[station] : server_free_in_[station];
  auto server = std::min_element(free.begin(), free.end());
  const network::Station& st = scenario_.stations[station];
  const double start = std::max(Now(), *server);
  *server = start + (out ? st.out_time_s : st.in_time_s);
  Cart& c = carts_[cart];
  c.phase = out ? Phase::kOutHandling : Phase::kInHandling;
  c.station = station;
  c.ready_s = *server;
}

void SumoNodePlant::FinishHandling(PlantStep* step) {
  const double now = Now();
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    Cart& cart = carts_[c];
    if (cart.ready_s > now + kEps || (cart.station >= 0 && outage_[cart.station])) continue;
    if (cart.phase == Phase::kOutHandling) {
      if (DepartingFrom(cart.station) < Servers(cart.station) && Depart(c, step))
        cart.phase = Phase::kDeparting;
      continue;
    }
    if (cart.phase != Phase::kInHandling) continue;
    const StationKind kind = scenario_.stations[cart.station].kind;
    const std::string& id = fleet_->carts()[c].id;
    if (kind == StationKind::kStorage) {
      cart.phase = Phase::kEbs;
      if (cart.bag >= 0) bags_[cart.bag].ebs_in_s = now;
      continue;
    }
    if (cart.bag >= 0) {
      if (kind == StationKind::kUnloading && graph_.destinations()[cart.dest].station == cart.station) {
        bags_[cart.bag].delivery_s = now;
        step->delivered_bags[cart.dest] += 1.0;
        delivered_ += 1.0;
        cart.bag = -1;
      } else {
        core::Log(core::LogLevel::kWarning, "SUMO plant: {} with bag {} parked at '{}', not its destination",
                  id, cart.bag, scenario_.stations[cart.station].id);
      }
    }
    cart.phase = Phase::kStack;
    if (cart.bag < 0) cart.dest = -1;
    fleet_->SetDestinationTag(id, "");
  }
}

// `servers` carts of a station leave at a time: SUMO lets a parked cart back onto its lane only behind a gap,
// and carts crawling out of a stack block the carts arriving on the same spur (docs/sumo-plant.md).
int SumoNodePlant::Servers(int station) const { return std::max(1, scenario_.stations[station].servers); }

// Carts of `station` that left its parking area and are not yet off its spurs.
int SumoNodePlant::DepartingFrom(int station) const {
  int n = 0;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const sumo_bridge::CartState& cs = fleet_->carts()[c];
    if (carts_[c].phase != Phase::kDeparting || carts_[c].station != station) continue;
    const int link = graph_.LinkIndex(cs.track);
    if (cs.place != CartPlace::kOnTrack || link == in_link_[station] || link == out_link_[station]) ++n;
  }
  return n;
}

// A handled cart leaves: from the EBS by Resume (its route continues), from a stack by Dispatch onto the
// successor of its out-link chosen as for any diverge, parking at its destination. False: retry later.
bool SumoNodePlant::Depart(int c, PlantStep* step) {
  Cart& cart = carts_[c];
  const std::string& id = fleet_->carts()[c].id;
  const network::Destination& dest = graph_.destinations()[cart.dest];
  if (cart.from_ebs) {
    const sumo_bridge::CommandResult r = fleet_->Resume(id);
    if (r.ok()) {
      if (cart.bag >= 0) bags_[cart.bag].ebs_out_s = Now();
      cart.decided_link = -1;
      cart.next_link = -1;
      cart.next_applied = true;
      return true;
    }
    if (r.status == CommandStatus::kRefused) {
      ++command_refusals_;
      return false;
    }  // rejected (no route beyond the EBS): dispatch it instead
  }
  const int out = out_link_[cart.station];
  const int pair = out >= 0 ? model_.PairIndex(out, cart.dest) : -1;
  bool full = false;
  const int next = pair >= 0 ? ChooseSuccessor(pair, out, step, &full) : -1;
  if (next < 0) return false;  // every successor closed or full: wait
  const sumo_bridge::CommandResult r =
      fleet_->Dispatch(id, {graph_.links()[next].id}, scenario_.stations[dest.station].id);
  if (!r.ok()) {
    if (r.status == CommandStatus::kRefused) ++command_refusals_;
    core::Log(core::LogLevel::kDebug, "SUMO plant: dispatch retried: {}", r.message);
    return false;
  }
  if (cart.bag >= 0 && !cart.from_ebs) bags_[cart.bag].load_s = Now();
  if (cart.bag >= 0 && cart.from_ebs) bags_[cart.bag].ebs_out_s = Now();
  cart.decided_link = out;
  cart.next_link = next;
  cart.next_applied = true;
  fleet_->SetDestinationTag(id, dest.id);
  return true;
}

void SumoNodePlant::HandleEvents(const sumo_bridge::StepEvents& events, PlantStep* step) {
  for (const sumo_bridge::ParkingEvent& e : events.parked) {
    const int c = fleet_->CartIndex(e.cart);
    const int st = scenario_.StationIndex(e.station);
    if (c < 0 || st < 0) continue;
    carts_[c].to_ebs = false;
    carts_[c].held = false;
    carts_[c].next_link = -1;
    carts_[c].next_applied = true;
    StartHandling(c, st, /*out=*/false);
  }
  for (const sumo_bridge::TrackEvent& e : events.entered) {
    const int track = scenario_.TrackIndex(e.track);
    if (track < 0 || e.parking) continue;
    ++track_entries_[track];
    const int c = fleet_->CartIndex(e.cart);
    const bool loaded = c >= 0 && carts_[c].bag >= 0;
    (loaded ? step->cart_m_loaded : step->cart_m_empty) += scenario_.tracks[track].length_m;
  }
  for (const std::string& lost : events.lost_carts)
    core::Log(core::LogLevel::kWarning, "SUMO plant: cart '{}' lost at t = {} s", lost, Now());
}

// SPEC §7.4: a cart on a link with a choice gets its next link when it nears the link's end (within what it
// covers in a model step plus its braking distance — on ch2's short tracks, at entry); refused changes are
// retried every SUMO step (the fleet counts them).
void SumoNodePlant::RouteDecisions(PlantStep* step) {
  const double dt = model_.dt_s();
  const double decel = scenario_.carts.decel_mps2;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    Cart& cart = carts_[c];
    if (cart.phase != Phase::kDeparting && cart.phase != Phase::kMoving) continue;
    const sumo_bridge::CartState& cs = fleet_->carts()[c];
    if (cs.place != CartPlace::kOnTrack) continue;
    const int link = graph_.LinkIndex(cs.track);
    if (link < 0) continue;
    if (cart.phase == Phase::kDeparting && link != in_link_[cart.station]) cart.phase = Phase::kMoving;
    if (link != cart.decided_link || cart.held) {
      const int pair = model_.PairIndex(link, cart.dest);
      if (pair < 0 || model_.InputsLeaving(pair).empty()) continue;
      const double v = cs.speed_mps;
      if (!cart.held && edge_length_[link] - cs.position_m > v * dt + v * v / (2.0 * decel) + 1.0) continue;
      bool full = false;
      const int next = ChooseSuccessor(pair, link, step, &full);
      if (full && !cart.held) step->blocked_carts += 1.0;
      if (next < 0 && full) {  // admission: wait at the end of the link for room
        if (!cart.held) {
          const sumo_bridge::CommandResult hold = fleet_->Hold(cs.id);
          if (!hold.ok()) core::Log(core::LogLevel::kDebug, "SUMO plant: {}", hold.message);
        }
        cart.decided_link = link;
        cart.next_link = -1;
        cart.next_applied = true;
        cart.held = true;
        continue;
      }
      cart.decided_link = link;
      cart.next_link = next;
      cart.next_applied = next < 0;
      cart.held = false;
    }
    if (cart.next_applied) continue;
    const sumo_bridge::CommandResult r = fleet_->SetNextTrack(cs.id, graph_.links()[cart.next_link].id);
    if (r.status == CommandStatus::kRefused) continue;  // retried next SUMO step
    cart.next_applied = true;
    if (!r.ok()) {
      core::Log(core::LogLevel::kWarning, "SUMO plant: {}", r.message);
      continue;
    }
    const network::Link& next = graph_.links()[cart.next_link];
    const bool passes_station =
        next.kind == LinkKind::kStationIn && next.station != graph_.destinations()[cart.dest].station;
    if (!passes_station) continue;
    const sumo_bridge::CommandResult park = fleet_->Park(cs.id, scenario_.stations[next.station].id);
    cart.to_ebs = park.ok();
    if (!park.ok()) {
      if (park.status == CommandStatus::kRefused) ++command_refusals_;
      core::Log(core::LogLevel::kWarning, "SUMO plant: {}", park.message);
    }
  }
}

// The successor of `link` for the pair's destination: smooth weighted round robin over the open successors
// with the current inputs' relative sizes as weights (the realised shares follow them without drift); with
// no flow commanded, the shortest route. The in-spur of a station without room is no candidate (admission).
// -1 when every successor is closed or full.
int SumoNodePlant::ChooseSuccessor(int pair, int link, PlantStep* step, bool* full) {
  const auto& inputs = model_.inputs();
  std::vector<int> open;
  double total = 0.0;
  bool wanted_full = false;  // a full station's in-spur with flow commanded into it
  int full_input = -1;
  for (int i : model_.InputsLeaving(pair)) {
    const network::Link& to = graph_.links()[inputs[i].to_link];
    if (!exported_route_[i] || closed_[inputs[i].to_link] ||
        (to.kind == LinkKind::kStationIn && outage_[to.station]))
      continue;
    if (to.kind == LinkKind::kStationIn && !Admits(to.station)) {  // admission (docs/sumo-plant.md)
      full_input = i;
      wanted_full = wanted_full || u_[i] > kEps;
      continue;
    }
    open.push_back(i);
    total += std::max(0.0, u_[i]);
  }
  if (full_input >= 0 && !wanted_full && total <= kEps) {
    // No flow commanded: blocked when the shortest route goes into the full station.
    const std::vector<int> route = graph_.ShortestRoute(link, model_.link_dests()[pair].destination);
    wanted_full = route.size() > 1 && route[1] == inputs[full_input].to_link;
  }
  *full = wanted_full || (full_input >= 0 && open.empty());
  if (open.empty()) return -1;
  int pick = open.front();
  if (total > kEps) {
    for (int i : open) route_credit_[i] += std::max(0.0, u_[i]) / total;
    for (int i : open) {
      if (route_credit_[i] > route_credit_[pick] + kEps) pick = i;
    }
    route_credit_[pick] -= 1.0;
  } else {
    const std::vector<int> route = graph_.ShortestRoute(link, model_.link_dests()[pair].destination);
    for (int i : open) {
      if (route.size() > 1 && inputs[i].to_link == route[1]) pick = i;
    }
  }
  if (step != nullptr) step->realised_inputs[pick] += 1.0 / model_.dt_s();
  const network::Link& to = graph_.links()[inputs[pick].to_link];
  if (to.kind == LinkKind::kStationIn) ++station_load_[to.station];
  return inputs[pick].to_link;
}

// Admission at station in-spurs: the station's carts as the Observation counts them (stack or EBS + its
// spurs, model::NodeOccupancy) plus the carts committed to its in-spur that are not on it yet.
void SumoNodePlant::RefreshStationLoad() {
  const model::Observation o = Observe();
  const model::NodeOccupancy occupancy(model_, o.state, o.in_transit);
  station_load_.assign(scenario_.stations.size(), 0);
  for (int st = 0; st < static_cast<int>(scenario_.stations.size()); ++st)
    station_load_[st] = static_cast<int>(std::lround(occupancy.StationCarts(st)));
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const Cart& cart = carts_[c];
    if ((cart.phase != Phase::kMoving && cart.phase != Phase::kDeparting) || cart.next_link < 0) continue;
    const network::Link& next = graph_.links()[cart.next_link];
    if (next.kind != LinkKind::kStationIn) continue;
    const sumo_bridge::CartState& cs = fleet_->carts()[c];
    if (cs.place == CartPlace::kOnTrack && graph_.LinkIndex(cs.track) == cart.next_link) continue;
    ++station_load_[next.station];
  }
}

bool SumoNodePlant::Admits(int station) const {
  return station_load_.empty() || station_load_[station] + 1 <= scenario_.stations[station].capacity_carts;
}

void SumoNodePlant::SetTrackCapacityFactor(int track, double factor) {
  capacity_factor_[graph_.LinkIndex(scenario_.tracks[track].id)] = factor;  // SUMO's lanes keep their room
}

void SumoNodePlant::SetTrackClosed(int track, bool closed) {
  closed_[graph_.LinkIndex(scenario_.tracks[track].id)] = closed;
}

void SumoNodePlant::SetStationOutage(int station, bool out) { outage_[station] = out; }

}  // namespace bagflow::co_sim
