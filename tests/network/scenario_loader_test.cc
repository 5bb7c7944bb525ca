#include "network/scenario_loader.h"

#include <gtest/gtest.h>

#include "tests/common/test_util.h"

namespace bagflow::network {
namespace {

using bagflow::test::ScenarioPath;

double TotalBags(const Scenario& s) {
  double total = 0.0;
  for (const auto& od : s.demand.nominal) total += od.TotalBags();
  for (const auto& b : s.demand.initial_bags) total += b.bags;
  return total;
}

TEST(LoadScenario, Ch2Integrated) {
  const Scenario s = LoadScenario(ScenarioPath("ch2-integrated"));
  EXPECT_EQ(s.name, "ch2-integrated");
  EXPECT_EQ(s.view, View::kNode);
  EXPECT_EQ(s.junctions.size(), 8u);
  EXPECT_EQ(s.tracks.size(), 10u);
  EXPECT_EQ(s.StationsOfKind(StationKind::kLoading).size(), 2u);
  EXPECT_EQ(s.StationsOfKind(StationKind::kUnloading).size(), 2u);
  EXPECT_EQ(s.StationsOfKind(StationKind::kStorage).size(), 1u);
  EXPECT_EQ(s.carts.fleet, 159);
  EXPECT_EQ(s.carts.initial_by_station.at("U1"), 90);
  EXPECT_DOUBLE_EQ(s.time.dt_s, 0.5);
  EXPECT_DOUBLE_EQ(s.time.duration_s, 75.0);
  // Default capacity ⌊length / (1.5 + 0.1)⌋: 15 m → 9, 10 m → 6 (docs/design.md, "ch2-integrated").
  EXPECT_EQ(s.tracks[s.TrackIndex("2-3")].capacity_carts, 9);
  EXPECT_EQ(s.tracks[s.TrackIndex("4-6")].capacity_carts, 6);
  EXPECT_FALSE(s.tracks[0].capacity_given);
  const Station& u2 = s.stations[s.StationIndex("U2")];
  ASSERT_TRUE(u2.window.has_value());
  EXPECT_DOUBLE_EQ(u2.window->open_s, 40.0);
  EXPECT_DOUBLE_EQ(u2.window->close_s, 60.0);
  EXPECT_EQ(u2.capacity_carts, 100);
  EXPECT_EQ(s.stations[s.StationIndex("EBS")].capacity_carts, 120);
  EXPECT_DOUBLE_EQ(s.stations[s.StationIndex("L1")].out_time_s, 0.5);  // load time
  EXPECT_EQ(s.stations[s.StationIndex("L1")].servers, 4);
  EXPECT_DOUBLE_EQ(TotalBags(s), 95.0);
  EXPECT_EQ(s.controller.name, "ilp");
  EXPECT_EQ(s.controller.horizon_steps, 8);
  EXPECT_EQ(s.controller.ilp_iterations, 3);
  EXPECT_DOUBLE_EQ(s.controller.u_max_carts_per_s, 6.0);
  EXPECT_DOUBLE_EQ(s.controller.node.r0, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.node.m2, 2.0);
  EXPECT_DOUBLE_EQ(s.controller.node.n2, 2.0);
  EXPECT_DOUBLE_EQ(s.sumo.tau_s, 0.1);
  EXPECT_EQ(s.plant.kind, "sumo");
}

TEST(LoadScenario, Ch3SingleOd) {
  const Scenario s = LoadScenario(ScenarioPath("ch3-single-od"));
  EXPECT_EQ(s.view, View::kVertical);
  EXPECT_EQ(s.junctions.size(), 5u);
  EXPECT_EQ(s.tracks.size(), 6u);
  EXPECT_NEAR(s.time.duration_s, 100 * 1.41421356, 1e-9);
  EXPECT_DOUBLE_EQ(TotalBags(s), 10.0 + 1.5 * 42.4264068);  // 10 waiting + 1.5 bags/s on 30 steps
  ASSERT_TRUE(s.demand.disturbance.perturbation_energy.has_value());
  EXPECT_DOUBLE_EQ(*s.demand.disturbance.perturbation_energy, 4.02);
  EXPECT_EQ(s.demand.disturbance.perturbation_end_step, 30);
  EXPECT_EQ(s.controller.horizon_steps, 12);
  EXPECT_DOUBLE_EQ(s.controller.vertical.alpha2, 125.0);
  EXPECT_DOUBLE_EQ(s.controller.vertical.c_gamma, 40.0);
  EXPECT_DOUBLE_EQ(s.controller.u_max_carts_per_s, 4.0);
}

TEST(LoadScenario, Ch4Robust) {
  const Scenario s = LoadScenario(ScenarioPath("ch4-robust"));
  EXPECT_EQ(s.view, View::kLink);
  EXPECT_EQ(s.tracks.size(), 28u);
  for (const Track& t : s.tracks) {
    EXPECT_EQ(t.capacity_carts, 48) << t.id;
    EXPECT_TRUE(t.capacity_given);
    EXPECT_DOUBLE_EQ(t.length_m, 64.0);
  }
  EXPECT_EQ(s.tracks[s.TrackIndex("2")].successors, (std::vector<std::string>{"3", "7"}));
  EXPECT_EQ(s.tracks[s.TrackIndex("26")].successors, (std::vector<std::string>{"27", "28"}));
  EXPECT_EQ(s.carts.fleet, 200);
  EXPECT_EQ(s.carts.initial_by_station.at("CDS"), 200);
  EXPECT_EQ(s.stations[s.StationIndex("EBS")].capacity_carts, 150);
  EXPECT_EQ(s.stations[s.StationIndex("CDS")].capacity_carts, 300);
  EXPECT_EQ(s.stations[s.StationIndex("LS2")].origin_link, "11");
  EXPECT_EQ(s.stations[s.StationIndex("LS2")].source_link, "28");
  EXPECT_NEAR(TotalBags(s), 354.0, 1e-9);
  EXPECT_NEAR(s.controller.u_max_carts_per_s, 100.0 / 60.0, 1e-12);
  const auto& bound = s.demand.disturbance.bound_bags_per_s;
  EXPECT_NEAR(bound.at({"LS1", "US1"}), 4.5 / 60.0, 1e-12);
  EXPECT_NEAR(bound.at({"LS2", "US2"}), 4.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.demand.disturbance.normalised_demand.at("VII"), 1.27);
  EXPECT_EQ(s.demand.disturbance.normalised_demand.size(), 7u);
}

}  // namespace
}  // namespace bagflow::network
