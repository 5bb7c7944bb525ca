// The fleet's commands (sumo_bridge/fleet.h): Dispatch, SetNextTrack, Hold, Park, Resume, and the route
// building they share. Each checks the cart's state in our terms first (kRejected) and then asks libsumo,
// whose refusals come back as values (kRefused). The state tracking is in fleet.cc.

#include <algorithm>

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

std::string Joined(const std::vector<std::string>& items) {
  return items.empty() ? "none" : fmt::format("{}", fmt::join(items, ", "));
}

CommandResult Reject(std::string message) { return {CommandStatus::kRejected, std::move(message)}; }

CommandResult Refused(std::string message) { return {CommandStatus::kRefused, std::move(message)}; }

// SUMO's shortest path (travel time, its own router) from `from` to `to`, both included; empty when none.
std::vector<std::string> ShortestEdges(const std::string& from, const std::string& to,
                                       const std::string& vtype) {
  std::vector<std::string> edges;
  const SumoResult<> found =
      Ask("findRoute", [&] { edges = libsumo::Simulation::findRoute(from, to, vtype).edges; });
  if (!found.ok()) return {};
  return edges;
}

// Removes every stop the cart still has (a hold it may be standing at included: it then drives on).
void ClearStops(const std::string& id) {
  while (!Must("getStops", [&] { return libsumo::Vehicle::getStops(id, 1); }).empty()) {
    Must("replaceStop", [&] { libsumo::Vehicle::replaceStop(id, 0, ""); });
  }
}

// A stop at the end of `track` (a hold) lasting `duration_s`.
SumoResult<> StopAtEnd(const std::string& id, const std::string& track, double length_m, double duration_s) {
  return Ask("setStop",
             [&] { libsumo::Vehicle::setStop(id, track, length_m, 0, duration_s, libsumo::STOP_DEFAULT); });
}

}  // namespace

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

// True when the route last given to the cart, from its current track on, is `route` (which starts there).
// SUMO's routes are only ours unless its rerouting device changes them (FleetOptions::cache_routes off).
bool SumoFleet::SameRouteAhead(int index, const std::vector<std::string>& route) {
  if (!options_.cache_routes) return false;
  Cart& cart = carts_[index];
  const std::vector<std::string>& given = cart.route;
  const auto at = std::find(given.begin() + std::min<std::size_t>(cart.route_at, given.size()), given.end(),
                            route.front());
  if (at == given.end()) return false;
  cart.route_at = static_cast<int>(at - given.begin());
  return std::equal(at, given.end(), route.begin(), route.end());
}

// A command may change the cart's stops: it is asked about them again at the next step, parked or not.
void SumoFleet::MarkCommanded(int index) {
  carts_[index].commanded = true;
  carts_[index].requery = true;
}

int SumoFleet::RequireCart(int index) const {
  if (index < 0 || index >= size()) {
    throw core::InputError("SumoFleet",
                           fmt::format("cart {} is not in the fleet (carts are 0 … {}: {}0 … {}{})", index,
                                       size() - 1, options_.cart_prefix, options_.cart_prefix, size() - 1));
  }
  return index;
}

void SumoFleet::SetDestinationTag(int cart, std::string tag) {
  carts_[RequireCart(cart)].state.destination_tag = std::move(tag);
}

const SumoFleet::StationArea* SumoFleet::AreaOf(int station) const {
  if (station < 0 || station >= static_cast<int>(area_of_station_.size())) return nullptr;
  const int area = area_of_station_[station];
  return area < 0 ? nullptr : &areas_[area];
}

SumoResult<> SumoFleet::StopAtArea(const std::string& id, const StationArea& area) const {
  return Ask("setStop", [&] {
    libsumo::Vehicle::setStop(id, area.parking_area, 1.0, 0, options_.stop_duration_s,
                              libsumo::STOP_PARKING_AREA | libsumo::STOP_PARKING);
  });
}

std::vector<std::string> SumoFleet::SuccessorIds(const std::string& track) const {
  std::vector<std::string> next;
  for (const ExportedConnection& c : connections_) {
    if (c.from_edge == track) next.push_back(c.to_edge);
  }
  return next;
}

std::vector<int> SumoFleet::SuccessorsOf(int track) const {
  std::vector<int> next;
  if (TrackId(track).empty()) return next;
  for (const std::string& id : SuccessorIds(TrackId(track))) next.push_back(TrackIndex(id));
  return next;
}

CommandResult SumoFleet::CheckChain(const std::string& cart, const std::vector<std::string>& chain) const {
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const std::vector<std::string> next = SuccessorIds(chain[k - 1]);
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
std::vector<std::string> SumoFleet::WithTail(std::vector<std::string> route, int park_target) const {
  if (park_target < 0) return route;
  const StationArea* area = AreaOf(park_target);
  BAGFLOW_ASSERT(area != nullptr, "park target '{}' has no parking area", StationId(park_target));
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
  Cart& kept = carts_[index];
  CartState& cart = kept.state;
  MarkCommanded(index);
  const std::string& id = cart.id;
  const StationArea* area = AreaOf(cart.park_target);
  const int area_index = area == nullptr ? -1 : static_cast<int>(area - areas_.data());
  // The cart's one stop is already its park target's parking area, on the new route too (it ends there):
  // SUMO keeps it across the route change.
  const bool keep_stop = !resume_first && area_index >= 0 && kept.park_stop == area_index && !kept.hold_stop;
  if (keep_stop && SameRouteAhead(index, route)) return {};  // SUMO has this route already
  if (const SumoResult<> set = Ask("setRoute", [&] { libsumo::Vehicle::setRoute(id, route); }); !set.ok()) {
    ++refused_route_changes_;
    return Refused(fmt::format("cart '{}': SUMO refused the route [{}]: {}", id, Joined(route), set.message));
  }
  kept.route = route;
  kept.route_at = 0;
  if (resume_first) {
    if (const SumoResult<> resumed = Ask("resume", [&] { libsumo::Vehicle::resume(id); }); !resumed.ok()) {
      return Refused(fmt::format("cart '{}': SUMO refused to resume: {}", id, resumed.message));
    }
  }
  if (keep_stop) {
    cart.holding = false;
    return {};
  }
  ClearStops(id);
  kept.hold_stop = false;
  kept.park_stop = -1;
  const SumoResult<> stop =
      area != nullptr
          ? StopAtArea(id, *area)
          : StopAtEnd(id, route.back(), TrackLength(TrackIndex(route.back())), options_.stop_duration_s);
  if (!stop.ok()) {
    core::Log(core::LogLevel::kWarning, "cart '{}': SUMO refused the stop at the end of [{}]: {}", id,
              Joined(route), stop.message);
    return Refused(fmt::format("cart '{}': SUMO refused the stop: {}", id, stop.message));
  }
  kept.park_stop = area_index;
  cart.holding = false;
  return {};
}

// `start` extended on to `park_target`'s parking area, which becomes the cart's park target when SUMO takes
// the route (ApplyRoute); rejected when there is no path.
CommandResult SumoFleet::RouteTo(int index, const std::vector<std::string>& start, int park_target,
                                 bool resume_first) {
  CartState& cart = carts_[index].state;
  const std::vector<std::string> route = WithTail(start, park_target);
  if (route.empty()) {
    return Reject(fmt::format("cart '{}': no path from track '{}' to station '{}'", cart.id, start.back(),
                              StationId(park_target)));
  }
  const int previous_target = cart.park_target;
  cart.park_target = park_target;
  CommandResult result = ApplyRoute(index, route, resume_first);
  if (!result.ok()) cart.park_target = previous_target;
  return result;
}

CommandResult SumoFleet::Dispatch(int index, const std::vector<int>& tracks, int park_at) {
  CartState& cart = carts_[RequireCart(index)].state;
  const std::string& id = cart.id;
  if (cart.place != CartPlace::kParked) {
    return Reject(fmt::format("cart '{}' cannot be dispatched: it is {}{}", id, ToString(cart.place),
                              cart.track < 0 ? "" : " ('" + TrackId(cart.track) + "')"));
  }
  if (tracks.empty()) return Reject(fmt::format("cart '{}': dispatch needs at least one track", id));
  for (const int track : tracks) {
    if (TrackId(track).empty())
      return Reject(fmt::format("cart '{}': track {} is not in the SUMO export", id, track));
  }
  if (park_at >= 0 && AreaOf(park_at) == nullptr) {
    return Reject(fmt::format("cart '{}': station '{}' has no parking area", id, StationId(park_at)));
  }
  const StationArea* from = AreaOf(cart.station);
  BAGFLOW_ASSERT(from != nullptr, "parked cart '{}' at station '{}' without a parking area", id,
                 StationId(cart.station));
  std::vector<std::string> chain = {from->edge};
  const std::string exit = StationId(cart.station) + ".out";
  if (view_ == network::View::kNode && TrackId(tracks.front()) != exit) chain.push_back(exit);
  for (const int track : tracks) chain.push_back(TrackId(track));
  if (CommandResult checked = CheckChain(id, chain); !checked.ok()) return checked;
  return RouteTo(index, chain, park_at, /*resume_first=*/true);
}

CommandResult SumoFleet::SetNextTrack(int index, int track) {
  const CartState& cart = carts_[RequireCart(index)].state;
  const std::string& id = cart.id;
  if ((cart.place != CartPlace::kOnTrack && cart.place != CartPlace::kBetween) || cart.track < 0) {
    return Reject(fmt::format("cart '{}' is {}: only a cart on a track can be given its next track", id,
                              cart.leaving() ? "leaving a parking area" : ToString(cart.place)));
  }
  if (TrackId(track).empty())
    return Reject(fmt::format("cart '{}': track {} is not in the SUMO export", id, track));
  const std::vector<std::string> start = {TrackId(cart.track), TrackId(track)};
  if (CommandResult checked = CheckChain(id, start); !checked.ok()) return checked;
  return RouteTo(index, start, cart.park_target, /*resume_first=*/false);
}

CommandResult SumoFleet::Hold(int index) {
  Cart& kept = carts_[RequireCart(index)];
  const CartState& cart = kept.state;
  const std::string& id = cart.id;
  if (cart.place != CartPlace::kOnTrack || cart.track < 0) {
    return Reject(fmt::format("cart '{}' is {}: only a cart on a track can be held", id,
                              cart.leaving() ? "leaving a parking area" : ToString(cart.place)));
  }
  const std::string& track = TrackId(cart.track);
  const SumoResult<> stop = StopAtEnd(id, track, TrackLength(cart.track), options_.stop_duration_s);
  if (!stop.ok()) {
    return Refused(
        fmt::format("cart '{}': SUMO refused the hold at the end of '{}': {}", id, track, stop.message));
  }
  kept.hold_stop = true;
  MarkCommanded(index);
  return {};
}

CommandResult SumoFleet::Park(int index, int station) {
  Cart& kept = carts_[RequireCart(index)];
  CartState& cart = kept.state;
  const std::string& id = cart.id;
  const StationArea* area = AreaOf(station);
  if (area == nullptr)
    return Reject(fmt::format("cart '{}': station '{}' has no parking area", id, StationId(station)));
  if (cart.place != CartPlace::kOnTrack && cart.place != CartPlace::kBetween) {
    return Reject(
        fmt::format("cart '{}' is {}: only a cart on a track can be parked", id, ToString(cart.place)));
  }
  const auto route = Must("getRoute", [&] { return libsumo::Vehicle::getRoute(id); });
  const int at = Must("getRouteIndex", [&] { return libsumo::Vehicle::getRouteIndex(id); });
  const auto on_route = std::find(route.begin() + std::max(at, 0), route.end(), area->edge);
  if (on_route != route.end() && on_route + 1 != route.end()) {
    // The route passes the station: stop there and keep the rest of the route (Resume continues it).
    if (const SumoResult<> stop = StopAtArea(id, *area); !stop.ok()) {
      return Refused(
          fmt::format("cart '{}': SUMO refused the stop at '{}': {}", id, area->parking_area, stop.message));
    }
    kept.park_stop = -1;  // a second stop before it
    MarkCommanded(index);
    return {};
  }
  return RouteTo(index, {TrackId(cart.track)}, station, /*resume_first=*/false);
}

CommandResult SumoFleet::Resume(int index) {
  const CartState& cart = carts_[RequireCart(index)].state;
  const std::string& id = cart.id;
  if (cart.place != CartPlace::kParked) {
    return Reject(
        fmt::format("cart '{}' is {}: only a parked cart can be resumed", id, ToString(cart.place)));
  }
  const auto stops = Must("getStops", [&] { return libsumo::Vehicle::getStops(id, 2); });
  if (stops.size() < 2) {
    return Reject(fmt::format("cart '{}' parked at station '{}' has no route beyond it: dispatch it instead",
                              id, StationId(cart.station)));
  }
  MarkCommanded(index);
  if (const SumoResult<> resumed = Ask("resume", [&] { libsumo::Vehicle::resume(id); }); !resumed.ok()) {
    return Refused(fmt::format("cart '{}': SUMO refused to resume: {}", id, resumed.message));
  }
  return {};
}

}  // namespace bagflow::sumo_bridge
