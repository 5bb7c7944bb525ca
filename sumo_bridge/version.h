#pragma once
/// \file
/// The version of the libsumo bagflow is linked with, for the provenance of a run (docs/outputs.md).

#include <string>

namespace bagflow::sumo_bridge {

/// libsumo's own version, e.g. "1.15.0" (Simulation::getVersion, which needs no running simulation).
std::string SumoVersion();

}  // namespace bagflow::sumo_bridge
