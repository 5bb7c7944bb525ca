#pragma once
// Shared helpers of the sumo_bridge tests: scenario paths, temporary directories, exports.

#include <string>

#include "network/network_graph.h"
#include "network/scenario.h"
#include "sumo_bridge/export.h"

namespace bagflow::sumo_bridge::testing {

/// scenarios/<name>.yaml in the source tree.
std::string ScenarioPath(const std::string& name);

/// A fresh, empty directory for the running test: <build>/tests/sumo_bridge/out/<suite>.<test>.
std::string FreshTempDir();

/// Loads scenarios/<name>.yaml and builds its graph.
struct Loaded {
  network::Scenario scenario;
  network::NetworkGraph graph;
};
Loaded Load(const std::string& name);

/// Exports `loaded` into a FreshTempDir() with default options.
ExportResult ExportToTemp(const Loaded& loaded);

/// The whole text of a file ("" when missing).
std::string ReadFile(const std::string& path);

}  // namespace bagflow::sumo_bridge::testing
