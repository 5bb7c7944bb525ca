#include "sumo_bridge/fleet.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "core/error.h"
#include "core/log.h"

namespace bagflow::sumo_bridge {
namespace {

// libsumo's stop-state bits (TraCI "stop state" variable).
constexpr int kStopStopped = 0x01;
constexpr int kStopParking = 0x02;
// The largest difference allowed between a speed derived from the distance moved in a step and SUMO's.
constexpr double kSpeedRounding = 1e-9;

// Runs a libsumo call that must work (a state query on a cart SUMO knows): any libsumo exception is a
// core::RuntimeError.
template <typename F>
auto Checked(const std::string& what, F&& call) {
  try {
    return call();
  } catch (const libsumo::FatalTraCIError& e) {
    throw core::RuntimeError(fmt::format("SUMO {}: fatal error: {}", what, e.what()));
  } catch (const libsumo::TraCIException& e) {
    throw core::RuntimeError(fmt::format("SUMO {}: {}", what, e.what()));
  }
}

// Runs a libsumo command that SUMO may refuse: returns libsumo's message when refused (TraCIException).
template <typename F>
std::optional<std::string> Refusal(F&& call) {
  try {
    call();
    return std::nullopt;
  } catch (const libsumo::FatalTraCIError& e) {
    throw core::RuntimeError(fmt::format("SUMO: fatal error: {}", e.what()));
  } catch (const libsumo::TraCIException& e) {
    return std::string(e.what());
  }
}

std::string Joined(const std::vector<std::string>& items) {
  return items.empty() ? "none" : fmt::format("{}", fmt::join(items, ", "));
}

// SUMO's shortest path (travel time, its own router) from `from` to `to`, both included; empty when none.
std::vector<std::string> ShortestEdges(const std::string& from, const std::string& to,
                                       const std::string& vtype) {
  std::vector<std::string> edges;
  const auto refused = Refusal([&] { edges = libsumo::Simulation::findRoute(from, to, vtype).edges; });
  if (refused) return {};
  return edges;
}

// libsumo's stop state of a cart; -1 while SUMO has not inserted it.
int StopStateOf(const std::string& id) {
  try {
    return libsumo::Vehicle::getStopState(id);
  } catch (const libsumo::TraCIException&) {
    return -1;
  }
}

// Removes every stop the cart still has (a hold it may be standing at included: it then drives on).
void ClearStops(const std::string& id) {
  while (!Checked("getStops", [&] { return libsumo::Vehicle::getStops(id, 1); }).empty()) {
    Checked("replaceStop", [&] {
      libsumo::Vehicle::replaceStop(id, 0, "");
      return 0;
    });
  }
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

const char* ToString(CommandStatus status) {
  switch (status) {
    case CommandStatus::kOk:
      return "ok";
    case CommandStatus::kRejected:
      return "rejected";
    case CommandStatus::kRefused:
      return "refused by SUMO";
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
  for (const ExportedParkingArea& a : exported.parking_areas) {
    areas_.push_back({scenario.stations[a.station].id, a.id, a.edge_id});
  }
  const std::string where = scenario.source_path.empty() ? scenario.name : scenario.source_path;
  std::set<std::string> spawn_routes;
  for (const network::Station& st : scenario.stations) {
    const auto initial = scenario.carts.initial_by_station.find(st.id);
    if (initial == scenario.carts.initial_by_station.end() || initial->second == 0) continue;
    const StationArea* area = AreaOf(st.id);
    if (area == nullptr) {
      throw core::InputError(where, fmt::format("carts: initial: station '{}' starts with {} carts but has "
                                                "no parking area in the SUMO export",
                                                st.id, initial->second));
    }
    const std::string route_id = "bagflow_spawn_" + area->edge;
    if (spawn_routes.insert(route_id).second) {
      Checked("Route::add", [&] {
        libsumo::Route::add(route_id, {area->edge});
        return 0;
      });
    }
    for (int k = 0; k < initial->second; ++k) {
      const std::string id = options_.cart_prefix + std::to_string(carts_.size());
      Checked("adding cart '" + id + "'", [&] {
        // departPos "stop": inserted at its parking stop, so it parks without driving.
        libsumo::Vehicle::add(id, route_id, exported.vtype_id, "now", "first", "stop", "0");
        libsumo::Vehicle::setStop(id, area->parking_area, 1.0, 0, options_.stop_duration_s,
                                  libsumo::STOP_PARKING_AREA | libsumo::STOP_PARKING);
        return 0;
      });
      index_[id] = static_cast<int>(carts_.size());
      CartState cart;
      cart.id = id;
      cart.station = st.id;
      cart.park_target = st.id;
      carts_.push_back(cart);
    }
  }
  if (size() != scenario.carts.fleet) {
    throw core::InputError(where, fmt::format("carts: initial carts sum to {}, but the fleet is {}", size(),
                                              scenario.carts.fleet));
  }
  books_.assign(carts_.size(), Book{});
  // SUMO never moves a cart faster than its vType's maximum speed.
  step_s_ = session.step_length_s();
  max_step_m_ =
      step_s_ * Checked("vType max speed", [&] { return libsumo::VehicleType::getMaxSpeed(vtype_); });
  euler_ = Checked("step method", [] { return libsumo::Simulation::getOption("step-method.ballistic"); }) ==
           "false";
  sumo_pending_ = size();
}

StepEvents SumoFleet::Step() {
  session_->Step();
  StepEvents events;
  events.time_s = session_->time_s();
  // The fleet check. SUMO removes a vehicle only when it arrives (leaves the simulation) — teleports are off
  // and collisions only warn — so while no vehicle has arrived since the last full check and the carts still
  // pending insertion are as many as SUMO's pending vehicles, every cart is there; else the per-id check.
  const int arrived = Checked("getArrivedNumber", [] { return libsumo::Simulation::getArrivedNumber(); });
  const auto pending =
      Checked("getPendingVehicles", [] { return libsumo::Simulation::getPendingVehicles(); });
  if (arrived > 0 || static_cast<int>(pending.size()) != sumo_pending_ || !full_check_done_) {
    const auto known = Checked("Vehicle::getIDList", [] { return libsumo::Vehicle::getIDList(); });
    CheckFleet(known, pending, events);
    full_check_done_ = true;
  }
  MarkStopEvents();
  for (int i = 0; i < size(); ++i) {
    // A parked cart stays parked until a command (its stop lasts "until told"): no queries for it.
    if (books_[i].lost || (carts_[i].place == CartPlace::kParked && !books_[i].commanded)) continue;
    UpdateCart(i, events);
    if (carts_[i].place == CartPlace::kParked) books_[i].commanded = false;
  }
  if (options_.verify_cached_state) {
    for (int i = 0; i < size(); ++i) VerifyCart(i);
  }
  events.collisions = Checked("collisions", [] { return libsumo::Simulation::getCollidingVehiclesNumber(); });
  events.teleports = Checked("teleports", [] { return libsumo::Simulation::getStartingTeleportNumber(); });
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
      if (index >= 0) books_[index].requery = true;
    }
  };
  if (Checked("stop events", [] { return libsumo::Simulation::getStopStartingVehiclesNumber(); }) > 0)
    mark(libsumo::Simulation::getStopStartingVehiclesIDList());
  if (Checked("stop events", [] { return libsumo::Simulation::getStopEndingVehiclesNumber(); }) > 0)
    mark(libsumo::Simulation::getStopEndingVehiclesIDList());
  if (Checked("parking events", [] { return libsumo::Simulation::getParkingStartingVehiclesNumber(); }) > 0)
    mark(libsumo::Simulation::getParkingStartingVehiclesIDList());
  if (Checked("parking events", [] { return libsumo::Simulation::getParkingEndingVehiclesNumber(); }) > 0)
    mark(libsumo::Simulation::getParkingEndingVehiclesIDList());
}

// Which carts SUMO has and which it has yet to insert; a cart in neither is lost (it must never happen: every
// route ends in a stop, teleports are off and collisions only warn).
void SumoFleet::CheckFleet(const std::vector<std::string>& known, const std::vector<std::string>& pending,
                           StepEvents& events) {
  // SUMO holds no vehicle but the fleet's (the export's route file has only the vType): when it reports as
  // many vehicles as the fleet has, every cart is there, and the per-id check (a map lookup per cart and
  // step, the bridge's largest cost on ch4) is not needed.
  if (known.size() + pending.size() == carts_.size() &&
      std::none_of(books_.begin(), books_.end(), [](const Book& b) { return b.lost; })) {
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
    if (seen[i] || books_[i].lost) continue;
    // Vehicle::getIDList leaves out carts that left a parking area and wait for a gap on the lane (SUMO keeps
    // them in its vehicle transfer); libsumo still answers for them.
    if (!Refusal([&] { libsumo::Vehicle::getStopState(carts_[i].id); })) {
      ++known_to_sumo_;
      continue;
    }
    books_[i].lost = true;
    events.lost_carts.push_back(carts_[i].id);
    core::Log(core::LogLevel::kWarning, "t = {} s: cart '{}' ({} '{}') is no longer in SUMO", events.time_s,
              carts_[i].id, ToString(carts_[i].place), carts_[i].track);
  }
}

void SumoFleet::UpdateCart(int index, StepEvents& events) {
  CartState& cart = carts_[index];
  const std::string& id = cart.id;
  const bool asked = books_[index].requery || books_[index].stop_state < 0;
  if (asked) {
    books_[index].stop_state = StopStateOf(id);
    books_[index].requery = false;
  }
  const int stop_state = books_[index].stop_state;
  if (stop_state < 0) return;  // pending in SUMO's insertion queue
  const CartPlace was = cart.place;
  const bool was_holding = cart.holding;
  std::string left_track;    // the track the cart left this step
  std::string left_station;  // the station whose parking area it left this step
  bool entered = false;      // onto a track this step
  const bool parked = (stop_state & kStopParking) != 0 && (stop_state & kStopStopped) != 0;
  if (parked) {
    if (was != CartPlace::kParked) {
      const auto stops = Checked("getStops", [&] { return libsumo::Vehicle::getStops(id, 1); });
      const auto area = std::find_if(areas_.begin(), areas_.end(), [&](const StationArea& a) {
        return !stops.empty() && a.parking_area == stops.front().stoppingPlaceID;
      });
      cart.station = area == areas_.end() ? "" : area->station;
    }
    if (was == CartPlace::kOnTrack) left_track = std::move(cart.track);
    cart.place = CartPlace::kParked;
    cart.track.clear();
    cart.speed_mps = 0.0;
    cart.position_m = 0.0;
    cart.holding = false;
  } else if (books_[index].spawning) {
    return;  // inserted at its stop, parks next step
  } else {
    // Standing at its hold since an earlier step, with no stop event or command since: it has not moved.
    if (!asked && cart.holding && cart.speed_mps == 0.0) return;
    // On a long track (over twice what a cart covers in a step) a cart that has not moved back is still on
    // it: on the next lane it would be at most one step's travel from its start, behind where it was.
    if (!asked && was == CartPlace::kOnTrack && books_[index].long_track) {
      const double position =
          Checked("getLanePosition", [&] { return libsumo::Vehicle::getLanePosition(id); });
      if (position >= cart.position_m) {
        // SUMO's Euler update moves a cart by speed × step: its speed is the distance over the step (to
        // rounding, ~1e-13 m/s), without asking.
        cart.speed_mps = euler_ ? (position - cart.position_m) / step_s_
                                : Checked("getSpeed", [&] { return libsumo::Vehicle::getSpeed(id); });
        cart.position_m = position;
        cart.holding = (stop_state & kStopStopped) != 0;
        if (cart.holding && !was_holding)
          events.held.push_back({id, cart.track, events.time_s, false, index});
        return;
      }
    }
    const std::string road = Checked("getRoadID", [&] { return libsumo::Vehicle::getRoadID(id); });
    const bool on_lane = !road.empty() && road.front() != ':';
    if (was == CartPlace::kOnTrack && (!on_lane || road != cart.track)) left_track = cart.track;
    entered = on_lane && (was != CartPlace::kOnTrack || road != cart.track);
    cart.place = on_lane ? CartPlace::kOnTrack : CartPlace::kBetween;
    if (entered) books_[index].long_track = TrackLength(road) > 2.0 * max_step_m_;
    if (on_lane) cart.track = road;
    if (!road.empty()) {
      cart.speed_mps = Checked("getSpeed", [&] { return libsumo::Vehicle::getSpeed(id); });
      cart.position_m =
          on_lane ? Checked("getLanePosition", [&] { return libsumo::Vehicle::getLanePosition(id); }) : 0.0;
    } else {
      cart.speed_mps = 0.0;  // leaving a parking area: off the lane until SUMO finds a gap
      cart.position_m = 0.0;
    }
    cart.holding = on_lane && (stop_state & kStopStopped) != 0;
    if (was == CartPlace::kParked) left_station = std::move(cart.station);
    cart.station.clear();
  }

  const double t = events.time_s;
  if (was == CartPlace::kPending && cart.place == CartPlace::kParked) {
    books_[index].spawning = false;
    events.spawned.push_back({id, cart.station, t, index});
    return;
  }
  if (was != CartPlace::kParked && cart.place == CartPlace::kParked) {
    events.parked.push_back({id, cart.station, t, index});
  }
  if (was == CartPlace::kParked && cart.place != CartPlace::kParked) {
    events.unparked.push_back({id, std::move(left_station), t, index});
    books_[index].leaving = true;
  }
  if (!left_track.empty())
    events.left.push_back({id, std::move(left_track), t, cart.place == CartPlace::kParked, index});
  if (entered) {
    events.entered.push_back({id, cart.track, t, static_cast<bool>(books_[index].leaving), index});
    books_[index].leaving = false;
  }
  if (cart.holding && !was_holding) events.held.push_back({id, cart.track, t, false, index});
}

// FleetOptions::verify_cached_state: what Step kept of a cart without asking SUMO is what SUMO says.
void SumoFleet::VerifyCart(int index) {
  const CartState& cart = carts_[index];
  if (books_[index].lost || books_[index].stop_state < 0 || books_[index].spawning) return;
  const std::string& id = cart.id;
  std::vector<std::string> wrong;
  const int stop_state = StopStateOf(id);
  if (stop_state != books_[index].stop_state)
    wrong.push_back(fmt::format("stop state {} (kept {})", stop_state, books_[index].stop_state));
  if (cart.place == CartPlace::kOnTrack) {
    const std::string road = libsumo::Vehicle::getRoadID(id);
    const double speed = libsumo::Vehicle::getSpeed(id);
    const double position = libsumo::Vehicle::getLanePosition(id);
    if (road != cart.track) wrong.push_back(fmt::format("track '{}' (kept '{}')", road, cart.track));
    // A speed kept from the distance moved differs from SUMO's by rounding only.
    if (std::abs(speed - cart.speed_mps) > kSpeedRounding)
      wrong.push_back(fmt::format("speed {} (kept {})", speed, cart.speed_mps));
    if (position != cart.position_m)
      wrong.push_back(fmt::format("position {} (kept {})", position, cart.position_m));
  }
  if (wrong.empty()) return;
  if (++verify_mismatches_ <= 10) {
    core::Log(core::LogLevel::kWarning, "t = {} s: cart '{}' ({}): SUMO has {}", time_s(), id,
              ToString(cart.place), Joined(wrong));
  }
}

bool SumoFleet::StepUntilSpawned(double max_time_s) {
  while (!AllSpawned() && session_->time_s() + 1e-9 < max_time_s) Step();
  return AllSpawned();
}

FleetCounts SumoFleet::Counts() const {
  FleetCounts counts;
  counts.fleet = size();
  for (const CartState& c : carts_) {
    switch (c.place) {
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

// ---------------------------------------------------------------------------------------------------------
// Commands

double SumoFleet::TrackLength(const std::string& track) const {
  auto it = track_length_.find(track);
  if (it == track_length_.end()) {
    const double length =
        Checked("lane length of '" + track + "'", [&] { return libsumo::Lane::getLength(track + "_0"); });
    it = track_length_.emplace(track, length).first;
  }
  return it->second;
}

// True when the route last given to the cart, from its current track on, is `route` (which starts there).
// SUMO's routes are only ours unless its rerouting device changes them (FleetOptions::cache_routes off).
bool SumoFleet::SameRouteAhead(int index, const std::vector<std::string>& route) {
  if (!options_.cache_routes) return false;
  const std::vector<std::string>& given = books_[index].route;
  const auto at = std::find(given.begin() + std::min<std::size_t>(books_[index].route_at, given.size()),
                            given.end(), route.front());
  if (at == given.end()) return false;
  books_[index].route_at = static_cast<int>(at - given.begin());
  return std::equal(at, given.end(), route.begin(), route.end());
}

// A command may change the cart's stops: it is asked about them again at the next step, parked or not.
void SumoFleet::MarkCommanded(int index) {
  books_[index].commanded = true;
  books_[index].requery = true;
}

int SumoFleet::CartIndex(const std::string& id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

int SumoFleet::RequireCart(const std::string& id) const {
  const int index = CartIndex(id);
  if (index < 0) {
    throw core::InputError("SumoFleet",
                           fmt::format("cart '{}' is not in the fleet (cart ids are {}0 … {}{})", id,
                                       options_.cart_prefix, options_.cart_prefix, size() - 1));
  }
  return index;
}

const CartState& SumoFleet::cart(const std::string& id) const { return carts_[RequireCart(id)]; }

void SumoFleet::SetDestinationTag(const std::string& cart, const std::string& tag) {
  carts_[RequireCart(cart)].destination_tag = tag;
}

const SumoFleet::StationArea* SumoFleet::AreaOf(const std::string& station) const {
  const auto it =
      std::find_if(areas_.begin(), areas_.end(), [&](const StationArea& a) { return a.station == station; });
  return it == areas_.end() ? nullptr : &*it;
}

CommandResult SumoFleet::Reject(std::string message) const {
  return {CommandStatus::kRejected, std::move(message)};
}

std::vector<std::string> SumoFleet::SuccessorsOf(const std::string& track) const {
  std::vector<std::string> next;
  for (const ExportedConnection& c : connections_) {
    if (c.from_edge == track) next.push_back(c.to_edge);
  }
  return next;
}

CommandResult SumoFleet::CheckChain(const std::string& cart, const std::vector<std::string>& chain) const {
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const std::vector<std::string> next = SuccessorsOf(chain[k - 1]);
    if (std::find(next.begin(), next.end(), chain[k]) == next.end()) {
      return Reject(
          fmt::format("cart '{}': track '{}' does not follow track '{}' in the network (successors "
                      "of '{}': {})",
                      cart, chain[k], chain[k - 1], chain[k - 1], Joined(next)));
    }
  }
  return {};
}

// `route` extended by SUMO's shortest path from its last track to the park target's parking edge; empty when
// there is none.
std::vector<std::string> SumoFleet::WithTail(std::vector<std::string> route,
                                             const std::string& park_target) const {
  if (park_target.empty()) return route;
  const StationArea* area = AreaOf(park_target);
  BAGFLOW_ASSERT(area != nullptr, "park target '{}' has no parking area", park_target);
  if (route.back() == area->edge) return route;
  // SUMO's router with the network's static weights (no rerouting device) gives the same tail every time:
  // asked once per (track, park target) — it was the largest single cost of SetNextTrack.
  const auto key = std::make_pair(route.back(), area->edge);
  auto cached = tails_.find(key);
  if (cached == tails_.end() || !options_.cache_routes)
    cached = tails_.insert_or_assign(key, ShortestEdges(route.back(), area->edge, vtype_)).first;
  const std::vector<std::string>& tail = cached->second;
  if (tail.empty()) return {};
  route.insert(route.end(), tail.begin() + 1, tail.end());
  return route;
}

// Sets the route, ends a parked cart's stay when asked, and replaces the cart's stops by the one its route
// ends in: the park target's parking area, or a hold at the end of the last track.
CommandResult SumoFleet::ApplyRoute(int index, const std::vector<std::string>& route, bool resume_first) {
  CartState& cart = carts_[index];
  MarkCommanded(index);
  const std::string& id = cart.id;
  const StationArea* area = cart.park_target.empty() ? nullptr : AreaOf(cart.park_target);
  const int area_index = area == nullptr ? -1 : static_cast<int>(area - areas_.data());
  // The cart's one stop is already its park target's parking area, on the new route too (it ends there):
  // SUMO keeps it across the route change.
  const bool keep_stop =
      !resume_first && area_index >= 0 && books_[index].park_stop == area_index && !books_[index].hold_stop;
  if (keep_stop && SameRouteAhead(index, route)) return {};  // SUMO has this route already
  if (auto refused = Refusal([&] { libsumo::Vehicle::setRoute(id, route); })) {
    ++refused_route_changes_;
    return {CommandStatus::kRefused,
            fmt::format("cart '{}': SUMO refused the route [{}]: {}", id, Joined(route), *refused)};
  }
  books_[index].route = route;
  books_[index].route_at = 0;
  if (resume_first) {
    if (auto refused = Refusal([&] { libsumo::Vehicle::resume(id); })) {
      return {CommandStatus::kRefused, fmt::format("cart '{}': SUMO refused to resume: {}", id, *refused)};
    }
  }
  if (keep_stop) {
    cart.holding = false;
    return {};
  }
  ClearStops(id);
  books_[index].hold_stop = false;
  books_[index].park_stop = -1;
  const auto refused = Refusal([&] {
    if (area != nullptr) {
      libsumo::Vehicle::setStop(id, area->parking_area, 1.0, 0, options_.stop_duration_s,
                                libsumo::STOP_PARKING_AREA | libsumo::STOP_PARKING);
    } else {
      libsumo::Vehicle::setStop(id, route.back(), TrackLength(route.back()), 0, options_.stop_duration_s,
                                libsumo::STOP_DEFAULT);
    }
  });
  if (refused) {
    core::Log(core::LogLevel::kWarning, "cart '{}': SUMO refused the stop at the end of [{}]: {}", id,
              Joined(route), *refused);
    return {CommandStatus::kRefused, fmt::format("cart '{}': SUMO refused the stop: {}", id, *refused)};
  }
  books_[index].park_stop = area_index;
  cart.holding = false;
  return {};
}

CommandResult SumoFleet::Dispatch(const std::string& cart_id, const std::vector<std::string>& tracks,
                                  const std::string& park_at) {
  const int index = RequireCart(cart_id);
  CartState& cart = carts_[index];
  if (cart.place != CartPlace::kParked) {
    return Reject(fmt::format("cart '{}' cannot be dispatched: it is {}{}", cart_id, ToString(cart.place),
                              cart.track.empty() ? "" : " ('" + cart.track + "')"));
  }
  if (tracks.empty()) return Reject(fmt::format("cart '{}': dispatch needs at least one track", cart_id));
  if (!park_at.empty() && AreaOf(park_at) == nullptr) {
    return Reject(fmt::format("cart '{}': station '{}' has no parking area", cart_id, park_at));
  }
  const StationArea* from = AreaOf(cart.station);
  BAGFLOW_ASSERT(from != nullptr, "parked cart '{}' at station '{}' without a parking area", cart_id,
                 cart.station);
  std::vector<std::string> chain = {from->edge};
  const std::string exit = cart.station + ".out";
  if (view_ == network::View::kNode && tracks.front() != exit) chain.push_back(exit);
  chain.insert(chain.end(), tracks.begin(), tracks.end());
  if (CommandResult checked = CheckChain(cart_id, chain); !checked.ok()) return checked;
  const std::vector<std::string> route = WithTail(chain, park_at);
  if (route.empty()) {
    return Reject(
        fmt::format("cart '{}': no path from track '{}' to station '{}'", cart_id, chain.back(), park_at));
  }
  const std::string previous_target = cart.park_target;
  cart.park_target = park_at;
  CommandResult result = ApplyRoute(index, route, /*resume_first=*/true);
  if (!result.ok()) cart.park_target = previous_target;
  return result;
}

CommandResult SumoFleet::SetNextTrack(const std::string& cart_id, const std::string& track) {
  const int index = RequireCart(cart_id);
  const CartState& cart = carts_[index];
  if ((cart.place != CartPlace::kOnTrack && cart.place != CartPlace::kBetween) || cart.track.empty() ||
      books_[index].leaving) {
    return Reject(fmt::format("cart '{}' is {}: only a cart on a track can be given its next track", cart_id,
                              books_[index].leaving ? "leaving a parking area" : ToString(cart.place)));
  }
  if (CommandResult checked = CheckChain(cart_id, {cart.track, track}); !checked.ok()) return checked;
  const std::vector<std::string> route = WithTail({cart.track, track}, cart.park_target);
  if (route.empty()) {
    return Reject(
        fmt::format("cart '{}': no path from track '{}' to station '{}'", cart_id, track, cart.park_target));
  }
  return ApplyRoute(index, route, /*resume_first=*/false);
}

CommandResult SumoFleet::Hold(const std::string& cart_id) {
  const int index = RequireCart(cart_id);
  const CartState& cart = carts_[index];
  if (cart.place != CartPlace::kOnTrack || cart.track.empty() || books_[index].leaving) {
    return Reject(fmt::format("cart '{}' is {}: only a cart on a track can be held", cart_id,
                              books_[index].leaving ? "leaving a parking area" : ToString(cart.place)));
  }
  const std::string& id = cart.id;
  const std::string& track = cart.track;
  if (auto refused = Refusal([&] {
        libsumo::Vehicle::setStop(id, track, TrackLength(track), 0, options_.stop_duration_s,
                                  libsumo::STOP_DEFAULT);
      })) {
    return {CommandStatus::kRefused,
            fmt::format("cart '{}': SUMO refused the hold at the end of '{}': {}", id, track, *refused)};
  }
  books_[index].hold_stop = true;
  MarkCommanded(index);
  return {};
}

CommandResult SumoFleet::Park(const std::string& cart_id, const std::string& station) {
  const int index = RequireCart(cart_id);
  CartState& cart = carts_[index];
  const StationArea* area = AreaOf(station);
  if (area == nullptr)
    return Reject(fmt::format("cart '{}': station '{}' has no parking area", cart_id, station));
  if (cart.place != CartPlace::kOnTrack && cart.place != CartPlace::kBetween) {
    return Reject(
        fmt::format("cart '{}' is {}: only a cart on a track can be parked", cart_id, ToString(cart.place)));
  }
  const std::string& id = cart.id;
  const auto route = Checked("getRoute", [&] { return libsumo::Vehicle::getRoute(id); });
  const int at = Checked("getRouteIndex", [&] { return libsumo::Vehicle::getRouteIndex(id); });
  const auto on_route = std::find(route.begin() + std::max(at, 0), route.end(), area->edge);
  if (on_route != route.end() && on_route + 1 != route.end()) {
    // The route passes the station: stop there and keep the rest of the route (Resume continues it).
    if (auto refused = Refusal([&] {
          libsumo::Vehicle::setStop(id, area->parking_area, 1.0, 0, options_.stop_duration_s,
                                    libsumo::STOP_PARKING_AREA | libsumo::STOP_PARKING);
        })) {
      return {CommandStatus::kRefused,
              fmt::format("cart '{}': SUMO refused the stop at '{}': {}", id, area->parking_area, *refused)};
    }
    books_[index].park_stop = -1;  // a second stop before it
    MarkCommanded(index);
    return {};
  }
  const std::vector<std::string> new_route = WithTail({cart.track}, station);
  if (new_route.empty()) {
    return Reject(
        fmt::format("cart '{}': no path from track '{}' to station '{}'", cart_id, cart.track, station));
  }
  const std::string previous_target = cart.park_target;
  cart.park_target = station;
  CommandResult result = ApplyRoute(index, new_route, /*resume_first=*/false);
  if (!result.ok()) cart.park_target = previous_target;
  return result;
}

CommandResult SumoFleet::Resume(const std::string& cart_id) {
  const int index = RequireCart(cart_id);
  const CartState& cart = carts_[index];
  if (cart.place != CartPlace::kParked) {
    return Reject(
        fmt::format("cart '{}' is {}: only a parked cart can be resumed", cart_id, ToString(cart.place)));
  }
  const auto stops = Checked("getStops", [&] { return libsumo::Vehicle::getStops(cart.id, 2); });
  if (stops.size() < 2) {
    return Reject(fmt::format("cart '{}' parked at station '{}' has no route beyond it: dispatch it instead",
                              cart_id, cart.station));
  }
  MarkCommanded(index);
  if (auto refused = Refusal([&] { libsumo::Vehicle::resume(cart.id); })) {
    return {CommandStatus::kRefused, fmt::format("cart '{}': SUMO refused to resume: {}", cart_id, *refused)};
  }
  return {};
}

}  // namespace bagflow::sumo_bridge
