#include "model/vertical_model.h"
#include "model/vertical_plant.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::model {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

// O → A → D at Δt = 0.5 s and 1 m/s: track OA (1.5 m) is 3 steps, AD (1 m) 2 steps; 5 bags wait at O.
constexpr const char* kTinyVertical = R"(
name: tiny-vertical
view: vertical
time: {dt_s: 0.5, duration_s: 50}
carts: {max_speed_mps: 1}
junctions: [{id: O}, {id: A}, {id: D}]
tracks:
  - {id: OA, from: O, to: A, length_m: 1.5, capacity_carts: 2}
  - {id: AD, from: A, to: D, length_m: 1.0, capacity_carts: 10}
stations:
  - {id: O, kind: loading, junction: O}
  - {id: D, kind: unloading, junction: D, window_s: [0, 50]}
demand:
  initial_bags: [{from: O, to: D, bags: 5}]
)";

// A scenario with its graph and model, kept together so that the model's pointers stay valid.
struct Built {
  explicit Built(network::Scenario s)
      : scenario(std::move(s)),
        graph(network::NetworkGraph::Build(scenario)),
        model(VerticalModel::Build(scenario, graph)) {}
  network::Scenario scenario;
  network::NetworkGraph graph;
  VerticalModel model;
};

Built Tiny() { return Built(network::LoadScenarioFromString(kTinyVertical, "tiny-vertical.yaml")); }

int State(const VerticalModel& m, const std::string& name) {
  const int i = m.state_names().Find(name);
  EXPECT_GE(i, 0) << name;
  return i;
}
int Input(const VerticalModel& m, const std::string& name) {
  const int i = m.input_names().Find(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

TEST(VerticalModel, Ch3DimensionsAndNames) {
  const Built b(network::LoadScenario(ScenarioPath("ch3-single-od")));
  const VerticalModel& m = b.model;
  // Queues at nodes 1–4 for destination 5 (none at the destination, A4); six tracks of 20 steps.
  EXPECT_EQ(m.num_queues(), 4);
  EXPECT_EQ(m.num_inputs(), 6);
  EXPECT_EQ(m.num_delay_states(), 6 * 20);
  EXPECT_EQ(m.num_states(), 124);
  EXPECT_EQ(m.max_delay_steps(), 20);
  EXPECT_EQ(m.A().rows(), 124);
  EXPECT_EQ(m.A().cols(), 124);
  EXPECT_EQ(m.B1().rows(), 124);
  EXPECT_EQ(m.B1().cols(), 1);
  EXPECT_EQ(m.B2().rows(), 124);
  EXPECT_EQ(m.B2().cols(), 6);
  EXPECT_EQ(m.arrivals().rows(), 1);
  EXPECT_EQ(m.state_names().Name(0), "x[1, 5]");
  EXPECT_GE(m.state_names().Find("x[4, 5]"), 0);
  EXPECT_EQ(m.state_names().Find("x[5, 5]"), -1);
  EXPECT_GE(m.input_names().Find("q[2 → 5, 5]"), 0);
  EXPECT_GE(m.state_names().Find("q[1 → 2, 5](k-20)"), 0);
  EXPECT_EQ(m.demand_names().Name(0), "Q[1, 5]");
  // 10 bags wait at the origin at t = 0 (Table 3.1).
  EXPECT_DOUBLE_EQ(m.InitialState()[State(m, "x[1, 5]")], 10.0);
  EXPECT_DOUBLE_EQ(m.InitialState().sum(), 10.0);
  // The model is a positive system in x and d.
  for (int k = 0; k < m.A().outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(m.A(), k); it; ++it) EXPECT_GE(it.value(), 0.0);
  }
}

TEST(VerticalModel, MatrixEntriesByHand) {
  const Built b = Tiny();
  const VerticalModel& m = b.model;
  const double dt = 0.5;
  const int xo = State(m, "x[O, D]"), xa = State(m, "x[A, D]");
  const int oa = Input(m, "q[O → A, D]"), ad = Input(m, "q[A → D, D]");
  EXPECT_EQ(m.inputs()[oa].delay_steps, 3);
  EXPECT_EQ(m.inputs()[ad].delay_steps, 2);
  EXPECT_EQ(m.num_states(), 2 + 3 + 2);
  const int oa1 = State(m, "q[O → A, D](k-1)"), oa2 = State(m, "q[O → A, D](k-2)");
  const int oa3 = State(m, "q[O → A, D](k-3)"), ad2 = State(m, "q[A → D, D](k-2)");
  EXPECT_DOUBLE_EQ(m.A().coeff(xo, xo), 1.0);
  EXPECT_DOUBLE_EQ(m.A().coeff(xa, oa3), dt);  // (3.2): q_{O,A}(k − 3) enters x_A
  EXPECT_DOUBLE_EQ(m.A().coeff(oa2, oa1), 1.0);
  EXPECT_DOUBLE_EQ(m.A().coeff(oa3, oa2), 1.0);
  EXPECT_DOUBLE_EQ(m.A().coeff(oa1, oa1), 0.0);
  EXPECT_DOUBLE_EQ(m.B2().coeff(xo, oa), -dt);  // (3.3): outflow of x_O
  EXPECT_DOUBLE_EQ(m.B2().coeff(oa1, oa), 1.0);
  EXPECT_DOUBLE_EQ(m.B2().coeff(xa, ad), -dt);
  EXPECT_DOUBLE_EQ(m.B1().coeff(xo, 0), dt);
  EXPECT_DOUBLE_EQ(m.arrivals().coeff(0, ad2), dt);  // delivered at D after 2 steps
  EXPECT_EQ(m.A().nonZeros(), 2 + 1 + 2 + 1);
}

TEST(VerticalModel, InflowAppearsDownstreamAfterTheTrackDelay) {
  const Built b = Tiny();
  const VerticalModel& m = b.model;
  const int xo = State(m, "x[O, D]"), xa = State(m, "x[A, D]");
  const int oa = Input(m, "q[O → A, D]"), ad = Input(m, "q[A → D, D]");
  Eigen::VectorXd x = m.InitialState();
  const Eigen::VectorXd no_demand = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  u[oa] = 4.0;  // 2 carts in step 0
  x = m.Next(x, no_demand, u);
  EXPECT_DOUBLE_EQ(x[xo], 3.0);
  u.setZero();
  for (int k = 1; k <= 3; ++k) {
    EXPECT_DOUBLE_EQ(x[xa], 0.0) << "step " << k;  // still on the track
    x = m.Next(x, no_demand, u);
  }
  EXPECT_DOUBLE_EQ(x[xa], 2.0);  // F_in(3) = q(0): in x_A from step 4 on
  // From A, 2 carts reach D two steps later and leave the network.
  u[ad] = 4.0;
  x = m.Next(x, no_demand, u);
  EXPECT_DOUBLE_EQ(x[xa], 0.0);
  EXPECT_DOUBLE_EQ((m.arrivals() * x)[0], 0.0);  // step 5
  u.setZero();
  x = m.Next(x, no_demand, u);
  EXPECT_DOUBLE_EQ((m.arrivals() * x)[0], 2.0);  // step 6 = 4 + 2: delivered
  x = m.Next(x, no_demand, u);
  EXPECT_DOUBLE_EQ(x.sum(), 3.0);  // the 3 bags still at O; nothing in transit
}

TEST(VerticalPlant, FollowsTheModelWhenNothingIsClippedAndReportsDeliveries) {
  const Built b = Tiny();
  const VerticalModel& m = b.model;
  VerticalPlant plant(m);
  Eigen::VectorXd x = m.InitialState();
  const int oa = Input(m, "q[O → A, D]"), ad = Input(m, "q[A → D, D]");
  const Eigen::VectorXd demand = Eigen::VectorXd::Constant(1, 0.4);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  double delivered = 0.0;
  for (int k = 0; k < 20; ++k) {
    u[oa] = 0.6;                 // 0.3 carts a step leave O, 0.2 bags a step arrive
    u[ad] = k >= 3 ? 0.5 : 0.0;  // A has carts from step 3 on
    const VerticalStepResult r = plant.Advance(demand, u);
    EXPECT_DOUBLE_EQ(r.clipped_carts, 0.0);
    EXPECT_DOUBLE_EQ(r.blocked_carts, 0.0);
    delivered += r.delivered_carts[0];
    x = m.Next(x, demand, u);
    EXPECT_LT((plant.state() - x).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
  }
  // q_{A,D} = 0.5 carts/s from step 3 on reaches D from step 5: 15 steps · 0.25 carts.
  EXPECT_NEAR(delivered, 15 * 0.25, 1e-12);
  const VerticalBalance bal = plant.Balance();
  EXPECT_NEAR(bal.arrived_bags, 5.0 + 20 * 0.2, 1e-12);
  EXPECT_NEAR(bal.delivered_carts, delivered, 1e-12);
}

TEST(VerticalPlant, OutflowIsClippedToWhatIsThere) {
  const Built b = Tiny();
  VerticalPlant plant(b.model);
  const int oa = Input(b.model, "q[O → A, D]");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  u[oa] = 20.0;  // 10 carts asked for, 5 there
  const VerticalStepResult r = plant.Advance(Eigen::VectorXd::Zero(1), u);
  EXPECT_DOUBLE_EQ(r.applied[oa], 10.0);
  EXPECT_DOUBLE_EQ(r.clipped_carts, 5.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 0.0);
  EXPECT_DOUBLE_EQ(plant.Queues()[State(b.model, "x[O, D]")], 0.0);
  // Negative commands count as zero.
  u[oa] = -3.0;
  EXPECT_DOUBLE_EQ(plant.Advance(Eigen::VectorXd::Zero(1), u).applied[oa], 0.0);
}

TEST(VerticalPlant, FullNodeBlocksInflowAndReportsIt) {
  network::Scenario s = network::LoadScenarioFromString(kTinyVertical, "tiny-vertical.yaml");
  const Built b(std::move(s));
  VerticalPlantOptions options;
  options.node_capacity_carts["A"] = 3.0;  // queued + in transit to A
  VerticalPlant plant(b.model, options);
  const int oa = Input(b.model, "q[O → A, D]");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  u[oa] = 4.0;  // 2 carts a step
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(1);
  VerticalStepResult r = plant.Advance(none, u);
  EXPECT_DOUBLE_EQ(r.applied[oa], 4.0);
  r = plant.Advance(none, u);  // 2 in transit: room for 1
  EXPECT_DOUBLE_EQ(r.applied[oa], 2.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 1.0);
  r = plant.Advance(none, u);  // full: the 2 carts left at O wait there
  EXPECT_DOUBLE_EQ(r.applied[oa], 0.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 2.0);
  EXPECT_DOUBLE_EQ(plant.Queues()[State(b.model, "x[O, D]")], 2.0);
  const VerticalBalance bal = plant.Balance();
  EXPECT_DOUBLE_EQ(bal.queued_carts + bal.in_transit_carts, 5.0);
}

TEST(VerticalPlant, BagsBeyondAFullOriginWaitBeforeIt) {
  const Built b = Tiny();
  VerticalPlantOptions options;
  options.node_capacity_carts["O"] = 2.0;
  VerticalPlant plant(b.model, options);
  EXPECT_DOUBLE_EQ(plant.Queues()[State(b.model, "x[O, D]")], 2.0);
  EXPECT_DOUBLE_EQ(plant.waiting_bags()[0], 3.0);
  const VerticalStepResult r = plant.Advance(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Zero(2));
  EXPECT_DOUBLE_EQ(r.admitted_demand[0], 0.0);
  EXPECT_DOUBLE_EQ(r.blocked_bags, 4.0);  // 3 initial + 1 new
  const VerticalBalance bal = plant.Balance();
  EXPECT_DOUBLE_EQ(bal.arrived_bags, 6.0);
  EXPECT_DOUBLE_EQ(bal.waiting_bags + bal.queued_carts, 6.0);
}

TEST(VerticalPlant, TrackOccupancyLimitCountsCartsInTransit) {
  const Built b = Tiny();  // OA holds 2 carts
  VerticalPlantOptions options;
  options.limit_track_occupancy = true;
  VerticalPlant plant(b.model, options);
  const int oa = Input(b.model, "q[O → A, D]");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  u[oa] = 2.0;  // 1 cart a step
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(1);
  EXPECT_DOUBLE_EQ(plant.Advance(none, u).applied[oa], 2.0);
  EXPECT_DOUBLE_EQ(plant.Advance(none, u).applied[oa], 2.0);
  const VerticalStepResult r = plant.Advance(none, u);  // 2 carts on the track
  EXPECT_DOUBLE_EQ(r.applied[oa], 0.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 1.0);
  // Next step the first cart leaves the track, so one may enter.
  EXPECT_DOUBLE_EQ(plant.Advance(none, u).applied[oa], 2.0);
}

TEST(VerticalPlant, ObservationHoldsQueuesAndCartsInTransit) {
  const Built b = Tiny();
  VerticalPlant plant(b.model);
  const int oa = Input(b.model, "q[O → A, D]");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  u[oa] = 4.0;
  plant.Advance(Eigen::VectorXd::Zero(1), u);
  const Observation obs = plant.Observe();
  EXPECT_EQ(obs.view, network::View::kVertical);
  EXPECT_EQ(obs.step, 1);
  EXPECT_DOUBLE_EQ(obs.time_s, 0.5);
  EXPECT_EQ(obs.state.size(), 2);
  ASSERT_EQ(obs.in_transit.size(), 4u);  // j = 0 … max delay 3
  // Sent at step 0 with delay 3: reaches A during step 3 = k + 2.
  EXPECT_DOUBLE_EQ(obs.in_transit[2][oa], 2.0);
  EXPECT_DOUBLE_EQ(obs.in_transit[0][oa] + obs.in_transit[1][oa] + obs.in_transit[3][oa], 0.0);
}

// Bags are conserved exactly over long random runs, with and without capacities, and capacities hold.
TEST(VerticalPlant, ConservesBagsOverLongRandomRuns) {
  const Built b(network::LoadScenario(ScenarioPath("ch3-single-od")));
  const VerticalModel& m = b.model;
  for (const bool capped : {false, true}) {
    VerticalPlantOptions options;
    if (capped) {
      options.node_capacity_carts = {{"1", 15.0}, {"2", 12.0}, {"4", 8.0}};
      options.limit_track_occupancy = true;
    }
    VerticalPlant plant(m, options);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> flow(0.0, 3.0), rate(0.0, 2.5);
    double blocked = 0.0;
    for (int k = 0; k < 2000; ++k) {
      Eigen::VectorXd u(m.num_inputs());
      for (int i = 0; i < u.size(); ++i) u[i] = flow(rng);
      const VerticalStepResult r = plant.Advance(Eigen::VectorXd::Constant(1, rate(rng)), u);
      blocked += r.blocked_carts;
      const VerticalBalance bal = plant.Balance();
      ASSERT_NEAR(bal.arrived_bags,
                  bal.waiting_bags + bal.queued_carts + bal.in_transit_carts + bal.delivered_carts,
                  1e-9 * std::max(1.0, bal.arrived_bags))
          << "step " << k;
      ASSERT_GE(plant.state().minCoeff(), -1e-12) << "step " << k;
    }
    if (capped) {
      EXPECT_GT(blocked, 0.0);
      for (const auto& [id, cap] : options.node_capacity_carts) {
        const int node = b.graph.NodeIndex(id);
        double queued = 0.0;
        for (int q = 0; q < m.num_queues(); ++q) {
          if (m.queues()[q].node == node) queued += plant.Queues()[q];
        }
        EXPECT_LE(queued, cap + 1e-9) << id;
      }
    }
    EXPECT_GT(plant.Balance().delivered_carts, 0.0);
  }
}

TEST(VerticalPlantOptions, DefaultsValidateAndBadValuesAreRejected) {
  EXPECT_EQ(VerticalPlantOptions{}.Validate(), "");
  VerticalPlantOptions bad;
  bad.node_capacity_carts["A"] = -1.0;
  EXPECT_EQ(bad.Validate(), "node_capacity_carts['A'] = -1 must be >= 0");
  const Built b = Tiny();
  VerticalPlantOptions unknown;
  unknown.node_capacity_carts["Z"] = 3.0;
  try {
    VerticalPlant plant(b.model, unknown);
    FAIL() << "unknown node accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "vertical plant options: node_capacity_carts: node 'Z' is not defined");
  }
  EXPECT_THROW(VerticalPlant(b.model, bad), core::InputError);
}

TEST(VerticalModel, RefusesOtherViews) {
  const network::Scenario s = network::LoadScenario(ScenarioPath("ch4-robust"));
  const network::NetworkGraph g = network::NetworkGraph::Build(s);
  try {
    VerticalModel::Build(s, g);
    FAIL() << "link view accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs view 'vertical', not 'link'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ch4-robust.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bagflow::model
