// Scenario overrides (network/scenario_overrides.h): each factor against a hand-computed scenario, the fleet
// kept whole and within the stacks, and the messages for what cannot be scaled.
#include "network/scenario_overrides.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::network {
namespace {

using ::testing::HasSubstr;

Scenario Ch4() { return LoadScenario(test::ScenarioPath("ch4-robust")); }
Scenario Ch2() { return LoadScenario(test::ScenarioPath("ch2-integrated")); }

int InitialCarts(const Scenario& s) {
  int sum = 0;
  for (const auto& [station, carts] : s.carts.initial_by_station) sum += carts;
  return sum;
}

TEST(ScenarioOverrides, DefaultsChangeNothingAndValidate) {
  const ScenarioOverrides none;
  EXPECT_FALSE(none.any());
  EXPECT_EQ(none.Validate(), "");
  EXPECT_TRUE(none.Changed().empty());
  const Scenario base = Ch4();
  const Scenario same = ApplyOverrides(base, none);
  EXPECT_EQ(same.demand.nominal.front().segments.front().bags_per_s,
            base.demand.nominal.front().segments.front().bags_per_s);
  EXPECT_EQ(same.carts.fleet, base.carts.fleet);
}

TEST(ScenarioOverrides, BadFactorsAreRefusedWithTheirValue) {
  ScenarioOverrides o;
  o.demand_factor = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("demand factor 0 must be a number > 0"));
  o.demand_factor = 1;
  o.capacity_factor = -2;
  EXPECT_THAT(o.Validate(), HasSubstr("capacity factor -2 must be"));
  try {
    ApplyOverrides(Ch4(), o);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ch4-robust.yaml"));
  }
}

TEST(ScenarioOverrides, DemandFactorScalesEveryRate) {
  ScenarioOverrides o;
  o.demand_factor = 1.5;
  const Scenario base = Ch4();
  const Scenario s = ApplyOverrides(base, o);
  double before = 0, after = 0;
  for (const OdDemand& od : base.demand.nominal) before += od.TotalBags();
  for (const OdDemand& od : s.demand.nominal) after += od.TotalBags();
  EXPECT_NEAR(before, 354.0, 1e-9);  // docs/design.md, "ch4-robust"
  EXPECT_NEAR(after, 1.5 * 354.0, 1e-9);
  ASSERT_EQ(o.Changed().size(), 1u);
  EXPECT_EQ(o.Changed().front().first, "demand_factor");
}

TEST(ScenarioOverrides, FleetFactorKeepsTheFleetWholeAndWithinTheStacks) {
  ScenarioOverrides o;
  o.fleet_factor = 0.5;
  Scenario s = ApplyOverrides(Ch4(), o);  // 200 carts at the CDS → 100
  EXPECT_EQ(s.carts.fleet, 100);
  EXPECT_EQ(InitialCarts(s), 100);
  // ch2: (L1, L2, U1, U2) = (20, 49, 90, 0), stacks 50 / 50 / 100 / 100. × 1.5 = 238.5 → 239 (round half
  // away from zero): exact shares 30.06, 73.64, 135.28 → 30, 73, 135 + one for the largest remainder (L2) =
  // 30, 74, 135; U1 holds 100, so 35 spill to the next station with room in station order.
  o.fleet_factor = 1.5;
  s = ApplyOverrides(Ch2(), o);
  EXPECT_EQ(s.carts.fleet, 239);
  EXPECT_EQ(InitialCarts(s), 239);
  EXPECT_EQ(s.carts.initial_by_station.at("L1"), 30 + 20);  // 20 of the spill fill L1 to 50
  EXPECT_EQ(s.carts.initial_by_station.at("L2"), 50);       // 74 > 50: 24 spill too
  EXPECT_EQ(s.carts.initial_by_station.at("U1"), 100);
  EXPECT_EQ(s.carts.initial_by_station.at("U2"), 39);
  for (const Station& st : s.stations) {
    const auto it = s.carts.initial_by_station.find(st.id);
    if (it != s.carts.initial_by_station.end()) {
      EXPECT_LE(it->second, st.capacity_carts) << st.id;
    }
  }
}

TEST(ScenarioOverrides, FleetThatDoesNotFitOrVanishesIsRefused) {
  ScenarioOverrides o;
  o.fleet_factor = 100;
  try {
    ApplyOverrides(Ch4(), o);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fleet factor 100 (fleet 200 -> 20000 carts): does not fit"));
  }
  o.fleet_factor = 0.001;
  EXPECT_THROW(ApplyOverrides(Ch4(), o), core::InputError);
}

TEST(ScenarioOverrides, CapacityFactorScalesTracksAndUmax) {
  ScenarioOverrides o;
  o.capacity_factor = 0.5;
  const Scenario base = Ch4();
  const Scenario s = ApplyOverrides(base, o);
  for (const Track& t : s.tracks) EXPECT_EQ(t.capacity_carts, 24) << t.id;  // 48 × 0.5
  EXPECT_NEAR(s.controller.u_max_carts_per_s, 0.5 * base.controller.u_max_carts_per_s, 1e-12);
  o.capacity_factor = 0.3;  // 48 × 0.3 = 14.4 → 14
  EXPECT_EQ(ApplyOverrides(base, o).tracks.front().capacity_carts, 14);
  o.capacity_factor = 0.001;  // at least one cart
  EXPECT_EQ(ApplyOverrides(base, o).tracks.front().capacity_carts, 1);
}

}  // namespace
}  // namespace bagflow::network

namespace bagflow::network {
namespace {

// The scenario fields of the stress experiments: the gridlock stop switched off, SUMO's own outputs.
TEST(ScenarioFields, GridlockNoneAndSumoOutputs) {
  const std::string ch2 = test::ReadFile(test::ScenarioPath("ch2-integrated"));
  const std::string off = test::Replace(ch2, "  kind: sumo\n", "  kind: sumo\n  gridlock_s: none\n");
  EXPECT_EQ(LoadScenarioFromString(off, "off.yaml").plant.gridlock_s, 0.0);
  EXPECT_EQ(LoadScenarioFromString(ch2, "ch2.yaml").plant.gridlock_s, 60.0);
  const std::string outputs =
      test::Replace(ch2, "  sigma: 0\n", "  sigma: 0\n  outputs: [tripinfo, detectors]\n");
  EXPECT_THAT(LoadScenarioFromString(outputs, "o.yaml").sumo.outputs,
              ::testing::ElementsAre("tripinfo", "detectors"));
  EXPECT_THAT([&] { LoadScenarioFromString(test::Replace(outputs, "detectors]", "fcd, fcd]"), "o.yaml"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("'fcd' is given twice")));
  EXPECT_THAT([&] { LoadScenarioFromString(test::Replace(outputs, "detectors]", "video]"), "o.yaml"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("'video' is not a SUMO output")));
}

}  // namespace
}  // namespace bagflow::network
