#include "sumo_plant/sumo_link_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "model/link_plant.h"
#include "sumo_plant/decision_zone.h"
#include "sumo_plant/tolerance.h"

namespace bagflow::sumo_plant {
namespace {

using model::LinkInputKind;
using network::LinkRole;
using sumo_bridge::CartPlace;
using sumo_bridge::CommandStatus;

}  // namespace

SumoLinkPlant::SumoLinkPlant(const model::LinkModel& model, const SumoPlantOptions& options)
    : SumoPlantBase(model.scenario(), model.graph(), model.demand(), model.dt_s(), model.num_inputs(),
                    options),
      model_(model) {
  const auto& links = graph().links();
  const int num_links = static_cast<int>(links.size());
  const int num_stations = static_cast<int>(scenario().stations.size());
  const int num_dest = static_cast<int>(graph().destinations().size());
  station_of_link_.assign(num_links, -1);
  parking_link_.assign(num_stations, -1);
  for (const sumo_bridge::ExportedParkingArea& a : exported().parking_areas) {
    const int l = graph().LinkIndex(a.edge_id);
    parking_link_[a.station] = l;
    if (l >= 0) station_of_link_[l] = a.station;
  }
  for (int st = 0; st < num_stations; ++st) {
    if (scenario().stations[st].kind == network::StationKind::kStorage) ebs_station_ = st;
    if (scenario().stations[st].kind == network::StationKind::kDepot) cds_station_ = st;
  }
  carts_.resize(fleet().size());
  for (int c = 0; c < fleet().size(); ++c) {
    carts_[c].station = fleet().cart(c).station;
    carts_[c].link = carts_[c].station >= 0 ? parking_link_[carts_[c].station] : -1;
  }
  const int num_inputs = model.num_inputs();
  inputs_.resize(num_inputs);
  std::vector<std::vector<std::vector<int>>> routes(num_links, std::vector<std::vector<int>>(num_dest + 1));
  for (int i = 0; i < num_inputs; ++i) {
    const model::LinkInput& in = model.inputs()[i];
    const LinkRole from_role = links[in.from_link].role;
    inputs_[i].gated =
        in.kind != LinkInputKind::kRoute || from_role == LinkRole::kOrigin || from_role == LinkRole::kStorage;
    // A loaded cart leaves a loading station from its stack on the source link: SUMO's connection is the
    // source link's (e.g. ch4 27 → 2), the origin link being a bag conveyor.
    int from = in.from_link;
    if (from_role == LinkRole::kOrigin) from = parking_link_[links[in.from_link].station];
    inputs_[i].connected = from >= 0 && Connected(from, in.to_link);
    if (!inputs_[i].gated) routes[in.from_link][in.destination + 1].push_back(i);
  }
  pair_of_.assign(num_links, std::vector<int>(num_dest + 1, -1));
  for (int l = 0; l < num_links; ++l) {
    for (int d = 0; d <= num_dest; ++d) {
      if (routes[l][d].empty()) continue;
      pair_of_[l][d] = static_cast<int>(pairs_.size());
      pairs_.emplace_back().routes = std::move(routes[l][d]);
    }
  }
}

void SumoLinkPlant::Decide(const Eigen::VectorXd& inputs, model::PlantStep* step) {
  // The carts this step's plan has in their links' queues (its Observation's); a cart that nears its link's
  // end later in the step waits for the next step's plan (RouteDecisions).
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    if (TransitLag(c) < 0) carts_[c].queued_step = step_index();
  }
  GateDecisions(inputs, step);
  IssuePermits(inputs);
}

void SumoLinkPlant::SubStep(model::PlantStep* step, std::vector<bool>* moved) {
  const sumo_bridge::StepEvents events = StepFleet(moved);
  HandleEvents(events, step);
  FinishHandling(step);
  RouteDecisions(step);
}

// At the stations (docs/design.md, "SUMO plant: actuation"): per gated input a deficit counter gains u·Δt
// carts; its whole part is commanded and the fraction carried. What cannot be realised (no cart, no bag) is
// counted unavailable, not carried; a flow into a closed link or out of a station in outage is blocked.
void SumoLinkPlant::GateDecisions(const Eigen::VectorXd& inputs, model::PlantStep* step) {
  const double dt = dt_s();
  const double u_max = scenario().controller.u_max_carts_per_s;
  const auto& links = graph().links();
  for (int i = 0; i < inputs.size(); ++i) {
    if (!inputs_[i].gated) continue;
    const int n = inputs_[i].due.Take(std::clamp(inputs[i], 0.0, u_max) * dt);
    if (n <= 0) continue;
    const model::LinkInput& in = model_.inputs()[i];
    const int station = in.kind == LinkInputKind::kDispatch ? cds_station_ : links[in.from_link].station;
    if (closed(in.to_link) || (station >= 0 && station_out(station)) || !inputs_[i].connected) {
      step->blocked_carts += n;
      continue;
    }
    // Admission: the link the input feeds holds at most its capacity, counting every cart already on it
    // (parked, handled or moving); the rest is blocked, as on the flow plant. Without it, empties sent to a
    // full loading station would queue on its source link in front of the full parking area, and the loaded
    // carts could not leave it.
    // A capacity drop (fault) lowers the room: SUMO's lane keeps its length.
    const int room = static_cast<int>(std::floor(
                         capacity_factor(in.to_link) * model_.LinkCapacityCarts(in.to_link) + kEps)) -
                     CartsOnLink(in.to_link);
    const int admitted = std::clamp(room, 0, n);
    step->blocked_carts += n - admitted;
    const int done = admitted > 0 ? RealiseGated(i, admitted) : 0;
    step->unavailable_carts += admitted - done;
    step->realised_inputs[i] += done / dt;
  }
}

// Takes up to `count` parked carts the input moves (lowest cart index first): empties from the CDS to a
// source link; at a loading station an empty with the oldest bag of its pair; stored carts of the EBS for
// the input's destination; loaded carts at an unloading station. Each is on the input's link from now on.
int SumoLinkPlant::RealiseGated(int input, int count) {
  const model::LinkInput& in = model_.inputs()[input];
  const auto& links = graph().links();
  const bool dispatch = in.kind == LinkInputKind::kDispatch;
  const bool unload = in.kind == LinkInputKind::kUnload;
  const bool loading = in.kind == LinkInputKind::kRoute && links[in.from_link].role == LinkRole::kOrigin;
  const int station = dispatch ? cds_station_ : links[in.from_link].station;
  const int pair = loading ? demand().Find(station, graph().destinations()[in.destination].station) : -1;
  const int wanted_dest = dispatch || loading ? -1 : in.destination;
  int done = 0;
  for (int c = 0; c < static_cast<int>(carts_.size()) && done < count; ++c) {
    Cart& cart = carts_[c];
    if (cart.phase != Phase::kParked || cart.station != station || cart.dest != wanted_dest) continue;
    if (loading) {
      cart.bag = TakeBag(pair, c);
      if (cart.bag < 0) break;
    }
    cart.phase = unload ? Phase::kInHandling : Phase::kOutHandling;
    cart.ready_s = ReserveServer(station, /*out=*/!unload);
    next_ready_s_ = std::min(next_ready_s_, cart.ready_s);
    handling_.insert(std::lower_bound(handling_.begin(), handling_.end(), c), c);
    cart.dest = unload || dispatch ? -1 : in.destination;
    cart.link = in.to_link;
    cart.entry_input = input;
    cart.entry_step = step_index();
    ++done;
  }
  return done;
}

void SumoLinkPlant::HandleEvents(const sumo_bridge::StepEvents& events, model::PlantStep* step) {
  const double now = Now();
  for (const sumo_bridge::ParkingEvent& e : events.parked) {
    const int c = e.cart;
    const int st = e.station;
    if (c < 0 || st < 0) continue;
    Cart& cart = carts_[c];
    cart.phase = Phase::kParked;  // in the station's queue: x_s, x_CDS, x_{EBS,d} or x_{d,d}
    cart.station = st;
    cart.link = parking_link_[st];
    cart.entry_input = -1;
    cart.decided_link = cart.next_link = -1;
    cart.next_applied = true;
    if (st == ebs_station_ && cart.bag >= 0) ledger().MarkStored(cart.bag, now);
  }
  const auto& inputs = model_.inputs();
  for (const sumo_bridge::TrackEvent& e : events.entered) {
    const int c = e.cart;
    if (c < 0) continue;
    Cart& cart = carts_[c];
    CountEntry(e, cart.bag >= 0, step);
    const int link = e.track;
    if (e.parking || link < 0 || link == cart.link) continue;
    // Onto the next link: the route input from the cart's link (realised where the successor was chosen).
    int input = -1;
    for (int i = 0; i < model_.num_inputs() && input < 0; ++i) {
      const model::LinkInput& in = inputs[i];
      if (in.kind == LinkInputKind::kRoute && in.from_link == cart.link && in.to_link == link &&
          in.destination == cart.dest)
        input = i;
    }
    if (input < 0) {
      core::Log(core::LogLevel::kDebug, "SUMO plant: {} entered '{}' from '{}' without a model input",
                fleet().cart(c).id, graph().links()[e.track].id,
                cart.link >= 0 ? graph().links()[cart.link].id : "?");
    }
    cart.link = link;
    cart.entry_input = input;
    cart.entry_step = step_index();
  }
}

// Handled carts leave in the order their handling ended (then by cart index), `servers` of a station at a
// time: in cart-index order, the CDS's low-numbered carts bound for one loading station took every
// departure and the carts for the other waited in their handling indefinitely.
void SumoLinkPlant::FinishHandling(model::PlantStep* step) {
  const double now = Now();
  if (next_ready_s_ > now + kEps) return;  // no handling ends yet
  std::vector<int> departing = DepartingByStation();
  std::vector<int> ready;  // handled, at a station with a departure free
  for (int c : handling_) {
    Cart& cart = carts_[c];
    if (cart.ready_s > now + kEps || cart.station < 0 || station_out(cart.station)) continue;
    if (cart.phase == Phase::kInHandling) {  // unloaded: the bag is delivered, the empty leaves for the CDS
      if (cart.bag >= 0) {
        Deliver(cart.bag, demand().pairs()[ledger().record(cart.bag).demand_pair].destination, step);
        cart.bag = -1;
      }
      mutable_fleet().SetDestinationTag(c, "");
      cart.phase = Phase::kOutHandling;
    }
    if (cart.phase == Phase::kOutHandling && departing[cart.station] < Servers(cart.station))
      ready.push_back(c);
  }
  std::stable_sort(ready.begin(), ready.end(),
                   [&](int a, int b) { return carts_[a].ready_s < carts_[b].ready_s - kEps; });
  for (int c : ready) {
    Cart& cart = carts_[c];
    if (departing[cart.station] < Servers(cart.station) && Depart(c)) {
      cart.phase = Phase::kDeparting;
      departing_.push_back(c);
      ++departing[cart.station];
    }
  }
  if (!ready.empty()) {
    handling_.erase(std::remove_if(handling_.begin(), handling_.end(),
                                   [&](int c) { return carts_[c].phase == Phase::kDeparting; }),
                    handling_.end());
  }
  next_ready_s_ = std::numeric_limits<double>::infinity();
  for (int c : handling_) next_ready_s_ = std::min(next_ready_s_, carts_[c].ready_s);
}

// Per station: its carts that left its parking area and are not yet off its link (departing_ loses the carts
// that are no longer departing here).
std::vector<int> SumoLinkPlant::DepartingByStation() {
  departing_.erase(std::remove_if(departing_.begin(), departing_.end(),
                                  [&](int c) { return carts_[c].phase != Phase::kDeparting; }),
                   departing_.end());
  std::vector<int> n(scenario().stations.size(), 0);
  for (int c : departing_) {
    const int station = carts_[c].station;
    if (station < 0) continue;
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place != CartPlace::kOnTrack || cs.track == parking_link_[station]) ++n[station];
  }
  return n;
}

// A handled cart leaves its parking area: from the EBS by Resume (its route continues; the successor the
// release chose is set next), else by Dispatch onto the input's link, parking at the next station it serves.
// False: retry later.
bool SumoLinkPlant::Depart(int c) {
  Cart& cart = carts_[c];
  const std::string& id = fleet().cart(c).id;
  const auto& links = graph().links();
  const model::LinkInput& in = model_.inputs()[cart.entry_input >= 0 ? cart.entry_input : 0];
  BAGFLOW_ASSERT(cart.entry_input >= 0, "cart {} leaves station {} without an input", id, cart.station);
  if (cart.station == ebs_station_) {
    const sumo_bridge::CommandResult r = mutable_fleet().Resume(c);
    if (r.status == CommandStatus::kRefused) {
      CountRefusal(r);
      return false;
    }
    if (r.ok()) {
      if (cart.bag >= 0) ledger().MarkReleased(cart.bag, Now());
      cart.decided_link = parking_link_[ebs_station_];
      cart.next_link = in.to_link;
      cart.next_applied = false;
      return true;
    }  // rejected (no route beyond the EBS): dispatch it instead
  }
  int park_at = -1;
  if (in.kind == LinkInputKind::kDispatch) park_at = links[in.to_link].station;
  if (in.kind == LinkInputKind::kUnload) park_at = cds_station_;
  if (in.kind == LinkInputKind::kRoute) park_at = graph().destinations()[in.destination].station;
  const sumo_bridge::CommandResult r = mutable_fleet().Dispatch(c, {in.to_link}, park_at);
  if (!r.ok()) {
    CountRefusal(r);
    core::Log(core::LogLevel::kDebug, "SUMO plant: dispatch retried: {}", r.message);
    return false;
  }
  if (cart.bag >= 0) {
    if (cart.station == ebs_station_) {
      ledger().MarkReleased(cart.bag, Now());
    } else {
      ledger().MarkLoaded(cart.bag, Now());
    }
    mutable_fleet().SetDestinationTag(c, graph().destinations()[cart.dest].id);
    cart.ebs_check_link = in.to_link;  // once on a track (SUMO parks only carts on a lane)
  }
  cart.decided_link = cart.next_link = -1;
  cart.next_applied = true;
  return true;
}

// At the diverges (docs/design.md, "SUMO plant: actuation"): a cart on a link with a choice gets its next
// link when it nears the link's end (within what it covers in a model step plus its braking distance);
// refused changes are retried every SUMO step. A cart released from the EBS gets the successor its release
// chose.
void SumoLinkPlant::RouteDecisions(model::PlantStep* step) {
  const double dt = dt_s();
  const double decel = scenario().carts.decel_mps2;
  held_front_.assign(graph().links().size(), -1.0);  // per link: the position of its held cart, or -1
  CountDropLoad();
  // The carts that can decide (on a track, leaving or moving), front carts first, so a held cart's permit is
  // not taken by one behind it.
  std::vector<int> order;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place != CartPlace::kOnTrack) continue;
    if (carts_[c].held && cs.track >= 0)
      held_front_[cs.track] = std::max(held_front_[cs.track], cs.position_m);
    const Phase phase = carts_[c].phase;
    if (phase == Phase::kDeparting || phase == Phase::kMoving) order.push_back(c);
  }
  // By position, front first; ties by cart index (a stable sort, without its buffer).
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double pa = fleet().cart(a).position_m, pb = fleet().cart(b).position_m;
    return pa > pb || (pa == pb && a < b);
  });
  for (int c : order) {
    Cart& cart = carts_[c];
    if (cart.phase != Phase::kDeparting && cart.phase != Phase::kMoving) continue;
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place != CartPlace::kOnTrack) continue;
    const int link = cs.track;
    if (link < 0) continue;
    if (cart.phase == Phase::kDeparting && link != parking_link_[cart.station]) cart.phase = Phase::kMoving;
    if (options().sumo_reroute) continue;  // SUMO routes the carts; they pass the EBS link without storing
    if (cart.ebs_check_link >= 0) {
      ParkAtEbsWhenPassing(c, cart.ebs_check_link);
      cart.ebs_check_link = -1;
    }
    if ((link != cart.decided_link || cart.held) && link == cart.link) {
      const std::vector<int>& leaving = RoutesFrom(link, cart.dest);
      if (leaving.empty()) continue;
      const double v = cs.speed_mps;
      const double remaining = EdgeLengthM(link) - cs.position_m;
      if (!cart.held && remaining > DecisionZoneM(v, decel, dt)) continue;
      // This step's plan was made with the cart in transit ((4.52): it had no outflow for it yet). It waits
      // for the next step's plan, which has it in the queue, while it can still stop before the end (it
      // entered the zone less than a step ago: more than its braking distance is left).
      if (!cart.held && cart.queued_step != step_index() && remaining > DecisionZoneM(v, decel, 0.0))
        continue;
      // The plan holds carts on this link (its outflow is below what the link has): a cart leaves only with
      // a permit, else it waits at the link's end (a hold) and asks again every SUMO step. Permits go in lane
      // order: a cart behind a held one waits its turn (it cannot pass it on one lane).
      const int pair = PairOf(link, cart.dest);
      const bool behind = held_front_[link] > cs.position_m + 1e-6;
      // One lane is first in, first out: a front cart without a permit of its own leaves on another
      // destination's permit of the same link (the link's outflow as planned, the mix as the lane has it);
      // else carts the plan lets go would wait behind it for good.
      const double own = pairs_[pair].permits;
      const int permit = own < 0 || own >= 1 ? pair : PermitOnLink(link);
      // Waits at the link's end (a hold; refused when it is too close to stop: then it drives on, counted).
      const auto wait_here = [&] {
        if (!cart.held && !behind) {
          const sumo_bridge::CommandResult hold = mutable_fleet().Hold(c);
          CountRefusal(hold);
          if (!hold.ok()) core::Log(core::LogLevel::kDebug, "SUMO plant: {}", hold.message);
          step->blocked_carts += 1.0;
          cart.held = true;
          held_front_[link] = std::max(held_front_[link], cs.position_m);
        }
      };
      // A capacity drop downstream (fault): no successor has room.
      if (!behind && !RoomAfter(link, cart.dest)) {
        wait_here();
        continue;
      }
      if (pairs_[pair].permits >= 0 || behind) {
        if (permit < 0 || behind) {
          wait_here();
          continue;
        }
        if (pairs_[permit].permits >= 1) --pairs_[permit].permits;
      }
      // A free pair lends the lane as many departures as it has carts to send (its own leave freely).
      if (permit >= 0 && pairs_[permit].permits < 0 && pairs_[permit].free_out > 0) --pairs_[permit].free_out;
      cart.held = false;
      cart.decided_link = link;
      cart.next_link = ChooseSuccessor(link, cart.dest, step);
      cart.next_applied = cart.next_link < 0;
    }
    if (cart.next_applied || link != cart.decided_link) continue;
    const sumo_bridge::CommandResult r = mutable_fleet().SetNextTrack(c, cart.next_link);
    if (r.status == CommandStatus::kRefused) continue;  // retried next SUMO step
    cart.next_applied = true;
    if (!r.ok()) {
      core::Log(core::LogLevel::kWarning, "SUMO plant: {}", r.message);
      continue;
    }
    ParkAtEbsWhenPassing(c, cart.next_link);
  }
}

// Per (link, destination) with routes: when the plan sends at least what the link has to send this step (its
// queue and the carts joining it now, less half a cart), carts leave freely (-1: no permits needed); else
// the planned outflow is realised by permits — a deficit counter as at the stations, whose whole part may
// leave this step. The heuristics always send what a link has; an MPC may hold carts on a link, as the
// link model allows (its every outflow is an input).
void SumoLinkPlant::IssuePermits(const Eigen::VectorXd& inputs) {
  const double dt = dt_s();
  const model::Observation o = Observe();
  std::vector<double> available(pairs_.size(), 0.0), planned(pairs_.size(), 0.0);
  for (int q = 0; q < model_.num_queue_states(); ++q) {
    const model::LinkState& st = model_.states()[q];
    const int pair = PairOf(st.link, st.destination);
    if (pair >= 0) available[pair] += o.state[q];
  }
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const model::LinkInput& in = model_.inputs()[i];
    const int into = PairOf(in.to_link, in.destination);
    if (into >= 0) available[into] += dt * o.past_inputs[in.delay_steps - 1][i];
    if (!inputs_[i].gated) {
      const int from = PairOf(in.from_link, in.destination);
      if (from >= 0) planned[from] += std::max(0.0, inputs[i]) * dt;
    }
  }
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    RoutePair& pair = pairs_[p];
    if (!options().hold_on_links || planned[p] >= available[p] - 0.5) {
      pair.permits = -1.0;
      pair.permit_due.Reset();
      // What it sends this step, for a front cart of another destination (PermitOnLink): nothing when the
      // plan sends nothing — a pair with nothing to send is free, but no cart of it waits behind.
      pair.free_out = planned[p] > kEps ? static_cast<int>(std::lround(available[p])) : 0;
      continue;
    }
    pair.free_out = 0;
    pair.permits = pair.permit_due.Take(planned[p]);
  }
}

int SumoLinkPlant::PermitOnLink(int link) const {
  for (const int p : pair_of_[link]) {
    if (p >= 0 && (pairs_[p].permits >= 1 || (pairs_[p].permits < 0 && pairs_[p].free_out > 0))) return p;
  }
  return -1;
}

int SumoLinkPlant::PairOf(int link, int dest) const { return link < 0 ? -1 : pair_of_[link][dest + 1]; }

const std::vector<int>& SumoLinkPlant::RoutesFrom(int link, int dest) const {
  static const std::vector<int> kNone;
  const int pair = PairOf(link, dest);
  return pair < 0 ? kNone : pairs_[pair].routes;
}

// Smooth weighted round robin over the open successors with the plan's first-step route inputs as weights
// (the realised shares follow them without drift); with no flow commanded, the shortest route. -1 when every
// successor is closed (the cart keeps SUMO's route).
int SumoLinkPlant::ChooseSuccessor(int link, int dest, model::PlantStep* step) {
  const auto& inputs = model_.inputs();
  std::vector<int> open;
  double total = 0.0;
  for (int i : RoutesFrom(link, dest)) {
    if (!inputs_[i].connected || closed(inputs[i].to_link) || !RoomOn(inputs[i].to_link)) continue;
    open.push_back(i);
    total += std::max(0.0, plan_inputs()[i]);
  }
  if (open.empty()) return -1;
  int pick = RoundRobin(open, &inputs_);
  if (pick < 0 && dest >= 0) {
    pick = open.front();
    const std::vector<int> route = graph().ShortestRoute(link, dest);
    for (int i : open) {
      if (route.size() > 1 && inputs[i].to_link == route[1]) pick = i;
    }
  }
  step->realised_inputs[pick] += 1.0 / dt_s();
  if (capacity_factor(inputs[pick].to_link) < 1.0) ++drop_load_[inputs[pick].to_link];
  return inputs[pick].to_link;
}

// Capacity drops (fault): SUMO's lane keeps its length, so the drop is realised by admission — a link under a
// drop to f takes no more carts while those whose model link it is plus those on their way to it (next link
// chosen) reach ⌊f × capacity⌋. The load is counted once per SUMO step, only while a drop is on.
void SumoLinkPlant::CountDropLoad() {
  drop_load_.assign(graph().links().size(), 0);
  if (!AnyCapacityDrop()) return;
  for (const Cart& cart : carts_) {
    if (cart.link >= 0 && capacity_factor(cart.link) < 1.0) ++drop_load_[cart.link];
    const bool moving = cart.phase == Phase::kMoving || cart.phase == Phase::kDeparting;
    if (moving && cart.next_link >= 0 && cart.next_link != cart.link && capacity_factor(cart.next_link) < 1.0)
      ++drop_load_[cart.next_link];
  }
}

bool SumoLinkPlant::RoomOn(int link) const {
  if (capacity_factor(link) >= 1.0) return true;
  return drop_load_[link] + 1 <= std::floor(capacity_factor(link) * model_.LinkCapacityCarts(link) + kEps);
}

// Some successor of `link` for `dest` is open and has room (true when every candidate is closed: the cart
// then keeps SUMO's route, as before).
bool SumoLinkPlant::RoomAfter(int link, int dest) const {
  bool any_open = false;
  for (int i : RoutesFrom(link, dest)) {
    const int to = model_.inputs()[i].to_link;
    if (!inputs_[i].connected || closed(to)) continue;
    any_open = true;
    if (RoomOn(to)) return true;
  }
  return !any_open;
}

// Every cart that enters the EBS link is stored there (its outflow is the controller's): after each route
// change, a loaded cart whose way to its destination passes the EBS link gets a parking stop there. The way
// is the graph's shortest route from `next_link`, which is SUMO's on networks without ties in length.
void SumoLinkPlant::ParkAtEbsWhenPassing(int c, int next_link) {
  Cart& cart = carts_[c];
  if (ebs_station_ < 0 || cart.bag < 0 || cart.dest < 0) return;
  const int ebs_link = parking_link_[ebs_station_];
  const std::vector<int> route = graph().ShortestRoute(next_link, cart.dest);
  if (next_link != ebs_link && std::find(route.begin(), route.end(), ebs_link) == route.end()) return;
  const sumo_bridge::CommandResult park = mutable_fleet().Park(c, ebs_station_);
  if (park.ok()) return;
  CountRefusal(park);
  core::Log(core::LogLevel::kWarning, "SUMO plant: {}", park.message);
}

int SumoLinkPlant::CartsOnLink(int link) const {
  return static_cast<int>(
      std::count_if(carts_.begin(), carts_.end(), [link](const Cart& c) { return c.link == link; }));
}

// On its model link, a link it leaves by a route input, within what it covers in a model step plus its
// braking distance (and 1 m) of the end: where it gets its next link (RouteDecisions).
bool SumoLinkPlant::NearLinkEnd(int c) const {
  const Cart& cart = carts_[c];
  const sumo_bridge::CartState& cs = fleet().cart(c);
  const int link = cart.link;
  if (cart.phase != Phase::kMoving || cs.place != CartPlace::kOnTrack || link < 0 || cs.track != link ||
      RoutesFrom(link, cart.dest).empty())
    return false;
  const double v = cs.speed_mps;
  return EdgeLengthM(link) - cs.position_m <= DecisionZoneM(v, scenario().carts.decel_mps2, dt_s());
}

// j of the delay state u(k − j)[i] a cart is in: it entered its link by input i during step e = k − j, j ≤
// t_y ((4.52): it joins the queue x(e + t_y + 1)); -1 when it is in its link's queue — parked, without a
// known input, past t_y, or already near its link's end. There it gets its next link, so the plan must have
// it in the queue: a SUMO lane can be faster than the model's t_y + 1 steps, and a cart counted in transit
// there would have no outflow in the plan and leave by the shortest route.
int SumoLinkPlant::TransitLag(int c) const {
  const Cart& cart = carts_[c];
  if (cart.phase == Phase::kParked || cart.entry_input < 0) return -1;
  const int j = step_index() - cart.entry_step;
  if (j < 1 || j > model_.inputs()[cart.entry_input].delay_steps || NearLinkEnd(c)) return -1;
  return j;
}

int SumoLinkPlant::QueueStateOf(const Cart& cart) const {
  return cart.link >= 0 ? model_.StateIndex(cart.link, cart.dest) : -1;
}

// Measurement in the link view (docs/design.md, "SUMO plant: measurement"): a cart that entered its link
// during step e by input i is in the delay state u(k − j)[i], j = k − e, while j ≤ t_y (it joins the queue
// x(e + t_y + 1), as in (4.52)); after that, and whenever parked at a station, it is in its link's queue.
// Waiting bags are the origin links' queues.
model::Observation SumoLinkPlant::Observe() const {
  const double dt = dt_s();
  model::Observation o;
  o.view = network::View::kLink;
  o.step = step_index();
  o.time_s = step_index() * dt;
  o.state = Eigen::VectorXd::Zero(model_.num_queue_states());
  o.past_inputs.assign(model_.delay_depth(), Eigen::VectorXd::Zero(model_.num_inputs()));
  // The origin link (a conveyor) holds its capacity in bags, oldest first; later bags wait before it, as on
  // the flow plant, and are not in the state.
  std::vector<int> room(graph().links().size(), 0);
  for (int p = 0; p < demand().size(); ++p) {
    const int l = model_.states()[model_.DemandState(p)].link;
    room[l] = static_cast<int>(std::floor(model_.LinkCapacityCarts(l) + kEps));
  }
  for (int b : ledger().WaitingInArrivalOrder()) {
    const int state = model_.DemandState(ledger().record(b).demand_pair);
    const int l = model_.states()[state].link;
    if (room[l] <= 0) continue;
    --room[l];
    o.state[state] += 1.0;
  }
  unmapped_ = 0;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const Cart& cart = carts_[c];
    const int j = TransitLag(c);
    if (j >= 1) {
      o.past_inputs[j - 1][cart.entry_input] += 1.0 / dt;
      continue;
    }
    const int state = QueueStateOf(cart);
    if (state >= 0) {
      o.state[state] += 1.0;
    } else {
      ++unmapped_;
    }
  }
  return o;
}

std::vector<std::string> SumoLinkPlant::RecordColumns() const { return model::LinkRecordColumns(scenario()); }

model::PlantSnapshot SumoLinkPlant::Snapshot() const {
  const model::Observation o = Observe();
  // Bags waiting before the origin links: those the conveyor has no room for (one state per demand pair).
  Eigen::VectorXd before(demand().size());
  for (int p = 0; p < demand().size(); ++p)
    before[p] = static_cast<double>(ledger().Waiting(p)) - o.state[model_.DemandState(p)];
  model::PlantSnapshot snap =
      model::LinkViewSnapshot(model_, o.state, before, model::LinkOccupancyOf(model_, o));
  FleetTotals(&snap);
  return snap;
}

int SumoLinkPlant::BagsOnCarts() const {
  return static_cast<int>(std::count_if(carts_.begin(), carts_.end(), [&](const Cart& c) {
    return c.bag >= 0 && !(c.phase == Phase::kParked && c.station == ebs_station_);
  }));
}

int SumoLinkPlant::BagsStored() const {
  return static_cast<int>(std::count_if(carts_.begin(), carts_.end(), [&](const Cart& c) {
    return c.bag >= 0 && c.phase == Phase::kParked && c.station == ebs_station_;
  }));
}

}  // namespace bagflow::sumo_plant
