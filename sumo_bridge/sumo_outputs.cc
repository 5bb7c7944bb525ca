#include "sumo_bridge/sumo_outputs.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "sumo_bridge/detectors.h"

namespace bagflow::sumo_bridge {

bool IsSumoOutput(std::string_view name) {
  return std::find(std::begin(kSumoOutputNames), std::end(kSumoOutputNames), name) !=
         std::end(kSumoOutputNames);
}

std::vector<std::string> SumoOutputFiles(std::string_view output, const std::string& dir) {
  const std::filesystem::path d(dir);
  if (output == "detectors")
    return {(d / kLaneAreaOutputFile).string(), (d / kInductionLoopOutputFile).string()};
  return {(d / (std::string(output) + ".xml")).string()};
}

std::vector<std::string> SumoOutputArgs(const std::vector<std::string>& outputs, const std::string& dir) {
  std::vector<std::string> args;
  for (const std::string& o : outputs) {
    BAGFLOW_ASSERT(IsSumoOutput(o), "'{}' is not a SUMO output", o);
    if (o == "detectors") continue;
    const std::string file = SumoOutputFiles(o, dir).front();
    if (o == "tripinfo")
      args.insert(args.end(), {"--tripinfo-output", file, "--tripinfo-output.write-unfinished", "true"});
    if (o == "fcd") args.insert(args.end(), {"--fcd-output", file});
    if (o == "summary") args.insert(args.end(), {"--summary-output", file});
    if (o == "stops") args.insert(args.end(), {"--stop-output", file});
  }
  return args;
}

}  // namespace bagflow::sumo_bridge
