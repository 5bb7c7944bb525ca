#include "sumo_plant/detector_outputs.h"

#include <filesystem>
#include <map>
#include <utility>

#include "core/error.h"
#include "core/files.h"
#include "sumo_bridge/detectors.h"

namespace bagflow::sumo_plant {

std::vector<DetectorSample> ReadDetectorOutputs(const std::string& sumo_dir) {
  const std::filesystem::path d(sumo_dir);
  const std::string e2_path = (d / sumo_bridge::kLaneAreaOutputFile).string();
  const std::string e1_path = (d / sumo_bridge::kInductionLoopOutputFile).string();
  const auto e2 = sumo_bridge::ParseLaneAreaOutput(
      core::ReadRegularFile(e2_path, "lane-area detector output", core::kAnySize), e2_path);
  const auto e1 = sumo_bridge::ParseInductionLoopOutput(
      core::ReadRegularFile(e1_path, "induction-loop detector output", core::kAnySize), e1_path);
  std::map<std::pair<std::string, double>, int> loops;
  for (const auto& i : e1) loops[{i.edge, i.begin_s}] = i.vehicles;
  std::vector<DetectorSample> samples;
  for (const auto& i : e2) {
    const auto loop = loops.find({i.edge, i.begin_s});
    if (loop == loops.end()) continue;
    samples.push_back({i.edge, i.begin_s, i.end_s, i.mean_vehicles, i.mean_speed_mps, loop->second});
  }
  return samples;
}

}  // namespace bagflow::sumo_plant
