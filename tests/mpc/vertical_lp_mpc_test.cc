// The vertical-queue LP-MPC `vlp` (thesis §3.3, (3.5)–(3.13)): the weights (3.6) and (3.8), a
// hand-derived toy, the switching penalty's auxiliary variables at the optimum, options, and ch3-single-od's
// closed loop delivering ≥ 95 % inside its window.
#include "mpc/vertical_lp_mpc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "co_sim/engine.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "model/demand.h"
#include "model/vertical_plant.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::mpc {
namespace {

// One origin A, one destination D, one 2 m track at 1 m/s, Δt = 1 s (2 steps); D's window [3, 10) s =
// steps [3, 10); one bag waiting at A; N_p = 3; c^tw = 2 so that holding is dearer than in the thesis.
const char* kToy = R"(
name: toy
view: vertical
time: {dt_s: 1, sim_steps: 8}
carts: {max_speed_mps: 1}
junctions: [{id: A, x_m: 0, y_m: 0}, {id: D, x_m: 2, y_m: 0}]
tracks: [{id: AD, from: A, to: D, length_m: 2}]
stations:
  - {id: A, kind: loading, junction: A}
  - {id: D, kind: unloading, junction: D, window_s: [3, 10]}
demand:
  initial_bags: [{from: A, to: D, bags: 1}]
controller:
  name: vlp
  horizon_steps: 3
  u_max_carts_per_s: 10
  weights: {alpha1: 1, alpha2: 1, alpha3: 1, c1_flow: 100, c2_flow: 0.2, c_tw: 2, c_gamma: 40}
plant: {kind: flow}
)";

struct Fixture {
  explicit Fixture(const std::string& yaml)
      : scenario(network::LoadScenarioFromString(yaml, "test.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::VerticalModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)) {}
  static Fixture Ch3() { return Fixture(test::ReadFile(test::ScenarioPath("ch3-single-od"))); }
  model::Forecast Forecast(int k, int n) const { return model::NominalForecast(scenario, demand, k, n); }
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::VerticalModel model;
  model::DemandIndex demand;
};

// (3.6) and (3.8) at node A of the toy: k_{A,D} = 2, k^open = 3, k^close = 10.
TEST(VerticalCost, TimeWindowAndFlowWeightsFollowTheThesis) {
  const Fixture f(kToy);
  const VerticalCost cost(f.model, f.scenario.controller.vertical);
  // C^tw: 0 while k + 2 ≤ 3, then c^tw (k + 2 − 3), then flat at c^tw (10 − 3) = 14.
  EXPECT_EQ(cost.TimeWindowWeight(0, 0), 0.0);
  EXPECT_EQ(cost.TimeWindowWeight(0, 1), 0.0);
  EXPECT_EQ(cost.TimeWindowWeight(0, 2), 2.0);
  EXPECT_EQ(cost.TimeWindowWeight(0, 8), 14.0);
  EXPECT_EQ(cost.TimeWindowWeight(0, 20), 14.0);
  // C^flow: −c₁ (k + 2 − 3) before, 0 inside, c₂ (k + 2 − 10) after.
  EXPECT_EQ(cost.FlowWeight(0, -1), 200.0);
  EXPECT_EQ(cost.FlowWeight(0, 0), 100.0);
  EXPECT_EQ(cost.FlowWeight(0, 1), 0.0);
  EXPECT_EQ(cost.FlowWeight(0, 8), 0.0);
  EXPECT_DOUBLE_EQ(cost.FlowWeight(0, 13), 0.2 * 5);
  EXPECT_DOUBLE_EQ(cost.InputWeights(0)[0], 101.0);  // α₁ C^flow + α₂
}

// The toy at k = 0, by hand (a flow of 1 cart/s for a step moves one cart; q(−1) = 0; C^tw(1..3) = 0, 2, 4;
// the flow weight α₁C^flow + α₂ is 101 at j = 0 and 1 after):
//   send at j = 0: flow 101 + switching |1 − 0| + |0 − 1| = 103, hopeless;
//   send a at j = 1 and 1 − a at j = 2: x(2) = 1 − a costs 2(1 − a), flows 1, switching a + |1 − 2a| (s(3) is
//   past the horizon): 4 − 3a for a ≤ ½, 2 + a for a ≥ ½, least at a = ½: 2.5;
//   (all at j = 1 costs 3, all at j = 2 costs 4, keeping carts to x(3) costs C^tw(3) = 4 each.)
// So q = (0, ½, ½) with objective 2.5: the switching penalty spreads the flow. Auxiliaries s = (0, ½, 0).
TEST(VerticalLpMpc, HandDerivedToyPlan) {
  const Fixture f(kToy);
  VerticalLpMpc mpc(f.model, VerticalLpMpcOptions::FromSpec(f.scenario.controller));
  ASSERT_EQ(f.model.num_inputs(), 1);
  model::Observation obs;
  obs.view = network::View::kVertical;
  obs.state = Eigen::VectorXd::Constant(1, 1.0);
  obs.in_transit.assign(3, Eigen::VectorXd::Zero(1));
  const model::ControlPlan plan = mpc.Plan(obs, f.Forecast(0, 3));
  EXPECT_EQ(model::StatusText(plan.info), "optimal");
  EXPECT_FALSE(plan.info.fallback);
  EXPECT_NEAR(plan.info.objective, 2.5, 1e-9);
  ASSERT_EQ(plan.inputs.size(), 3u);
  EXPECT_NEAR(plan.inputs[0][0], 0.0, 1e-9);
  EXPECT_NEAR(plan.inputs[1][0], 0.5, 1e-9);
  EXPECT_NEAR(plan.inputs[2][0], 0.5, 1e-9);
  const VerticalLpSolution& s = mpc.last_solution();
  EXPECT_NEAR(s.switching[0][0], 0.0, 1e-9);
  EXPECT_NEAR(s.switching[1][0], 0.5, 1e-9);
  EXPECT_NEAR(s.switching[2][0], 0.0, 1e-9);
  EXPECT_NEAR(s.queues[1][0], 1.0, 1e-9);
  EXPECT_NEAR(s.queues[2][0], 0.5, 1e-9);
  EXPECT_NEAR(s.queues[3][0], 0.0, 1e-9);
}

// Closed loop on the toy: nothing moves at step 0; from step 1 the cart leaves (at once, or split over steps
// 1 and 2: at k = 1 every split a ≥ ½ ties at 3) and arrives in the window, from step 3 on.
TEST(VerticalLpMpc, ToyClosedLoopDeliversInWindow) {
  const Fixture f(kToy);
  co_sim::RunRequest r;
  r.plant = "flow";
  r.plots = false;
  r.out_dir = test::FreshTempDir() + "/toy";
  const co_sim::RunResult result = co_sim::RunScenario(f.scenario, r, nullptr);
  EXPECT_NEAR(result.kpi.bags_on_time, 1.0, 1e-9);
  EXPECT_EQ(result.kpi.fallbacks, 0);
  ASSERT_TRUE(result.kpi.closed_loop_cost.has_value());
  // (3.11) realised, for any of the tied splits a ≥ ½: x(2) = 1 − a costs 2(1 − a), flows 1, switching
  // a + (2a − 1) + (1 − a): 3.
  EXPECT_NEAR(*result.kpi.closed_loop_cost, 3.0, 1e-9);
}

// Remark R2: at the optimum every auxiliary s equals |q(j) − q(j−1)| (α₃ > 0 presses it down onto the
// larger of its two lower bounds), on ch3-single-od along a closed loop of the model.
TEST(VerticalLpMpc, SwitchingAuxiliariesEqualAbsoluteChangesAtTheOptimum) {
  const Fixture f = Fixture::Ch3();
  const VerticalLpMpcOptions o = VerticalLpMpcOptions::FromSpec(f.scenario.controller);
  VerticalLpMpc mpc(f.model, o);
  model::VerticalPlant plant(f.model);
  double total_switching = 0.0;
  for (int k = 0; k < 40; ++k) {
    const model::ControlPlan plan = mpc.Plan(plant.Observe(), f.Forecast(k, o.horizon_steps));
    ASSERT_EQ(model::StatusText(plan.info), "optimal") << "step " << k;
    const VerticalLpSolution& s = mpc.last_solution();
    for (int j = 0; j < o.horizon_steps; ++j) {
      const Eigen::VectorXd& before = j == 0 ? s.previous_input : s.inputs[j - 1];
      const Eigen::VectorXd change = (s.inputs[j] - before).cwiseAbs();
      for (int i = 0; i < change.size(); ++i) {
        EXPECT_NEAR(s.switching[j][i], change[i], 1e-7) << "step " << k << ", j " << j << ", input " << i;
      }
      total_switching += s.switching[j].sum();
    }
    plant.Advance(model::NominalDemandAtStep(f.scenario, f.demand, k), plan.inputs[0]);
  }
  EXPECT_GT(total_switching, 1.0);  // the check is not vacuous: the flows do change
}

// ≥ 95 % of the bags inside [40, 70) steps, nominal and perturbed demand.
TEST(VerticalLpMpc, Ch3ClosedLoopDeliversInsideTheWindow) {
  const Fixture f = Fixture::Ch3();
  for (const char* disturbance : {"nominal", "perturbed"}) {
    co_sim::RunRequest r;
    r.plant = "flow";
    r.plots = false;
    r.disturbance = disturbance;
    r.out_dir = test::FreshTempDir() + "/ch3-" + disturbance;
    const co_sim::RunResult result = co_sim::RunScenario(f.scenario, r, nullptr);
    EXPECT_GE(result.kpi.on_time_share, 0.95) << disturbance;
    EXPECT_EQ(result.kpi.fallbacks, 0) << disturbance;
    EXPECT_NEAR(result.kpi.bags_undelivered, 0.0, 1e-6) << disturbance;
    EXPECT_TRUE(result.kpi.closed_loop_cost.has_value());
  }
}

// A solve that does not end optimal (here: one simplex iteration allowed) reports its status and plans
// nothing; the engine's fallback: no previous plan yet, so zero flows over the horizon, flagged, with a NaN
// objective.
TEST(VerticalLpMpc, FailedSolveFallsBackToZeroFlows) {
  const Fixture f = Fixture::Ch3();
  VerticalLpMpcOptions o = VerticalLpMpcOptions::FromSpec(f.scenario.controller);
  o.lp_iteration_limit = 1;
  VerticalLpMpc mpc(f.model, o);
  const model::VerticalPlant plant(f.model);
  const model::ControlPlan failed = mpc.Plan(plant.Observe(), f.Forecast(0, o.horizon_steps));
  EXPECT_EQ(failed.info.status, model::PlanStatus::kIterationLimit);
  EXPECT_TRUE(failed.inputs.empty());
  VerticalHoldController hold(f.model);
  co_sim::PlanSupervisor supervisor(mpc, hold);
  const co_sim::ControlStep& step = supervisor.Step(plant.Observe(), f.Forecast(0, o.horizon_steps));
  const model::ControlPlan& plan = step.plan;
  EXPECT_TRUE(plan.info.fallback);
  EXPECT_EQ(step.failure, "iteration limit");
  EXPECT_TRUE(std::isnan(plan.info.objective));
  ASSERT_EQ(static_cast<int>(plan.inputs.size()), o.horizon_steps);
  for (const Eigen::VectorXd& u : plan.inputs) EXPECT_EQ(u.norm(), 0.0);
}

TEST(VerticalLpMpcOptions, DefaultsAreTable31AndValidate) {
  const VerticalLpMpcOptions o;
  EXPECT_EQ(o.Validate(), "");
  EXPECT_EQ(o.horizon_steps, 12);
  EXPECT_EQ(o.u_max_carts_per_s, 4.0);
  EXPECT_EQ(o.weights.alpha2, 125.0);
  EXPECT_EQ(o.weights.c1_flow, 100.0);
}

TEST(VerticalLpMpcOptions, RejectsBadValuesWithTheValue) {
  VerticalLpMpcOptions o;
  o.horizon_steps = 0;
  EXPECT_EQ(o.Validate(), "horizon_steps 0 must be >= 1");
  o = {};
  o.u_max_carts_per_s = -1;
  EXPECT_EQ(o.Validate(), "u_max_carts_per_s -1 must be finite and > 0");
  o = {};
  o.weights.alpha3 = -2;
  EXPECT_EQ(o.Validate(), "weight alpha3 = -2 must be finite and >= 0");
  o = {};
  o.detour_weight = -0.5;
  EXPECT_EQ(o.Validate(), "detour_weight -0.5 must be finite and >= 0");
  const Fixture f(kToy);
  o = {};
  o.horizon_steps = -3;
  EXPECT_THROW(VerticalLpMpc(f.model, o), core::InputError);
}

TEST(VerticalHoldController, PlansZeroFlows) {
  const Fixture f(kToy);
  VerticalHoldController hold(f.model);
  const model::ControlPlan plan = hold.Plan(model::Observation{}, f.Forecast(0, 4));
  ASSERT_EQ(plan.inputs.size(), 4u);
  for (const Eigen::VectorXd& u : plan.inputs) EXPECT_EQ(u.norm(), 0.0);
}

}  // namespace
}  // namespace bagflow::mpc
