// LP-MPC and ILP-MPC on the node model: a hand-derived toy, ILP(1) = LP, the prediction against the
// model's equations and the plant, the infeasible start's fallback, options.
#include "mpc/node_lp_mpc.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "co_sim/costs.h"
#include "co_sim/engine.h"
#include "co_sim/run.h"
#include "model/demand.h"
#include "model/node_limits.h"
#include "model/node_plant.h"
#include "mpc/node_heuristics.h"
#include "mpc/node_lp_problem.h"
#include "network/calibration.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_triangle.h"

namespace bagflow::mpc {
namespace {

// Two junctions A ⇄ B, 10 m tracks at 10 m/s, Δt = 1 s (1 step each); L at A, U at B (unload 3 s: U.in
// takes 3 steps); U's window [0, 100) s; u_max = 1 cart/s. Table 2.1's weights but s₀ = 0.5.
const char* kToy = R"(
view: node
time: {dt_s: 1, duration_s: 20}
carts: {fleet: 2, initial: {L: 2}, length_m: 1.5, gap_m: 0.5, max_speed_mps: 10}
junctions: [{id: A}, {id: B}]
tracks:
  - {id: AB, from: A, to: B, length_m: 10}
  - {id: BA, from: B, to: A, length_m: 10}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 10, load_time_s: 1, store_empty_time_s: 1}
  - {id: U, kind: unloading, junction: B, capacity_carts: 10,
     unload_time_s: 3, release_time_s: 1, window_s: [0, 100]}
demand:
  initial_bags: [{from: L, to: U, bags: 0}]
controller:
  u_max_carts_per_s: 1
  weights: {alpha1: 1, alpha2: 1, s0: 0.5, s1: 1, n1: 1, n2: 2, r0: 0.5, m1: 1, m2: 2, t1: 1}
)";

struct Fixture {
  explicit Fixture(const std::string& yaml)
      : scenario(network::LoadScenarioFromString(yaml, "test.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::NodeModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)) {}
  static Fixture Ch2() { return Fixture(test::ReadFile(test::ScenarioPath("ch2-integrated"))); }
  int Input(const std::string& name) const { return model.input_names().Find(name); }
  int State(const std::string& name) const { return model.state_names().Find(name); }
  model::Forecast Forecast(int k, int n) const { return model::NominalForecast(scenario, demand, k, n); }
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::NodeModel model;
  model::DemandIndex demand;
};

NodeLpMpcOptions Options(int horizon, int iterations) {
  NodeLpMpcOptions o;
  o.horizon_steps = horizon;
  o.ilp_iterations = iterations;
  return o;
}

// The toy, N_p = 3, at k = 0: everything empty except two loaded carts for U reaching the end of AB at k = 0.
// Derivation. Weights (normalisers 1, Δt = 1 so a flow of 1 cart/s for a step is one cart):
//  - the queue x[AB, U] at node B costs C^q(k, B, U) (2.18a) with k¹_{B,U} = 0 − k^nom_{B,U} = 0 − 3 = −3
//    (the only way on is U.in, 3 steps): C^q(1) = 0.5 + 1·(1 + 3) = 4.5, C^q(2) = 5.5;
//  - q[AB → U.in, U] costs C^f(k, B, U) = s₁ = 1 (2.18b, before k²) plus the unloading inflow weight at its
//    arrival k + 3, inside the window, s₀ = 0.5 (2.18e): 1.5;
//  - q[AB → BA, U] (a loop back towards U) costs s₁ = 1, and a cart then reaches BA's end a step later, where
//    it must be routed on again (q[BA → AB, U], 1) or queue at A (C^q(k, A, U) ≥ 0.5 + 1·(k + 4) > 1);
//    carts still travelling at the end of the horizon cost nothing (J₁ has no transit term);
//  - nothing else is there to move; every other input costs ≥ 0, and flows into U.in arrive after the
//    horizon (3 steps), so U's stack gets nothing to release.
// u_max = 1 and the track's discharge limit let one cart leave AB's end per step. Candidates:
//   U.in at j = 0, U.in at j = 1:                        1.5 + 4.5 + 1.5       = 7.5
//   U.in at j = 0, loop at j = 1, on again at j = 2:      1.5 + 4.5 + 1 + 1     = 8
//   loop at j = 0, U.in at j = 1, BA → AB at j = 1, …:    1 + 4.5 + 1.5 + 1 + 1 = 9 or more
//   hold one more step (x(2) > 0):                        ≥ 7.5 + 5.5 − 1.5 > 7.5
// So the optimum is q[AB → U.in, U] = 1 cart/s at j = 0 and j = 1, nothing else, objective 7.5.
TEST(NodeLpMpc, OneTrackToyMatchesTheHandDerivedPlan) {
  Fixture f(kToy);
  NodeLpMpc lp(f.model, Options(3, 1));
  model::Observation obs = model::NodePlant(f.model).Observe();
  obs.state.setZero();
  const int pair = f.model.PairIndex(f.graph.LinkIndex("AB"), f.graph.DestinationIndex("U"));
  ASSERT_GE(pair, 0);
  obs.in_transit[0][pair] = 2.0;
  const model::ControlPlan plan = lp.Plan(obs, f.Forecast(0, 3));
  ASSERT_FALSE(plan.info.fallback) << model::StatusText(plan.info);
  EXPECT_EQ(model::StatusText(plan.info), "optimal");
  EXPECT_NEAR(plan.info.objective, 7.5, 1e-7);
  ASSERT_EQ(plan.inputs.size(), 3u);
  const int route = f.Input("q[AB → U.in, U]");
  ASSERT_GE(route, 0);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < plan.inputs[j].size(); ++i) {
      EXPECT_NEAR(plan.inputs[j][i], i == route && j < 2 ? 1.0 : 0.0, 1e-7)
          << f.model.input_names().Name(i) << " j " << j;
    }
  }
  const auto& x = lp.last_prediction().solution.states;
  EXPECT_NEAR(x[1][f.State("x[AB, U]")], 1.0, 1e-7);
  EXPECT_NEAR(x[2][f.State("x[AB, U]")], 0.0, 1e-7);
}

// The model's equations, recomputed independently from the prediction at its frozen delays: arrivals at the
// end of each pair = known in transit + Δt·u entered j' earlier with j' + k_l(j') = j; then (2.3), (2.4),
// (2.8), (2.12), (2.16), and no queue at the out-links' ends.
void ExpectPredictionSatisfiesModel(const Fixture& f, const model::Observation& obs,
                                    const model::Forecast& forecast, const NodeLpPrediction& pred) {
  const model::NodeModel& m = f.model;
  const double dt = m.dt_s();
  const auto& x = pred.solution.states;
  const auto& u = pred.solution.inputs;
  const int n = static_cast<int>(u.size());
  const int num_pairs = static_cast<int>(m.link_dests().size());
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd arrivals = Eigen::VectorXd::Zero(num_pairs);
    if (j < static_cast<int>(obs.in_transit.size())) arrivals = obs.in_transit[j];
    for (int jp = 0; jp < j; ++jp) {
      for (int i = 0; i < u[jp].size(); ++i) {
        const model::NodeInput& in = m.inputs()[i];
        if (jp + pred.delays[jp][in.to_link] == j) arrivals[in.to_pair] += dt * u[jp][i];
      }
    }
    Eigen::VectorXd next = x[j];
    for (int p = 0; p < num_pairs; ++p) {
      const model::LinkDest& ld = m.link_dests()[p];
      if (ld.queue_state >= 0) next[ld.queue_state] += arrivals[p];
      if (m.ReceivingState(p) >= 0) next[m.ReceivingState(p)] += arrivals[p];
      if (ld.queue_state < 0 && m.ReceivingState(p) < 0) {  // a station out-link: Σ leaving = arrivals
        double leaving = pred.solution.returned[j][p];
        for (int i : m.InputsLeaving(p)) leaving += dt * u[j][i];
        EXPECT_NEAR(leaving, arrivals[p], 1e-6) << m.pair_names().Name(p) << " j " << j;
      }
    }
    for (int i = 0; i < u[j].size(); ++i) {
      const model::NodeInput& in = m.inputs()[i];
      if (in.from_state >= 0) next[in.from_state] -= dt * u[j][i];
      if (in.kind == model::NodeInputKind::kDispatch &&
          f.scenario.stations[in.station].kind == network::StationKind::kLoading) {
        const int pair = m.demand().Find(in.station, f.graph.destinations()[in.destination].station);
        next[m.BagQueueState(pair)] -= dt * u[j][i];
      }
    }
    for (int s = 0; s < next.size(); ++s) {
      if (m.states()[s].kind == model::NodeStateKind::kBagQueue)
        next[s] += dt * forecast.demand[j][m.states()[s].demand_pair];
    }
    for (int p = 0; p < num_pairs; ++p) {  // returned carts go back to their stack (and bag queue)
      const double back = pred.solution.returned[j][p];
      if (back == 0.0) continue;
      for (int i : m.InputsEntering(p)) {
        const model::NodeInput& in = m.inputs()[i];
        if (in.kind != model::NodeInputKind::kDispatch) continue;
        next[in.from_state] += back;
        if (f.scenario.stations[in.station].kind != network::StationKind::kLoading) continue;
        next[m.BagQueueState(m.demand().Find(in.station, f.graph.destinations()[in.destination].station))] +=
            back;
      }
    }
    for (int s = 0; s < next.size(); ++s) {
      EXPECT_NEAR(x[j + 1][s], next[s], 1e-6) << m.state_names().Name(s) << " j " << j;
      EXPECT_GE(x[j + 1][s], -1e-7) << m.state_names().Name(s);
    }
  }
}

// Runs `steps` plant steps under SOA and returns the plant.
model::NodePlant PlantAfterSoa(const Fixture& f, int steps) {
  model::NodePlant plant(f.model);
  NodeSoaController soa(f.model);
  for (int k = 0; k < steps; ++k) {
    const model::ControlPlan p = soa.Plan(plant.Observe(), f.Forecast(k, 1));
    plant.Step(p.inputs[0], f.Forecast(k, 1).demand[0]);
  }
  return plant;
}

TEST(NodeLpMpc, PredictionSatisfiesTheModelAtTheFrozenDelays) {
  const Fixture f = Fixture::Ch2();
  for (int start : {0, 40, 70}) {
    for (int iterations : {1, 3}) {
      const model::NodePlant plant = PlantAfterSoa(f, start);
      NodeLpMpc mpc(f.model, Options(8, iterations));
      const model::Observation obs = plant.Observe();
      const model::Forecast forecast = f.Forecast(start, 8);
      const model::ControlPlan plan = mpc.Plan(obs, forecast);
      ASSERT_FALSE(plan.info.fallback) << model::StatusText(plan.info);
      SCOPED_TRACE(testing::Message() << "k = " << start << ", iterations " << iterations);
      ExpectPredictionSatisfiesModel(f, obs, forecast, mpc.last_prediction());
      if (iterations == 1) {  // A-LP: every step of the horizon uses the travel times at x(k)
        const FrozenDelays at_k = mpc.problem().DelaysAt(obs.state);
        EXPECT_EQ(mpc.last_prediction().delays, at_k);
      }
    }
  }
}

// When the frozen delays are the ones the plant will see (an ILP fixed point) and nothing is clipped or sent
// back, the plant stepped with the plan reproduces the prediction.
TEST(NodeLpMpc, PlantReplaysTheIlpPredictionAtAFixedPoint) {
  const Fixture f = Fixture::Ch2();
  int checked = 0;
  for (int start : {0, 20, 40, 60, 80}) {
    model::NodePlant plant = PlantAfterSoa(f, start);
    NodeLpMpc mpc(f.model, Options(8, 20));
    const model::ControlPlan plan = mpc.Plan(plant.Observe(), f.Forecast(start, 8));
    const NodeLpPrediction& pred = mpc.last_prediction();
    ASSERT_FALSE(plan.info.fallback);
    if (mpc.problem().DelaysAlong(pred.solution.states) != pred.delays) continue;  // not converged
    double returned = 0.0;  // the plant blocks proportionally, the LP picks which cart returns: skip those
    for (const Eigen::VectorXd& r : pred.solution.returned) returned += r.sum();
    if (returned > 1e-9) continue;
    ++checked;
    for (int j = 0; j < 8; ++j) {
      const model::PlantStep r = plant.Step(plan.inputs[j], f.Forecast(start + j, 1).demand[0]);
      EXPECT_LT(r.blocked_carts, 1e-6) << "k = " << start << " j " << j;
      for (int s = 0; s < plant.state().size(); ++s) {
        EXPECT_NEAR(plant.state()[s], pred.solution.states[j + 1][s], 1e-6)
            << f.model.state_names().Name(s) << " k = " << start << " j " << j;
      }
    }
  }
  EXPECT_GT(checked, 0) << "no ILP fixed point reached at any start step";
}

TEST(NodeLpMpc, IlpWithOneIterationIsExactlyLpMpc) {
  const Fixture f = Fixture::Ch2();
  const network::Scenario& s = f.scenario;
  co_sim::RunRequest lp, ilp;
  lp.plant = ilp.plant = "flow";
  lp.plots = ilp.plots = false;
  lp.controller = "lp";
  ilp.controller = "ilp";
  ilp.ilp_iterations = 1;
  lp.out_dir = test::FreshTempDir() + "/lp";
  ilp.out_dir = test::FreshTempDir() + "/ilp";
  const co_sim::RunResult a = co_sim::RunScenario(s, lp, nullptr);
  const co_sim::RunResult b = co_sim::RunScenario(s, ilp, nullptr);
  ASSERT_EQ(a.controller_log.size(), b.controller_log.size());
  for (std::size_t k = 0; k < a.controller_log.size(); ++k) {
    EXPECT_EQ(a.controller_log[k].objective, b.controller_log[k].objective) << "step " << k;
    EXPECT_EQ(b.controller_log[k].iterations, 1);
  }
  ASSERT_EQ(a.timeseries.rows.size(), b.timeseries.rows.size());
  for (std::size_t k = 0; k < a.timeseries.rows.size(); ++k) {
    for (std::size_t c = 0; c < a.timeseries.rows[k].size(); ++c) {
      const double x = a.timeseries.rows[k][c], y = b.timeseries.rows[k][c];
      if (!(std::isnan(x) && std::isnan(y))) {
        EXPECT_EQ(x, y) << "step " << k << " column " << c;
      }
    }
  }
  EXPECT_EQ(a.kpi.closed_loop_cost, b.kpi.closed_loop_cost);
  EXPECT_EQ(a.options.ilp_iterations, 1);
  EXPECT_EQ(a.options.horizon, 8);
}

// A controller that reports a stack above its capacity: the LP's station-capacity rows cannot hold.
class OverfullStack : public model::Controller {
 public:
  OverfullStack(const Fixture& f, int stack) : lp_(f.model, Options(4, 2)), stack_(stack) {
    capacity_ = f.model.states()[stack].capacity;
  }
  std::string name() const override { return "overfull"; }
  network::View view() const override { return network::View::kNode; }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast& forecast) override {
    model::Observation bad = obs;
    bad.state[stack_] = capacity_ + 5.0;
    return lp_.Plan(bad, forecast);
  }

 private:
  NodeLpMpc lp_;
  int stack_;
  double capacity_ = 0.0;
};

TEST(NodeLpMpc, InfeasibleStartFallsBackAndIsCounted) {
  const Fixture f = Fixture::Ch2();
  const int stack = f.State("stack[L1]");
  ASSERT_GE(stack, 0);
  // By hand: the observation itself has the stack over capacity. The controller reports it and plans
  // nothing; the engine's fallback is SOA's plan, as there is no plan in force.
  NodeLpMpc mpc(f.model, Options(4, 3));
  model::Observation obs = model::NodePlant(f.model).Observe();
  obs.state[stack] = f.model.states()[stack].capacity + 5.0;
  const model::ControlPlan failed = mpc.Plan(obs, f.Forecast(0, 4));
  EXPECT_EQ(failed.info.status, model::PlanStatus::kInfeasible);
  EXPECT_EQ(model::StatusText(failed.info), "infeasible");
  EXPECT_FALSE(failed.info.fallback);
  EXPECT_TRUE(failed.inputs.empty());
  EXPECT_TRUE(std::isnan(failed.info.objective));
  NodeSoaController baseline(f.model);
  co_sim::PlanSupervisor supervisor(mpc, baseline);
  const co_sim::ControlStep& step = supervisor.Step(obs, f.Forecast(0, 4));
  const model::ControlPlan& plan = step.plan;
  EXPECT_TRUE(plan.info.fallback);
  EXPECT_EQ(step.failure, "infeasible");
  ASSERT_FALSE(plan.inputs.empty());  // SOA's plan: there is no previous plan
  EXPECT_EQ(plan.inputs[0].size(), static_cast<int>(f.model.inputs().size()));
  // In closed loop: every control step falls back, and the engine counts each.
  model::NodePlant plant(f.model);
  OverfullStack overfull(f, stack);
  NodeSoaController soa(f.model);
  co_sim::NodeStageCost cost(f.model);
  co_sim::EngineOptions options;
  options.horizon_steps = 4;
  const co_sim::RunResult r =
      co_sim::RunEngine({&f.scenario, &f.graph, &f.demand, &plant, &overfull, &soa, &cost}, options);
  EXPECT_EQ(r.kpi.fallbacks, static_cast<int>(r.controller_log.size()));
  EXPECT_GT(r.kpi.fallbacks, 0);
  for (const auto& rec : r.controller_log) EXPECT_TRUE(rec.fallback);
}

TEST(NodeLpMpc, AFailedSolveAfterASuccessUsesThePreviousPlanShifted) {
  const Fixture f = Fixture::Ch2();
  NodeLpMpc mpc(f.model, Options(8, 1));
  NodeSoaController baseline(f.model);
  co_sim::PlanSupervisor supervisor(mpc, baseline);
  model::NodePlant plant(f.model);
  const model::ControlPlan first = supervisor.Step(plant.Observe(), f.Forecast(0, 8)).plan;
  ASSERT_FALSE(first.info.fallback);
  plant.Step(first.inputs[0], f.Forecast(0, 1).demand[0]);
  model::Observation obs = plant.Observe();
  obs.state[f.State("stack[L2]")] = 1000.0;
  const model::ControlPlan second = supervisor.Step(obs, f.Forecast(1, 8)).plan;
  EXPECT_TRUE(second.info.fallback);
  ASSERT_EQ(second.inputs.size(), first.inputs.size() - 1);
  EXPECT_EQ(second.inputs[0], first.inputs[1]);
}

TEST(NodeLpMpcOptions, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_EQ(NodeLpMpcOptions{}.Validate(), "");
  EXPECT_EQ(NodeLpMpcOptions{}.horizon_steps, 8);
  EXPECT_EQ(NodeLpMpcOptions{}.ilp_iterations, 3);
  EXPECT_FALSE(NodeLpMpcOptions{}.warm_start_from_previous_plan);
  NodeLpMpcOptions o;
  o.horizon_steps = 0;
  EXPECT_EQ(o.Validate(), "horizon_steps 0 must be >= 1");
  o = {};
  o.ilp_iterations = 0;
  EXPECT_EQ(o.Validate(), "ilp_iterations 0 must be >= 1");
  o = {};
  o.time_limit_s = 0.0;
  EXPECT_EQ(o.Validate(), "time_limit_s 0 must be > 0");
  o = {};
  o.lp_iteration_limit = 0;
  EXPECT_EQ(o.Validate(), "lp_iteration_limit 0 must be >= 1");
  const Fixture f(kToy);
  o = {};
  o.horizon_steps = -2;
  EXPECT_THROW(NodeLpMpc(f.model, o), core::InputError);
}

TEST(NodeLpMpcOptions, FromTheScenarioAndNames) {
  network::ControllerSpec spec;
  spec.horizon_steps = 6;
  spec.ilp_iterations = 4;
  spec.time_limit_s = 2.0;
  const NodeLpMpcOptions o = NodeLpMpcOptions::FromSpec(spec);
  EXPECT_EQ(o.horizon_steps, 6);
  EXPECT_EQ(o.ilp_iterations, 4);
  EXPECT_EQ(o.time_limit_s, 2.0);
  spec.name = "lp";
  EXPECT_EQ(NodeLpMpcOptions::FromSpec(spec).ilp_iterations, 1);
  const Fixture f(kToy);
  EXPECT_EQ(NodeLpMpc(f.model, Options(2, 1)).name(), "lp");
  EXPECT_EQ(NodeLpMpc(f.model, Options(2, 3)).name(), "ilp");
}

TEST(NodeLpMpc, WarmAndColdSolvesAgree) {
  const Fixture f = Fixture::Ch2();
  NodeLpMpcOptions cold = Options(8, 3);
  cold.lp_warm_start = false;
  NodeLpMpc a(f.model, Options(8, 3)), b(f.model, cold);
  model::NodePlant plant(f.model);
  for (int k = 0; k < 30; ++k) {
    const model::ControlPlan pa = a.Plan(plant.Observe(), f.Forecast(k, 8));
    const model::ControlPlan pb = b.Plan(plant.Observe(), f.Forecast(k, 8));
    ASSERT_FALSE(pa.info.fallback || pb.info.fallback);
    EXPECT_NEAR(pa.info.objective, pb.info.objective, 1e-6 * (1.0 + std::abs(pa.info.objective))) << k;
    plant.Step(pa.inputs[0], f.Forecast(k, 1).demand[0]);
  }
}

// A warm dual simplex that runs out of its pivot budget is finished by a cold solve with presolve
// (docs/lp-mpc.md, "Solving"): with a budget of 1 pivot nearly every solve takes that path, and the optima
// are the unbudgeted ones.
TEST(NodeLpMpc, ASolveOverItsPivotBudgetEndsColdWithTheSameOptimum) {
  const Fixture f = Fixture::Ch2();
  NodeLpMpcOptions tight = Options(8, 3);
  tight.dual_pivot_budget = 1;
  NodeLpMpc a(f.model, Options(8, 3)), b(f.model, tight);
  model::NodePlant plant(f.model);
  for (int k = 0; k < 30; ++k) {
    const model::ControlPlan pa = a.Plan(plant.Observe(), f.Forecast(k, 8));
    const model::ControlPlan pb = b.Plan(plant.Observe(), f.Forecast(k, 8));
    ASSERT_FALSE(pa.info.fallback || pb.info.fallback) << k;  // a budget hit is not a failure
    EXPECT_EQ(model::StatusText(pb.info), "optimal") << k;
    EXPECT_NEAR(pa.info.objective, pb.info.objective, 1e-6 * (1.0 + std::abs(pa.info.objective))) << k;
    plant.Step(pa.inputs[0], f.Forecast(k, 1).demand[0]);
  }
  NodeLpMpcOptions bad;
  bad.dual_pivot_budget = 0;
  EXPECT_EQ(bad.Validate(), "dual_pivot_budget 0 must be >= 1");
}

// A calibrated merge yield (docs/calibration.md, "Merges") is one LP row per step: on the triangle, C's
// minor BC yields to U.out with alone 2 carts/s and 2 s per major cart: q_BC + 4 q_U.out ≤ 2.
TEST(NodeLpProblem, AMergeYieldIsOneRowPerStepWithTheMajorWeighted) {
  network::Scenario s = network::LoadScenarioFromString(test::kTriangle, "t.yaml");
  auto c = std::make_shared<network::Calibration>();
  c->stations = {{"L", 1.0, 0.5}, {"U", 0.8, 0.9}};
  c->merges = {{"C", 3.0, {{"BC", 3.0}, {"U.out", 0.0}}, network::MergeYield{"BC", "U.out", 2.0, 2.0}}};
  s.calibration = c;
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::NodeModel model = model::NodeModel::Build(s, graph);
  const model::NodeCost cost(model);
  const int horizon = 3;
  const NodeLpProblem lp(model, cost, horizon, 1000.0);
  const model::NodeYieldRow y = model::NodeLimitsOf(model).yields.at(0);
  const Eigen::SparseMatrix<double, Eigen::RowMajor> a = lp.lp().constraints;
  int rows = 0;
  for (int row = 0; row < a.rows(); ++row) {
    if (lp.lp().row_upper[row] != 2.0) continue;
    std::map<int, double> entries;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(a, row); it; ++it)
      entries[static_cast<int>(it.col())] = it.value();
    for (int j = 0; j < horizon; ++j) {
      std::map<int, double> expected;
      for (int i : y.minor) expected[lp.InputCol(i, j)] = 1.0;
      for (int i : y.major) expected[lp.InputCol(i, j)] = 4.0;
      rows += entries == expected;
    }
  }
  EXPECT_EQ(rows, horizon);
}

}  // namespace
}  // namespace bagflow::mpc
