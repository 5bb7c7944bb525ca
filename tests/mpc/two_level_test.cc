// The two-level controller `two-level` (thesis §3.5–3.6; docs/l2-two-level.md) on ch3-single-od: the queue
// deviation model, the synthesis it runs (γ and the certificate), the nominal run reproducing vlp's exactly,
// and under `perturbed` the origin queue kept closer to the nominal trajectory than vlp alone, with the
// achieved γ within the promised one.
#include "mpc/two_level.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/engine.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "model/vertical_plant.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::mpc {
namespace {

struct Ch3 {
  network::Scenario scenario = network::LoadScenario(test::ScenarioPath("ch3-single-od"));
  network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  model::VerticalModel model = model::VerticalModel::Build(scenario, graph);
};

TwoLevelOptions Ch3Options(const network::Scenario& s) {
  TwoLevelOptions t;
  t.mpc = VerticalLpMpcOptions::FromSpec(s.controller);
  t.synthesis.c_gamma = t.mpc.weights.c_gamma;
  return t;
}

TEST(TwoLevel, DeviationModelActsOnShortestRoutes) {
  const Ch3 f;
  const VerticalCost cost(f.model, f.scenario.controller.vertical);
  const QueueDeviationModel d = BuildQueueDeviationModel(f.model, cost);
  const int nx = f.model.num_queues();
  ASSERT_EQ(nx, 4);
  ASSERT_EQ(static_cast<int>(d.primary_input.size()), nx);
  const double dt = f.model.dt_s();
  for (int q = 0; q < nx; ++q) {
    const model::VerticalInput& in = f.model.inputs()[d.primary_input[q]];
    EXPECT_EQ(in.from_queue, q);
    EXPECT_EQ(cost.DetourSteps()[d.primary_input[q]], 0.0);  // the shortest route from the node
    EXPECT_DOUBLE_EQ(d.system.b2(q, q), -dt);
    EXPECT_DOUBLE_EQ(d.system.b2.col(q).sum(), in.to_queue >= 0 ? 0.0 : -dt);  // carts conserved
  }
  EXPECT_DOUBLE_EQ(d.system.b1(f.model.DemandQueue(0), 0), dt);
  EXPECT_DOUBLE_EQ(d.system.b1.sum(), dt);
}

// The decentralised synthesis on the two-queue path 1 → 2 → 5: each queue at best passes its deviation on a
// step later (dead-beat, K = 1/Δt on the path), so the promised γ is Δt·√2 = 2 (both queues carry the energy
// Δt²‖d̃‖²); (3.16) holds with P = Q⁻¹.
TEST(TwoLevel, Ch3SynthesisPromisesTwoWithADeadBeatGain) {
  const Ch3 f;
  const TwoLevelController c(f.model, Ch3Options(f.scenario));
  const L2SynthesisResult& r = c.synthesis();
  ASSERT_TRUE(r.feasible()) << r.sdp.raw_message;
  EXPECT_NEAR(r.gamma, f.model.dt_s() * std::sqrt(2.0), 1e-4);
  EXPECT_LE(r.bounded_real_max_eigenvalue, 0.0);
  EXPECT_LT(r.spectral_radius, 1.0);
  const int origin = f.model.DemandQueue(0);
  EXPECT_NEAR(r.k(origin, origin), 1.0 / f.model.dt_s(), 1e-4);
  EXPECT_NEAR((r.k - Eigen::MatrixXd(r.k.diagonal().asDiagonal())).norm(), 0.0, 1e-12);
}

TEST(TwoLevel, HardFormIsRejected) {
  const Ch3 f;
  TwoLevelOptions t = Ch3Options(f.scenario);
  t.synthesis.form = L2ConstraintForm::kHard;
  EXPECT_THROW(TwoLevelController(f.model, t), core::InputError);
}

struct Runs {
  co_sim::RunResult nominal, vlp, two_level, two_level_nominal;
};

co_sim::RunResult RunCh3(const network::Scenario& s, const std::string& controller, const std::string& d) {
  co_sim::RunRequest r;
  r.plant = "flow";
  r.controller = controller;
  r.disturbance = d;
  r.plots = false;
  r.out_dir = test::FreshTempDir() + "/" + controller + "-" + d;
  return co_sim::RunScenario(s, r, nullptr);
}

const Runs& Ch3Runs() {
  static const Runs runs = [] {
    const Ch3 f;
    return Runs{RunCh3(f.scenario, "vlp", "nominal"), RunCh3(f.scenario, "vlp", "perturbed"),
                RunCh3(f.scenario, "two-level", "perturbed"), RunCh3(f.scenario, "two-level", "nominal")};
  }();
  return runs;
}

// Per step: the deviation of the "queue[...]" columns from the nominal run (origin column first).
std::vector<std::vector<double>> Deviations(const co_sim::RunResult& run, const co_sim::RunResult& nominal) {
  std::vector<int> cols;
  for (int c = 0; c < static_cast<int>(run.timeseries.columns.size()); ++c)
    if (run.timeseries.columns[c].rfind("queue[", 0) == 0) cols.push_back(c);
  std::vector<std::vector<double>> out;
  for (std::size_t k = 0; k < run.timeseries.rows.size(); ++k) {
    std::vector<double> e;
    for (int c : cols) e.push_back(run.timeseries.rows[k][c] - nominal.timeseries.rows[k][c]);
    out.push_back(e);
  }
  return out;
}

TEST(TwoLevel, WithoutPerturbationItIsTheNominalTrajectory) {
  const Runs& r = Ch3Runs();
  for (const auto& e : Deviations(r.two_level_nominal, r.nominal))
    for (double v : e) EXPECT_NEAR(v, 0.0, 1e-9);
  EXPECT_NEAR(r.two_level_nominal.kpi.bags_on_time, r.nominal.kpi.bags_on_time, 1e-9);
}

// Fig. 3.7 / Table 3.1: the origin queue (column "queue[1, 5]") stays closer to the nominal trajectory with
// the feedback, in L2 and not worse in L∞ (both controllers meet the floor Δt·d̃(k − 1) at most steps: the
// perturbation is only seen once it is in the queue); γ achieved on all queues within the promised 2.
TEST(TwoLevel, KeepsTheOriginCloserToTheNominalTrajectoryThanVlpAlone) {
  const Runs& r = Ch3Runs();
  ASSERT_EQ(r.vlp.timeseries.columns[2], "queue[1, 5]");
  auto norms = [&](const co_sim::RunResult& run) {
    double l2 = 0.0, linf = 0.0, all = 0.0;
    for (const auto& e : Deviations(run, r.nominal)) {
      l2 += e[0] * e[0];
      linf = std::max(linf, std::abs(e[0]));
      for (double v : e) all += v * v;
    }
    return std::tuple{std::sqrt(l2), linf, std::sqrt(all)};
  };
  const auto [vlp_l2, vlp_linf, vlp_all] = norms(r.vlp);
  const auto [two_l2, two_linf, two_all] = norms(r.two_level);
  EXPECT_GT(vlp_l2, 0.5);  // the perturbation is felt at all
  EXPECT_LT(two_l2, vlp_l2 - 1e-3);
  EXPECT_LE(two_linf, vlp_linf + 1e-6);
  const double d_norm = std::sqrt(4.02);  // docs/design.md, "ch3-single-od": Σ d̃² = 4.02
  EXPECT_LE(two_all / d_norm, 2.0);
  // Every bag still arrives; the feedback does not cost on-time share beyond round-off.
  EXPECT_NEAR(r.two_level.kpi.on_time_share, r.vlp.kpi.on_time_share, 1e-3);
}

// Thesis §3.5: with the MPC updated every m = 4 steps only (its plan followed in between), vlp alone lets the
// perturbation pile up for up to four steps while two-level's feedback still acts every step. Closed loops on
// the flow model (the engine calls every controller at one period).
std::vector<Eigen::VectorXd> SlowLoop(const Ch3& f, model::Controller& c, int every, bool perturbed) {
  model::VerticalPlant plant(f.model);
  plant.Reset();
  const model::DisturbanceSequence d =
      model::MakeDisturbance(f.scenario, f.model.demand(), perturbed ? "perturbed" : "nominal", 100);
  std::vector<Eigen::VectorXd> out{plant.Queues()};
  VerticalHoldController hold(f.model);
  co_sim::PlanSupervisor supervisor(c, hold);  // the engine's fallback
  for (int k = 0; k < 100; ++k) {
    if (k % every == 0)
      supervisor.Step(plant.Observe(), model::NominalForecast(f.scenario, f.model.demand(), k, 12));
    const model::ControlPlan& plan = supervisor.in_force();
    plant.Advance(model::NominalDemandAtStep(f.scenario, f.model.demand(), k) + d.At(k, 1),
                  plan.inputs.at(k - plan.first_step));
    out.push_back(plant.Queues());
  }
  return out;
}

TEST(TwoLevel, WithAnMpcEveryFourStepsTheFeedbackHalvesTheDeviation) {
  const Ch3 f;
  const TwoLevelOptions t = [&] {
    TwoLevelOptions o = Ch3Options(f.scenario);
    o.mpc_every_steps = 4;
    return o;
  }();
  VerticalLpMpc nominal_mpc(f.model, t.mpc), vlp_mpc(f.model, t.mpc);
  TwoLevelController two(f.model, t), two_nominal(f.model, t);
  const auto nominal = SlowLoop(f, nominal_mpc, 4, false);
  const auto vlp = SlowLoop(f, vlp_mpc, 4, true);
  const auto tl = SlowLoop(f, two, 1, true);
  const auto tln = SlowLoop(f, two_nominal, 1, false);
  const int o = f.model.DemandQueue(0);
  double vlp_l2 = 0.0, two_l2 = 0.0, nominal_gap = 0.0;
  for (std::size_t k = 0; k < nominal.size(); ++k) {
    vlp_l2 += std::pow(vlp[k][o] - nominal[k][o], 2);
    two_l2 += std::pow(tl[k][o] - nominal[k][o], 2);
    nominal_gap = std::max(nominal_gap, (tln[k] - nominal[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(nominal_gap, 1e-9);  // two-level with an MPC every m steps is that MPC without perturbation
  EXPECT_LT(std::sqrt(two_l2), 0.5 * std::sqrt(vlp_l2));
}

}  // namespace
}  // namespace bagflow::mpc
