// The fleet's state tracking (sumo_bridge/fleet.h): spawning, stepping, the events of a step, the counts and
// the checks. Its commands are in fleet_commands.cc.

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "core/error.h"
#include "core/log.h"
#include "sumo_bridge/fleet.h"
#include "sumo_bridge/libsumo_call.h"

namespace bagflow::sumo_bridge {
namespace {

using internal::Ask;
using internal::Must;

// libsumo's stop-state bits (TraCI "stop state" variable).
constexpr int kStopStopped = 0x01;
constexpr int kStopParking = 0x02;
// The largest difference allowed between a speed derived from the distance moved in a step and SUMO's.
constexpr double kSpeedRounding = 1e-9;

// libsumo's stop state of a cart; -1 while SUMO has not inserted it.
int StopStateOf(const std::string& id) {
  const SumoResult<int> state = Ask("getStopState", [&] { return libsumo::Vehicle::getStopState(id); });
  return state.ok() ? state.value : -1;
}

}  // namespace

const char* ToString(CartPlace place) {
  switch (place) {
    case CartPlace::kPending:
      return "pending";
    case CartPlace::kParked:
      return "parked";
    case CartPlace::kOnTrack:
      return "on track";
    case CartPlace::kBetween:
      return "between tracks";
  }
  return "?";
}

std::string FleetOptions::Validate() const {
  if (cart_prefix.empty()) return "cart_prefix must not be empty";
  if (!(stop_duration_s > 0)) return fmt::format("stop_duration_s {} must be > 0", stop_duration_s);
  if (!(halting_speed_mps > 0)) return fmt::format("halting_speed_mps {} must be > 0", halting_speed_mps);
  return "";
}

SumoFleet::SumoFleet(SumoSession& session, const network::Scenario& scenario, const ExportResult& exported,
                     const FleetOptions& options)
    : session_(&session),
      options_(options),
      view_(scenario.view),
      vtype_(exported.vtype_id),
      connections_(exported.connections) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("fleet options", problem);
  }
  if (!session.is_open()) throw core::RuntimeError("SumoFleet: the session is closed");
  std::sort(connections_.begin(), connections_.end());
  for (const network::Station& st : scenario.stations) station_ids_.push_back(st.id);
  area_of_station_.assign(scenario.stations.size(), -1);
  for (const ExportedParkingArea& a : exported.parking_areas) {
    area_of_station_[a.station] = static_cast<int>(areas_.size());
    areas_.push_back({a.station, a.id, a.edge_id});
  }
  for (const ExportedEdge& e : exported.edges) {
    BAGFLOW_ASSERT(e.link >= 0, "exported edge '{}' without its graph link", e.id);
    if (e.link >= static_cast<int>(tracks_.size())) tracks_.resize(e.link + 1);
    tracks_[e.link].id = e.id;
    track_index_[e.id] = e.link;
  }
  const std::string where = scenario.source_path.empty() ? scenario.name : scenario.source_path;
  std::set<std::string> spawn_routes;
  for (int s = 0; s < static_cast<int>(scenario.stations.size()); ++s) {
    const network::Station& st = scenario.stations[s];
    const auto initial = scenario.carts.initial_by_station.find(st.id);
    if (initial == scenario.carts.initial_by_station.end() || initial->second == 0) continue;
    const StationArea* area = AreaOf(s);
    if (area == nullptr) {
      throw core::InputError(where, fmt::format("carts: initial: station '{}' starts with {} carts but has "
                                                "no parking area in the SUMO export",
                                                st.id, initial->second));
    }
    const std::string route_id = "bagflow_spawn_" + area->edge;
    if (spawn_routes.insert(route_id).second) {
      Must("Route::add", [&] { libsumo::Route::add(route_id, {area->edge}); });
    }
    for (int k = 0; k < initial->second; ++k) {
      const std::string id = options_.cart_prefix + std::to_string(carts_.size());
      const std::string what = "adding cart '" + id + "'";
      // departPos "stop": inserted at its parking stop, so it parks without driving.
      Must(what,
           [&] { libsumo::Vehicle::add(id, route_id, exported.vtype_id, "now", "first", "stop", "0"); });
      if (const SumoResult<> stop = StopAtArea(id, *area); !stop.ok())
        internal::ThrowRefused(what, stop.message);
      index_[id] = static_cast<int>(carts_.size());
      Cart cart;
      cart.state.id = id;
      cart.state.station = s;
      cart.state.park_target = s;
      carts_.push_back(std::move(cart));
      initial_stays_.push_back({id, st.id, area->parking_area, area->edge});
    }
  }
  if (size() != scenario.carts.fleet) {
    throw core::InputError(where, fmt::format("carts: initial carts sum to {}, but the fleet is {}", size(),
                                              scenario.carts.fleet));
  }
  // SUMO never moves a cart faster than its vType's maximum speed.
  step_s_ = session.step_length_s();
  max_step_m_ = step_s_ * Must("vType max speed", [&] { return libsumo::VehicleType::getMaxSpeed(vtype_); });
  euler_ =
      Must("step method", [] { return libsumo::Simulation::getOption("step-method.ballistic"); }) == "false";
  sumo_pending_ = size();
}

StepEvents SumoFleet::Step() {
  session_->Step();
  StepEvents events;
  events.time_s = session_->time_s();
  // The fleet check. SUMO removes a vehicle only when it arrives (leaves the simulation) — teleports are off
  // and collisions only warn — so while no vehicle has arrived since the last full check and the carts still
  // pending insertion are as many as SUMO's pending vehicles, every cart is there; else the per-id check.
  const int arrived = Must("getArrivedNumber", [] { return libsumo::Simulation::getArrivedNumber(); });
  const auto pending = Must("getPendingVehicles", [] { return libsumo::Simulation::getPendingVehicles(); });
  if (arrived > 0 || static_cast<int>(pending.size()) != sumo_pending_ || !full_check_done_) {
    const auto known = Must("Vehicle::getIDList", [] { return libsumo::Vehicle::getIDList(); });
    CheckFleet(known, pending, events);
    full_check_done_ = true;
  }
  MarkStopEvents();
  for (int i = 0; i < size(); ++i) {
    // A parked cart stays parked until a command (its stop lasts "until told"): no queries for it.
    Cart& cart = carts_[i];
    if (cart.lost || (cart.state.place == CartPlace::kParked && !cart.commanded)) continue;
    UpdateCart(i, events);
    if (cart.state.place == CartPlace::kParked) cart.commanded = false;
  }
  if (options_.verify_cached_state) {
    for (int i = 0; i < size(); ++i) VerifyCart(i);
  }
  events.collisions = Must("collisions", [] { return libsumo::Simulation::getCollidingVehiclesNumber(); });
  events.teleports = Must("teleports", [] { return libsumo::Simulation::getStartingTeleportNumber(); });
  collisions_ += events.collisions;
  teleports_ += events.teleports;
  // Counts().Consistent(): every cart has one place of ours, so what remains to check is SUMO's count.
  if (known_to_sumo_ + sumo_pending_ != size()) ++fleet_violations_;
  return events;
}

// A cart's stop state changes only when it reaches or ends a stop (SUMO lists those carts every step) or by
// our commands (which mark the cart themselves): only those carts are asked for it again.
void SumoFleet::MarkStopEvents() {
  const auto mark = [this](const std::vector<std::string>& ids) {
    for (const std::string& id : ids) {
      const int index = CartIndex(id);
      if (index >= 0) carts_[index].requery = true;
    }
  };
  if (Must("stop events", [] { return libsumo::Simulation::getStopStartingVehiclesNumber(); }) > 0)
    mark(Must("stop events", [] { return libsumo::Simulation::getStopStartingVehiclesIDList(); }));
  if (Must("stop events", [] { return libsumo::Simulation::getStopEndingVehiclesNumber(); }) > 0)
    mark(Must("stop events", [] { return libsumo::Simulation::getStopEndingVehiclesIDList(); }));
  if (Must("parking events", [] { return libsumo::Simulation::getParkingStartingVehiclesNumber(); }) > 0)
    mark(Must("parking events", [] { return libsumo::Simulation::getParkingStartingVehiclesIDList(); }));
  if (Must("parking events", [] { return libsumo::Simulation::getParkingEndingVehiclesNumber(); }) > 0)
    mark(Must("parking events", [] { return libsumo::Simulation::getParkingEndingVehiclesIDList(); }));
}

// Which carts SUMO has and which it has yet to insert; a cart in neither is lost (it must never happen: every
// route ends in a stop, teleports are off and collisions only warn).
void SumoFleet::CheckFleet(const std::vector<std::string>& known, const std::vector<std::string>& pending,
                           StepEvents& events) {
  // SUMO holds no vehicle but the fleet's (the export's route file has only the vType): when it reports as
  // many vehicles as the fleet has, every cart is there, and the per-id check (a map lookup per cart and
  // step, the bridge's largest cost on ch4) is not needed.
  if (known.size() + pending.size() == carts_.size() &&
      std::none_of(carts_.begin(), carts_.end(), [](const Cart& c) { return c.lost; })) {
    known_to_sumo_ = static_cast<int>(known.size());
    sumo_pending_ = static_cast<int>(pending.size());
    return;
  }
  std::vector<bool> seen(carts_.size(), false);
  known_to_sumo_ = 0;
  sumo_pending_ = 0;
  for (const auto* ids : {&known, &pending}) {
    for (const std::string& id : *ids) {
      const auto it = index_.find(id);
      if (it == index_.end()) continue;  // not ours
      seen[it->second] = true;
      ++(ids == &known ? known_to_sumo_ : sumo_pending_);
    }
  }
  for (int i = 0; i < size(); ++i) {
    Cart& cart = carts_[i];
    if (seen[i] || cart.lost) continue;
    // Vehicle::getIDList leaves out carts that left a parking area and wait for a gap on the lane (SUMO keeps
    // them in its vehicle transfer); libsumo still answers for them.
    if (Ask("getStopState", [&] { libsumo::Vehicle::getStopState(cart.state.id); }).ok()) {
      ++known_to_sumo_;
      continue;
    }
    cart.lost = true;
    events.lost_carts.push_back(i);
    core::Log(core::LogLevel::kWarning, "t = {} s: cart '{}' ({} '{}') is no longer in SUMO", events.time_s,
              cart.state.id, ToString(cart.state.place), TrackId(cart.state.track));
  }
}

void SumoFleet::UpdateCart(int index, StepEvents& events) {
  Cart& kept = carts_[index];
  CartState& cart = kept.state;
  const std::string& id = cart.id;
  const bool asked = kept.requery || kept.stop_state < 0;
  if (asked) {
    kept.stop_state = StopStateOf(id);
    kept.requery = false;
  }
  const int stop_state = kept.stop_state;
  if (stop_state < 0) return;  // pending in SUMO's insertion queue
  const CartPlace was = cart.place;
  const bool was_holding = cart.holding;
  const bool was_leaving = cart.leaving();
  int left_track = -1;    // the track the cart left this step
  int left_station = -1;  // the station whose parking area it left this step
  bool entered = false;   // onto a track this step
  const bool parked = (stop_state & kStopParking) != 0 && (stop_state & kStopStopped) != 0;
  if (parked) {
    if (was != CartPlace::kParked) {
      const auto stops = Must("getStops", [&] { return libsumo::Vehicle::getStops(id, 1); });
      const auto area = std::find_if(areas_.begin(), areas_.end(), [&](const StationArea& a) {
        return !stops.empty() && a.parking_area == stops.front().stoppingPlaceID;
      });
      cart.station = area == areas_.end() ? -1 : area->station;
    }
    if (was == CartPlace::kOnTrack) left_track = cart.track;
    cart.place = CartPlace::kParked;
    cart.track = -1;
    cart.speed_mps = 0.0;
    cart.position_m = 0.0;
    cart.holding = false;
  } else if (was == CartPlace::kPending) {
    return;  // inserted at its stop, parks next step
  } else {
    // Standing at its hold since an earlier step, with no stop event or command since: it has not moved.
    if (!asked && cart.holding && cart.speed_mps == 0.0) return;
    // On a long track (over twice what a cart covers in a step) a cart that has not moved back is still on
    // it: on the next lane it would be at most one step's travel from its start, behind where it was.
    if (!asked && was == CartPlace::kOnTrack && kept.long_track) {
      const double position = Must("getLanePosition", [&] { return libsumo::Vehicle::getLanePosition(id); });
      if (position >= cart.position_m) {
        // SUMO's Euler update moves a cart by speed × step: its speed is the distance over the step (to
        // rounding, ~1e-13 m/s), without asking.
        cart.speed_mps = euler_ ? (position - cart.position_m) / step_s_
                                : Must("getSpeed", [&] { return libsumo::Vehicle::getSpeed(id); });
        cart.position_m = position;
        cart.holding = (stop_state & kStopStopped) != 0;
        if (cart.holding && !was_holding) events.held.push_back({index, cart.track, events.time_s, false});
        return;
      }
    }
    const std::string road = Must("getRoadID", [&] { return libsumo::Vehicle::getRoadID(id); });
    const bool on_lane = !road.empty() && road.front() != ':';
    const int road_track = on_lane ? TrackIndex(road) : -1;
    BAGFLOW_ASSERT(!on_lane || road_track >= 0, "cart '{}' on edge '{}', which the export does not have", id,
                   road);
    if (was == CartPlace::kOnTrack && (!on_lane || road_track != cart.track)) left_track = cart.track;
    entered = on_lane && (was != CartPlace::kOnTrack || road_track != cart.track);
    cart.place = on_lane ? CartPlace::kOnTrack : CartPlace::kBetween;
    if (entered) kept.long_track = TrackLength(road_track) > 2.0 * max_step_m_;
    if (on_lane) cart.track = road_track;
    if (!road.empty()) {
      cart.speed_mps = Must("getSpeed", [&] { return libsumo::Vehicle::getSpeed(id); });
      cart.position_m =
          on_lane ? Must("getLanePosition", [&] { return libsumo::Vehicle::getLanePosition(id); }) : 0.0;
    } else {
      cart.speed_mps = 0.0;  // leaving a parking area: off the lane until SUMO finds a gap
      cart.position_m = 0.0;
    }
    cart.holding = on_lane && (stop_state & kStopStopped) != 0;
    if (was == CartPlace::kParked) left_station = cart.station;
    cart.station = -1;
  }

  const double t = events.time_s;
  if (was == CartPlace::kPending && cart.place == CartPlace::kParked) {
    events.spawned.push_back({index, cart.station, t});
    return;
  }
  if (was != CartPlace::kParked && cart.place == CartPlace::kParked) {
    events.parked.push_back({index, cart.station, t});
  }
  if (was == CartPlace::kParked && cart.place != CartPlace::kParked) {
    events.unparked.push_back({index, left_station, t});
  }
  if (left_track >= 0) events.left.push_back({index, left_track, t, cart.place == CartPlace::kParked});
  // From a parking area: it left one in this step, or in an earlier one and was not on a lane since.
  if (entered) events.entered.push_back({index, cart.track, t, was_leaving || was == CartPlace::kParked});
  if (cart.holding && !was_holding) events.held.push_back({index, cart.track, t, false});
}

// FleetOptions::verify_cached_state: what Step kept of a cart without asking SUMO is what SUMO says.
void SumoFleet::VerifyCart(int index) {
  const Cart& kept = carts_[index];
  const CartState& cart = kept.state;
  if (kept.lost || kept.stop_state < 0 || cart.place == CartPlace::kPending) return;
  const std::string& id = cart.id;
  std::vector<std::string> wrong;
  const int stop_state = StopStateOf(id);
  if (stop_state != kept.stop_state)
    wrong.push_back(fmt::format("stop state {} (kept {})", stop_state, kept.stop_state));
  if (cart.place == CartPlace::kOnTrack) {
    const std::string road = Must("getRoadID", [&] { return libsumo::Vehicle::getRoadID(id); });
    const double speed = Must("getSpeed", [&] { return libsumo::Vehicle::getSpeed(id); });
    const double position = Must("getLanePosition", [&] { return libsumo::Vehicle::getLanePosition(id); });
    if (road != TrackId(cart.track))
      wrong.push_back(fmt::format("track '{}' (kept '{}')", road, TrackId(cart.track)));
    // A speed kept from the distance moved differs from SUMO's by rounding only.
    if (std::abs(speed - cart.speed_mps) > kSpeedRounding)
      wrong.push_back(fmt::format("speed {} (kept {})", speed, cart.speed_mps));
    if (position != cart.position_m)
      wrong.push_back(fmt::format("position {} (kept {})", position, cart.position_m));
  }
  if (wrong.empty()) return;
  if (++verify_mismatches_ <= 10) {
    core::Log(core::LogLevel::kWarning, "t = {} s: cart '{}' ({}): SUMO has {}", time_s(), id,
              ToString(cart.place), fmt::join(wrong, ", "));
  }
}

bool SumoFleet::StepUntilSpawned(double max_time_s) {
  while (!AllSpawned() && session_->time_s() + 1e-9 < max_time_s) Step();
  return AllSpawned();
}

FleetCounts SumoFleet::Counts() const {
  FleetCounts counts;
  counts.fleet = size();
  for (const Cart& c : carts_) {
    switch (c.state.place) {
      case CartPlace::kPending:
        ++counts.pending;
        break;
      case CartPlace::kParked:
        ++counts.parked;
        break;
      case CartPlace::kOnTrack:
        ++counts.on_track;
        break;
      case CartPlace::kBetween:
        ++counts.between;
        break;
    }
  }
  counts.known_to_sumo = known_to_sumo_;
  counts.sumo_pending = sumo_pending_;
  return counts;
}

double SumoFleet::TrackLength(int track) const {
  const Track& t = tracks_[track];
  if (t.length_m < 0.0) {
    t.length_m = Must("lane length of '" + t.id + "'", [&] { return libsumo::Lane::getLength(t.id + "_0"); });
  }
  return t.length_m;
}

int SumoFleet::CartIndex(const std::string& id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

const CartState& SumoFleet::cart(int index) const { return carts_[RequireCart(index)].state; }

const std::string& SumoFleet::TrackId(int track) const {
  static const std::string kNone;
  return track >= 0 && track < static_cast<int>(tracks_.size()) ? tracks_[track].id : kNone;
}

int SumoFleet::TrackIndex(const std::string& id) const {
  const auto it = track_index_.find(id);
  return it == track_index_.end() ? -1 : it->second;
}

const std::string& SumoFleet::StationId(int station) const {
  static const std::string kNone;
  return station >= 0 && station < static_cast<int>(station_ids_.size()) ? station_ids_[station] : kNone;
}

}  // namespace bagflow::sumo_bridge
