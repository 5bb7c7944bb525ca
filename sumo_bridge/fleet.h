#pragma once
/// \file
/// The DCV fleet as SUMO vehicles (docs/sumo-bridge.md), in network terms: carts live on
/// the exported network's edges (scenario tracks and, node view, the stations' spurs "<station>.in" /
/// "<station>.out" — the network graph's links, called tracks here) and rest in the stations' parking areas.
/// No libsumo type appears in this header.
///
/// Ids are integers: a cart is its index in the fleet (0 … size() − 1), a track its NetworkGraph link index
/// (ExportedEdge::link), a station its index in Scenario::stations; -1 is "none". The string ids ("cart0",
/// "2-3", "U1": CartState::id, TrackId, StationId) are for messages and outputs only.
///
/// Every route the fleet gives a cart ends in a stop, so no cart ever leaves SUMO: either the parking area
/// of its park target, or a *hold* at the end of its last track (the cart waits there for SetNextTrack).
/// The fleet is checked every step: carts known to SUMO (on tracks, between tracks, parked) + carts pending
/// insertion = the fleet.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "network/scenario.h"
#include "sumo_bridge/export.h"
#include "sumo_bridge/sumo_session.h"

namespace bagflow::sumo_bridge {

/// How the fleet drives SUMO.
struct FleetOptions {
  std::string cart_prefix = "cart";  ///< cart ids are prefix + index
  /// A parking or hold stop lasts this long unless ended by a command (i.e. "until told").
  double stop_duration_s = 1e7;
  double halting_speed_mps = 0.1;  ///< a cart slower than this is halting (queued)
  /// Route tails to a park target are asked of SUMO once per (track, target) and reused. Off when SUMO's
  /// edge weights change during the run (its rerouting device: the sumo-reroute mode).
  bool cache_routes = true;
  /// Checks every step that what the fleet kept of each cart without asking SUMO (the stop state between stop
  /// events, a held cart's place and speed) is what SUMO says (costly: tests).
  bool verify_cached_state = false;

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// Where a cart is.
enum class CartPlace {
  kPending,  ///< being spawned: not yet in its initial stack (SUMO inserts one cart per lane and step)
  kParked,   ///< in a station's parking area (its stack)
  kOnTrack,  ///< on a track (or spur) of the exported network
  kBetween,  ///< on a junction between two tracks, or leaving a parking area (not on a lane yet)
};
const char* ToString(CartPlace place);

/// One cart's state after the last step, in network terms.
struct CartState {
  std::string id;  ///< "cart<i>", for messages and outputs
  CartPlace place = CartPlace::kPending;
  /// On track: the track. Between: the track it came from (-1 while leaving a parking area). Else -1.
  int track = -1;
  int station = -1;  ///< parked: the station; pending: the station it is spawned into; else -1
  /// The station whose parking area the cart is heading for (-1 = none: it holds at its route's end).
  int park_target = -1;
  bool holding = false;         ///< stopped at the end of its route, waiting for SetNextTrack
  double speed_mps = 0.0;       ///< 0 when parked, pending or leaving a parking area
  double position_m = 0.0;      ///< distance from the start of `track` (on track only)
  std::string destination_tag;  ///< set by the caller (SetDestinationTag); "" = untagged

  /// Left a parking area and not on a lane yet (SUMO has it off the network).
  bool leaving() const { return place == CartPlace::kBetween && track < 0; }
};

/// Did a command work. kRejected: our code refused it (wrong state, not a successor in our network, no
/// route); kRefused: libsumo refused it (SumoStatus::kRefused, e.g. a route change while the cart is on a
/// junction) — retry later.
enum class CommandStatus { kOk, kRejected, kRefused };
const char* ToString(CommandStatus status);

struct CommandResult {
  CommandStatus status = CommandStatus::kOk;
  std::string message;  ///< why, naming the cart and the tracks; libsumo's words when refused
  bool ok() const { return status == CommandStatus::kOk; }
};

/// A cart entering or leaving a track.
struct TrackEvent {
  int cart = -1;  ///< the cart's index in the fleet
  int track = -1;
  double time_s = 0.0;   ///< the simulation time of the step it was seen in
  bool parking = false;  ///< entered: re-entered its lane from a parking area; left: parked on it
};

/// A cart arriving at a parking area, or leaving it.
struct ParkingEvent {
  int cart = -1;
  int station = -1;
  double time_s = 0.0;
};

/// What happened in one step.
struct StepEvents {
  double time_s = 0.0;
  std::vector<TrackEvent> entered;
  std::vector<TrackEvent> left;
  std::vector<TrackEvent> held;        ///< began holding (a stop at their track's end) this step
  std::vector<ParkingEvent> parked;    ///< arrived at a parking area (spawning carts not included)
  std::vector<ParkingEvent> unparked;  ///< left a parking area
  std::vector<ParkingEvent> spawned;   ///< inserted by SUMO into their initial stack
  int collisions = 0;                  ///< SUMO's colliding vehicles this step
  int teleports = 0;                   ///< SUMO's starting teleports this step
  std::vector<int> lost_carts;         ///< carts SUMO no longer knows (a fleet violation)
};

/// The fleet by place.
struct FleetCounts {
  int fleet = 0;
  int pending = 0, parked = 0, on_track = 0, between = 0;
  int known_to_sumo = 0;  ///< vehicles SUMO has (inserted), after the last step
  int sumo_pending = 0;   ///< vehicles SUMO has yet to insert, after the last step
  /// Our places sum to the fleet (carts on tracks + between + parked + pending = fleet), and SUMO has every
  /// cart (inserted + waiting for insertion = fleet).
  bool Consistent() const {
    return pending + parked + on_track + between == fleet && known_to_sumo + sumo_pending == fleet;
  }
};

/// Where a cart starts: parked in its station's parking area (the stack it is spawned into).
struct InitialStay {
  std::string cart;
  std::string station;       ///< the scenario's station id
  std::string parking_area;  ///< the export's parking area id
  std::string edge;          ///< the parking area's edge
};

/// The fleet: its state tracking (fleet.cc: stepping, events, counts, the checks) and its commands
/// (fleet_commands.cc), both through the one libsumo call wrapper (libsumo_call.h).
class SumoFleet {
 public:
  /// Adds the whole fleet to the open `session`: scenario.carts.initial_by_station carts per station, in the
  /// scenario's station order, cart 0 first, each with a parking stop at its station's parking area (SUMO
  /// inserts one cart per lane and step, so they are pending for a while: run StepUntilSpawned). Throws
  /// core::InputError for invalid options or a station with initial carts but no parking area, and
  /// core::RuntimeError when the session is closed or libsumo refuses to add a cart.
  SumoFleet(SumoSession& session, const network::Scenario& scenario, const ExportResult& exported,
            const FleetOptions& options = {});

  /// Advances SUMO one step and updates every cart; returns what happened. Checks the fleet.
  StepEvents Step();
  /// Steps until no cart is pending or `max_time_s` of simulation time is reached; returns true when spawned.
  bool StepUntilSpawned(double max_time_s);
  bool AllSpawned() const { return Counts().pending == 0; }

  /// Leaves the parking area onto [parking edge, (node view: the station's out-spur), tracks…], then, with
  /// `park_at` (a station), on the shortest path to that station's parking area and parks there; without
  /// (-1), holds at the end of the last track. The cart must be parked and `tracks` non-empty and a chain of
  /// successors.
  CommandResult Dispatch(int cart, const std::vector<int>& tracks, int park_at = -1);
  /// Sets the route to [current track, `track`, shortest path on to the park target] (or holds at the end of
  /// `track` when the cart has none). Rejected unless `track` succeeds the current track in our network;
  /// refused (and counted) when libsumo refuses the change.
  CommandResult SetNextTrack(int cart, int track);
  /// Holds a cart on a track at the end of that track (a stop there; its route and park target are kept):
  /// it waits until the next SetNextTrack (which drops the hold). Rejected unless the cart is on a track;
  /// refused when libsumo refuses the stop (e.g. too close to brake) — the cart then drives on.
  CommandResult Hold(int cart);
  /// Makes `station` the cart's park target: a stop at its parking area, on the current route when the route
  /// passes it (the rest of the route is kept, for Resume), else on the shortest path from the current track.
  CommandResult Park(int cart, int station);
  /// Ends a parked cart's stay when its route continues beyond the parking area (see Park).
  CommandResult Resume(int cart);
  /// Tags a cart with the caller's destination (for measurement); any string, "" = untagged.
  void SetDestinationTag(int cart, std::string tag);

  int size() const { return static_cast<int>(carts_.size()); }
  /// The cart with this index; throws core::InputError when there is none (every command does the same).
  const CartState& cart(int index) const;
  /// The index of the cart with this id ("cart<i>"); -1 when unknown.
  int CartIndex(const std::string& id) const;
  /// The edge id of a track (the graph's link id); "" when the export has no such track.
  const std::string& TrackId(int track) const;
  /// The track with this edge id; -1 when the export has none.
  int TrackIndex(const std::string& id) const;
  const std::string& StationId(int station) const;  ///< the scenario's id; "" when there is none
  FleetCounts Counts() const;
  double time_s() const { return session_->time_s(); }
  const FleetOptions& options() const { return options_; }
  /// The tracks that may follow `track` in the exported network (by id); empty for an unknown track.
  std::vector<int> SuccessorsOf(int track) const;

  /// Every cart's initial stay, in fleet order (cart 0 first).
  const std::vector<InitialStay>& initial_stays() const { return initial_stays_; }

  int refused_route_changes() const { return refused_route_changes_; }  ///< libsumo refusals, in total
  int collisions() const { return collisions_; }                        ///< colliding vehicles, summed
  int teleports() const { return teleports_; }                          ///< starting teleports, summed
  int fleet_violations() const { return fleet_violations_; }            ///< steps failing the check
  /// FleetOptions::verify_cached_state: carts and steps where the kept state differed from SUMO's.
  int verify_mismatches() const { return verify_mismatches_; }

 private:
  struct StationArea {
    int station = -1;
    std::string parking_area;
    std::string edge;
  };
  /// A track of the export: its edge id and its lane's length (asked of SUMO once; < 0 until then).
  struct Track {
    std::string id;
    mutable double length_m = -1.0;
  };
  /// One cart: what callers see of it, and what the fleet keeps to ask SUMO only what can have changed
  /// (docs/sumo-bridge.md, "What the fleet asks SUMO").
  struct Cart {
    CartState state;
    bool lost = false;        ///< no longer known to SUMO
    bool commanded = false;   ///< a command since the cart last parked (parked carts are not queried)
    bool requery = false;     ///< a stop event or a command since the last step: ask its stop state
    int stop_state = -1;      ///< libsumo's stop state when last asked; -1: not inserted yet
    int park_stop = -1;       ///< the area (index) of the cart's only stop, set by ApplyRoute; -1: other
    bool hold_stop = false;   ///< a hold stop (Hold) not cleared yet
    bool long_track = false;  ///< its track is longer than 2 × max_step_m_
    std::vector<std::string> route;  ///< the route last given (ApplyRoute), as SUMO's edge ids
    int route_at = 0;                ///< where in it the cart was last seen (SameRouteAhead)
  };

  // State tracking (fleet.cc).
  void UpdateCart(int index, StepEvents& events);
  void MarkStopEvents();
  void VerifyCart(int index);
  void CheckFleet(const std::vector<std::string>& known, const std::vector<std::string>& pending,
                  StepEvents& events);
  double TrackLength(int track) const;  ///< its lane's, asked of SUMO once
  // Commands (fleet_commands.cc).
  int RequireCart(int index) const;
  const StationArea* AreaOf(int station) const;
  /// A parking stop at `area` lasting FleetOptions::stop_duration_s.
  SumoResult<> StopAtArea(const std::string& id, const StationArea& area) const;
  CommandResult ApplyRoute(int cart, const std::vector<std::string>& route, bool resume_first);
  CommandResult RouteTo(int cart, const std::vector<std::string>& start, int park_target, bool resume_first);
  CommandResult CheckChain(const std::string& cart, const std::vector<std::string>& chain) const;
  std::vector<std::string> SuccessorIds(const std::string& track) const;
  std::vector<std::string> WithTail(std::vector<std::string> route, int park_target) const;
  void MarkCommanded(int index);
  bool SameRouteAhead(int index, const std::vector<std::string>& route);

  SumoSession* session_;
  FleetOptions options_;
  network::View view_;
  std::string vtype_;
  std::vector<StationArea> areas_;
  std::vector<int> area_of_station_;             ///< per station: index into areas_, or -1
  std::vector<std::string> station_ids_;         ///< per station
  std::vector<Track> tracks_;                    ///< per track index ("" id: not exported)
  std::map<std::string, int> track_index_;       ///< edge id → track
  std::vector<ExportedConnection> connections_;  ///< sorted
  std::vector<Cart> carts_;
  std::vector<InitialStay> initial_stays_;  ///< per cart, set when it is added
  std::map<std::string, int> index_;        ///< cart id → index
  /// (track, parking edge) → SUMO's shortest edges between them (FleetOptions::cache_routes).
  mutable std::map<std::pair<std::string, std::string>, std::vector<std::string>> tails_;
  bool full_check_done_ = false;  ///< a per-id fleet check has run (the first step always does one)
  double max_step_m_ = 0.0;       ///< the farthest a cart moves in one SUMO step
  double step_s_ = 0.0;           ///< SUMO's step length
  bool euler_ = true;             ///< SUMO integrates positions by Euler steps (not ballistic)
  int verify_mismatches_ = 0;
  int known_to_sumo_ = 0;
  int sumo_pending_ = 0;
  int refused_route_changes_ = 0;
  int collisions_ = 0;
  int teleports_ = 0;
  int fleet_violations_ = 0;
};

}  // namespace bagflow::sumo_bridge
