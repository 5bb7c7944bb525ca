#pragma once
/// \file
/// SUMO's own output files, written on request into a SUMO run's `sumo/` directory next to the network, so
/// that SUMO's tools read a bagflow run (docs/sumo-export.md, "SUMO's own outputs"): tripinfo, fcd,
/// summary, stops, and the detectors' outputs (sumo_bridge/detectors.h). None is written by default.

#include <string>
#include <string_view>
#include <vector>

namespace bagflow::sumo_bridge {

/// The outputs a run may ask for, as named on the command line and in a scenario's `sumo.outputs`.
inline constexpr std::string_view kSumoOutputNames[] = {"tripinfo", "fcd", "summary", "stops", "detectors"};
bool IsSumoOutput(std::string_view name);

/// The files of an output in `dir` ("detectors": e2.xml and e1.xml; the others <name>.xml).
std::vector<std::string> SumoOutputFiles(std::string_view output, const std::string& dir);

/// SUMO's command-line options that write `outputs` into `dir` (the detectors are declared in the
/// additional file instead: no option). tripinfo includes the carts still under way at the end (no cart
/// ever arrives: every route ends in a stop). Precondition: every name IsSumoOutput.
std::vector<std::string> SumoOutputArgs(const std::vector<std::string>& outputs, const std::string& dir);

}  // namespace bagflow::sumo_bridge
