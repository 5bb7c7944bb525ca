#include "tests/sumo_bridge/test_util.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "network/scenario_loader.h"

namespace bagflow::sumo_bridge::testing {

std::string ScenarioPath(const std::string& name) {
  return std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

std::string FreshTempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  // In the build tree, one directory per test: nothing left in /tmp, and the last run's files can be
  // inspected.
  const std::filesystem::path dir =
      std::filesystem::path(BAGFLOW_BINARY_DIR) / "tests" / "sumo_bridge" / "out" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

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

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace bagflow::sumo_bridge::testing
