// TB-MPC and TB-MPC with optimised tube base on ch4-robust (thesis §4.4.2, (4.16), (4.21)):
// bounds kept under seeded random disturbances in W over whole runs, the tube around the nominal trajectory
// without disturbance, and the optimised base within x − p ≤ v ≤ x.
#include "mpc/tube_mpc.h"

#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "co_sim/engine.h"
#include "model/demand.h"
#include "model/link_plant.h"
#include "mpc/link_heuristics.h"
#include "mpc/link_positive_system.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::mpc {
namespace {

struct Ch4 {
  Ch4()
      : scenario(network::LoadScenario(test::ScenarioPath("ch4-robust"))),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::LinkModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)),
        omega_max(BuildLinkPositiveSystem(model, true).omega_max_per_min / kSecondsPerMinute) {}
  int Steps() const { return static_cast<int>(scenario.time.duration_s / scenario.time.dt_s + 0.5); }
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::LinkModel model;
  model::DemandIndex demand;
  Eigen::VectorXd omega_max;  ///< ω_M, bags/s
};

// What a closed-loop run on the flow plant saw.
struct Loop {
  int steps = 0, fallbacks = 0;
  double max_state_excess = -1e9;    ///< max over steps and queues of x − x_max (carts)
  double max_outflow_excess = -1e9;  ///< max over steps and rows of G u − u_max (carts/s), commanded
  double min_input = 1e9;
  double max_tube_violation = 0.0;  ///< max of −e and e − p over the tube's entries
  double max_base_violation = 0.0;  ///< (4.21): max of (ξ − p) − v and v − ξ
  double delivered = 0.0;
};

// Runs `mpc` for the whole scenario; `seed` 0: no disturbance, else ω uniform in [0, ω_M] per pair and
// step while the pair's nominal demand is on (the set W of §4.6.1).
Loop RunClosedLoop(const Ch4& c, LinkTubeMpc& mpc, unsigned seed) {
  const model::LinkModel& m = c.model;
  model::LinkPlant plant(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LinkSoaController soa(m);
  co_sim::PlanSupervisor supervisor(mpc, soa);  // the engine's fallback
  Loop loop;
  for (int k = 0; k < c.Steps(); ++k) {
    const model::Forecast f = model::NominalForecast(c.scenario, c.demand, k, 25);
    const model::Observation obs = plant.Observe();
    const model::ControlPlan plan = supervisor.Step(obs, f).plan;
    const Eigen::VectorXd& u = plan.inputs[0];
    ++loop.steps;
    loop.fallbacks += plan.info.fallback ? 1 : 0;
    loop.max_state_excess = std::max(loop.max_state_excess, (obs.state - m.x_max()).maxCoeff());
    loop.max_outflow_excess = std::max(loop.max_outflow_excess, (m.G() * u - m.u_max()).maxCoeff());
    loop.min_input = std::min(loop.min_input, u.minCoeff());
    const LinkTubeStep& st = mpc.last_step();
    if (st.left_tube && std::getenv("BAGFLOW_TUBE_DEBUG"))
      std::printf("step %d: %s off by %.3g\n", k, m.state_names().Name(st.worst_entry).c_str(),
                  st.worst_violation);
    if (!plan.info.fallback && st.step == k) {
      const Eigen::VectorXd xi = m.Augment(obs.state, obs.past_inputs);
      for (int a = 0; a < m.num_states(); ++a) {
        if (!mpc.tube().in_tube[a]) continue;
        loop.max_tube_violation =
            std::max({loop.max_tube_violation, -st.error[a], st.error[a] - mpc.tube().p[a]});
        loop.max_base_violation =
            std::max({loop.max_base_violation, (xi[a] - mpc.tube().p[a]) - st.base[a], st.base[a] - xi[a]});
      }
    }
    Eigen::VectorXd omega = f.demand[0];
    if (seed != 0) {
      for (int p = 0; p < omega.size(); ++p) {
        if (f.demand[0][p] > 0.0) omega[p] += c.omega_max[p] * unit(rng);
      }
    }
    loop.delivered += plant.Advance(omega, u).delivered_bags.sum();
  }
  return loop;
}

LinkTubeMpcOptions Options(bool optimise_base) {
  LinkTubeMpcOptions o;
  o.optimise_base = optimise_base;
  return o;
}

TEST(LinkTubeMpc, TubeDesignOnCh4) {
  const Ch4 c;
  const LinkTubeMpc mpc(c.model, Options(false));
  const LinkTubeDesign& t = mpc.tube();
  ASSERT_TRUE(t.feasible);
  EXPECT_NEAR(t.gamma, 1.0 / 64.0, 1e-4);   // docs/positive-lps.md: the box sits at M = I on 64 m links
  EXPECT_GE(t.k.coeffs().minCoeff(), 0.0);  // Y₂ = 0: K ≥ 0
  // U = 10 carts/min bounds each input's feedback effort on the box: K p ≤ 1/6 carts/s.
  EXPECT_LE(t.kp.maxCoeff(), 10.0 / 60.0 + 1e-9);
  // The tightened bounds: x_max − p on the tube's queues, G ū ≤ u_max − G K p row by row.
  const LinkMpcConstraints& k = mpc.constraints();
  for (int s = 0; s < c.model.num_queue_states(); ++s) {
    const double expected = t.in_tube[s] ? c.model.x_max()[s] - t.p[s] : c.model.x_max()[s];
    EXPECT_NEAR(k.x_upper[s], expected, 1e-12) << c.model.state_names().Name(s);
  }
  EXPECT_LT((k.outflow_upper - (c.model.u_max() - c.model.G() * t.kp)).cwiseAbs().maxCoeff(), 1e-12);
  const int n = c.model.num_queue_states();
  std::printf(
      "tube: gamma = %.6g, K %d nonzeros, p on queues [%.4g, %.4g] carts, on delays up to %.4g carts/s, "
      "K p up to %.4g carts/s, tightest G row %.4g of %.4g carts/s, reserve %.4g carts\n",
      t.gamma, static_cast<int>(t.k.nonZeros()), t.p.head(n).maxCoeff() > 0 ? 1.0 : 0.0,
      t.p.head(n).maxCoeff(), t.p.tail(t.p.size() - n).maxCoeff(), t.kp.maxCoeff(),
      k.outflow_upper.minCoeff(), c.model.u_max().minCoeff(), k.reserve.maxCoeff());
}

// The engine's shifted plan is TB-MPC's nominal ū from this step on: OnFallback puts the feedback (4.16) back
// on its first input, around the shifted nominal state; after SOA the nominal system restarts from the
// observation.
TEST(LinkTubeMpc, AShiftedFallbackGetsTheFeedbackAroundTheShiftedNominal) {
  const Ch4 c;
  const model::LinkModel& m = c.model;
  LinkTubeMpc mpc(m, Options(false));
  LinkSoaController soa(m);
  model::LinkPlant plant(m);
  auto forecast = [&](int k) { return model::NominalForecast(c.scenario, c.demand, k, 25); };
  int k = 0;
  for (; k < 40; ++k) plant.Advance(forecast(k).demand[0], soa.Plan(plant.Observe(), forecast(k)).inputs[0]);
  const model::ControlPlan planned = mpc.Plan(plant.Observe(), forecast(k));
  ASSERT_TRUE(model::Succeeded(planned.info.status)) << model::StatusText(planned.info);
  // More bags than the nominal system expects arrive at the origins.
  plant.Advance(forecast(k).demand[0] + c.omega_max, planned.inputs[0]);
  ++k;
  const model::Observation obs = plant.Observe();
  model::ControlPlan held;
  held.first_step = k;
  held.inputs.assign(planned.inputs.begin() + 1, planned.inputs.end());
  mpc.OnFallback(obs, model::FallbackKind::kShifted, &held);
  const LinkTubeStep& st = mpc.last_step();
  EXPECT_EQ(st.step, k);
  EXPECT_EQ(st.nominal_input, planned.inputs[1]);
  EXPECT_EQ(held.inputs[0], st.applied);
  const Eigen::VectorXd xi = m.Augment(obs.state.cwiseMax(0.0), internal::HistoryOf(m, obs));
  EXPECT_LT((st.error - (xi - st.base)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(st.error.maxCoeff(), 1e-6);  // the extra bags are an error the feedback acts on
  ASSERT_FALSE(st.clamped);
  EXPECT_LT(((st.applied - st.nominal_input) - mpc.tube().k * st.error).cwiseAbs().maxCoeff(), 1e-9);
  // After the baseline the nominal system starts again at the state observed: no error at the next solve.
  model::ControlPlan baseline = soa.Plan(obs, forecast(k));
  mpc.OnFallback(obs, model::FallbackKind::kBaseline, &baseline);
  plant.Advance(forecast(k).demand[0], baseline.inputs[0]);
  ++k;
  const model::ControlPlan next = mpc.Plan(plant.Observe(), forecast(k));
  ASSERT_TRUE(model::Succeeded(next.info.status)) << model::StatusText(next.info);
  EXPECT_EQ(mpc.last_step().step, k);
  EXPECT_LT(mpc.last_step().error.cwiseAbs().maxCoeff(), 1e-9);
}

// Without disturbance the plant is the nominal model, so the state stays in the tube around the nominal
// trajectory (here: on it, up to the LP's tolerance), whatever the empties do.
TEST(LinkTubeMpc, WithoutDisturbanceTheTrajectoryStaysInItsTube) {
  const Ch4 c;
  LinkTubeMpc mpc(c.model, Options(false));
  const Loop loop = RunClosedLoop(c, mpc, 0);
  RecordProperty("fallbacks", loop.fallbacks);
  EXPECT_LE(loop.max_tube_violation, 1e-6);
  EXPECT_EQ(mpc.tube_exits(), 0);
  EXPECT_EQ(mpc.clamps(), 0);
  EXPECT_NEAR(loop.delivered, 354.0, 1e-3);
}

// Seeded random disturbances in W over whole runs: every state within x_max, every commanded input within
// [0, u_max] (per link, (4.43)–(4.45)); the fallbacks are counted and reported.
TEST(LinkTubeMpc, KeepsStatesAndInputsWithinBoundsUnderRandomDisturbances) {
  const Ch4 c;
  for (const unsigned seed : {11u, 12u}) {
    LinkTubeMpc mpc(c.model, Options(false));
    const Loop loop = RunClosedLoop(c, mpc, seed);
    RecordProperty("fallbacks_seed_" + std::to_string(seed), loop.fallbacks);
    RecordProperty("tube_exits_seed_" + std::to_string(seed), mpc.tube_exits());
    std::printf("seed %u: %d fallbacks, %d tube exits, %d clamps, max tube violation %.3g\n", seed,
                loop.fallbacks, mpc.tube_exits(), mpc.clamps(), loop.max_tube_violation);
    // On the flow plant the model is exact, so the tube is robustly invariant (Thm 4.2) and never left;
    // the empties' reserve keeps the feedback's extra loading from being clipped.
    EXPECT_EQ(mpc.tube_exits(), 0) << "seed " << seed;
    EXPECT_EQ(mpc.clamps(), 0) << "seed " << seed;
    EXPECT_LE(loop.max_state_excess, 1e-9) << "seed " << seed;
    EXPECT_LE(loop.max_outflow_excess, 1e-9) << "seed " << seed;
    EXPECT_GE(loop.min_input, 0.0) << "seed " << seed;
  }
}

TEST(LinkTubeMpc, OptimisedBaseStaysWithinTheTubeOfTheState) {
  const Ch4 c;
  LinkTubeMpc mpc(c.model, Options(true));
  EXPECT_EQ(mpc.name(), "tb-mpc-opt");
  const Loop loop = RunClosedLoop(c, mpc, 13);
  RecordProperty("fallbacks", loop.fallbacks);
  EXPECT_LE(loop.max_base_violation, 1e-7);  // x − p ≤ v ≤ x (4.21a)
  EXPECT_LE(loop.max_state_excess, 1e-9);
  EXPECT_LE(loop.max_outflow_excess, 1e-9);
  EXPECT_GE(loop.min_input, 0.0);
}

TEST(LinkTubeMpcOptions, DefaultsValidateAndBadOnesAreRejected) {
  LinkTubeMpcOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.tube.control_budget_per_min = 0.0;
  EXPECT_EQ(o.Validate(), "control_budget_per_min 0 must be finite and > 0");
  o = {};
  o.tube_tolerance = -1.0;
  EXPECT_EQ(o.Validate(), "tube_tolerance -1 must be >= 0");
  o = {};
  o.reserve_cost = -2.0;
  EXPECT_EQ(o.Validate(), "reserve_cost -2 must be finite and >= 0");
  o = {};
  o.error_cost_steps = 0;
  EXPECT_EQ(o.Validate(), "error_cost_steps 0 must be >= 1");
}

}  // namespace
}  // namespace bagflow::mpc
