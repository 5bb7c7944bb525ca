#include "sumo_bridge/version.h"

#include <libsumo/Simulation.h>

namespace bagflow::sumo_bridge {

std::string SumoVersion() {
  // getVersion() gives (TraCI API version, "SUMO <version>").
  std::string text = libsumo::Simulation::getVersion().second;
  constexpr std::string_view kPrefix = "SUMO ";
  if (text.rfind(kPrefix, 0) == 0) text.erase(0, kPrefix.size());
  return text;
}

}  // namespace bagflow::sumo_bridge
