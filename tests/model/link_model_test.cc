#include "model/link_model.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "model/link_plant.h"
#include "network/calibration.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "tests/common/tiny_link.h"

namespace bagflow::model {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

using test::kTinyLink;

struct Built {
  explicit Built(network::Scenario s)
      : scenario(std::move(s)),
        graph(network::NetworkGraph::Build(scenario)),
        model(LinkModel::Build(scenario, graph)) {}
  network::Scenario scenario;
  network::NetworkGraph graph;
  LinkModel model;
};

Built Tiny(const std::string& yaml = kTinyLink) {
  return Built(network::LoadScenarioFromString(yaml, "tiny-link.yaml"));
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

int State(const LinkModel& m, const std::string& name) {
  const int i = m.state_names().Find(name);
  EXPECT_GE(i, 0) << name;
  return i;
}
int Input(const LinkModel& m, const std::string& name) {
  const int i = m.input_names().Find(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

class Ch4Model : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { built_ = new Built(network::LoadScenario(ScenarioPath("ch4-robust"))); }
  static void TearDownTestSuite() {
    delete built_;
    built_ = nullptr;
  }
  static const LinkModel& model() { return built_->model; }
  static Built* built_;
};
Built* Ch4Model::built_ = nullptr;

// The thesis (§4.6) reports n = 47, n_u = 106, n_d = 848 for its Fig. 4.61. On the reconstruction of
// docs/design.md, "ch4-robust", counting x_{n,d} and q_{x→y,d} only where the link lies in P_d as (4.25) and
// (4.35) say:
//  - 36 loaded (link, destination) pairs: 11 links reach both US1 and US2 (1, 2, 3, 4, 7, 10, 11, 12, 13,
//    14, 15), 7 only US1 (5, 6, 9, 19, 21, 25, 18), 7 only US2 (8, 16, 17, 20, 22, 24, 23); plus the source
//    links 27, 28 and the CDS: n = 39;
//  - 38 routing flows over the 28 loaded transitions, 2 unloading flows, 2 dispatches: n_u = 42;
//  - every input delayed 8 steps, stacked as in (4.52): n_d = 8 · n_u = 336 (the thesis' 848 = 8 · 106 has
//    the same structure). docs/flow-models-vertical-link.md discusses the difference.
TEST_F(Ch4Model, DimensionsOfTheReconstruction) {
  const LinkModel& m = model();
  EXPECT_EQ(m.num_queue_states(), 39);
  EXPECT_EQ(m.num_inputs(), 42);
  EXPECT_EQ(m.delay_depth(), 8);
  EXPECT_EQ(m.num_delay_states(), 336);
  EXPECT_EQ(m.num_disturbances(), 4);
  EXPECT_EQ(m.num_states(), 39 + 336);
  EXPECT_EQ(m.A().rows(), 375);
  EXPECT_EQ(m.A().cols(), 375);
  EXPECT_EQ(m.B1().rows(), 375);
  EXPECT_EQ(m.B1().cols(), 4);
  EXPECT_EQ(m.B2().rows(), 375);
  EXPECT_EQ(m.B2().cols(), 42);
  EXPECT_EQ(m.C().rows(), 39);
  EXPECT_EQ(m.C().cols(), 375);
  EXPECT_EQ(m.Bu().rows(), 39);
  EXPECT_EQ(m.Atau(8).nonZeros(), 42);  // every inflow arrives after 8 steps
  EXPECT_EQ(m.Atau(1).nonZeros(), 0);
  int bags = 0, empties = 0;
  for (const LinkState& s : m.states()) {
    bags += s.kind == LinkStateKind::kBags;
    empties += s.kind == LinkStateKind::kEmpty;
  }
  EXPECT_EQ(bags, 4);
  EXPECT_EQ(empties, 3);
}

TEST_F(Ch4Model, NamesArePrintable) {
  const LinkModel& m = model();
  EXPECT_EQ(m.state_names().Name(0), "x[1, US1]");
  for (const char* name :
       {"x[15, US1]", "x[15, US2]", "x[18, US1]", "x[23, US2]", "x[26]", "x[27]", "x[11, US2]"}) {
    EXPECT_GE(m.state_names().Find(name), 0) << name;
  }
  EXPECT_EQ(m.state_names().Find("x[18, US2]"), -1);  // 18 ∉ P_US2
  EXPECT_EQ(m.state_names().Find("x[5, US2]"), -1);   // 5 → 6 → 18 only
  for (const char* name :
       {"q[1 → 2, US1]", "q[14 → 9, US1]", "q[15 → 20, US2]", "q_out[18, US1]", "q_in[27]"}) {
    EXPECT_GE(m.input_names().Find(name), 0) << name;
  }
  EXPECT_EQ(m.input_names().Find("q[14 → 9, US2]"), -1);
  EXPECT_GE(m.state_names().Find("q[1 → 2, US1](t-8)"), 0);
  EXPECT_EQ(m.disturbance_names().Name(0), "Q[LS1, US1]");
  const int cds = m.graph().LinkIndex("26");
  EXPECT_EQ(m.cds_link(), cds);
  EXPECT_EQ(m.StateIndex(cds, -1), m.cds_state());
}

TEST_F(Ch4Model, CapacityDataAndOutflowRows) {
  const LinkModel& m = model();
  EXPECT_DOUBLE_EQ(m.x_max()[State(m, "x[2, US1]")], 48.0);
  EXPECT_DOUBLE_EQ(m.x_max()[State(m, "x[15, US2]")], 150.0);  // the EBS station's capacity
  EXPECT_DOUBLE_EQ(m.x_max()[State(m, "x[26]")], 300.0);       // the CDS station's capacity
  EXPECT_DOUBLE_EQ(m.x_max()[State(m, "x[27]")], 48.0);
  // (4.46)–(4.51): one row per link with states, summing its destinations.
  EXPECT_EQ(m.H().rows(), 28);
  const int ebs_row = m.capacity_row_names().Find("cap[15]");
  ASSERT_GE(ebs_row, 0);
  EXPECT_DOUBLE_EQ(m.h()[ebs_row], 150.0);
  EXPECT_DOUBLE_EQ(m.H().coeff(ebs_row, State(m, "x[15, US1]")), 1.0);
  EXPECT_DOUBLE_EQ(m.H().coeff(ebs_row, State(m, "x[15, US2]")), 1.0);
  EXPECT_DOUBLE_EQ(Eigen::VectorXd(m.H() * Eigen::VectorXd::Ones(39)).sum(), 39.0);
  // (4.43)–(4.45): origins 1, 11 and the 21 network links, destination links 18, 23, the CDS.
  EXPECT_EQ(m.G().rows(), 2 + 21 + 2 + 1);
  EXPECT_NEAR(m.u_max()[0], 100.0 / 60.0, 1e-12);
  const int row14 = m.outflow_row_names().Find("out[14]");
  ASSERT_GE(row14, 0);
  EXPECT_DOUBLE_EQ(m.G().coeff(row14, Input(m, "q[14 → 9, US1]")), 1.0);
  EXPECT_DOUBLE_EQ(m.G().coeff(row14, Input(m, "q[14 → 16, US2]")), 1.0);
  EXPECT_DOUBLE_EQ(Eigen::VectorXd(m.G() * Eigen::VectorXd::Ones(42)).sum(), 42.0);  // each input in one row
  const Eigen::VectorXd xa_max = m.AugmentedXMax();
  EXPECT_EQ(xa_max.size(), 375);
  EXPECT_NEAR(xa_max[m.DelayState(0, 8)], 100.0 / 60.0, 1e-12);
  // The fleet starts in the CDS.
  EXPECT_DOUBLE_EQ(m.InitialState()[m.cds_state()], 200.0);
  EXPECT_DOUBLE_EQ(m.InitialState().sum(), 200.0);
  EXPECT_DOUBLE_EQ(m.fleet_carts(), 200.0);
}

// (4.52) is a positive system: A ≥ 0 and B₁ ≥ 0 (B₂ carries the outflows, so it is not).
TEST_F(Ch4Model, AugmentedFormIsPositive) {
  const LinkModel& m = model();
  EXPECT_EQ(MostNegativeEntry(m.A()), 0.0);
  EXPECT_EQ(MostNegativeEntry(m.B1()), 0.0);
  EXPECT_EQ(MostNegativeEntry(m.C()), 0.0);
  EXPECT_DOUBLE_EQ(MostNegativeEntry(m.B2()), -m.dt_s());
}

TEST(MostNegativeEntry, FindsTheSmallestStoredEntry) {
  SparseMatrix m(3, 3);
  EXPECT_EQ(MostNegativeEntry(m), 0.0);
  m.insert(0, 1) = 2.0;
  m.insert(2, 2) = 0.5;
  EXPECT_EQ(MostNegativeEntry(m), 0.0);
  m.insert(1, 0) = -0.25;
  m.insert(2, 0) = -3.0;
  EXPECT_EQ(MostNegativeEntry(m), -3.0);
}

// The compact form with delayed flows as earlier inputs and the augmented form (4.52) agree exactly.
TEST_F(Ch4Model, AugmentedAndCompactFormsGiveIdenticalTrajectories) {
  const LinkModel& m = model();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> flow(0.0, 1.7), rate(0.0, 0.3);
  const int d = m.delay_depth();
  auto random_u = [&] {
    Eigen::VectorXd u(m.num_inputs());
    for (int i = 0; i < u.size(); ++i) u[i] = flow(rng);
    return u;
  };
  // Start with a known past: u(−1 … −d) random, as past values a controller would be given.
  std::vector<Eigen::VectorXd> history;  // history[τ] = u(t − τ) once u(t) is inserted
  for (int j = 0; j < d; ++j) history.push_back(random_u());
  Eigen::VectorXd x = m.InitialState();
  Eigen::VectorXd xi = m.Augment(x, history);
  double worst = 0.0;
  for (int t = 0; t < 400; ++t) {
    history.insert(history.begin(), random_u());  // u(t)
    history.resize(d + 1);
    Eigen::VectorXd omega(m.num_disturbances());
    for (int p = 0; p < omega.size(); ++p) omega[p] = rate(rng);
    x = m.CompactNext(x, history, omega);
    xi = m.AugmentedNext(xi, omega, history[0]);
    worst = std::max(worst, (xi.head(m.num_queue_states()) - x).cwiseAbs().maxCoeff());
    const std::vector<Eigen::VectorXd> stored = m.PastInputs(xi);
    for (int j = 0; j < d; ++j) ASSERT_EQ(stored[j], history[j]) << "t " << t << " lag " << j + 1;
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(x.cwiseAbs().maxCoeff(), 1.0);  // the trajectories went somewhere
}

TEST(LinkModel, TinyNetworkByHand) {
  const Built b = Tiny();
  const LinkModel& m = b.model;
  EXPECT_EQ(m.num_queue_states(), 5);  // x[o, US], x[n, US], x[d, US], x[c], x[s]
  EXPECT_EQ(m.num_inputs(), 4);        // q[o → n, US], q[n → d, US], q_out[d, US], q_in[s]
  EXPECT_EQ(m.delay_depth(), 3);
  const int route = Input(m, "q[o → n, US]"), unload = Input(m, "q_out[d, US]"),
            dispatch = Input(m, "q_in[s]");
  EXPECT_EQ(m.inputs()[route].delay_steps, 3);
  EXPECT_EQ(m.inputs()[unload].delay_steps, 2);
  EXPECT_EQ(m.inputs()[dispatch].delay_steps, 2);
  const int xo = State(m, "x[o, US]"), xn = State(m, "x[n, US]"), xs = State(m, "x[s]"),
            xc = State(m, "x[c]");
  EXPECT_DOUBLE_EQ(m.Bu().coeff(xo, route), -1.0);  // (4.31)
  EXPECT_DOUBLE_EQ(m.Bu().coeff(xs, route), -1.0);  // (4.34): the loaded cart was an empty on s
  EXPECT_DOUBLE_EQ(m.Atau(3).coeff(xn, route), 1.0);
  EXPECT_DOUBLE_EQ(m.Atau(2).coeff(xc, unload), 1.0);    // (4.41)
  EXPECT_DOUBLE_EQ(m.Atau(2).coeff(xs, dispatch), 1.0);  // (4.32)
  EXPECT_DOUBLE_EQ(m.Bu().coeff(xc, dispatch), -1.0);
  EXPECT_DOUBLE_EQ(m.A().coeff(xn, m.DelayState(route, 3)), 1.0);
  EXPECT_DOUBLE_EQ(m.A().coeff(m.DelayState(route, 2), m.DelayState(route, 1)), 1.0);
  EXPECT_DOUBLE_EQ(m.B2().coeff(m.DelayState(route, 1), route), 1.0);
  EXPECT_DOUBLE_EQ(m.B1().coeff(xo, 0), 1.0);
  EXPECT_DOUBLE_EQ(m.InitialState()[xs], 10.0);  // the loading station's empties wait on its source link
  EXPECT_DOUBLE_EQ(m.InitialState()[xo], 10.0);  // initial bags on the origin link
}

TEST(LinkPlant, InflowJoinsTheQueueAfterTheLinkDelay) {
  const Built b = Tiny();
  const LinkModel& m = b.model;
  LinkPlant plant(m);
  const int route = Input(m, "q[o → n, US]");
  const int xo = State(m, "x[o, US]"), xn = State(m, "x[n, US]"), xs = State(m, "x[s]");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.num_inputs());
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(1);
  u[route] = 2.0;
  LinkStepResult r = plant.Advance(none, u);
  EXPECT_DOUBLE_EQ(r.applied[route], 2.0);
  EXPECT_DOUBLE_EQ(plant.Queues()[xo], 8.0);
  EXPECT_DOUBLE_EQ(plant.Queues()[xs], 8.0);
  u.setZero();
  for (int t = 1; t <= 3; ++t) {
    EXPECT_DOUBLE_EQ(plant.Queues()[xn], 0.0) << "t " << t;
    EXPECT_DOUBLE_EQ(plant.LinkOccupancy(m.graph().LinkIndex("n")), 2.0) << "t " << t;  // in transit
    plant.Advance(none, u);
  }
  EXPECT_DOUBLE_EQ(plant.Queues()[xn], 2.0);  // (4.35): q(t − 3) joined x_n
  const Observation obs = plant.Observe();
  EXPECT_EQ(obs.view, network::View::kLink);
  EXPECT_EQ(obs.state.size(), 5);
  ASSERT_EQ(obs.past_inputs.size(), 3u);
  EXPECT_DOUBLE_EQ(obs.past_inputs[2][route], 0.0);  // u(1): the 2.0 of u(0) has left the stack
}

TEST(LinkPlant, FollowsTheModelWhenNothingIsClippedOrBlocked) {
  const Built b = Tiny();
  const LinkModel& m = b.model;
  LinkPlant plant(m);
  const int route = Input(m, "q[o → n, US]"), pass = Input(m, "q[n → d, US]");
  const int unload = Input(m, "q_out[d, US]"), dispatch = Input(m, "q_in[s]");
  Eigen::VectorXd xi = m.Augment(m.InitialState(), {});
  const Eigen::VectorXd omega = Eigen::VectorXd::Constant(1, 0.5);
  double delivered = 0.0;
  for (int t = 0; t < 30; ++t) {
    // A feasible plan: each flow starts once the first carts can have arrived where it draws from.
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.num_inputs());
    u[route] = 0.5;
    u[pass] = t >= 3 ? 0.5 : 0.0;
    u[unload] = t >= 5 ? 0.5 : 0.0;
    u[dispatch] = t >= 7 ? 0.5 : 0.0;
    const LinkStepResult r = plant.Advance(omega, u);
    EXPECT_DOUBLE_EQ(r.clipped_carts, 0.0) << "t " << t;
    EXPECT_DOUBLE_EQ(r.blocked_carts, 0.0) << "t " << t;
    delivered += r.delivered_bags.sum();
    xi = m.AugmentedNext(xi, omega, u);
    ASSERT_LT((plant.state() - xi).cwiseAbs().maxCoeff(), 1e-12) << "t " << t;
  }
  EXPECT_NEAR(delivered, 25 * 0.5, 1e-12);
  EXPECT_NEAR(plant.Queues()[State(m, "x[o, US]")], 10.0, 1e-12);  // 0.5 bags/s in, 0.5 carts/s out
}

TEST(LinkPlant, FullLinkBlocksInflowAndReportsIt) {
  const Built b = Tiny();  // link n holds 5 carts, queued and in transit
  const LinkModel& m = b.model;
  LinkPlant plant(m);
  const int route = Input(m, "q[o → n, US]");
  const int n = m.graph().LinkIndex("n");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.num_inputs());
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(1);
  u[route] = 4.0;
  LinkStepResult r = plant.Advance(none, u);
  EXPECT_DOUBLE_EQ(r.applied[route], 4.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 0.0);
  r = plant.Advance(none, u);
  EXPECT_DOUBLE_EQ(r.applied[route], 1.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 3.0);
  for (int t = 2; t < 10; ++t) {
    r = plant.Advance(none, u);
    EXPECT_DOUBLE_EQ(r.applied[route], 0.0) << "t " << t;
    EXPECT_DOUBLE_EQ(r.blocked_carts, 4.0) << "t " << t;
    EXPECT_DOUBLE_EQ(plant.LinkOccupancy(n), 5.0);
  }
  EXPECT_DOUBLE_EQ(plant.Queues()[State(m, "x[n, US]")], 5.0);
  EXPECT_DOUBLE_EQ(plant.Queues()[State(m, "x[o, US]")], 5.0);  // the bags wait on the origin link
  EXPECT_NEAR(plant.Balance().BagResidual(), 0.0, 1e-12);
  EXPECT_NEAR(plant.Balance().CartResidual(), 0.0, 1e-12);
}

TEST(LinkPlant, RoutesNeedBagsAndEmptyCarts) {
  // All carts in the CDS: nothing on the source link yet, so nothing can leave the origin link (4.34).
  const Built b = Tiny(Replace(kTinyLink, "initial: {LS: 10}", "initial: {CDS: 10}"));
  const LinkModel& m = b.model;
  LinkPlant plant(m);
  const int route = Input(m, "q[o → n, US]"), dispatch = Input(m, "q_in[s]");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.num_inputs());
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(1);
  u[route] = 1.0;
  u[dispatch] = 3.0;
  LinkStepResult r = plant.Advance(none, u);
  EXPECT_DOUBLE_EQ(r.applied[route], 0.0);
  EXPECT_DOUBLE_EQ(r.clipped_carts, 1.0);
  EXPECT_DOUBLE_EQ(r.applied[dispatch], 3.0);
  r = plant.Advance(none, u);
  EXPECT_DOUBLE_EQ(r.applied[route], 0.0);
  r = plant.Advance(none, u);  // the first empties reach s during t = 2 and are used in the same step
  EXPECT_DOUBLE_EQ(r.applied[route], 1.0);
  EXPECT_DOUBLE_EQ(plant.Queues()[State(m, "x[s]")], 2.0);
  // Bags beyond the origin link's room wait before it, still counted.
  const Built small = Tiny(Replace(kTinyLink, "length_m: 2, capacity_carts: 20, successors: [n]",
                                   "length_m: 2, capacity_carts: 4, successors: [n]"));
  LinkPlant p2(small.model);
  EXPECT_DOUBLE_EQ(p2.Queues()[State(small.model, "x[o, US]")], 4.0);
  EXPECT_DOUBLE_EQ(p2.waiting_bags()[0], 6.0);
  r = p2.Advance(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(small.model.num_inputs()));
  EXPECT_DOUBLE_EQ(r.blocked_bags, 7.0);
  EXPECT_NEAR(p2.Balance().BagResidual(), 0.0, 1e-12);
}

// Carts and bags are conserved exactly, capacities hold and queues stay non-negative over a long random run.
TEST_F(Ch4Model, PlantConservesCartsAndBagsOverLongRandomRuns) {
  const LinkModel& m = model();
  LinkPlant plant(m);
  std::mt19937 rng(2022);
  std::uniform_real_distribution<double> flow(0.0, 2.0), rate(0.0, 2.0);
  double blocked = 0.0, clipped = 0.0, delivered = 0.0, waiting = 0.0;
  for (int t = 0; t < 2000; ++t) {
    Eigen::VectorXd u(m.num_inputs()), omega(m.num_disturbances());
    for (int i = 0; i < u.size(); ++i) u[i] = flow(rng);
    for (int p = 0; p < omega.size(); ++p) omega[p] = rate(rng);
    const LinkStepResult r = plant.Advance(omega, u);
    blocked += r.blocked_carts;
    clipped += r.clipped_carts;
    delivered += r.delivered_bags.sum();
    waiting = std::max(waiting, r.blocked_bags);
    const LinkBalance bal = plant.Balance();
    ASSERT_NEAR(bal.CartResidual(), 0.0, 1e-9) << "t " << t;
    ASSERT_NEAR(bal.BagResidual(), 0.0, 1e-9 * std::max(1.0, bal.arrived_bags)) << "t " << t;
    ASSERT_GE(plant.Queues().minCoeff(), -1e-9) << "t " << t;
    for (int l = 0; l < static_cast<int>(m.graph().links().size()); ++l) {
      ASSERT_LE(plant.LinkOccupancy(l), m.LinkCapacityCarts(l) + 1e-9)
          << m.graph().links()[l].id << " t " << t;
    }
  }
  EXPECT_GT(blocked, 0.0);
  EXPECT_GT(clipped, 0.0);
  EXPECT_GT(delivered, 100.0);
  EXPECT_GT(waiting, 0.0);  // demand beyond what the origin links can take waited before them
}

TEST(LinkPlantOptions, DefaultsValidate) { EXPECT_EQ(LinkPlantOptions{}.Validate(), ""); }

TEST(LinkModel, RefusesOtherViewsAndMissingCds) {
  const network::Scenario s = network::LoadScenario(ScenarioPath("ch3-single-od"));
  const network::NetworkGraph g = network::NetworkGraph::Build(s);
  try {
    LinkModel::Build(s, g);
    FAIL() << "vertical view accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs view 'link', not 'vertical'"), std::string::npos) << e.what();
  }
  // Empties straight from the destination link to the source link: no CDS.
  std::string yaml = Replace(kTinyLink, "successors: [c]}", "successors: [s]}");
  yaml = Replace(yaml, "  - {id: c, from: D, to: E, length_m: 2, capacity_carts: 20, successors: [s]}\n", "");
  yaml = Replace(yaml, "  - {id: CDS, kind: depot, link: c, capacity_carts: 50}\n", "");
  yaml = Replace(yaml, "{id: s, from: E,", "{id: s, from: D,");
  yaml = Replace(yaml, ", {id: E}", "");
  // Validation refuses it first, so that no run reaches the model with it (docs/scenario-format.md).
  try {
    network::LoadScenarioFromString(yaml, "no-cds.yaml");
    FAIL() << "missing CDS accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "no-cds.yaml: link view: no CDS link (a station of kind 'depot' with a link)");
  }
}

// A calibration bounds each link's outflow by its track's saturation flow and its station's out-rate, adds
// an in-rate row per station, and replaces the tracks' capacities (docs/calibration.md); the plant keeps
// within the rows. Hand-computed on the tiny link network (u_max 4 carts/s).
TEST(LinkModel, TakesACalibrationsLimitsAndThePlantKeepsThem) {
  network::Scenario s = network::LoadScenarioFromString(kTinyLink, "tiny-link.yaml");
  auto c = std::make_shared<network::Calibration>();
  c->layout_sha256 = network::LayoutSha256(s);
  c->stations = {{"LS", 0.7, 0.6}, {"US", 0.9, 0.5}, {"CDS", 1.1, 0.8}};
  c->tracks = {{"n", 1.5, 4, 1.6}, {"d", 3.0, 25, 1.6}, {"c", 3.0, 30, 1.6}, {"s", 3.0, 21, 1.6}};
  EXPECT_TRUE(network::MergesOf(s).empty());  // B: the origin link o is a conveyor, not a SUMO edge
  network::ValidateCalibration(*c, s);
  const Built plain = Tiny();
  s.calibration = c;
  const Built b(s);
  const LinkModel& m = b.model;
  auto row = [&](const std::string& name) {
    const int r = m.outflow_row_names().Find(name);
    EXPECT_GE(r, 0) << name;
    return r < 0 ? -1.0 : m.u_max()[r];
  };
  EXPECT_DOUBLE_EQ(row("out[o]"), 0.6);  // LS's out-rate (o is no SUMO track)
  EXPECT_DOUBLE_EQ(row("out[n]"), 1.5);  // n's saturation flow
  EXPECT_DOUBLE_EQ(row("out[d]"), 0.5);  // min(d's 3.0, US's out-rate 0.5)
  EXPECT_DOUBLE_EQ(row("out[c]"), 0.8);  // min(c's 3.0, the CDS's 0.8)
  EXPECT_DOUBLE_EQ(row("in[LS]"), 0.7);
  EXPECT_DOUBLE_EQ(row("in[US]"), 0.9);
  EXPECT_DOUBLE_EQ(row("in[CDS]"), 1.1);
  EXPECT_EQ(m.G().rows(), plain.model.G().rows() + 3);
  for (int r = 0; r < plain.model.u_max().size(); ++r) EXPECT_DOUBLE_EQ(plain.model.u_max()[r], 4.0);
  const int n = b.graph.LinkIndex("n"), d = b.graph.LinkIndex("d"), cds = b.graph.LinkIndex("c");
  EXPECT_DOUBLE_EQ(m.LinkCapacityCarts(n), 4.0);
  EXPECT_DOUBLE_EQ(m.LinkCapacityCarts(d), 25.0);
  EXPECT_DOUBLE_EQ(m.LinkCapacityCarts(cds), 50.0);  // the depot holds its carts in storage
  EXPECT_DOUBLE_EQ(m.x_max()[State(m, "x[n, US]")], 4.0);

  // 3 carts/s commanded from o (10 bags and 10 empties wait): the plant lets LS's 0.6 through.
  LinkPlant plant(m);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.num_inputs());
  u[Input(m, "q[o → n, US]")] = 3.0;
  const LinkStepResult r = plant.Advance(Eigen::VectorXd::Zero(1), u);
  EXPECT_DOUBLE_EQ(r.applied[Input(m, "q[o → n, US]")], 0.6);
  EXPECT_DOUBLE_EQ(r.clipped_carts, 2.4);
  LinkPlant thesis(plain.model);
  EXPECT_DOUBLE_EQ(thesis.Advance(Eigen::VectorXd::Zero(1), u).applied[Input(plain.model, "q[o → n, US]")],
                   3.0);
}

}  // namespace
}  // namespace bagflow::model
