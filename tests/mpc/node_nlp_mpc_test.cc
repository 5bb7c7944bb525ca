// NLP-MPC on the node model: the exact re-simulation against the ILP's fixed point, the NLP plan's
// exact-model cost against the LP plan's within the relaxation's bound, the fallbacks, options.
#include "mpc/node_nlp_mpc.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "model/demand.h"
#include "model/node_cost.h"
#include "model/node_plant.h"
#include "mpc/node_heuristics.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::mpc {
namespace {

struct Fixture {
  Fixture()
      : scenario(network::LoadScenarioFromString(test::ReadFile(test::ScenarioPath("ch2-integrated")),
                                                 "ch2-integrated.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::NodeModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)) {}
  model::Forecast Forecast(int k, int n) const { return model::NominalForecast(scenario, demand, k, n); }
  // The plant after `steps` steps under SOA (queues on the tracks, so delays below free flow).
  model::NodePlant PlantAfterSoa(int steps) const {
    model::NodePlant plant(model);
    NodeSoaController soa(model);
    for (int k = 0; k < steps; ++k) {
      const model::ControlPlan p = soa.Plan(plant.Observe(), Forecast(k, 1));
      plant.Step(p.inputs[0], Forecast(k, 1).demand[0]);
    }
    return plant;
  }
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::NodeModel model;
  model::DemandIndex demand;
};

NodeNlpMpcOptions Options(int horizon, int ilp_iterations) {
  NodeNlpMpcOptions o;
  o.lp.horizon_steps = horizon;
  o.lp.ilp_iterations = ilp_iterations;
  return o;
}

// The relaxation's bound on |exact − smoothed| for one plan (docs/nlp-mpc.md): a relaxed arrival is at most
// one step away from the exact one, so each tap's flow, at most Δt·u_max per input and step, sits in the
// wrong state for at most one step; each such cart costs at most the largest state weight over the horizon.
double RelaxationBound(const Fixture& f, int k, int horizon) {
  const model::NodeCost cost(f.model);
  double w = 0.0;
  for (int j = 1; j <= horizon; ++j) w = std::max(w, cost.StateWeights(k + j).cwiseAbs().maxCoeff());
  return horizon * static_cast<double>(f.model.inputs().size()) * f.model.dt_s() *
         f.model.u_max_carts_per_s() * w;
}

TEST(NodeNlpMpc, ExactReplayOfTheIlpFixedPointIsItsPrediction) {
  // At a fixed point of (2.30) the LP's frozen delays are the exact ones along its own prediction, so the
  // exact re-simulation must reproduce the LP's cost (an independent check of ReplayExact).
  const Fixture f;
  int fixed_points = 0;
  for (int start : {0, 30, 60}) {
    const model::NodePlant plant = f.PlantAfterSoa(start);
    NodeNlpMpc mpc(f.model, Options(4, 10));
    const model::ControlPlan plan = mpc.Plan(plant.Observe(), f.Forecast(start, 4));
    ASSERT_FALSE(plan.inputs.empty());
    if (mpc.lp_mpc().last_prediction().solves >= 10) continue;  // no fixed point reached
    ++fixed_points;
    EXPECT_NEAR(mpc.last_prediction().lp_exact_cost, mpc.last_prediction().lp_cost,
                1e-6 * (1.0 + std::abs(mpc.last_prediction().lp_cost)))
        << "start " << start;
  }
  EXPECT_GT(fixed_points, 0);
}

TEST(NodeNlpMpc, ExactCostIsNoWorseThanTheLpPlansWithinTheRelaxationBound) {
  const Fixture f;
  int used = 0;
  for (int start : {0, 20, 40, 60}) {
    const model::NodePlant plant = f.PlantAfterSoa(start);
    NodeNlpMpc mpc(f.model, Options(4, 1));
    const model::ControlPlan plan = mpc.Plan(plant.Observe(), f.Forecast(start, 4));
    const NodeNlpPrediction& p = mpc.last_prediction();
    ASSERT_TRUE(std::isfinite(p.lp_exact_cost));
    if (!p.nlp_used) continue;
    ++used;
    const double bound = RelaxationBound(f, start, 4);
    EXPECT_LE(p.exact_cost, p.lp_exact_cost + 2.0 * bound) << "start " << start;
    EXPECT_LE(std::abs(p.exact_cost - p.smoothed_cost), bound) << "start " << start;
    EXPECT_DOUBLE_EQ(plan.info.objective, p.smoothed_cost);
    ASSERT_EQ(plan.inputs.size(), 4u);
    for (const auto& u : plan.inputs) {
      EXPECT_GE(u.minCoeff(), 0.0);
      EXPECT_LE(u.maxCoeff(), f.model.u_max_carts_per_s());
    }
  }
  EXPECT_GT(used, 0);
}

TEST(NodeNlpMpc, StatusReportsBothCosts) {
  const Fixture f;
  NodeNlpMpc mpc(f.model, Options(3, 1));
  EXPECT_EQ(mpc.name(), "nlp");
  const model::ControlPlan plan = mpc.Plan(model::NodePlant(f.model).Observe(), f.Forecast(0, 3));
  const std::string status = model::StatusText(plan.info);
  ASSERT_TRUE(mpc.last_prediction().nlp_used) << status;
  EXPECT_FALSE(plan.info.fallback);
  EXPECT_EQ(status.rfind("optimal; smoothed=", 0), 0u) << status;
  EXPECT_NE(status.find("; exact="), std::string::npos);
  EXPECT_NE(status.find("; lp_exact="), std::string::npos);
  EXPECT_GT(plan.info.iterations, 1);  // one LP solve plus the Ipopt iterations
}

TEST(NodeNlpMpc, AFailedNlpSolveReturnsTheLpPlanMarkedFallback) {
  const Fixture f;
  NodeNlpMpcOptions o = Options(4, 1);
  o.nlp_iteration_limit = 1;  // Ipopt cannot converge in one iteration from the LP's vertex
  NodeNlpMpc mpc(f.model, o);
  const model::NodePlant plant = f.PlantAfterSoa(20);
  const model::ControlPlan plan = mpc.Plan(plant.Observe(), f.Forecast(20, 4));
  EXPECT_TRUE(plan.info.fallback);  // the controller's own stand-in (§2.3.4), applied by the engine
  EXPECT_EQ(model::StatusText(plan.info), "optimal; nlp iteration limit: lp plan");
  EXPECT_FALSE(mpc.last_prediction().nlp_used);
  ASSERT_EQ(plan.inputs.size(), mpc.lp_mpc().last_prediction().solution.inputs.size());
  for (std::size_t j = 0; j < plan.inputs.size(); ++j)
    EXPECT_EQ(plan.inputs[j], mpc.lp_mpc().last_prediction().solution.inputs[j]);
}

// An infeasible LP-MPC start is the LP-MPC's failure, returned as it is: no plan, for the engine's fallback.
TEST(NodeNlpMpc, AnInfeasibleStartIsTheLpMpcsFailure) {
  const Fixture f;
  NodeNlpMpc mpc(f.model, Options(4, 1));
  model::Observation obs = model::NodePlant(f.model).Observe();
  const int stack = f.model.state_names().Find("stack[L1]");
  ASSERT_GE(stack, 0);
  obs.state[stack] = f.model.states()[stack].capacity + 5.0;
  const model::ControlPlan plan = mpc.Plan(obs, f.Forecast(0, 4));
  EXPECT_FALSE(plan.info.fallback);
  EXPECT_TRUE(plan.inputs.empty());
  EXPECT_EQ(model::StatusText(plan.info), "infeasible");
  EXPECT_FALSE(mpc.last_prediction().nlp_used);
}

TEST(NodeNlpMpcOptions, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_EQ(NodeNlpMpcOptions{}.Validate(), "");
  NodeNlpMpcOptions o;
  o.nlp_iteration_limit = 0;
  EXPECT_EQ(o.Validate(), "nlp_iteration_limit 0 must be >= 1");
  o = {};
  o.nlp_tolerance = 0.0;
  EXPECT_EQ(o.Validate(), "nlp_tolerance 0 must be > 0");
  o = {};
  o.lp.horizon_steps = 0;
  EXPECT_EQ(o.Validate(), "lp.horizon_steps 0 must be >= 1");
  const Fixture f;
  EXPECT_THROW(NodeNlpMpc(f.model, o), core::InputError);
}

}  // namespace
}  // namespace bagflow::mpc
