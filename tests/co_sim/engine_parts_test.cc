// The engine with controllers made for the test: fallbacks when a controller fails, and the vertical view's
// flow plant driven in closed loop.
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/costs.h"
#include "co_sim/engine.h"
#include "model/node_plant.h"
#include "model/vertical_model.h"
#include "model/vertical_plant.h"
#include "mpc/node_heuristics.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::co_sim {
namespace {

// SOA that throws at chosen steps, as a failing MPC would.
class FailingController : public model::Controller {
 public:
  FailingController(const model::NodeModel& m, std::vector<int> fail_at)
      : soa_(m), fail_at_(std::move(fail_at)) {}
  std::string name() const override { return "failing"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast& f) override {
    if (std::find(fail_at_.begin(), fail_at_.end(), obs.step) != fail_at_.end()) {
      throw std::runtime_error("solver exploded");
    }
    return soa_.Plan(obs, f);
  }

 private:
  mpc::NodeSoaController soa_;
  std::vector<int> fail_at_;
};

struct Ch2 {
  Ch2()
      : scenario(network::LoadScenario(test::ScenarioPath("ch2-integrated"))),
        graph(network::NetworkGraph::Build(scenario)),
        demand(model::DemandIndex::Build(scenario, graph)),
        model(model::NodeModel::Build(scenario, graph)) {}
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::DemandIndex demand;
  model::NodeModel model;
};

TEST(EngineFallback, AFailingControllerFallsBackToSoaAndIsCounted) {
  Ch2 c;
  model::NodePlant plant(c.model);
  FailingController failing(c.model, {3, 7, 8});
  mpc::NodeSoaController soa(c.model);
  NodeStageCost cost(c.model);
  const RunResult r = RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &failing, &soa, &cost}, {});
  EXPECT_EQ(r.kpi.fallbacks, 3);
  ASSERT_GT(r.controller_log.size(), 8u);
  EXPECT_TRUE(r.controller_log[3].fallback);
  EXPECT_THAT(r.controller_log[3].status, ::testing::HasSubstr("solver exploded"));
  EXPECT_FALSE(r.controller_log[4].fallback);
  // The run goes on with SOA's plans: the same result as SOA throughout (SOA plans one step, so nothing to
  // shift).
  model::NodePlant plant2(c.model);
  mpc::NodeSoaController soa2(c.model);
  const RunResult reference = RunEngine({&c.scenario, &c.graph, &c.demand, &plant2, &soa2, &soa2, &cost}, {});
  EXPECT_NEAR(r.kpi.bags_delivered, reference.kpi.bags_delivered, 1e-9);
  EXPECT_EQ(reference.kpi.fallbacks, 0);
}

// The node flow plant, except that from `still_from` on nothing moves and `to_move` carts have somewhere to
// go (a jam, or an LP's dust of a cart).
class StillPlant : public model::NodePlant {
 public:
  StillPlant(const model::NodeModel& m, int still_from, double to_move)
      : model::NodePlant(m), still_from_(still_from), to_move_(to_move) {}
  model::PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand) override {
    model::PlantStep s = model::NodePlant::Step(inputs, demand);
    if (step_++ >= still_from_) s.moved_carts = 0.0;
    return s;
  }
  model::PlantSnapshot Snapshot() const override {
    model::PlantSnapshot snap = model::NodePlant::Snapshot();
    if (step_ > still_from_) snap.carts_to_move = to_move_;
    return snap;
  }

 private:
  int still_from_;
  double to_move_;
  int step_ = 0;
};

TEST(EngineGridlock, NothingMovingForGridlockSecondsStopsTheRunAndSaysWhere) {
  Ch2 c;
  c.scenario.time.duration_s = 75.0;
  c.scenario.plant.gridlock_s = 10.0;  // 20 steps of 0.5 s
  StillPlant plant(c.model, 40, 2.0);
  mpc::NodeSoaController soa(c.model);
  NodeStageCost cost(c.model);
  const RunResult r = RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &soa, &soa, &cost}, {});
  ASSERT_TRUE(r.kpi.gridlock);
  // Still from step 40 on: the 20th still step is step 59, which ends at t = 30 s.
  ASSERT_TRUE(r.kpi.gridlock_t_s.has_value());
  EXPECT_NEAR(*r.kpi.gridlock_t_s, 30.0, 1e-9);
  EXPECT_THAT(r.kpi.gridlock_where.value_or(""), ::testing::HasSubstr("nothing moved for 10 s"));
  EXPECT_EQ(r.timeseries.rows.size(),
            61u);  // the run stops there: the rows of steps 0 … 59 and its end state
}

TEST(EngineGridlock, ALeftoverDustOfACartIsNoGridlock) {
  Ch2 c;
  c.scenario.plant.gridlock_s = 10.0;
  StillPlant plant(c.model, 40, 1e-8);  // an LP's leftover: not a cart
  mpc::NodeSoaController soa(c.model);
  NodeStageCost cost(c.model);
  const RunResult r = RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &soa, &soa, &cost}, {});
  EXPECT_FALSE(r.kpi.gridlock);
  // Every step's row and the final state's.
  EXPECT_EQ(r.timeseries.rows.size(),
            static_cast<std::size_t>(std::lround(c.scenario.time.duration_s / c.scenario.time.dt_s)) + 1);
}

TEST(EngineFallback, ControllerBudgetFaultForcesFallbacksInsideItsInterval) {
  Ch2 c;
  c.scenario.faults.push_back({network::FaultKind::kControllerBudget, "", 5.0, 10.0, 0.0});  // 0 s budget
  model::NodePlant plant(c.model);
  mpc::NodeSoaController soa(c.model);
  const RunResult r = RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &soa, &soa, nullptr}, {});
  EXPECT_EQ(r.kpi.fallbacks, 10);  // steps 10 … 19 at Δt = 0.5 s
  EXPECT_FALSE(r.kpi.closed_loop_cost.has_value());
}

// Sends every queue's carts along the shortest route (a test controller for the vertical view).
class ShortestRouteVertical : public model::Controller {
 public:
  explicit ShortestRouteVertical(const model::VerticalModel& m) : m_(m) {}
  std::string name() const override { return "shortest"; }
  network::View view() const override { return network::View::kVertical; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast&) override {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m_.num_inputs());
    for (int i = 0; i < m_.num_inputs(); ++i) {
      const model::VerticalInput& in = m_.inputs()[i];
      const int from_node = m_.graph().links()[in.link].from_node;
      const auto route = m_.graph().ShortestRoute(
          m_.graph().OutLinks(from_node, network::CartClass::kLoaded)[0], in.destination);
      if (!route.empty() && route[0] == in.link) u[i] = obs.state[in.from_queue] / m_.graph().dt_s() + 1.5;
    }
    model::ControlPlan plan;
    plan.inputs = {u};
    return plan;
  }

 private:
  const model::VerticalModel& m_;
};

TEST(EngineVertical, TheVerticalFlowPlantRunsInClosedLoopAndDeliversEveryBag) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch3-single-od"));
  const network::NetworkGraph g = network::NetworkGraph::Build(s);
  const model::DemandIndex demand = model::DemandIndex::Build(s, g);
  const model::VerticalModel m = model::VerticalModel::Build(s, g);
  model::VerticalPlant plant(m);
  ShortestRouteVertical controller(m);
  const RunResult r = RunEngine({&s, &g, &demand, &plant, &controller, &controller, nullptr}, {});
  EXPECT_NEAR(r.kpi.bags_total, 10.0 + 1.5 * 30 * 1.41421356, 1e-6);
  EXPECT_NEAR(r.kpi.bags_delivered, r.kpi.bags_total, 1e-6);  // 100 steps is ample for 40-step trips
  EXPECT_NEAR(r.kpi.bags_total, r.kpi.bags_delivered + r.kpi.bags_undelivered, 1e-9);
  // The shortest route takes 40 steps, the window opens at step 40: nothing is early.
  EXPECT_DOUBLE_EQ(r.kpi.bags_early, 0.0);
  EXPECT_GT(r.kpi.bags_on_time, 0.0);
  EXPECT_EQ(r.timeseries.columns[2], "queue[1, 5]");
}

}  // namespace
}  // namespace bagflow::co_sim
