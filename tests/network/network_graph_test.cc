#include "network/network_graph.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::network {
namespace {

using bagflow::test::ScenarioPath;

class Ch2Graph : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(LoadScenario(ScenarioPath("ch2-integrated")));
    graph_ = new NetworkGraph(NetworkGraph::Build(*scenario_));
  }
  static void TearDownTestSuite() {
    delete graph_;
    delete scenario_;
  }
  int Steps(const std::string& from, const std::string& to) const {
    return graph_->NominalStepsFromStation(scenario_->StationIndex(from), graph_->DestinationIndex(to));
  }
  int Link(const std::string& id) const { return graph_->LinkIndex(id); }
  static Scenario* scenario_;
  static NetworkGraph* graph_;
};
Scenario* Ch2Graph::scenario_ = nullptr;
NetworkGraph* Ch2Graph::graph_ = nullptr;

TEST_F(Ch2Graph, LinksAreTracksPlusTwoVirtualLinksPerStation) {
  EXPECT_EQ(graph_->links().size(), 10u + 2u * 5u);
  EXPECT_EQ(graph_->nodes().size(), 8u + 5u);
  // Free flow: 15 m at 10 m/s and Δt = 0.5 s is 3 steps, 10 m is 2; station times 0.5 s are 1 step.
  EXPECT_EQ(graph_->links()[Link("2-3")].delay_steps, 3);
  EXPECT_EQ(graph_->links()[Link("3-11")].delay_steps, 2);
  EXPECT_EQ(graph_->links()[Link("L1.out")].delay_steps, 1);
  EXPECT_EQ(graph_->links()[Link("EBS.in")].delay_steps, 1);
  EXPECT_EQ(graph_->links()[Link("L1.in")].capacity_carts, 0);  // virtual links hold no queue
  EXPECT_TRUE(graph_->roundings().empty());
}

TEST_F(Ch2Graph, DestinationsAreUnloadingThenLoadingStations) {
  ASSERT_EQ(graph_->destinations().size(), 4u);
  EXPECT_EQ(graph_->destinations()[0].id, "U1");
  EXPECT_EQ(graph_->destinations()[1].id, "U2");
  EXPECT_EQ(graph_->destinations()[2].id, "L1");
  EXPECT_EQ(graph_->destinations()[0].cart_class, CartClass::kLoaded);
  EXPECT_EQ(graph_->destinations()[2].cart_class, CartClass::kEmpty);
  // Windows [30, 45) s and [40, 60) s at Δt = 0.5 s: steps 60–90 and 80–120 (Table 2.1).
  EXPECT_EQ(graph_->destinations()[0].open_step, 60);
  EXPECT_EQ(graph_->destinations()[0].close_step, 90);
  EXPECT_EQ(graph_->destinations()[1].open_step, 80);
  EXPECT_EQ(graph_->destinations()[1].close_step, 120);
}

TEST_F(Ch2Graph, NominalTravelTimesByHand) {
  // L1→U1 over 2→3→4: 3 + 3 = 6 steps on tracks, 8 with L1's out-link and U1's in-link (1 step each).
  EXPECT_EQ(Steps("L1", "U1"), 8);
  // L2→U2 over 10→11→12: 3 + 3 + 2 virtual = 8.
  EXPECT_EQ(Steps("L2", "U2"), 8);
  // Cross trips: L1→U2 over 2→3→11→12: 3 + 2 + 3 + 2 = 10; L2→U1 over 10→11→3→4: 3 + 2 + 3 + 2 = 10.
  EXPECT_EQ(Steps("L1", "U2"), 10);
  EXPECT_EQ(Steps("L2", "U1"), 10);
  // Empties: U2→L1 over 12→7→2: 2 + 3 + 2 = 7; U1→L2 over 4→6→10: 2 + 3 + 2 = 7;
  // U1→L1 all the way round 4→6→10→11→12→7→2: 2+3+3+3+2+3 + 2 = 18.
  EXPECT_EQ(Steps("U2", "L1"), 7);
  EXPECT_EQ(Steps("U1", "L2"), 7);
  EXPECT_EQ(Steps("U1", "L1"), 18);
  // From a junction (k^nom_{v,z} with v ∈ V2): junction 3 to U1 is track 3→4 + U1's in-link = 4.
  const int u1 = graph_->DestinationIndex("U1");
  EXPECT_EQ(graph_->NominalStepsFromNode(graph_->NodeIndex("3"), u1), 4);
  // From the EBS (v*): EBS.out + 7→2→3→4 + U1.in = 1 + 3 + 3 + 3 + 1 = 11.
  EXPECT_EQ(graph_->NominalStepsFromNode(graph_->NodeIndex("EBS"), u1), 11);
}

TEST_F(Ch2Graph, RelativeWindowSteps) {
  const int u1 = graph_->DestinationIndex("U1");
  const int l1 = graph_->NodeIndex("L1");
  EXPECT_EQ(graph_->RelativeOpenStep(l1, u1), 60 - 8);   // k¹ = k_open − k_nom
  EXPECT_EQ(graph_->RelativeCloseStep(l1, u1), 90 - 8);  // k² = k_close − k_nom
}

TEST_F(Ch2Graph, ShortestRoute) {
  const int u1 = graph_->DestinationIndex("U1");
  std::vector<std::string> ids;
  for (int l : graph_->ShortestRoute(Link("L1.out"), u1)) ids.push_back(graph_->links()[l].id);
  EXPECT_EQ(ids, (std::vector<std::string>{"L1.out", "2-3", "3-4", "U1.in"}));
}

TEST_F(Ch2Graph, LinksOnPathsRespectTheRoutingRules) {
  const int u1 = graph_->DestinationIndex("U1");
  const int l1 = graph_->DestinationIndex("L1");
  // Loaded carts for U1 may pass the EBS but not another station.
  EXPECT_TRUE(graph_->IsOnPathTo(Link("EBS.in"), u1));
  EXPECT_TRUE(graph_->IsOnPathTo(Link("EBS.out"), u1));
  EXPECT_TRUE(graph_->IsOnPathTo(Link("L1.out"), u1));
  EXPECT_FALSE(graph_->IsOnPathTo(Link("U2.in"), u1));
  EXPECT_FALSE(graph_->IsOnPathTo(Link("L1.in"), u1));
  EXPECT_FALSE(graph_->IsOnPathTo(Link("U1.out"), u1));
  // Every track reaches U1 on the ring.
  for (const auto& t : scenario_->tracks) EXPECT_TRUE(graph_->IsOnPathTo(Link(t.id), u1)) << t.id;
  // Empty carts for L1 never enter the EBS or an unloading station.
  EXPECT_FALSE(graph_->IsOnPathTo(Link("EBS.in"), l1));
  EXPECT_FALSE(graph_->IsOnPathTo(Link("U2.in"), l1));
  EXPECT_TRUE(graph_->IsOnPathTo(Link("U1.out"), l1));
  EXPECT_TRUE(graph_->IsOnPathTo(Link("L1.in"), l1));
  const auto& lz = graph_->LinksToDestination(u1);
  EXPECT_TRUE(std::is_sorted(lz.begin(), lz.end()));
  EXPECT_EQ(lz.size(), 10u + 1u /*U1.in*/ + 2u /*L1.out, L2.out*/ + 2u /*EBS*/);
}

TEST_F(Ch2Graph, SuccessorsAtAJunction) {
  // At junction 3 a loaded cart from 2→3 can go on to 3→4 or 3→11; no station is at 3.
  std::vector<std::string> ids;
  for (int p : graph_->Successors(Link("2-3"), CartClass::kLoaded)) ids.push_back(graph_->links()[p].id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<std::string>{"3-11", "3-4"}));
  // At junction 7 a loaded cart from 12→7 may enter the EBS; an empty one may not.
  auto has = [&](const std::string& from, CartClass c, const std::string& to) {
    const auto& s = graph_->Successors(Link(from), c);
    return std::find(s.begin(), s.end(), Link(to)) != s.end();
  };
  EXPECT_TRUE(has("12-7", CartClass::kLoaded, "EBS.in"));
  EXPECT_FALSE(has("12-7", CartClass::kEmpty, "EBS.in"));
  EXPECT_TRUE(has("EBS.in", CartClass::kLoaded, "EBS.out"));
  EXPECT_TRUE(graph_->Successors(Link("U1.in"), CartClass::kLoaded).empty());  // the trip ends there
  // A station's out-link never turns straight back into it.
  EXPECT_FALSE(has("L1.out", CartClass::kLoaded, "L1.in"));
}

TEST(Ch3Graph, SnappedDelaysAndWindow) {
  const Scenario s = LoadScenario(ScenarioPath("ch3-single-od"));
  const NetworkGraph g = NetworkGraph::Build(s);
  for (const Link& l : g.links()) {
    EXPECT_EQ(l.delay_steps, 20) << l.id;  // 40 m / (√2 m/s · √2 s) snaps to 20
    EXPECT_FALSE(l.delay_rounded);
  }
  ASSERT_EQ(g.destinations().size(), 1u);
  EXPECT_EQ(g.destinations()[0].open_step, 40);
  EXPECT_EQ(g.destinations()[0].close_step, 70);
  EXPECT_EQ(g.NominalStepsFromStation(s.StationIndex("1"), 0), 40);  // two tracks
  EXPECT_EQ(g.NominalStepsFromNode(g.NodeIndex("3"), 0), 40);        // 3→4→5
  EXPECT_EQ(g.LinksToDestination(0).size(), 6u);
  EXPECT_TRUE(g.Successors(g.LinkIndex("2-5"), CartClass::kLoaded).empty());  // the destination absorbs
}

TEST(Ch4Graph, LinkViewTravelTimes) {
  const Scenario s = LoadScenario(ScenarioPath("ch4-robust"));
  const NetworkGraph g = NetworkGraph::Build(s);
  EXPECT_EQ(g.links().size(), 28u);
  for (const Link& l : g.links()) EXPECT_EQ(l.delay_steps, 8) << l.id;  // 64 m at 8 m/s, Δt = 1 s
  auto steps = [&](const std::string& from, const std::string& to) {
    return g.NominalStepsFromStation(s.StationIndex(from), g.DestinationIndex(to));
  };
  EXPECT_EQ(steps("LS1", "US1"), 7 * 8);  // 1 2 3 4 5 6 18
  EXPECT_EQ(steps("LS1", "US2"), 8 * 8);  // 1 2 7 15 20 22 17 23
  EXPECT_EQ(steps("LS2", "US1"), 8 * 8);  // 11 12 10 15 19 21 6 18
  EXPECT_EQ(steps("LS2", "US2"), 7 * 8);  // 11 12 13 14 16 17 23
  EXPECT_EQ(steps("US1", "LS1"), 2 * 8);  // 26 27
  EXPECT_EQ(steps("US2", "LS2"), 2 * 8);  // 26 28
  EXPECT_EQ(g.links()[g.LinkIndex("1")].role, LinkRole::kOrigin);
  EXPECT_EQ(g.links()[g.LinkIndex("27")].role, LinkRole::kSource);
  EXPECT_EQ(g.links()[g.LinkIndex("18")].role, LinkRole::kDestination);
  EXPECT_EQ(g.links()[g.LinkIndex("15")].role, LinkRole::kStorage);
  EXPECT_EQ(g.links()[g.LinkIndex("26")].role, LinkRole::kDepot);
  const int us1 = g.DestinationIndex("US1");
  EXPECT_TRUE(g.IsOnPathTo(g.LinkIndex("15"), us1));   // through the EBS
  EXPECT_FALSE(g.IsOnPathTo(g.LinkIndex("23"), us1));  // not through US2
  EXPECT_FALSE(g.IsOnPathTo(g.LinkIndex("26"), us1));  // not through the CDS
  const int ls1 = g.DestinationIndex("LS1");
  EXPECT_FALSE(g.IsOnPathTo(g.LinkIndex("15"), ls1));  // empties never use the EBS
  EXPECT_TRUE(g.IsOnPathTo(g.LinkIndex("26"), ls1));
  EXPECT_FALSE(g.IsOnPathTo(g.LinkIndex("28"), ls1));
}

}  // namespace
}  // namespace bagflow::network
