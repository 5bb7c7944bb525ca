#pragma once
/// \file
/// The export's physics report (docs/sumo-export.md, "Physics report"): the flow a SUMO lane
/// carries with the scenario's cart type and SUMO options, measured by a short real SUMO run on a synthetic
/// straight network, next to the flow model's values per track (length, capacity, u_max) and the junction
/// length SUMO adds after each track.
///
/// Two experiments per distinct track speed, each on its own straight two-edge chain (first edge → second
/// edge, one junction between them), all in one SUMO run:
/// - **saturation flow from standing**: a standing queue of carts (at minGap) behind a leader stopped at the
///   end of the first edge is released; the discharge rate is counted by an induction loop just past the end
///   of the first edge;
/// - **free-flow capacity**: carts inserted as densely as SUMO allows at the lane's speed (departSpeed="max",
///   all wanting to depart at t = 0); the rate of the platoon at the same loop.
/// libsumo is a process-wide singleton: the measurement opens one SumoSession and closes it before it returns
/// (no other session may be open). No libsumo type appears here.

#include <string>
#include <vector>

#include "network/scenario.h"
#include "sumo_bridge/export.h"

namespace bagflow::sumo_bridge {

/// How to measure. Defaults give docs/sumo-export.md's figures.
struct PhysicsOptions {
  std::string work_dir;  ///< the synthetic network's files go here (created when missing)
  /// netconvert; "" = the one CMake found at build time (as ExportOptions::netconvert_path).
  std::string netconvert_path;
  std::string sumo_home = "/usr/share/sumo";
  int queue_carts = 40;    ///< carts in the standing queue (the leader, stopped, not counted)
  int platoon_carts = 40;  ///< carts in the free-flow platoon
  /// Discharges not counted at the start of each experiment (start-up of the queue, insertion transient).
  int skip_first = 4;
  double lane_width_m = 0.5;  ///< as ExportOptions::lane_width_m
  int seed = 1;               ///< SUMO's --seed (σ = 0 makes the runs deterministic anyway)

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// What a SUMO lane carries at one speed.
struct LaneFlow {
  double speed_mps = 0.0;  ///< the lane's speed (a track's speed: min of its limit and the carts' max)
  /// Steady discharge of a standing queue past the end of the first edge, carts/s.
  double saturation_from_standing_carts_per_s = 0.0;
  double free_flow_carts_per_s =
      0.0;                ///< a platoon inserted at the lane's speed at SUMO's minimum insertion headway
  int queue_counted = 0;  ///< discharges the saturation flow is measured over
  int platoon_counted = 0;
  double queue_exit_speed_mps = 0.0;  ///< mean speed of the counted queue carts at the loop
  /// Jam density bound v / (cart length + minGap): what a lane would carry at its speed with standstill gaps.
  double jam_spacing_bound_carts_per_s = 0.0;
  /// Krauss' safe-gap bound v / (cart length + minGap + v·tau): the equilibrium headway at speed v.
  double krauss_bound_carts_per_s = 0.0;
};

/// The report of one track: the model's values next to SUMO's.
struct TrackPhysics {
  std::string track_id;
  double length_m = 0.0;
  double speed_mps = 0.0;
  int model_capacity_carts = 0;
  int sumo_capacity_carts = 0;  ///< 0: not exported (link-view origin link)
  bool exported = true;
  double junction_mean_m = 0.0;          ///< internal-lane length after the track, mean over its connections
  double junction_max_m = 0.0;           ///< and the longest
  double model_u_max_carts_per_s = 0.0;  ///< scenario.controller.u_max_carts_per_s
  int flow = -1;  ///< index into PhysicsReport::flows of the measurement at the track's speed; -1: none
};

struct PhysicsReport {
  std::vector<LaneFlow> flows;       ///< one per distinct track speed, ascending; empty when not measured
  std::vector<TrackPhysics> tracks;  ///< one per scenario track, in file order
};

/// Measures the lane flows of `scenario`'s SUMO options, with the cart's vType from `exported`'s route file
/// (so it is exactly the one the export wrote), at each distinct track speed. Throws core::InputError for
/// invalid options and core::RuntimeError when netconvert or SUMO fails, another SumoSession is open, or too
/// few carts cross the loop to measure.
std::vector<LaneFlow> MeasureLaneFlows(const network::Scenario& scenario, const ExportResult& exported,
                                       const PhysicsOptions& options);

/// The per-track table from an export, with `flows` (may be empty: --no-physics) matched by track speed.
/// Junction lengths are read from the export's .net.xml. Throws core::RuntimeError when it cannot be read.
PhysicsReport MakePhysicsReport(const network::Scenario& scenario, const ExportResult& exported,
                                std::vector<LaneFlow> flows);

/// Per normal edge of a .net.xml: the lengths of the internal lanes its connections cross (the whole chain
/// of internal lanes of one connection summed), one entry per connection. Throws core::RuntimeError when the
/// file cannot be read.
std::vector<std::pair<std::string, std::vector<double>>> JunctionLengthsByEdge(const std::string& net_path);

}  // namespace bagflow::sumo_bridge
