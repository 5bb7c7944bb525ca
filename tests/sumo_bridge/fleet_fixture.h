#pragma once
// A SUMO session with the fleet spawned, on an exported scenario (sumo_bridge fleet and measurement tests).

#include <memory>
#include <string>
#include <vector>

#include "sumo_bridge/fleet.h"
#include "sumo_bridge/sumo_session.h"
#include "tests/sumo_bridge/test_util.h"

namespace bagflow::sumo_bridge::testing {

/// One process holds one SUMO session: a FleetRun lives for one test at most.
struct FleetRun {
  Loaded loaded;
  ExportResult exported;
  SumoSession session;
  std::unique_ptr<SumoFleet> fleet;

  /// Exports `scenario`, starts SUMO (seed 1), adds the fleet and steps until every cart is in its stack.
  explicit FleetRun(const std::string& scenario, double spawn_limit_s = 400.0)
      : loaded(Load(scenario)), exported(ExportToTemp(loaded)), session(Start(exported)) {
    fleet = std::make_unique<SumoFleet>(session, loaded.scenario, exported);
    spawned = fleet->StepUntilSpawned(spawn_limit_s);
  }
  bool spawned = false;

  /// The fleet speaks indices (cart = fleet index, track = graph link, station = scenario index); the tests
  /// name them by id.
  int Cart(const std::string& id) const { return fleet->CartIndex(id); }
  int Track(const std::string& id) const { return fleet->TrackIndex(id); }
  std::vector<int> Tracks(const std::vector<std::string>& ids) const {
    std::vector<int> tracks;
    for (const std::string& id : ids) tracks.push_back(Track(id));
    return tracks;
  }
  int Station(const std::string& id) const { return loaded.scenario.StationIndex(id); }

  static SumoSession Start(const ExportResult& exported) {
    SumoSessionOptions options;
    options.config_path = exported.config_path;
    options.seed = 1;
    return SumoSession::Start(options);
  }
};

}  // namespace bagflow::sumo_bridge::testing
