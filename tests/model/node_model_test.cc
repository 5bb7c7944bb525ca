// The node model as a plant: hand-computed tiny cases and invariants.
#include "model/node_model.h"

#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/node_plant.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_triangle.h"

namespace bagflow::model {
namespace {

// A triangle A→B→C→A of 30 m tracks at 10 m/s and Δt = 1 s (3 steps each); L at A, U at C; carts take 2 m.
using test::kTriangle;

using test::Replace;

struct Fixture {
  explicit Fixture(const std::string& yaml)
      : scenario(network::LoadScenarioFromString(yaml, "test.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(NodeModel::Build(scenario, graph)) {}
  int Input(const std::string& name) const {
    const int i = model.input_names().Find(name);
    EXPECT_GE(i, 0) << "no input " << name;
    return i;
  }
  int State(const std::string& name) const {
    const int i = model.state_names().Find(name);
    EXPECT_GE(i, 0) << "no state " << name;
    return i;
  }
  Eigen::VectorXd Zero() const { return Eigen::VectorXd::Zero(static_cast<int>(model.inputs().size())); }
  Eigen::VectorXd NoDemand() const { return Eigen::VectorXd::Zero(model.demand().size()); }
  network::Scenario scenario;
  network::NetworkGraph graph;
  NodeModel model;
};

TEST(NodeModel, NamesStatesAndInputs) {
  Fixture f(kTriangle);
  EXPECT_GE(f.State("bag[L, U]"), 0);
  EXPECT_GE(f.State("stack[L]"), 0);
  EXPECT_GE(f.State("x[AB, U]"), 0);
  EXPECT_GE(f.State("x[CA, L]"), 0);
  EXPECT_GE(f.State("x[CA, U]"), 0);  // a loaded cart may loop: from CA's end U is reachable via A, B
  EXPECT_GE(f.Input("dispatch[L, U]"), 0);
  EXPECT_GE(f.Input("dispatch[U, L]"), 0);
  EXPECT_GE(f.Input("q[L.out → AB, U]"), 0);
  EXPECT_GE(f.Input("q[BC → U.in, U]"), 0);
  EXPECT_LT(f.model.input_names().Find("q[BC → U.in, L]"), 0);  // (2.7): only loaded carts for U enter U
}

TEST(NodeModel, VirtualDelaysFollowStationTimes) {
  Fixture f(kTriangle);
  const auto& links = f.graph.links();
  EXPECT_EQ(links[f.graph.LinkIndex("L.out")].delay_steps, 1);         // load 1 s
  EXPECT_EQ(links[f.graph.LinkIndex("L.in")].delay_steps, 2);          // store-empty 2 s
  EXPECT_EQ(links[f.graph.LinkIndex("U.in")].delay_steps, 3);          // unload 3 s
  EXPECT_EQ(links[f.graph.LinkIndex("U.out")].delay_steps, 1);         // release 1 s
  EXPECT_EQ(f.model.TravelSteps(f.graph.LinkIndex("U.in"), 99.0), 3);  // virtual: no queue dependence
}

TEST(NodeModel, QueueShortensTravelTimeButNeverBelowOneStep) {
  Fixture f(kTriangle);
  const int ab = f.graph.LinkIndex("AB");
  // k_l = ⌈(30 − 2 x_l) / 10⌉: 3, then 2 from x_l > 0, 1 from x_l ≥ 5 (exact: 20/10 = 2), never 0.
  EXPECT_EQ(f.model.TravelSteps(ab, 0.0), 3);
  EXPECT_EQ(f.model.TravelSteps(ab, 0.5), 3);  // 29/10 → 3
  EXPECT_EQ(f.model.TravelSteps(ab, 5.0), 2);
  EXPECT_EQ(f.model.TravelSteps(ab, 5.5), 2);  // 19/10 → 2
  EXPECT_EQ(f.model.TravelSteps(ab, 10.0), 1);
  EXPECT_EQ(f.model.TravelSteps(ab, 15.0), 1);
  EXPECT_EQ(f.model.TravelSteps(ab, 40.0), 1);
}

TEST(NodePlant, InflowAppearsAtTheEndAfterTheTrackDelay) {
  Fixture f(kTriangle);
  NodePlant plant(f.model);
  const int x_ab = f.State("x[AB, U]");
  Eigen::VectorXd u = f.Zero();
  u[f.Input("dispatch[L, U]")] = 1.0;    // k = 0: one loaded cart into L's out-link (1 step)
  u[f.Input("q[L.out → AB, U]")] = 1.0;  // its share at the out-link's end: all into AB
  plant.Step(u, f.NoDemand());           // k = 0
  u[f.Input("dispatch[L, U]")] = 0.0;
  for (int k = 1; k <= 3; ++k) {
    plant.Step(u, f.NoDemand());  // k = 1 enters AB (3 steps): arrives during k = 4
    EXPECT_DOUBLE_EQ(plant.state()[x_ab], 0.0) << "k = " << k;
  }
  EXPECT_NEAR(plant.TrackCarts(f.graph.LinkIndex("AB")), 1.0, 1e-12);
  plant.Step(f.Zero(), f.NoDemand());  // k = 4: arrives and stays queued (no outflow commanded)
  EXPECT_DOUBLE_EQ(plant.state()[x_ab], 1.0);
  EXPECT_DOUBLE_EQ(plant.TrackQueue(f.graph.LinkIndex("AB")), 1.0);
}

TEST(NodePlant, StacksAndBagQueuesEvolveAsEquations23And24) {
  Fixture f(kTriangle);
  NodePlant plant(f.model);
  const int stack = f.State("stack[L]");
  const int bags = f.State("bag[L, U]");
  EXPECT_DOUBLE_EQ(plant.state()[stack], 6.0);
  EXPECT_DOUBLE_EQ(plant.state()[bags], 5.0);
  Eigen::VectorXd u = f.Zero();
  u[f.Input("dispatch[L, U]")] = 2.0;  // 2 carts/s for Δt = 1 s
  u[f.Input("q[L.out → AB, U]")] = 1.0;
  Eigen::VectorXd q = f.NoDemand();
  q[0] = 0.5;  // Q_{L,U} = 0.5 bags/s
  plant.Step(u, q);
  // (2.3): x_o(1) = 6 + 1·(0 − 2) = 4; (2.4): x^bag(1) = 5 + 1·(0.5 − 2) = 3.5.
  EXPECT_DOUBLE_EQ(plant.state()[stack], 4.0);
  EXPECT_DOUBLE_EQ(plant.state()[bags], 3.5);
  EXPECT_DOUBLE_EQ(plant.bags_arrived(), 5.5);
  // A dispatch beyond the bags there is clipped, not blocked: 3.5 + 0.5 available, 10 commanded.
  u[f.Input("dispatch[L, U]")] = 10.0;
  const PlantStep r = plant.Step(u, q);
  EXPECT_DOUBLE_EQ(plant.state()[bags], 0.0);
  EXPECT_DOUBLE_EQ(plant.state()[stack], 0.0);  // 4 carts for 4 bags
  EXPECT_DOUBLE_EQ(r.unavailable_carts, 6.0);
  EXPECT_DOUBLE_EQ(r.blocked_carts, 0.0);
}

TEST(NodePlant, FullTrackBlocksAndTheCartWaitsInItsStack) {
  Fixture f(Replace(kTriangle, "{id: AB, from: A, to: B, length_m: 30}",
                    "{id: AB, from: A, to: B, length_m: 30, capacity_carts: 2}"));
  NodePlant plant(f.model);
  Eigen::VectorXd u = f.Zero();
  u[f.Input("dispatch[L, U]")] = 5.0;
  u[f.Input("q[L.out → AB, U]")] = 1.0;
  plant.Step(u, f.NoDemand());  // 5 loaded carts onto L's out-link
  u[f.Input("dispatch[L, U]")] = 0.0;
  const PlantStep r = plant.Step(u, f.NoDemand());  // they reach its end; AB takes 2
  EXPECT_DOUBLE_EQ(r.blocked_carts, 3.0);
  EXPECT_DOUBLE_EQ(plant.TrackCarts(f.graph.LinkIndex("AB")), 2.0);
  // The 3 blocked carts are back in L's stack with their bags back in the queue.
  EXPECT_DOUBLE_EQ(plant.state()[f.State("stack[L]")], 1.0 + 3.0);
  EXPECT_DOUBLE_EQ(plant.state()[f.State("bag[L, U]")], 3.0);
  EXPECT_NEAR(plant.CartsTotal(), 6.0, 1e-12);
}

TEST(NodePlant, FullStackBlocksInflowWhichWaitsAtTheTrackEnd) {
  Fixture f(Replace(kTriangle, "junction: C, capacity_carts: 10", "junction: C, capacity_carts: 2"));
  NodePlant plant(f.model);
  Eigen::VectorXd u = f.Zero();
  u[f.Input("dispatch[L, U]")] = 5.0;
  u[f.Input("q[L.out → AB, U]")] = 1.0;
  u[f.Input("q[AB → BC, U]")] = 100.0;
  u[f.Input("q[BC → U.in, U]")] = 100.0;
  double blocked = 0.0;
  for (int k = 0; k < 12; ++k) {
    blocked += plant.Step(u, f.NoDemand()).blocked_carts;
    u[f.Input("dispatch[L, U]")] = 0.0;
  }
  // U holds 2: its stack (nobody releases) stays at 2, the other 3 carts wait at BC's end.
  EXPECT_DOUBLE_EQ(plant.state()[f.State("stack[U]")], 2.0);
  EXPECT_DOUBLE_EQ(plant.state()[f.State("x[BC, U]")], 3.0);
  EXPECT_DOUBLE_EQ(plant.bags_delivered(), 2.0);
  EXPECT_GT(blocked, 0.0);
}

TEST(NodePlant, ConservesCartsAndBagsUnderRandomInputs) {
  const network::Scenario scenario =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch2-integrated.yaml");
  const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  const NodeModel model = NodeModel::Build(scenario, graph);
  NodePlant plant(model);
  std::mt19937 rng(20221214);
  std::uniform_real_distribution<double> flow(0.0, 8.0);  // beyond u_max = 6 sometimes
  std::uniform_real_distribution<double> rate(0.0, 1.5);
  const double fleet = scenario.carts.fleet;
  double blocked = 0.0;
  for (int k = 0; k < 2000; ++k) {
    Eigen::VectorXd u(static_cast<int>(model.inputs().size()));
    for (int i = 0; i < u.size(); ++i) u[i] = flow(rng) * (rng() % 3 == 0 ? 0.0 : 1.0);
    Eigen::VectorXd q(model.demand().size());
    for (int i = 0; i < q.size(); ++i) q[i] = k < 1500 ? rate(rng) : 0.0;
    blocked += plant.Step(u, q).blocked_carts;
    ASSERT_NEAR(plant.CartsTotal(), fleet, 1e-9) << "k = " << k;
    ASSERT_NEAR(plant.bags_arrived(), plant.BagsInSystem() + plant.bags_delivered(), 1e-9) << "k = " << k;
    ASSERT_GE(plant.state().minCoeff(), -1e-12) << "k = " << k;
    for (const auto& link : graph.links()) {
      if (link.kind == network::LinkKind::kTrack) {
        const int l = graph.LinkIndex(link.id);
        ASSERT_LE(plant.TrackCarts(l), link.capacity_carts + 1e-9) << link.id << " k = " << k;
      }
    }
  }
  EXPECT_GT(plant.bags_delivered(), 10.0);  // the random policy does move bags (then it jams the ring)
  EXPECT_GT(blocked, 0.0);                  // and runs into full tracks
}

}  // namespace
}  // namespace bagflow::model
