#pragma once
// A reference scenario loaded from (edited) text with its graph and one model view, for the plant tests.

#include <string>

#include <gtest/gtest.h>

#include "model/controller.h"
#include "model/demand.h"
#include "model/plant.h"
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

/// Runs `controller` on `plant` for `steps` model steps with the nominal demand (no engine), calling
/// `check(k)` after every step.
template <typename Model, typename Check>
void RunSteps(const LoadedScenario<Model>& loaded, model::Plant& plant, model::Controller& controller,
              int steps, Check check) {
  for (int k = 0; k < steps; ++k) {
    model::Forecast forecast;
    forecast.first_step = k;
    forecast.demand.push_back(model::NominalDemandAtStep(loaded.scenario, loaded.model.demand(), k));
    const model::ControlPlan plan = controller.Plan(plant.Observe(), forecast);
    ASSERT_FALSE(plan.inputs.empty()) << "step " << k << ": " << controller.name() << " made no plan ("
                                      << model::ToString(plan.info.status) << ")";
    plant.Step(plan.inputs.front(), forecast.demand.front());
    check(k);
  }
}

/// ch2-integrated cut to `steps` model steps, loaded in the node view.
inline std::string Ch2Text(int steps) {
  return ScenarioTextWith("ch2-integrated", "sim_steps: 150", "sim_steps: " + std::to_string(steps));
}

/// ch4-robust cut to `seconds`.
inline std::string Ch4Text(int seconds) {
  return ScenarioTextWith("ch4-robust", "duration_s: 1200", "duration_s: " + std::to_string(seconds));
}

}  // namespace bagflow::test
