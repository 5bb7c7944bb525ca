#pragma once
/// \file
/// SUMO's own detectors on the exported network (docs/sumo-export.md, "Detectors"): one lane-area detector
/// (E2) over the whole lane and one induction loop (E1) at the lane's end per exported edge, declared in the
/// additional file when the export asks for them, and their XML outputs read back. Densities and flows
/// measured this way are SUMO's, independent of bagflow's own traversal records.

#include <string>
#include <string_view>
#include <vector>

namespace bagflow::sumo_bridge {

/// The detector ids of an edge: "e2_<edge>" and "e1_<edge>".
std::string LaneAreaDetectorId(const std::string& edge);
std::string InductionLoopId(const std::string& edge);
/// The edge of a detector id made by the two functions above; "" for any other id.
std::string DetectorEdge(const std::string& detector_id);

/// The output files, relative to the additional file's directory (SUMO resolves them there).
inline constexpr char kLaneAreaOutputFile[] = "e2.xml";
inline constexpr char kInductionLoopOutputFile[] = "e1.xml";
/// The induction loop sits this far before the lane's end (SUMO needs it on the lane).
inline constexpr double kLoopBeforeEndM = 0.1;

/// One aggregation interval of a lane-area detector (E2), SUMO's attributes in SI units.
struct LaneAreaInterval {
  std::string id;    ///< the detector
  std::string edge;  ///< DetectorEdge(id)
  double begin_s = 0.0, end_s = 0.0;
  double sampled_s = 0.0;     ///< sampledSeconds: vehicle-seconds on the area
  int entered = 0;            ///< nVehEntered
  int left = 0;               ///< nVehLeft
  int seen = 0;               ///< nVehSeen
  double mean_speed_mps = 0;  ///< meanSpeed; -1 when no vehicle was seen
  double mean_occupancy_pct = 0.0;
  double max_occupancy_pct = 0.0;
  double mean_vehicles = 0.0;  ///< meanVehicleNumber: sampled_s / interval length
  int max_vehicles = 0;        ///< maxVehicleNumber
  int started_halts = 0;       ///< startedHalts
};

/// One aggregation interval of an induction loop (E1).
struct InductionLoopInterval {
  std::string id;
  std::string edge;
  double begin_s = 0.0, end_s = 0.0;
  int vehicles = 0;               ///< nVehContrib: vehicles whose front passed the loop
  double flow_per_h = 0.0;        ///< flow: vehicles per hour
  double occupancy_pct = 0.0;     ///< time share the loop was occupied
  double speed_mps = 0.0;         ///< mean speed; -1 when no vehicle passed
  double vehicle_length_m = 0.0;  ///< mean length; -1 when none
  int entered = 0;                ///< nVehEntered
};

/// The intervals of an E2 output file's text, in file order. Throws core::InputError naming `where`, the
/// interval and the attribute when one is missing or not a number.
std::vector<LaneAreaInterval> ParseLaneAreaOutput(std::string_view xml, const std::string& where);
/// The intervals of an E1 output file's text, in file order. Throws like ParseLaneAreaOutput.
std::vector<InductionLoopInterval> ParseInductionLoopOutput(std::string_view xml, const std::string& where);

/// The additional-file entries of both detectors of one edge (lane "<edge>_0", length `length_m`),
/// aggregating over `period_s`.
std::string DetectorEntriesXml(const std::string& edge, double length_m, double period_s);

}  // namespace bagflow::sumo_bridge
