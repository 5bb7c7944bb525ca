#pragma once
/// \file
/// How a SUMO plant runs (docs/sumo-plant.md). Filled from the run request in one place (co_sim/run.cc);
/// the plants' constructors validate it.

#include <string>
#include <vector>

namespace bagflow::sumo_plant {

struct SumoPlantOptions {
  std::string work_dir;          ///< where the SUMO files are exported (created when missing)
  int seed = 1;                  ///< SUMO's --seed
  double spawn_limit_s = 600.0;  ///< SUMO time allowed to fill the stacks before t = 0
  /// Export: station out-spurs have the right of way at their junctions (sumo_bridge::ExportOptions).
  bool station_exit_priority = true;
  /// The `sumo-reroute` baseline (docs/sumo-plant.md): SUMO's rerouting device routes every cart by current
  /// travel times (period `reroute_period_s`); the plant makes no routing decision (no next tracks, no EBS
  /// stops, no holds) and realises only the stations' dispatches.
  bool sumo_reroute = false;
  double reroute_period_s = 1.0;
  /// Link view: realise the plan's holds on links — where it sends less than a link has, carts leave only
  /// as planned and wait at the link's end (docs/sumo-plant.md). False: only stations and diverge shares.
  bool hold_on_links = true;
  /// Node view: a station's leaving carts are taken spread over its parking area (farthest from the
  /// station's carts already in handling or leaving), so that SUMO lets them back onto the in-spur together
  /// rather than one per ~1.2 s (docs/sumo-plant.md). False: the lowest-numbered carts first.
  bool spread_departures = true;
  /// Node view: a cart sent past a full station re-decides its next link while it stands at the end of its
  /// track, as soon as the station has room again (docs/sumo-plant.md).
  bool redecide_diverted = true;
  /// Tests: the fleet checks every SUMO step that what it keeps without asking SUMO is SUMO's state
  /// (sumo_bridge::FleetOptions::verify_cached_state; SumoFleet::verify_mismatches()).
  bool verify_fleet_state = false;
  /// SUMO's own outputs written into work_dir (sumo_bridge/sumo_outputs.h): "tripinfo", "fcd", "summary",
  /// "stops", "detectors"; none by default. They do not change how the carts drive.
  std::vector<std::string> sumo_outputs = {};
  double detector_period_s = 60.0;  ///< the detectors' aggregation interval

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

}  // namespace bagflow::sumo_plant
