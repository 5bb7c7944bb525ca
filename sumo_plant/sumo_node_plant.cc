#include "sumo_plant/sumo_node_plant.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "model/demand.h"
#include "model/node_occupancy.h"
#include "sumo_plant/decision_zone.h"
#include "sumo_plant/tolerance.h"

namespace bagflow::sumo_plant {
namespace {

using model::NodeInputKind;
using model::NodeStateKind;
using network::LinkKind;
using network::StationKind;
using sumo_bridge::CartPlace;
using sumo_bridge::CommandStatus;

}  // namespace

SumoNodePlant::SumoNodePlant(const model::NodeModel& model, const SumoPlantOptions& options)
    : SumoPlantBase(model.scenario(), model.graph(), model.demand(), model.dt_s(),
                    static_cast<int>(model.inputs().size()), options),
      model_(model) {
  const network::Scenario& s = scenario();
  const int num_stations = static_cast<int>(s.stations.size());
  const int num_dest = static_cast<int>(graph().destinations().size());
  carts_.resize(fleet().size());
  for (int c = 0; c < fleet().size(); ++c) carts_[c].station = fleet().cart(c).station;
  // The spawned stacks: SUMO gives each arriving cart the first free lot of its parking area, and the fleet
  // spawns a station's carts in index order, so the k-th cart of a stack stands in lot k.
  std::vector<int> rank(s.stations.size(), 0);
  for (int c = 0; c < fleet().size(); ++c) {
    const int st = carts_[c].station;
    if (st < 0) continue;
    for (const sumo_bridge::ExportedParkingArea& pa : exported().parking_areas) {
      if (pa.station != st || pa.capacity_carts <= 0) continue;
      carts_[c].lot_m = pa.start_m + (pa.end_m - pa.start_m) * (rank[st] + 1) / pa.capacity_carts;
    }
    ++rank[st];
  }
  for (int st = 0; st < num_stations; ++st) {
    spurs_.push_back(
        {graph().LinkIndex(s.stations[st].id + ".in"), graph().LinkIndex(s.stations[st].id + ".out")});
  }
  ebs_state_.assign(num_stations, std::vector<int>(num_dest, -1));
  for (int i = 0; i < static_cast<int>(model.states().size()); ++i) {
    const model::NodeState& st = model.states()[i];
    if (st.kind == NodeStateKind::kEbsQueue) ebs_state_[st.station][st.destination] = i;
  }
  // Dispatches are gated at their stations; routes are shares at diverges, realisable where the export has
  // their connection (the graph may allow more, e.g. a U-turn).
  inputs_.resize(model.inputs().size());
  for (int i = 0; i < static_cast<int>(model.inputs().size()); ++i) {
    const model::NodeInput& in = model.inputs()[i];
    inputs_[i].gated = in.kind == NodeInputKind::kDispatch;
    inputs_[i].connected = in.kind != NodeInputKind::kRoute || Connected(in.from_link, in.to_link);
  }
}

void SumoNodePlant::SubStep(model::PlantStep* step, std::vector<bool>* moved) {
  const sumo_bridge::StepEvents events = StepFleet(moved);
  HandleEvents(events, step);
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place == CartPlace::kOnTrack) carts_[c].last_pos_m = cs.position_m;
  }
  RefreshStationLoad();
  FinishHandling(step);
  RouteDecisions(step);
}

// docs/design.md, "SUMO plant: actuation": per dispatch input a deficit counter gains u·Δt carts; its whole
// part is commanded and the fraction carried. What cannot be realised (no cart, no bag) is counted
// unavailable, not carried.
void SumoNodePlant::DispatchDecisions(const Eigen::VectorXd& inputs, model::PlantStep* step) {
  const double dt = model_.dt_s();
  const double u_max = model_.u_max_carts_per_s();
  for (int i = 0; i < inputs.size(); ++i) {
    const model::NodeInput& in = model_.inputs()[i];
    if (!inputs_[i].gated) continue;
    const int n = inputs_[i].due.Take(std::clamp(inputs[i], 0.0, u_max) * dt);
    if (n <= 0) continue;
    if (station_out(in.station)) {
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
  const bool loading = scenario().stations[in.station].kind == StationKind::kLoading;
  const int pair =
      loading ? model_.demand().Find(in.station, graph().destinations()[in.destination].station) : -1;
  int done = 0;
  // Carts leave their parking area where they stand, onto the in-spur behind a gap: carts standing side by
  // side (lots are capacity / area length apart, 0.1–0.2 m) leave one after another, ~1.2 s apart from a
  // standing start, while carts a jam spacing apart leave together. So the stack's carts are taken farthest
  // (along the spur) from the carts of the station still in handling or leaving, ties to the lowest index.
  std::vector<int> order;
  std::vector<double> leaving;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const Cart& k = carts_[c];
    if (k.station != in.station) continue;
    if (k.phase == Phase::kOutHandling || k.phase == Phase::kDeparting) leaving.push_back(k.lot_m);
    if (from_ebs ? (k.phase == Phase::kEbs && k.dest == in.destination) : k.phase == Phase::kStack)
      order.push_back(c);
  }
  if (options().spread_departures) {
    for (int n = 0; n < static_cast<int>(order.size()) && n < count; ++n) {
      int best = n;
      double best_d = -1.0;
      for (int i = n; i < static_cast<int>(order.size()); ++i) {
        double d = std::numeric_limits<double>::infinity();
        for (double l : leaving) d = std::min(d, std::fabs(l - carts_[order[i]].lot_m));
        if (d > best_d + kEps) best_d = d, best = i;
      }
      std::rotate(order.begin() + n, order.begin() + best, order.begin() + best + 1);
      leaving.push_back(carts_[order[n]].lot_m);
    }
  }
  for (int c : order) {
    if (done >= count) break;
    Cart& cart = carts_[c];
    if (cart.station != in.station) continue;
    if (from_ebs ? (cart.phase != Phase::kEbs || cart.dest != in.destination) : cart.phase != Phase::kStack)
      continue;
    if (loading) {
      cart.bag = TakeBag(pair, c);
      if (cart.bag < 0) break;
    }
    cart.dest = in.destination;
    cart.from_ebs = from_ebs;
    StartHandling(c, in.station, /*out=*/true);
    ++done;
  }
  return done;
}

void SumoNodePlant::StartHandling(int cart, int station, bool out) {
  Cart& c = carts_[cart];
  c.phase = out ? Phase::kOutHandling : Phase::kInHandling;
  c.station = station;
  c.ready_s = ReserveServer(station, out);
}

void SumoNodePlant::FinishHandling(model::PlantStep* step) {
  const double now = Now();
  // Handled carts leave in the order their handling ended (then by cart index), as on the link view's plant.
  std::vector<int> ready;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const Cart& cart = carts_[c];
    if (cart.phase == Phase::kOutHandling && cart.ready_s <= now + kEps &&
        !(cart.station >= 0 && station_out(cart.station)))
      ready.push_back(c);
  }
  std::stable_sort(ready.begin(), ready.end(),
                   [&](int a, int b) { return carts_[a].ready_s < carts_[b].ready_s - kEps; });
  std::vector<int> departing(scenario().stations.size(), 0);
  if (!ready.empty()) {
    for (int st = 0; st < static_cast<int>(departing.size()); ++st) departing[st] = DepartingFrom(st);
  }
  // `servers` carts of a station leave at a time: SUMO lets a parked cart back onto its lane only behind a
  // gap, and carts crawling out of a stack block the carts arriving on the same spur (docs/sumo-plant.md).
  for (int c : ready) {  // counted once per SUMO step, not once per ready cart
    const int st = carts_[c].station;
    if (departing[st] < Servers(st) && Depart(c, step)) {
      carts_[c].phase = Phase::kDeparting;
      ++departing[st];
    }
  }
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    Cart& cart = carts_[c];
    if (cart.ready_s > now + kEps || (cart.station >= 0 && station_out(cart.station))) continue;
    if (cart.phase != Phase::kInHandling) continue;
    const StationKind kind = scenario().stations[cart.station].kind;
    const std::string& id = fleet().cart(c).id;
    if (kind == StationKind::kStorage) {
      cart.phase = Phase::kEbs;
      if (cart.bag >= 0) ledger().MarkStored(cart.bag, now);
      continue;
    }
    if (cart.bag >= 0) {
      if (kind == StationKind::kUnloading && graph().destinations()[cart.dest].station == cart.station) {
        Deliver(cart.bag, cart.dest, step);
        cart.bag = -1;
      } else {
        core::Log(core::LogLevel::kWarning, "SUMO plant: {} with bag {} parked at '{}', not its destination",
                  id, cart.bag, scenario().stations[cart.station].id);
      }
    }
    cart.phase = Phase::kStack;
    if (cart.bag < 0) cart.dest = -1;
    mutable_fleet().SetDestinationTag(c, "");
  }
}

// Carts of `station` that left its parking area and are not yet off its spurs.
int SumoNodePlant::DepartingFrom(int station) const {
  int n = 0;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (carts_[c].phase != Phase::kDeparting || carts_[c].station != station) continue;
    const int link = cs.track;
    if (cs.place != CartPlace::kOnTrack || link == spurs_[station].in || link == spurs_[station].out) ++n;
  }
  return n;
}

// A handled cart leaves: from the EBS by Resume (its route continues), from a stack by Dispatch onto the
// successor of its out-link chosen as for any diverge, parking at its destination. False: retry later.
bool SumoNodePlant::Depart(int c, model::PlantStep* step) {
  Cart& cart = carts_[c];
  const network::Destination& dest = graph().destinations()[cart.dest];
  if (cart.from_ebs) {
    const sumo_bridge::CommandResult r = mutable_fleet().Resume(c);
    if (r.ok()) {
      if (cart.bag >= 0) ledger().MarkReleased(cart.bag, Now());
      cart.decided_link = -1;
      cart.next_link = -1;
      cart.next_applied = true;
      return true;
    }
    if (r.status == CommandStatus::kRefused) {
      CountRefusal(r);
      return false;
    }  // rejected (no route beyond the EBS): dispatch it instead
  }
  const int out = spurs_[cart.station].out;
  const int pair = out >= 0 ? model_.PairIndex(out, cart.dest) : -1;
  bool full = false;
  const int next = pair >= 0 ? ChooseSuccessor(pair, out, step, &full) : -1;
  if (next < 0) return false;  // every successor closed or full: wait
  const sumo_bridge::CommandResult r = mutable_fleet().Dispatch(c, {next}, dest.station);
  if (!r.ok()) {
    CountRefusal(r);
    core::Log(core::LogLevel::kDebug, "SUMO plant: dispatch retried: {}", r.message);
    return false;
  }
  if (cart.bag >= 0 && !cart.from_ebs) ledger().MarkLoaded(cart.bag, Now());
  if (cart.bag >= 0 && cart.from_ebs) ledger().MarkReleased(cart.bag, Now());
  cart.decided_link = out;
  cart.next_link = next;
  cart.next_applied = true;
  mutable_fleet().SetDestinationTag(c, dest.id);
  return true;
}

void SumoNodePlant::HandleEvents(const sumo_bridge::StepEvents& events, model::PlantStep* step) {
  for (const sumo_bridge::ParkingEvent& e : events.parked) {
    const int c = e.cart;
    const int st = e.station;
    if (c < 0 || st < 0) continue;
    carts_[c].lot_m = carts_[c].last_pos_m;  // it stopped at its lot, then left the lane
    carts_[c].to_ebs = false;
    carts_[c].held = false;
    carts_[c].next_link = -1;
    carts_[c].next_applied = true;
    StartHandling(c, st, /*out=*/false);
  }
  // The track a cart left is the one before its next (a cart entering from a parking area has none).
  for (const sumo_bridge::TrackEvent& e : events.left) {
    if (!e.parking) carts_[e.cart].prev_link = e.track;
  }
  for (const sumo_bridge::TrackEvent& e : events.entered) {
    const int c = e.cart;
    CountEntry(e, c >= 0 && carts_[c].bag >= 0, step);
    if (c >= 0 && e.parking) carts_[c].prev_link = -1;
  }
}

// docs/design.md, "SUMO plant: actuation": a cart on a link with a choice gets its next link when it nears
// the link's end (within what it covers in a model step plus its braking distance — on ch2's short tracks, at
// entry); refused changes are retried every SUMO step (the fleet counts them).
void SumoNodePlant::RouteDecisions(model::PlantStep* step) {
  const double dt = model_.dt_s();
  const double decel = scenario().carts.decel_mps2;
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    Cart& cart = carts_[c];
    if (cart.phase != Phase::kDeparting && cart.phase != Phase::kMoving) continue;
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place != CartPlace::kOnTrack) continue;
    const int link = cs.track;
    if (link < 0) continue;
    if (cart.phase == Phase::kDeparting && link != spurs_[cart.station].in) cart.phase = Phase::kMoving;
    if (options().sumo_reroute) {  // SUMO routes the carts, apart from early ones
      KeepOutOfRefusingStation(c, step);
      continue;
    }
    // A cart sent past a full station re-decides while it still stands on the link, once the station has
    // room.
    bool retry = false;
    if (options().redecide_diverted && cart.diverted && link == cart.decided_link && !cart.held &&
        cart.next_link >= 0 && cs.speed_mps < fleet().options().halting_speed_mps) {
      const int pair = model_.PairIndex(link, cart.dest);
      for (int i : pair >= 0 ? model_.InputsLeaving(pair) : std::vector<int>{}) {
        const network::Link& to = graph().links()[model_.inputs()[i].to_link];
        if (to.kind == LinkKind::kStationIn && to.station == graph().destinations()[cart.dest].station &&
            Admits(to.station))
          retry = true;
      }
    }
    if (link != cart.decided_link || cart.held || retry) {
      const int pair = model_.PairIndex(link, cart.dest);
      if (pair < 0 || model_.InputsLeaving(pair).empty()) continue;
      const double v = cs.speed_mps;
      if (!cart.held && EdgeLengthM(link) - cs.position_m > DecisionZoneM(v, decel, dt)) continue;
      bool full = false;
      const int next = ChooseSuccessor(pair, link, step, &full);
      if (full && !cart.held) step->blocked_carts += 1.0;
      if (next < 0 && full) {  // admission: wait at the end of the link for room
        if (!cart.held) {
          // Refused when the cart is too close to the link's end to stop there (a link shorter than the
          // braking distance): it drives on, and the refusal is counted (route_changes_refused).
          const sumo_bridge::CommandResult hold = mutable_fleet().Hold(c);
          CountRefusal(hold);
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
      cart.diverted = full;
    }
    if (cart.next_applied) continue;
    const sumo_bridge::CommandResult r = mutable_fleet().SetNextTrack(c, cart.next_link);
    if (r.status == CommandStatus::kRefused) continue;  // retried next SUMO step
    cart.next_applied = true;
    if (!r.ok()) {
      core::Log(core::LogLevel::kWarning, "SUMO plant: {}", r.message);
      continue;
    }
    const network::Link& next = graph().links()[cart.next_link];
    const bool passes_station =
        next.kind == LinkKind::kStationIn && next.station != graph().destinations()[cart.dest].station;
    if (!passes_station) continue;
    const sumo_bridge::CommandResult park = mutable_fleet().Park(c, next.station);
    cart.to_ebs = park.ok();
    if (!park.ok()) {
      CountRefusal(park);
      core::Log(core::LogLevel::kWarning, "SUMO plant: {}", park.message);
    }
  }
}

// sumo-reroute (docs/sumo-plant.md, "Early unloading"): SUMO's rerouting would take a cart into its
// station's in-spur before the window opens. Within the decision zone of a link that leads into the refusing
// in-spur the cart is parked at the EBS instead when the EBS admits it (SUMO then routes it there), else it
// holds at the link's end until the window opens.
void SumoNodePlant::KeepOutOfRefusingStation(int c, model::PlantStep* step) {
  Cart& cart = carts_[c];
  const sumo_bridge::CartState& cs = fleet().cart(c);
  if (cart.to_ebs || cart.dest < 0) return;
  const int pair = model_.PairIndex(cs.track, cart.dest);
  bool refused = false;
  for (int i : pair >= 0 ? model_.InputsLeaving(pair) : std::vector<int>{})
    refused = refused || model_.Refuses(i, step_index());
  if (!refused) {
    if (!cart.held || pair < 0) return;
    // The window opened: a route into the in-spur drops the hold.
    for (int i : model_.InputsLeaving(pair)) {
      const network::Link& to = graph().links()[model_.inputs()[i].to_link];
      if (to.kind != LinkKind::kStationIn || to.station != graph().destinations()[cart.dest].station)
        continue;
      const sumo_bridge::CommandResult r = mutable_fleet().SetNextTrack(c, model_.inputs()[i].to_link);
      CountRefusal(r);
      cart.held = !r.ok();
    }
    return;
  }
  if (cart.held || EdgeLengthM(cs.track) - cs.position_m >
                       DecisionZoneM(cs.speed_mps, scenario().carts.decel_mps2, model_.dt_s()))
    return;
  for (int e : scenario().StationsOfKind(StationKind::kStorage)) {
    if (!Admits(e)) continue;
    const sumo_bridge::CommandResult park = mutable_fleet().Park(c, e);
    CountRefusal(park);
    if (!park.ok()) continue;
    cart.to_ebs = true;
    ++station_load_[e];
    return;
  }
  const sumo_bridge::CommandResult hold = mutable_fleet().Hold(c);
  CountRefusal(hold);
  cart.held = hold.ok();
  if (cart.held) step->blocked_carts += 1.0;
}

// The successor of `link` for the pair's destination: smooth weighted round robin over the open successors
// with the current inputs' relative sizes as weights (the realised shares follow them without drift); with
// no flow commanded, the shortest route. The in-spur of a station without room is no candidate (admission).
// -1 when every successor is closed or full.
int SumoNodePlant::ChooseSuccessor(int pair, int link, model::PlantStep* step, bool* full) {
  const auto& inputs = model_.inputs();
  std::vector<int> open;
  double total = 0.0;
  bool wanted_full = false;  // a full station's in-spur with flow commanded into it
  int full_input = -1;
  bool refused = false;  // the destination's in-spur, refusing before its window (docs/design.md)
  for (int i : model_.InputsLeaving(pair)) {
    const network::Link& to = graph().links()[inputs[i].to_link];
    if (!inputs_[i].connected || closed(inputs[i].to_link) ||
        (to.kind == LinkKind::kStationIn && station_out(to.station)))
      continue;
    if (model_.Refuses(i, step_index())) {
      refused = true;
      continue;
    }
    if (!RoomOn(inputs[i].to_link)) {  // admission (docs/sumo-plant.md)
      full_input = i;
      wanted_full = wanted_full || plan_inputs()[i] > kEps;
      continue;
    }
    open.push_back(i);
    total += std::max(0.0, plan_inputs()[i]);
  }
  if (full_input >= 0 && !wanted_full && total <= kEps) {
    // No flow commanded: blocked when the shortest route goes into the full station.
    const std::vector<int> route = graph().ShortestRoute(link, model_.link_dests()[pair].destination);
    wanted_full = route.size() > 1 && route[1] == inputs[full_input].to_link;
  }
  // Nowhere to go but a refusing station: the cart waits at the end of its link, as at a full one.
  *full = wanted_full || ((full_input >= 0 || refused) && open.empty());
  if (open.empty()) return -1;
  int pick = RoundRobin(open, &inputs_);
  // Early for a refusing station with no other flow planned: what the model does (the EBS, else round again;
  // docs/sumo-plant.md, "Early unloading").
  if (pick < 0 && refused) pick = model::EarlyDetour(model_, open);
  if (pick < 0) {
    pick = open.front();
    const std::vector<int> route = graph().ShortestRoute(link, model_.link_dests()[pair].destination);
    for (int i : open) {
      if (route.size() > 1 && inputs[i].to_link == route[1]) pick = i;
    }
  }
  if (step != nullptr) step->realised_inputs[pick] += 1.0 / model_.dt_s();
  const network::Link& to = graph().links()[inputs[pick].to_link];
  if (to.kind == LinkKind::kStationIn) ++station_load_[to.station];
  if (capacity_factor(inputs[pick].to_link) < 1.0) ++track_load_[inputs[pick].to_link];
  return inputs[pick].to_link;
}

// Admission at station in-spurs: the station's carts as the Observation counts them (stack or EBS + its
// spurs, model::NodeOccupancy) plus the carts committed to its in-spur that are not on it yet. Likewise on
// a track under a capacity drop (fault): its carts plus the carts committed to it.
void SumoNodePlant::RefreshStationLoad() {
  const model::Observation o = Observe();
  const model::NodeOccupancy occupancy(model_, o.state, o.in_transit);
  station_load_.assign(scenario().stations.size(), 0);
  for (int st = 0; st < static_cast<int>(scenario().stations.size()); ++st)
    station_load_[st] = static_cast<int>(std::lround(occupancy.StationCarts(st)));
  track_load_.assign(graph().links().size(), 0);
  for (int l = 0; l < static_cast<int>(graph().links().size()); ++l) {
    if (capacity_factor(l) < 1.0) track_load_[l] = static_cast<int>(std::lround(occupancy.Carts(l)));
  }
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const Cart& cart = carts_[c];
    if ((cart.phase != Phase::kMoving && cart.phase != Phase::kDeparting) || cart.next_link < 0) continue;
    const network::Link& next = graph().links()[cart.next_link];
    const bool station = next.kind == LinkKind::kStationIn;
    if (!station && capacity_factor(cart.next_link) >= 1.0) continue;
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place == CartPlace::kOnTrack && cs.track == cart.next_link) continue;
    ++(station ? station_load_[next.station] : track_load_[cart.next_link]);
  }
}

// Room for one more cart on `link`: a station's in-spur while the station admits it; a track under a
// capacity drop while its carts stay within ⌊factor × capacity⌋ (SUMO's lane keeps its length: the drop is
// realised by admission, as at the stations); any other link.
bool SumoNodePlant::RoomOn(int link) const {
  const network::Link& l = graph().links()[link];
  if (l.kind == LinkKind::kStationIn) return Admits(l.station);
  if (capacity_factor(link) >= 1.0 || track_load_.empty()) return true;
  return track_load_[link] + 1 <= std::floor(capacity_factor(link) * l.capacity_carts + kEps);
}

bool SumoNodePlant::Admits(int station) const {
  return station_load_.empty() || station_load_[station] + 1 <= scenario().stations[station].capacity_carts;
}

}  // namespace bagflow::sumo_plant
