#pragma once
/// \file
/// SUMO's detector outputs of a SUMO run (sumo_bridge/detectors.h) read back for the layers above, which
/// reach SUMO only through the plant: each edge's lane-area detector (E2) and end-of-lane induction loop
/// (E1) interval joined into one sample.

#include <string>
#include <vector>

namespace bagflow::sumo_plant {

/// One aggregation interval of one edge's two detectors.
struct DetectorSample {
  std::string edge;
  double begin_s = 0.0, end_s = 0.0;
  double mean_vehicles = 0.0;  ///< E2 meanVehicleNumber: vehicles on the lane, time-averaged
  double mean_speed_mps = -1;  ///< E2 meanSpeed; -1 when no vehicle was seen
  int loop_vehicles = 0;       ///< E1 nVehContrib: vehicles whose front passed the lane's end
};

/// The samples of the e2.xml and e1.xml in `sumo_dir`, in E2 file order; an E2 interval without an E1
/// interval of the same edge and begin is left out. Throws core::InputError when a file cannot be read
/// or does not parse.
std::vector<DetectorSample> ReadDetectorOutputs(const std::string& sumo_dir);

}  // namespace bagflow::sumo_plant
