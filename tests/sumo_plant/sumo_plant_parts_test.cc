// The SUMO plants' small parts, without SUMO: options, the deficit counter, the decision zone, the bag
// ledger; and that a plant refuses bad options before it starts SUMO.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/node_model.h"
#include "sumo_bridge/sumo_session.h"
#include "sumo_plant/bag_ledger.h"
#include "sumo_plant/decision_zone.h"
#include "sumo_plant/deficit_counter.h"
#include "sumo_plant/sumo_node_plant.h"
#include "sumo_plant/sumo_plant_options.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

using ::testing::HasSubstr;

TEST(SumoPlantOptions, DefaultsValidateAndBadValuesAreNamed) {
  SumoPlantOptions options;
  EXPECT_THAT(options.Validate(), HasSubstr("work_dir must be given"));
  options.work_dir = "/tmp/sumo";
  EXPECT_EQ(options.Validate(), "");
  EXPECT_TRUE(options.spread_departures);
  EXPECT_TRUE(options.redecide_diverted);
  options.spawn_limit_s = -1.0;
  EXPECT_EQ(options.Validate(), "spawn_limit_s -1 must be > 0");
  options = SumoPlantOptions{"/tmp/sumo"};
  options.reroute_period_s = 0.0;
  EXPECT_EQ(options.Validate(), "reroute_period_s 0 must be > 0");
}

TEST(SumoPlantOptions, APlantRefusesBadOptionsBeforeItStartsSumo) {
  const test::LoadedScenario<model::NodeModel> ch2("ch2-integrated", test::Ch2Text(10));
  SumoPlantOptions options{test::FreshTempDir() + "/sumo", 1};
  options.spawn_limit_s = 0.0;
  try {
    SumoNodePlant plant(ch2.model, options);
    FAIL() << "bad options accepted";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "SUMO plant options: spawn_limit_s 0 must be > 0");
  }
  EXPECT_FALSE(sumo_bridge::SumoSession::AnyOpen());
  EXPECT_FALSE(std::filesystem::exists(options.work_dir));  // nothing exported
}

// 0.4 carts a step: whole carts at steps 3, 5, 8, 10 (credit 1.2, 1.0, 1.2 + …), 2 carts in 5 steps.
TEST(DeficitCounter, GivesWholeCartsAndCarriesTheFraction) {
  DeficitCounter counter;
  std::vector<int> carts;
  for (int k = 0; k < 10; ++k) carts.push_back(counter.Take(0.4));
  EXPECT_EQ(carts, (std::vector<int>{0, 0, 1, 0, 1, 0, 0, 1, 0, 1}));
  EXPECT_NEAR(counter.credit(), 0.0, 1e-12);
  EXPECT_EQ(counter.Take(2.5), 2);  // more than one at once
  EXPECT_NEAR(counter.credit(), 0.5, 1e-12);
  counter.Reset();
  EXPECT_EQ(counter.credit(), 0.0);
  // Within the tolerance below a whole number counts as that number.
  DeficitCounter almost;
  EXPECT_EQ(almost.Take(3.0 - 1e-12), 3);
  EXPECT_EQ(almost.credit(), 0.0);
}

// 10 m/s, 2.5 m/s², Δt = 0.5 s: 5 m in the step + 20 m to brake + the 1 m margin.
TEST(DecisionZone, IsTheStepsDistancePlusBrakingDistancePlusTheMargin) {
  EXPECT_DOUBLE_EQ(DecisionZoneM(10.0, 2.5, 0.5), 26.0);
  EXPECT_DOUBLE_EQ(DecisionZoneM(10.0, 2.5, 0.0), 21.0);  // only whether it can still stop
  EXPECT_DOUBLE_EQ(DecisionZoneM(0.0, 2.5, 0.5), kDecisionMarginM);
}

TEST(BagLedger, BagsAreTakenOldestFirstAndCountedOnce) {
  BagLedger ledger(2);
  ledger.Add({{0, 0.0, ""}, {1, 0.5, "LH1"}, {0, 1.0, ""}});
  EXPECT_EQ(ledger.Waiting(), 3);
  EXPECT_EQ(ledger.Waiting(0), 2);
  EXPECT_EQ(ledger.Take(0, "cart7"), 0);
  EXPECT_EQ(ledger.Take(1, "cart8"), 1);
  EXPECT_EQ(ledger.Take(1, "cart9"), -1);  // none left
  EXPECT_EQ(ledger.Take(-1, "cart9"), -1);
  EXPECT_EQ(ledger.WaitingInArrivalOrder(), (std::vector<int>{2}));
  ledger.MarkDelivered(1, 4.5);
  EXPECT_EQ(ledger.delivered(), 1);
  EXPECT_EQ(ledger.SystemTimesS(), (std::vector<double>{4.0}));
  EXPECT_EQ(ledger.record(0).cart, "cart7");
  EXPECT_EQ(ledger.record(1).label, "LH1");
}

}  // namespace
}  // namespace bagflow::sumo_plant
