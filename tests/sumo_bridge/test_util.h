#pragma once
// Shared helpers of the sumo_bridge tests: scenario paths, temporary directories, exports.

#include <string>

#include "network/network_graph.h"
#include "network/scenario.h"
#include "sumo_bridge/export.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_bridge::testing {

using bagflow::test::FreshTempDir;
using bagflow::test::ReadFile;
using bagflow::test::ScenarioPath;

/// Loads scenarios/<name>.yaml and builds its graph.
struct Loaded {
  network::Scenario scenario;
  network::NetworkGraph graph;
};
Loaded Load(const std::string& name);

/// Exports `loaded` into a FreshTempDir() with default options.
ExportResult ExportToTemp(const Loaded& loaded);

}  // namespace bagflow::sumo_bridge::testing
