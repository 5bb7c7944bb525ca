// The engine with controllers made for the test: fallbacks when a controller fails, and the vertical view's
// flow plant driven in closed loop.
#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/costs.h"
#include "co_sim/engine.h"
#include "core/error.h"
#include "model/node_plant.h"
#include "model/vertical_model.h"
#include "model/vertical_plant.h"
#include "mpc/node_heuristics.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::co_sim {
namespace {

// SOA that fails at chosen steps by calling `fail`, which throws: by default a runtime failure, as a failing
// solver library would.
class FailingController : public model::Controller {
 public:
  FailingController(
      const model::NodeModel& m, std::vector<int> fail_at,
      std::function<void()> fail = [] { throw core::RuntimeError("solver exploded"); })
      : soa_(m), fail_at_(std::move(fail_at)), fail_(std::move(fail)) {}
  std::string name() const override { return "failing"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast& f) override {
    if (std::find(fail_at_.begin(), fail_at_.end(), obs.step) != fail_at_.end()) fail_();
    return soa_.Plan(obs, f);
  }

 private:
  mpc::NodeSoaController soa_;
  std::vector<int> fail_at_;
  std::function<void()> fail_;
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
  EXPECT_GT(plant.bags_arrived() - plant.bags_delivered(), 1.0);  // bags wait: the network is blocked
  EXPECT_THAT(r.kpi.gridlock_where.value_or(""), ::testing::HasSubstr("; blocked: "));
  EXPECT_EQ(r.status, RunStatus::kGridlock);
  EXPECT_EQ(r.timeseries.rows.size(),
            61u);  // the run stops there: the rows of steps 0 … 59 and its end state
}

// StillPlant with every bag that arrived delivered: carts stand (empties queued in front of a full loading
// station) but nothing waits to be delivered.
class IdlePlant : public StillPlant {
 public:
  using StillPlant::StillPlant;
  double bags_delivered() const override { return bags_arrived(); }
};

TEST(EngineGridlock, AStandstillWithEveryBagDeliveredIsIdleNotGridlock) {
  Ch2 c;
  c.scenario.plant.gridlock_s = 10.0;
  IdlePlant plant(c.model, 40, 2.0);
  mpc::NodeSoaController soa(c.model);
  NodeStageCost cost(c.model);
  const RunResult r = RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &soa, &soa, &cost}, {});
  EXPECT_FALSE(r.kpi.gridlock);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_EQ(r.timeseries.rows.size(),
            static_cast<std::size_t>(std::lround(c.scenario.time.duration_s / c.scenario.time.dt_s)) + 1);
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

// Plans of three steps whose every input is (j + 1) · 0.001 carts/s at step j of the plan, so that the input
// applied tells which plan and which step of it the engine used; at chosen steps it reports an infeasible
// solve and plans nothing. It records the engine's fallbacks as it sees them.
class MarkedPlans : public model::Controller {
 public:
  MarkedPlans(const model::NodeModel& m, std::vector<int> fail_at) : m_(m), fail_at_(std::move(fail_at)) {}
  std::string name() const override { return "marked"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast&) override {
    model::ControlPlan plan;
    plan.first_step = obs.step;
    if (std::find(fail_at_.begin(), fail_at_.end(), obs.step) != fail_at_.end()) {
      plan.info.status = model::PlanStatus::kInfeasible;
      return plan;
    }
    plan.info.status = model::PlanStatus::kOptimal;
    for (int j = 0; j < 3; ++j)
      plan.inputs.push_back(Eigen::VectorXd::Constant(m_.inputs().size(), 0.001 * (j + 1)));
    return plan;
  }
  void OnFallback(const model::Observation& obs, model::FallbackKind kind, model::ControlPlan*) override {
    fallbacks.emplace_back(obs.step, kind);
  }
  std::vector<std::pair<int, model::FallbackKind>> fallbacks;

 private:
  const model::NodeModel& m_;
  std::vector<int> fail_at_;
};

// The baseline for MarkedPlans: one step of 0.0005 carts/s everywhere.
class MarkedBaseline : public model::Controller {
 public:
  explicit MarkedBaseline(const model::NodeModel& m) : m_(m) {}
  std::string name() const override { return "baseline"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast&) override {
    model::ControlPlan plan;
    plan.first_step = obs.step;
    plan.inputs = {Eigen::VectorXd::Constant(m_.inputs().size(), 0.0005)};
    return plan;
  }

 private:
  const model::NodeModel& m_;
};

// The node flow plant, recording the first entry of every input it is given.
class RecordingPlant : public model::NodePlant {
 public:
  using model::NodePlant::NodePlant;
  model::PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand) override {
    applied.push_back(inputs[0]);
    return model::NodePlant::Step(inputs, demand);
  }
  std::vector<double> applied;
};

TEST(EngineFallback, AFailedStatusShiftsThePlanInForceThenUsesTheBaseline) {
  Ch2 c;
  RecordingPlant plant(c.model);
  MarkedPlans controller(c.model, {5, 6, 7, 10});
  MarkedBaseline baseline(c.model);
  const RunResult r =
      RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &controller, &baseline, nullptr}, {});
  ASSERT_GT(plant.applied.size(), 11u);
  EXPECT_DOUBLE_EQ(plant.applied[4], 0.001);   // step 4: its own plan, first step
  EXPECT_DOUBLE_EQ(plant.applied[5], 0.002);   // step 5: step 4's plan shifted by one
  EXPECT_DOUBLE_EQ(plant.applied[6], 0.0005);  // step 6: it would cover step 6 only, not the next: baseline
  EXPECT_DOUBLE_EQ(plant.applied[7], 0.0005);  // step 7: the baseline's one-step plan cannot be shifted
  EXPECT_DOUBLE_EQ(plant.applied[8], 0.001);
  EXPECT_DOUBLE_EQ(plant.applied[10], 0.002);
  EXPECT_EQ(r.kpi.fallbacks, 4);
  for (int k : {5, 6, 7, 10}) {
    EXPECT_TRUE(r.controller_log[k].fallback) << k;
    EXPECT_EQ(r.controller_log[k].status, "fallback: infeasible") << k;
    EXPECT_TRUE(std::isnan(r.controller_log[k].objective)) << k;
  }
  EXPECT_EQ(r.controller_log[4].status, "optimal");
  EXPECT_FALSE(r.controller_log[4].fallback);
  using K = model::FallbackKind;
  EXPECT_EQ(controller.fallbacks,
            (std::vector<std::pair<int, K>>{
                {5, K::kShifted}, {6, K::kBaseline}, {7, K::kBaseline}, {10, K::kShifted}}));
  EXPECT_EQ(r.status, RunStatus::kCompleted);
}

TEST(EngineFallback, AnInternalErrorInTheControllerEndsTheRunKeepingTheRunSoFar) {
  Ch2 c;
  model::NodePlant plant(c.model);
  // An assertion at step 3: a bug, not a fallback.
  FailingController controller(c.model, {3}, [] { BAGFLOW_ASSERT(false, "a broken invariant"); });
  mpc::NodeSoaController soa(c.model);
  RunResult partial;
  EXPECT_THAT(
      [&] {
        RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &controller, &soa, nullptr}, {}, &partial);
      },
      ::testing::ThrowsMessage<core::InternalError>(
          ::testing::AllOf(::testing::HasSubstr("controller 'failing' at step 3"),
                           ::testing::HasSubstr("a broken invariant"))));
  EXPECT_EQ(partial.status, RunStatus::kFailed);
  EXPECT_EQ(partial.kpi.fallbacks, 0);
  EXPECT_EQ(partial.controller_log.size(), 3u);
  EXPECT_EQ(partial.timeseries.rows.size(), 4u);  // steps 0, 1, 2 and the state at step 3
  EXPECT_EQ(partial.timeseries.rows.back()[0], 3.0);
}

// Only core::RuntimeError is a runtime failure to fall back from; any other exception is a bug.
TEST(EngineFallback, AnyOtherExceptionIsAnInternalError) {
  Ch2 c;
  model::NodePlant plant(c.model);
  FailingController controller(c.model, {2}, [] { throw std::out_of_range("vector::at"); });
  mpc::NodeSoaController soa(c.model);
  EXPECT_THAT(
      [&] {
        RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &controller, &soa, nullptr}, {});
      },
      ::testing::ThrowsMessage<core::InternalError>(::testing::HasSubstr("vector::at")));
}

TEST(Engine, AnInterruptEndsTheRunAfterTheStepWithItsOutputs) {
  Ch2 c;
  model::NodePlant plant(c.model);
  mpc::NodeSoaController soa(c.model);
  EngineOptions options;
  int asked = 0;
  options.interrupted = [&] { return ++asked == 10; };
  const RunResult r = RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &soa, &soa, nullptr}, options);
  EXPECT_EQ(r.status, RunStatus::kInterrupted);
  EXPECT_EQ(asked, 10);
  EXPECT_EQ(r.timeseries.rows.size(), 11u);  // steps 0 … 9 and the state at step 10
  EXPECT_FALSE(r.kpi.gridlock);
}

TEST(EngineOptions, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_EQ(EngineOptions{}.Validate(), "");
  EngineOptions o;
  o.horizon_steps = 0;
  EXPECT_EQ(o.Validate(), "horizon_steps 0 must be >= 1");
  o = {};
  o.seed = -1;
  EXPECT_EQ(o.Validate(), "seed -1 must be >= 0");
  o = {};
  o.disturbance.name = "V";
  o.disturbance.per_step = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, std::nan(""))};
  EXPECT_EQ(o.Validate(), "disturbance 'V': step 1 is not finite");
  Ch2 c;
  model::NodePlant plant(c.model);
  mpc::NodeSoaController soa(c.model);
  EXPECT_THAT(
      [&] {
        RunEngine({&c.scenario, &c.graph, &c.demand, &plant, &soa, &soa, nullptr}, o);
      },
      ::testing::ThrowsMessage<core::InputError>(::testing::HasSubstr("engine options: disturbance")));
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
    plan.first_step = obs.step;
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
