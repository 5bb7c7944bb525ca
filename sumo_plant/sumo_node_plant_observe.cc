// The node view's SUMO plant (sumo_plant/sumo_node_plant.h) observed: the fleet mapped into the node model's
// Observation (docs/sumo-plant.md "Carts", in one place), the timeseries.csv columns and the snapshot
// (docs/outputs.md).

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "model/node_occupancy.h"
#include "sumo_plant/sumo_node_plant.h"
#include "sumo_plant/tolerance.h"

namespace bagflow::sumo_plant {
namespace {

using model::NodeStateKind;
using network::LinkKind;
using network::StationKind;
using sumo_bridge::CartPlace;

// The pipeline slot of something that reaches the end of its link in `seconds`: in_transit[j] arrives
// during step k + j, so j = ⌈seconds / Δt⌉ − 1, within [0, max delay].
int Slot(double seconds, double dt, int max_slot) {
  const int steps = static_cast<int>(std::ceil(std::max(0.0, seconds) / dt - kEps));
  return std::clamp(steps - 1, 0, max_slot);
}

}  // namespace

model::Observation SumoNodePlant::Observe() const {
  const double dt = model_.dt_s();
  const int max_slot = model_.max_delay_steps();
  model::Observation o;
  o.view = network::View::kNode;
  o.step = step_index();
  o.time_s = step_index() * dt;
  o.state = Eigen::VectorXd::Zero(static_cast<int>(model_.states().size()));
  o.in_transit.assign(max_slot + 1, Eigen::VectorXd::Zero(static_cast<int>(model_.link_dests().size())));
  for (int p = 0; p < model_.demand().size(); ++p)
    o.state[model_.BagQueueState(p)] = static_cast<double>(ledger().Waiting(p));
  unmapped_ = 0;
  const double now = Now();
  std::vector<int> straddling;  // moving carts whose rear is not yet on their track
  for (int c = 0; c < static_cast<int>(carts_.size()); ++c) {
    const Cart& cart = carts_[c];
    int state = -1, pair = -1;
    switch (cart.phase) {
      case Phase::kStack:
        state = model_.StackState(cart.station);
        break;
      case Phase::kEbs:
        state = ebs_state_[cart.station][cart.dest];
        break;
      case Phase::kOutHandling:  // on the virtual out-link: loading or release
        pair = spurs_[cart.station].out >= 0 ? model_.PairIndex(spurs_[cart.station].out, cart.dest) : -1;
        break;
      case Phase::kInHandling: {  // on the virtual in-link: unloading or storing
        const int z =
            cart.dest >= 0 ? cart.dest : graph().DestinationIndex(scenario().stations[cart.station].id);
        pair = spurs_[cart.station].in >= 0 && z >= 0 ? model_.PairIndex(spurs_[cart.station].in, z) : -1;
        break;
      }
      case Phase::kDeparting:
      case Phase::kMoving: {
        if (!MapMovingCart(c, &o, /*straddling=*/false, 1.0)) {
          ++unmapped_;
          continue;
        }
        const sumo_bridge::CartState& cs = fleet().cart(c);
        const int link = cs.place == CartPlace::kOnTrack ? cs.track : -1;
        if (cart.phase == Phase::kMoving && link >= 0 && cart.prev_link >= 0 &&
            graph().links()[link].kind == LinkKind::kTrack &&
            graph().links()[cart.prev_link].kind == LinkKind::kTrack &&
            cs.position_m < scenario().carts.length_m && model_.PairIndex(cart.prev_link, cart.dest) >= 0)
          straddling.push_back(c);
        continue;
      }
    }
    if (state >= 0) {
      o.state[state] += 1.0;
    } else if (pair >= 0) {
      o.in_transit[Slot(cart.ready_s - now, dt, max_slot)][pair] += 1.0;
    } else {
      ++unmapped_;
    }
  }
  MapStraddlingCarts(straddling, &o);
  return o;
}

// A cart on the network: halting on a track → the track queue x_{l,z}; moving → in transit on (l, z),
// arriving after remaining length / the cart's free speed (at least the current step). A cart leaving its
// stack is on the station's out-link; a cart on a junction at the end of the link it left. `straddling`: the
// cart is counted at the end of the link it came from (Cart::prev_link), as a cart on the junction; `sign` −1
// takes a mapping back.
bool SumoNodePlant::MapMovingCart(int c, model::Observation* o, bool straddling, double sign) const {
  const Cart& cart = carts_[c];
  const sumo_bridge::CartState& cs = fleet().cart(c);
  const int max_slot = model_.max_delay_steps();
  int link = cs.track;
  if (cart.phase == Phase::kDeparting && (cs.place != CartPlace::kOnTrack || link == spurs_[cart.station].in))
    link = spurs_[cart.station].out;
  if (straddling) link = cart.prev_link;
  const int pair = link >= 0 ? model_.PairIndex(link, cart.dest) : -1;
  if (pair < 0) return false;
  const model::LinkDest& ld = model_.link_dests()[pair];
  const bool on_lane = !straddling && cs.place == CartPlace::kOnTrack && link == cs.track;
  if ((on_lane || straddling) && ld.queue_state >= 0 && cs.speed_mps < fleet().options().halting_speed_mps) {
    o->state[ld.queue_state] += sign;
    return true;
  }
  const double remaining = on_lane ? std::max(0.0, EdgeLengthM(link) - cs.position_m) : 0.0;
  const double v = std::max(0.1, scenario().carts.max_speed_mps);
  o->in_transit[Slot(remaining / v, model_.dt_s(), max_slot)][pair] += sign;
  return true;
}

// A cart whose front has just entered a track, its rear not yet on it (front less than a cart length past the
// start), may be one cart more than the track holds: SUMO's jam spacing (length + minGap) fits ⌊length /
// spacing⌋ carts and the front of one more (ch2: 10 fronts on a 15 m lane of capacity 9). Such a cart is
// counted at the end of the track it came from, as a cart on the junction — only where its track would
// otherwise be above its capacity (a start above capacity makes the MPC infeasible), the last one in first.
// Not from a station's out-spur: that would count it in the station (admission).
void SumoNodePlant::MapStraddlingCarts(const std::vector<int>& candidates, model::Observation* o) const {
  if (candidates.empty()) return;
  std::vector<int> order = candidates;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return fleet().cart(a).position_m < fleet().cart(b).position_m; });
  for (int c : order) {
    const int link = fleet().cart(c).track;
    const model::NodeOccupancy occupancy(model_, o->state, o->in_transit);
    if (occupancy.Carts(link) <= graph().links()[link].capacity_carts + kEps) continue;
    MapMovingCart(c, o, /*straddling=*/false, -1.0);
    MapMovingCart(c, o, /*straddling=*/true, 1.0);
  }
}

int SumoNodePlant::StationCarts(int station) const {
  const model::Observation o = Observe();
  return static_cast<int>(
      std::lround(model::NodeOccupancy(model_, o.state, o.in_transit).StationCarts(station)));
}

std::vector<std::string> SumoNodePlant::RecordColumns() const {
  std::vector<std::string> columns;
  for (int o : scenario().StationsOfKind(StationKind::kLoading))
    columns.push_back(fmt::format("bag[{}]", scenario().stations[o].id));
  for (int st = 0; st < static_cast<int>(scenario().stations.size()); ++st) {
    if (model_.StackState(st) >= 0) columns.push_back(fmt::format("stack[{}]", scenario().stations[st].id));
  }
  for (int e : scenario().StationsOfKind(StationKind::kStorage))
    columns.push_back(fmt::format("ebs[{}]", scenario().stations[e].id));
  for (const network::Track& t : scenario().tracks) columns.push_back(fmt::format("track[{}]", t.id));
  return columns;
}

model::PlantSnapshot SumoNodePlant::Snapshot() const {
  const int num_stations = static_cast<int>(scenario().stations.size());
  std::vector<double> bags(num_stations, 0.0), stack(num_stations, 0.0), ebs(num_stations, 0.0);
  for (int p = 0; p < model_.demand().size(); ++p)
    bags[model_.demand().pairs()[p].origin_station] += static_cast<double>(ledger().Waiting(p));
  for (const Cart& cart : carts_) {
    if (cart.phase == Phase::kStack) stack[cart.station] += 1.0;
    if (cart.phase == Phase::kEbs) ebs[cart.station] += 1.0;
  }
  std::vector<double> on_track(scenario().tracks.size(), 0.0);
  for (int c = 0; c < fleet().size(); ++c) {
    const sumo_bridge::CartState& cs = fleet().cart(c);
    if (cs.place != CartPlace::kOnTrack) continue;
    if (const int t = graph().links()[cs.track].track; t >= 0) on_track[t] += 1.0;
  }
  model::PlantSnapshot snap;
  for (int o : scenario().StationsOfKind(StationKind::kLoading)) snap.values.push_back(bags[o]);
  for (int st = 0; st < num_stations; ++st) {
    if (model_.StackState(st) >= 0) snap.values.push_back(stack[st]);
  }
  for (int e : scenario().StationsOfKind(StationKind::kStorage)) {
    snap.values.push_back(ebs[e]);
    snap.ebs_carts += ebs[e];
  }
  for (int t = 0; t < static_cast<int>(scenario().tracks.size()); ++t) {
    snap.values.push_back(on_track[t]);
    const network::Link& link = graph().links()[graph().LinkIndex(scenario().tracks[t].id)];
    if (on_track[t] > snap.max_track_carts) snap.max_track_carts = on_track[t], snap.max_track = link.id;
    if (on_track[t] > link.capacity_carts + kEps) ++snap.tracks_over_capacity;
  }
  FleetTotals(&snap);
  return snap;
}

int SumoNodePlant::BagsOnCarts() const {
  return static_cast<int>(std::count_if(carts_.begin(), carts_.end(),
                                        [](const Cart& c) { return c.bag >= 0 && c.phase != Phase::kEbs; }));
}

int SumoNodePlant::BagsStored() const {
  return static_cast<int>(std::count_if(carts_.begin(), carts_.end(),
                                        [](const Cart& c) { return c.bag >= 0 && c.phase == Phase::kEbs; }));
}

}  // namespace bagflow::sumo_plant
