#include "tests/sumo_bridge/test_util.h"

#include "network/scenario_loader.h"

namespace bagflow::sumo_bridge::testing {

Loaded Load(const std::string& name) {
  network::Scenario scenario = network::LoadScenario(ScenarioPath(name));
  network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  return {std::move(scenario), std::move(graph)};
}

ExportResult ExportToTemp(const Loaded& loaded) {
  ExportOptions options;
  options.output_dir = FreshTempDir();
  return ExportSumo(loaded.scenario, loaded.graph, options);
}

}  // namespace bagflow::sumo_bridge::testing
