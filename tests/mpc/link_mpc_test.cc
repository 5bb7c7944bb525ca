// The link-view MPC's LP (thesis (4.10); docs/tube-mpc.md): hand-checkable small cases on a five-link
// network, the prediction against the model's own step, the terminal box hard and soft, options, and the
// recursive feasibility of the hard terminal box on ch4-robust's demand-free tail.
#include "mpc/link_mpc.h"

#include <gtest/gtest.h>

#include "co_sim/engine.h"
#include "model/demand.h"
#include "model/link_plant.h"
#include "mpc/link_heuristics.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_link.h"

namespace bagflow::mpc {
namespace {

// The shared tiny network (tests/common/tiny_link.h) cut to 40 s.
const std::string kTinyLink = test::Replace(test::kTinyLink, "duration_s: 100", "duration_s: 40");

struct Built {
  explicit Built(network::Scenario s)
      : scenario(std::move(s)),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::LinkModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)),
        cost(model) {}
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::LinkModel model;
  model::DemandIndex demand;
  model::LinkCost cost;
};

int Input(const model::LinkModel& m, const std::string& name) { return m.input_names().Find(name); }
int State(const model::LinkModel& m, const std::string& name) { return m.state_names().Find(name); }

// Solves the LP once from the model's x(0), no history, zero forecast.
LinkMpcSolution SolveOnce(const Built& b, LinkMpcProblem& problem, std::string* status = nullptr) {
  const Eigen::VectorXd x0 = b.model.InitialState();
  const std::vector<Eigen::VectorXd> h(b.model.delay_depth(), Eigen::VectorXd::Zero(b.model.num_inputs()));
  problem.SetStep(0, x0, x0, h, h, model::Forecast{});
  const solvers::SolveResult r = problem.Solve({});
  if (status) *status = std::string(solvers::ToString(r.model_status));
  return r.optimal() ? problem.Extract(r) : LinkMpcSolution{};
}

TEST(LinkMpcProblem, OneStepShipsAtTheOutflowBound) {
  const Built b(network::LoadScenarioFromString(kTinyLink, "tiny-link.yaml"));
  const model::LinkModel& m = b.model;
  LinkMpcProblem problem(m, b.cost, 1, NominalLinkConstraints(m));
  const LinkMpcSolution s = SolveOnce(b, problem);
  ASSERT_EQ(s.inputs.size(), 1u);
  // Shipping a bag costs 12·0.02 = 0.24 and saves its queue weight (> 1) at t = 1, the carts in transit are
  // free: ship at u_max = 4 (the room on n, 5 carts, is not the limit in one step).
  const int route = Input(m, "q[o → n, US]");
  EXPECT_NEAR(s.inputs[0][route], 4.0, 1e-7);
  const int xo = State(m, "x[o, US]"), xs = State(m, "x[s]");
  EXPECT_NEAR(s.states[1][xo], 6.0, 1e-7);
  EXPECT_NEAR(s.states[1][xs], 6.0, 1e-7);  // (4.34): each loaded cart was an empty on s
  const double w = b.cost.StateWeights(1)[xo];
  EXPECT_NEAR(w, 1.0 + (1.0 + m.graph().NominalStepsFromLink(m.states()[xo].link, 0)) / 30.0, 1e-12);
  EXPECT_NEAR(s.objective, 6.0 * w + 4.0 * 12.0 * 0.02, 1e-7);
}

TEST(LinkMpcProblem, RoomOnTheNextLinkLimitsTheInflowOverItsTravelTime) {
  const Built b(network::LoadScenarioFromString(kTinyLink, "tiny-link.yaml"));
  const model::LinkModel& m = b.model;
  LinkMpcProblem problem(m, b.cost, 8, NominalLinkConstraints(m));
  const LinkMpcSolution s = SolveOnce(b, problem);
  ASSERT_EQ(s.inputs.size(), 8u);
  const int route = Input(m, "q[o → n, US]");
  // The plant's room rule: carts queued on n + in transit into it + this step's inflow ≤ 5. The first carts
  // reach n's queue at x(4), so u(0) + … + u(3) ≤ 5, and shipping is worth it: exactly 5.
  double first_four = 0.0;
  for (int j = 0; j < 4; ++j) first_four += s.inputs[j][route];
  EXPECT_NEAR(first_four, 5.0, 1e-6);
  // Every step of the plan keeps the room rule with the queue on n.
  const int xn = State(m, "x[n, US]");
  for (int j = 0; j < 8; ++j) {
    double occupancy = s.states[j][xn];
    for (int lag = 0; lag <= 3; ++lag) occupancy += j - lag >= 0 ? s.inputs[j - lag][route] : 0.0;
    EXPECT_LE(occupancy, 5.0 + 1e-7) << "step " << j;
  }
}

TEST(LinkMpcProblem, PredictionFollowsTheModelsOwnStep) {
  const Built b(network::LoadScenarioFromString(kTinyLink, "tiny-link.yaml"));
  const model::LinkModel& m = b.model;
  LinkMpcProblem problem(m, b.cost, 10, NominalLinkConstraints(m));
  const LinkMpcSolution s = SolveOnce(b, problem);
  ASSERT_EQ(s.states.size(), 11u);
  std::vector<Eigen::VectorXd> history(m.delay_depth() + 1, Eigen::VectorXd::Zero(m.num_inputs()));
  Eigen::VectorXd x = m.InitialState();
  const Eigen::VectorXd omega = Eigen::VectorXd::Zero(m.num_disturbances());
  for (int j = 0; j < 10; ++j) {
    history.insert(history.begin(), s.inputs[j]);  // history[τ] = u(j − τ)
    history.pop_back();
    x = m.CompactNext(x, history, omega);
    EXPECT_LT((x - s.states[j + 1]).cwiseAbs().maxCoeff(), 1e-7) << "step " << j + 1;
    EXPECT_LE((m.G() * s.inputs[j] - m.u_max()).maxCoeff(), 1e-9);
  }
}

TEST(LinkMpcProblem, HardTerminalBoxIsInfeasibleWhereTheSoftOnePaysItsSlack) {
  const Built b(network::LoadScenarioFromString(kTinyLink, "tiny-link.yaml"));
  const model::LinkModel& m = b.model;
  LinkMpcConstraints c = NominalLinkConstraints(m);
  const int xo = State(m, "x[o, US]");
  c.terminal_inverse_box[xo] = 1.0;  // x_o(N) ≤ s_f, s_f ≤ 1 when hard
  c.terminal_cost = 100.0;
  c.terminal_slack_cost = 1000.0;
  LinkMpcProblem problem(m, b.cost, 1, c);
  problem.SetTerminalHard(true);
  std::string status;
  SolveOnce(b, problem, &status);
  EXPECT_EQ(status, "infeasible");  // 10 bags, at most 4 leave in one step: x_o(1) ≥ 6 > 1
  problem.SetTerminalHard(false);
  problem.ResetBasis();
  const LinkMpcSolution s = SolveOnce(b, problem, &status);
  ASSERT_EQ(status, "optimal");
  EXPECT_NEAR(s.terminal_level, 6.0, 1e-7);
  const double w = b.cost.StateWeights(1)[xo];
  EXPECT_NEAR(s.objective, 6.0 * w + 0.96 + 100.0 * 6.0 + 1000.0 * 5.0, 1e-6);
}

TEST(LinkMpcOptions, DefaultsValidateAndBadOnesAreRejected) {
  LinkMpcOptions o;
  EXPECT_EQ(o.Validate(), "");
  EXPECT_EQ(o.horizon_steps, 25);
  o.horizon_steps = 0;
  EXPECT_EQ(o.Validate(), "horizon_steps 0 must be >= 1");
  o = {};
  o.terminal.lambda = 1.0;
  EXPECT_EQ(o.Validate(), "lambda 1 must be in [0, 1)");
  o = {};
  o.terminal_slack_cost = -1.0;
  EXPECT_NE(o.Validate().find("terminal_slack_cost -1"), std::string::npos);
}

// ch4-robust on the flow plant.
struct Ch4 {
  Ch4() : b(network::LoadScenario(test::ScenarioPath("ch4-robust"))) {}
  int Steps() const { return static_cast<int>(b.scenario.time.duration_s / b.scenario.time.dt_s + 0.5); }
  model::Forecast Forecast(int k, int horizon) const {
    return model::NominalForecast(b.scenario, b.demand, k, horizon);
  }
  Built b;
};

TEST(LinkMpc, TerminalIngredientsExistOnCh4) {
  const Ch4 c;
  const LinkMpc mpc(c.b.model, LinkMpcOptions{});
  const LinkTerminalDesign& t = mpc.terminal();
  ASSERT_TRUE(t.feasible) << t.status;
  EXPECT_GT(t.cost_weight, 0.0);
  // p_f ≥ 10·1 is not possible on (4.52), a box ≥ s·1 is (docs/design.md, "Positive systems and tube MPC").
  EXPECT_GT(t.box_scale, 1.0);
  EXPECT_LT(t.box_scale, 10.0);
  for (int s = 0; s < c.b.model.num_queue_states(); ++s) EXPECT_LE(t.box[s], c.b.model.x_max()[s] + 1e-9);
  std::printf(
      "terminal: r = %.6g, box scale s = %.6g, queue boxes [%.4g, %.4g] carts; LP %d rows x %d cols\n",
      t.cost_weight, t.box_scale, t.min_queue_box_carts, t.max_queue_box_carts, mpc.problem().num_rows(),
      mpc.problem().num_cols());
}

// Recursive feasibility (§4.4.3, Prop 4.5/4.6): over the demand-free tail (ω̄ = 0, and no disturbance either,
// docs/design.md, "Disturbances I–VII" draws it only while nominal demand is on) the MPC with the hard box,
// once feasible, stays feasible. The run gets there with the soft box.
TEST(LinkMpc, HardTerminalBoxIsRecursivelyFeasibleOnTheDemandFreeTail) {
  const Ch4 c;
  const model::LinkModel& m = c.b.model;
  LinkMpc soft(m, LinkMpcOptions{});
  LinkMpcOptions hard_options;
  hard_options.terminal_box = TerminalBox::kHard;
  LinkMpc hard(m, hard_options);
  LinkSoaController soa(m);
  co_sim::PlanSupervisor supervisor(hard, soa);  // the engine's fallback
  model::LinkPlant plant(m);
  const int tail = 720;  // the last nominal demand ends at 720 s (docs/design.md, "ch4-robust")
  int first_feasible = -1, failures_after = 0, hard_steps = 0;
  for (int k = 0; k < c.Steps(); ++k) {
    const model::Forecast f = c.Forecast(k, 25);
    const model::Observation obs = plant.Observe();
    model::ControlPlan plan;
    if (k < tail) {
      plan = soft.Plan(obs, f);
    } else {
      plan = supervisor.Step(obs, f).plan;
      ++hard_steps;
      if (!plan.info.fallback && first_feasible < 0) first_feasible = k;
      if (plan.info.fallback && first_feasible >= 0) ++failures_after;
    }
    plant.Advance(f.demand[0], plan.inputs[0]);
  }
  RecordProperty("first_feasible_step", first_feasible);
  ASSERT_GE(first_feasible, tail) << "the hard box never became feasible on the tail";
  EXPECT_EQ(failures_after, 0) << "feasible at " << first_feasible << ", infeasible later";
  EXPECT_GT(hard_steps, 400);
}

}  // namespace
}  // namespace bagflow::mpc
