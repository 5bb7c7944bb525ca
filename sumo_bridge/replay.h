#pragma once
/// \file
/// A SUMO run replayed without bagflow (docs/sumo-bridge.md, "Replay"): the run's carts, their routes and
/// their stops as a plain SUMO route file on the run's own exported network, so that `sumo -c` or `sumo-gui
/// -c` plays the run again with no TraCI client. Built from the run's traversals.csv: each cart drives the
/// tracks it entered, in order, and stops where it stopped in the run — in a parking area (a stack, a
/// station, the EBS, the depot) and at the end of a track where the plant held it — with `until` the SUMO
/// time it moved on in the run. Absolute `until` times keep the run's schedule of decisions; between stops a
/// cart drives freely, so its arrivals follow from SUMO's car following as they did in the run.
/// `CheckReplay` compares SUMO's stop-output of the replay with the run.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sumo_bridge/traversal.h"

namespace bagflow::sumo_bridge {

enum class ReplayStopKind {
  kStart,  ///< the cart's initial parking area: it is inserted parked there and leaves at `until`
  kStay,   ///< a parking area it entered in the run and left at `until` (or never: the last stay)
  kHold,   ///< the end of a track where the plant held it; it moves on at `until`
  kEnd,    ///< the end of the track it was on when the run ended: it stays there
};
/// "start", "stay", "hold", "end".
const char* ToString(ReplayStopKind kind);

struct ReplayStop {
  ReplayStopKind kind = ReplayStopKind::kStay;
  std::string parking_area;  ///< kStart, kStay: the parking area's id
  std::string edge;          ///< the edge the stop is on
  /// The SUMO time the cart arrived here in the run (kStay: first seen parked); nullopt for kStart, kHold
  /// (the run does not record when a held cart came to a standstill) and kEnd.
  std::optional<double> run_arrival_s;
  /// When it leaves: the run's departure (first seen off the stop) less one SUMO step, since a cart that
  /// SUMO releases at t is seen moving after the step that starts at t; nullopt: it stays to the end.
  std::optional<double> until_s;
};

struct ReplayVehicle {
  std::string id;                  ///< the cart's id
  std::vector<std::string> edges;  ///< its route: the tracks entered, a stay's edge once
  std::vector<ReplayStop> stops;   ///< in route order
};

struct ReplayPlan {
  std::vector<ReplayVehicle> vehicles;  ///< by cart number (cart0, cart1, …)
  double step_s = 0.0;                  ///< SUMO's step length in the run
  double end_s = 0.0;                   ///< the last time of the run seen in its traversals
};

/// fleet.csv (docs/outputs.md): cart,initial_station,initial_parking_area,edge — one row per cart in fleet
/// order; a SUMO run writes it so that a replay inserts the carts that never moved too.
std::string FleetCsv(const std::vector<InitialStay>& stays);
/// Parses the text of a fleet.csv. Throws core::InputError naming `where` and the line for a missing column.
std::vector<InitialStay> ParseFleetCsv(const std::string& text, const std::string& where);

/// The replay of a run: every cart of `fleet` inserted parked in its initial stay, then driving its
/// `traversals` (a run's traversals.csv, in order of entry) on a network whose parking areas are
/// `parking_area_by_edge` (edge id → parking area id). Throws core::InputError naming `where` when a
/// traversal belongs to no cart of the fleet, a cart's first traversal does not leave its initial stay, or a
/// traversal parks on an edge without a parking area.
ReplayPlan PlanReplay(const std::vector<InitialStay>& fleet, const std::vector<Traversal>& traversals,
                      const std::map<std::string, std::string>& parking_area_by_edge, double step_s,
                      const std::string& where);

/// The route file of the replay: the vType comes from the run's own route file, given beside it.
std::string ReplayRoutesXml(const ReplayPlan& plan, const std::string& vtype_id);

/// One stop of SUMO's stop-output (`<stopinfo>`).
struct StopRecord {
  std::string vehicle;
  std::string place;  ///< the parking area's id, or the lane for a stop on a lane
  double started_s = 0.0;
  double ended_s = 0.0;
};
/// The `<stopinfo>` elements of a stop-output file, in file order. Throws core::InputError naming `where`
/// for a record without a vehicle or with a bad time.
std::vector<StopRecord> ParseStopOutput(std::string_view xml, const std::string& where);
/// The `<collision>` elements of a collision-output file.
int CountCollisions(std::string_view xml);

/// The replay against the run.
struct ReplayCheck {
  int vehicles = 0;
  int stops_timed = 0;    ///< kStart, kStay and kHold stops with an `until` (SUMO must end them)
  int stops_ended = 0;    ///< of those, found ended in the stop-output
  int arrivals = 0;       ///< kStay stops with a run arrival
  int arrivals_seen = 0;  ///< of those, found in the stop-output
  int arrivals_within_tolerance = 0;
  /// max |replay − run| over the arrivals seen: SUMO's stop start + one step (the run sees a cart parked
  /// after the step that parks it) against the run's first step parked.
  double max_arrival_error_s = 0.0;
  double mean_arrival_error_s = 0.0;   ///< mean |replay − run|
  double max_departure_error_s = 0.0;  ///< max |ended − until| over the timed stops ended: a late exit
  int collisions = 0;
  double tolerance_s = 1.0;
  /// Up to five stops furthest off (or missing), for the message: "cart7 at pa_EBS: parked 812.4 s, run 809.1
  /// s".
  std::vector<std::string> worst;
  /// Every timed stop ended, every arrival seen and within the tolerance, no collision.
  bool passed() const {
    return stops_ended == stops_timed && arrivals_seen == arrivals && arrivals_within_tolerance == arrivals &&
           collisions == 0;
  }
};
/// Matches SUMO's stop records of each vehicle, in order, with the plan's stops.
ReplayCheck CheckReplay(const ReplayPlan& plan, const std::vector<StopRecord>& stops, int collisions,
                        double tolerance_s);

/// The files of a run directory's replay (WriteReplay).
struct ReplayFiles {
  std::string config_path;                              ///< replay.sumocfg
  std::string routes_path;                              ///< replay.rou.xml
  std::string stop_output_path, collision_output_path;  ///< what SUMO writes when it plays the replay
  ReplayPlan plan;
};
/// Reads a SUMO run directory (fleet.csv, traversals.csv and the exported network in sumo/: its .sumocfg,
/// .net.xml, .add.xml, .rou.xml) and writes replay.rou.xml and replay.sumocfg into `out_dir` (created), the
/// paths in the configuration relative to it. Throws core::InputError naming the run directory or the file
/// when the directory is not a SUMO run's, core::RuntimeError when a file cannot be written.
ReplayFiles WriteReplay(const std::string& run_dir, const std::string& out_dir);

}  // namespace bagflow::sumo_bridge
