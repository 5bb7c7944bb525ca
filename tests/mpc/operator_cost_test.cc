// The operator cost of the node-view LP (docs/lp-mpc.md, "Operator cost"): its column costs against a hand
// derivation on the ring of tests/common/tiny_refuse.h, the closed loop it drives, and its scenario entries.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/node_cost.h"
#include "model/node_plant.h"
#include "mpc/node_lp_mpc.h"
#include "mpc/node_lp_problem.h"
#include "network/calibration.h"
#include "network/scenario_loader.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_refuse.h"
#include "tests/network/load_errors.h"

namespace bagflow::mpc {
namespace {

// The ring with the operator cost and its default weights (on time 1, late 5, early 5, waiting 1, moving
// 0.05, blocking 0.1), accepting early carts so that the early charge shows.
std::string OperatorRing() {
  return test::Replace(test::Replace(test::kRefuseRing, "early_unloading: refuse", "early_unloading: accept"),
                       "demand:", "controller: {cost: operator}\ndemand:");
}

struct Ring : test::LoadedScenario<model::NodeModel> {
  Ring() : LoadedScenario("refuse-ring", OperatorRing()), cost(model), lp(model, cost, 4, 1000.0) {}
  // The costs of the LP at step k with every link at free flow.
  Eigen::VectorXd CostsAt(int k) {
    model::Observation obs = model::NodePlant(model).Observe();
    obs.step = k;
    lp.SetStep(obs, model::Forecast{});
    lp.SetDelays(lp.DelaysAt(obs.state));
    return lp.lp().cost;
  }
  int Input(const std::string& name) const {
    const int i = model.input_names().Find(name);
    EXPECT_GE(i, 0) << name;
    return i;
  }
  int State(const std::string& name) const {
    const int s = model.state_names().Find(name);
    EXPECT_GE(s, 0) << name;
    return s;
  }
  model::NodeCost cost;
  NodeLpProblem lp;
};

TEST(OperatorCost, TheRingsWindowInSteps) {
  const Ring ring;
  const network::Destination& u = ring.graph.destinations()[ring.graph.DestinationIndex("U")];
  EXPECT_EQ(u.open_step, 20);
  EXPECT_EQ(u.close_step, 60);
  EXPECT_EQ(ring.scenario.controller.node_cost, network::NodeCostKind::kOperator);
}

// A delivery into U.in at step j (1-step in-link, Δt = 1 s) is at U's stack in x(j + 2): it saves the
// undelivered charge ω(k + t) for t = j + 2 … N = 4; ω is 0 before the window, 1 in it, 5 after it.
TEST(OperatorCost, ADeliveryEarnsTheChargeItEndsInsideTheHorizon) {
  Ring ring;
  const int deliver = ring.Input("q[BC → U.in, U]");
  Eigen::VectorXd c = ring.CostsAt(18);
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(deliver, 0)], -3.0);  // ω(20) + ω(21) + ω(22)
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(deliver, 1)], -2.0);  // ω(21) + ω(22)
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(deliver, 2)], -1.0);  // ω(22)
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(deliver, 3)], 0.0);   // at the stack after the horizon: nothing left
  c = ring.CostsAt(57);
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(deliver, 0)], -7.0);  // ω(59) + ω(60) + ω(61) = 1 + 1 + 5
  // Early (the station accepts it): at the stack at k + 2 = 12, eight steps before the window, 5 per step.
  c = ring.CostsAt(10);
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(deliver, 0)], 40.0);
}

// A cart that enters BC at j = 3 (2 steps) reaches BC's end after the horizon, enters U.in at step 5 and is
// at the stack in x(7): undelivered at t = 5 and 6 beyond N = 4, at ω(k + N) = ω(22) = 1 each.
TEST(OperatorCost, WhatTheHorizonCutsOffPaysItsShortestRemainingTrip) {
  Ring ring;
  const Eigen::VectorXd c = ring.CostsAt(18);
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(ring.Input("q[AB → BC, U]"), 3)], 2.0);
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(ring.Input("q[AB → BC, U]"), 1)], 0.0);  // at BC's end inside it
  // A bag still at L in x(N): load (1) + AB (2) + BC (2) + U.in (1) = 6 steps, plus its waiting charge 1.
  const int bag = ring.State("bag[L, U]");
  EXPECT_DOUBLE_EQ(c[ring.lp.StateCol(bag, 4)], 1.0 + 6.0);
  for (int j = 1; j < 4; ++j) EXPECT_DOUBLE_EQ(c[ring.lp.StateCol(bag, j)], 1.0) << "j " << j;
  EXPECT_DOUBLE_EQ(c[ring.lp.StateCol(bag, 0)], 0.0);  // x(0) is the observation
  // A loaded cart queued at AB's end in x(N): BC (2) + U.in (1).
  EXPECT_DOUBLE_EQ(c[ring.lp.StateCol(ring.State("x[AB, U]"), 4)], 3.0);
  // Empties in U's stack block it; empties at L do not.
  EXPECT_DOUBLE_EQ(c[ring.lp.StateCol(ring.State("stack[U]"), 2)], 0.1);
  EXPECT_DOUBLE_EQ(c[ring.lp.StateCol(ring.State("stack[L]"), 2)], 0.0);
  // Routing and dispatch flows carry no charge of their own (their carts pay on the tracks).
  EXPECT_DOUBLE_EQ(c[ring.lp.InputCol(ring.Input("q[AB → BC, U]"), 0)], 0.0);
}

// L's bags at N with an empty to take them (the last column): each saves waiting + on time (1 + 1) for the
// T_L = 6 steps the next empty needs from U (U.out 1, CD 2, DA 2, L.in 1); at most what L loads in 6 s.
TEST(OperatorCost, ABagMatchedWithAnEmptyAtTheHorizonsEndIsWorthTheWaitForTheNextEmpty) {
  Ring ring;
  const Eigen::VectorXd c = ring.CostsAt(18);
  const int last = static_cast<int>(c.size()) - 1;
  EXPECT_DOUBLE_EQ(c[last], -12.0);
  EXPECT_DOUBLE_EQ(ring.lp.lp().col_upper[last], 6.0);
  EXPECT_DOUBLE_EQ(ring.lp.lp().col_lower[last], 0.0);
  // The thesis' cost has no such column.
  const test::LoadedScenario<model::NodeModel> thesis("refuse-ring", test::kRefuseRing);
  const model::NodeCost cost(thesis.model);
  EXPECT_EQ(NodeLpProblem(thesis.model, cost, 4, 1000.0).num_cols(), ring.lp.num_cols() - 1);
}

// With a calibration the cap takes L's measured out-rate when it is below the nominal 1 cart/s: 0.5 × 6 s.
TEST(OperatorCost, TheMatchedBagsCapIsTheCalibratedOutRateWhenLower) {
  network::Scenario s = network::LoadScenarioFromString(OperatorRing(), test::ScenarioPath("refuse-ring"));
  auto c = std::make_shared<network::Calibration>();
  c->stations = {{"L", 1.0, 0.5}};  // in 1.0, out 0.5 carts/s
  s.calibration = c;
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::NodeModel model = model::NodeModel::Build(s, graph);
  const model::NodeCost cost(model);
  NodeLpProblem lp(model, cost, 4, 1000.0);
  model::Observation obs = model::NodePlant(model).Observe();
  lp.SetStep(obs, model::Forecast{});
  lp.SetDelays(lp.DelaysAt(obs.state));
  EXPECT_DOUBLE_EQ(lp.lp().col_upper[lp.num_cols() - 1], 3.0);
  c->stations = {{"L", 1.0, 4.0}};  // above the nominal rate: the nominal stays
  NodeLpProblem fast(model, cost, 4, 1000.0);
  fast.SetStep(obs, model::Forecast{});
  fast.SetDelays(fast.DelaysAt(obs.state));
  EXPECT_DOUBLE_EQ(fast.lp().col_upper[fast.num_cols() - 1], 6.0);
}

// The closed loop on the ring: both bags delivered inside U's window [20, 60) s, every cart kept.
TEST(OperatorCost, IlpDeliversTheRingsBagsInTheirWindow) {
  Ring ring;
  NodeLpMpcOptions options;
  options.horizon_steps = 8;
  NodeLpMpc ilp(ring.model, options);
  model::NodePlant plant(ring.model);
  test::RunSteps(ring, plant, ilp, 60, [&](int k) {
    EXPECT_NEAR(plant.CartsTotal(), 3.0, 1e-9) << "k " << k;
    if (k < 19) {
      EXPECT_NEAR(plant.bags_delivered(), 0.0, 1e-9) << "early at k " << k;
    }
  });
  EXPECT_NEAR(plant.bags_delivered(), 2.0, 1e-6);
}

using network::scenario_test::BadCase;

class RejectsBadOperatorCost : public ::testing::TestWithParam<BadCase> {};

TEST_P(RejectsBadOperatorCost, NamesFileEntryValueAndRule) {
  network::scenario_test::ExpectRefused(OperatorRing(), GetParam());
}

INSTANTIATE_TEST_SUITE_P(
    Rules, RejectsBadOperatorCost,
    ::testing::Values(BadCase{"unknown_cost", "cost: operator", "cost: cheapest",
                              "controller.cost: 'cheapest' is not a cost; expected thesis or operator"},
                      BadCase{"negative_weight", "cost: operator",
                              "cost: operator, operator_weights: {late: -1}",
                              "controller: operator_weights: late -1 must be in [0, 1000000]"},
                      BadCase{"unknown_weight", "cost: operator",
                              "cost: operator, operator_weights: {lateness: 3}",
                              "controller.operator_weights.lateness: unknown key"},
                      BadCase{"not_node_view", "view: node", "view: vertical",
                              "the operator cost is defined for the node view only"}));

}  // namespace
}  // namespace bagflow::mpc
