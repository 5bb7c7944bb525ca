// What the SUMO fleet keeps without asking SUMO every step (docs/sumo-bridge.md, "What the fleet asks SUMO")
// is SUMO's state: whole closed-loop runs of both plants with FleetOptions::verify_cached_state, which asks
// SUMO about every cart every step and counts the differences. One SumoSession per process at a time: every
// test builds and destroys its own plant.

#include <gtest/gtest.h>

#include <string>

#include "co_sim/assemble.h"
#include "co_sim/engine.h"
#include "core/steps.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "model/link_model.h"
#include "model/node_model.h"
#include "sumo_plant/sumo_link_plant.h"
#include "sumo_plant/sumo_node_plant.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

using co_sim::AssembleLinkControllers;
using co_sim::AssembleNodeControllers;
using co_sim::ControllerAssembly;
using co_sim::EngineOptions;
using co_sim::EngineParts;
using co_sim::RunRequest;
using co_sim::RunResult;

// Runs `controller` on `plant` in closed loop for the scenario's duration, as RunScenario assembles it.
template <typename Model>
RunResult RunClosedLoop(const test::LoadedScenario<Model>& loaded, const ControllerAssembly& control,
                        model::Plant& plant) {
  const network::Scenario& s = loaded.scenario;
  const model::DemandIndex demand = model::DemandIndex::Build(s, loaded.graph);
  EngineOptions options;
  options.horizon_steps = control.horizon.value_or(1);
  options.disturbance =
      model::MakeDisturbance(s, demand, "nominal", core::CeilSteps(s.time.duration_s, s.time.dt_s, 0).steps);
  const EngineParts parts{&s,
                          &loaded.graph,
                          &demand,
                          &plant,
                          control.controller.get(),
                          control.fallback.get(),
                          control.cost.get()};
  return co_sim::RunEngine(parts, options);
}

SumoPlantOptions Verifying() {
  SumoPlantOptions options{test::FreshTempDir(), 1};
  options.verify_fleet_state = true;
  return options;
}

// ch4-robust cut to 400 s: the link plant with the static controller (stations and diverges) and with MPC
// (holds on links: carts standing at their track's end between commands).
class LinkPlantState : public ::testing::TestWithParam<std::string> {};

TEST_P(LinkPlantState, KeptStateIsSumosEveryStep) {
  const test::LoadedScenario<model::LinkModel> ch4(
      "ch4-robust", test::ScenarioTextWith("ch4-robust", "duration_s: 1200", "duration_s: 400"));
  RunRequest request;
  request.plant = "sumo";
  const ControllerAssembly control = AssembleLinkControllers(ch4.scenario, ch4.model, GetParam(), request);
  SumoLinkPlant plant(ch4.model, Verifying());
  const RunResult result = RunClosedLoop(ch4, control, plant);
  EXPECT_EQ(plant.fleet().verify_mismatches(), 0);
  EXPECT_GT(plant.traversals().size(), 500u);  // the check saw carts moving, parking and leaving
  EXPECT_GT(plant.bags_delivered(), 0.0);
  EXPECT_EQ(plant.fleet().collisions(), 0);
  EXPECT_GT(result.kpi.bags_total, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Controllers, LinkPlantState, ::testing::Values("static", "mpc"));

// ch2-integrated (75 s): the node plant with ILP-MPC, whose holds before full stations and EBS stops make
// carts stand and leave between commands.
TEST(NodePlantState, KeptStateIsSumosEveryStep) {
  const test::LoadedScenario<model::NodeModel> ch2("ch2-integrated",
                                                   test::ReadFile(test::ScenarioPath("ch2-integrated")));
  RunRequest request;
  request.plant = "sumo";
  const ControllerAssembly control = AssembleNodeControllers(ch2.scenario, ch2.model, "ilp", request);
  SumoNodePlant plant(ch2.model, Verifying());
  RunClosedLoop(ch2, control, plant);
  EXPECT_EQ(plant.fleet().verify_mismatches(), 0);
  EXPECT_GT(plant.traversals().size(), 100u);
  EXPECT_GT(plant.fleet().time_s(), 75.0);
}

}  // namespace
}  // namespace bagflow::sumo_plant
