#pragma once
// A reference scenario loaded from (edited) text with its graph and one model view, for the plant tests.

#include <string>

#include "network/network_graph.h"
#include "network/scenario.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::test {

/// scenarios/<name>.yaml with the first `from` replaced by `to` (e.g. a shorter duration).
inline std::string ScenarioTextWith(const std::string& name, const std::string& from, const std::string& to) {
  return Replace(ReadFile(ScenarioPath(name)), from, to);
}

template <typename Model>
struct LoadedScenario {
  LoadedScenario(const std::string& name, const std::string& text)
      : scenario(network::LoadScenarioFromString(text, ScenarioPath(name))),
        graph(network::NetworkGraph::Build(scenario)),
        model(Model::Build(scenario, graph)) {}
  network::Scenario scenario;
  network::NetworkGraph graph;
  Model model;
};

}  // namespace bagflow::test
