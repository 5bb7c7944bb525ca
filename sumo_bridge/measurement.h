#pragma once
/// \file
/// Measurement of the SUMO fleet in network terms (docs/design.md, "SUMO plant: measurement";
/// docs/sumo-bridge.md): per track (every edge of the export: tracks and, node view, station spurs) the carts
/// on it, the carts halting on it (queued: slower than FleetOptions::halting_speed_mps, 0.1 m/s by default)
/// and the carts that entered it since the last Take; per station the carts in its stack (parking area). Each
/// count is also split by the carts' destination tags (SumoFleet::SetDestinationTag; "" = untagged). The SUMO
/// plant maps these to a model view.

#include <map>
#include <string>
#include <vector>

#include "sumo_bridge/export.h"
#include "sumo_bridge/fleet.h"

namespace bagflow::sumo_bridge {

/// Carts per destination tag.
using TagCounts = std::map<std::string, int>;

struct TrackMeasurement {
  std::string track;
  int carts = 0;    ///< on the track's lane now
  int halting = 0;  ///< of those, slower than the halting speed (queued at its end)
  int entered = 0;  ///< entered since the last Take (including carts leaving a parking area onto it)
  TagCounts carts_by_tag, halting_by_tag;
  TagCounts entered_by_tag;  ///< by the tag the cart had when it entered
};

struct StackMeasurement {
  std::string station;
  int parked = 0;          ///< carts in its parking area now
  int capacity_carts = 0;  ///< the parking area's capacity
  TagCounts parked_by_tag;
};

struct Measurement {
  double time_s = 0.0;                   ///< when it was taken
  double window_s = 0.0;                 ///< the time the `entered` counts cover (since the previous Take)
  std::vector<TrackMeasurement> tracks;  ///< in the export's edge order
  std::vector<StackMeasurement> stacks;  ///< in the export's parking-area order
  int between = 0;                       ///< carts on junctions or leaving a parking area (on no track)
  int pending = 0;                       ///< carts not yet spawned into their stack

  /// nullptr when absent.
  const TrackMeasurement* Track(const std::string& id) const;
  const StackMeasurement* Stack(const std::string& station) const;
};

/// Accumulates a fleet's track entries between measurements.
class FleetMeter {
 public:
  /// The tracks and stacks measured are those of `exported`; `scenario` names the parking areas' stations.
  FleetMeter(const network::Scenario& scenario, const ExportResult& exported);

  /// Counts the entries of one step (call it with every SumoFleet::Step's events).
  void Record(const SumoFleet& fleet, const StepEvents& events);
  /// The measurement now; the entries cover the time since the previous Take (or the start), then restart.
  Measurement Take(const SumoFleet& fleet);
  /// Like Take, without restarting the entries.
  Measurement Peek(const SumoFleet& fleet) const;

 private:
  int Measured(int track) const;  ///< the index in tracks_ of a fleet track (asserted to be measured)
  struct Stack {
    int station = -1;
    std::string id;
    int capacity_carts = 0;
  };
  std::vector<std::string> tracks_;  ///< the measured tracks' ids, in the export's edge order
  std::vector<int> measured_;        ///< per fleet track index: its index in tracks_, or -1
  std::vector<Stack> stacks_;
  std::vector<int> entered_;
  std::vector<TagCounts> entered_by_tag_;
  double window_start_s_ = 0.0;
};

}  // namespace bagflow::sumo_bridge
