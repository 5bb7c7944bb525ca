// Whole runs on the SUMO plants through co_sim's RunScenario, as `bagflow run` makes them: reproducible
// outputs, a summary.json that validates, and the sumo-reroute baseline. One SumoSession per process at a
// time.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "co_sim/run.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/co_sim/schema_check.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

using co_sim::RunRequest;
using co_sim::RunResult;
using co_sim::RunScenario;
using co_sim::ValidateAgainstSchema;
using co_sim::Validation;
using test::Ch2Text;
using test::Ch4Text;

// Runs `controller` on the SUMO plant twice, into dir/run0 and dir/run1, and checks each run's accounts:
// every bag counted, no collision, no fleet violation. The runs' outputs are read from the directories.
void RunTwiceOnSumo(const network::Scenario& s, const std::string& controller, const std::string& dir,
                    std::vector<RunResult>* runs) {
  for (int run = 0; run < 2; ++run) {
    RunRequest request;
    request.plant = "sumo";
    request.controller = controller;
    request.out_dir = dir + "/run" + std::to_string(run);
    request.plots = false;
    const RunResult r = RunScenario(s, request, nullptr);
    EXPECT_EQ(r.plant, "sumo");
    EXPECT_EQ(r.kpi.bags_total, r.kpi.bags_delivered + r.kpi.bags_undelivered);
    ASSERT_TRUE(r.kpi.collisions.has_value());
    EXPECT_EQ(*r.kpi.collisions, 0);
    EXPECT_EQ(r.kpi.fleet_violations, 0);
    runs->push_back(r);
  }
}

TEST(SumoNodePlant, BagsCsvIsDeterministicAndSummaryValidates) {
  const std::string dir = test::FreshTempDir();
  const network::Scenario s =
      network::LoadScenarioFromString(Ch2Text(60), test::ScenarioPath("ch2-integrated"));
  std::vector<RunResult> runs;
  RunTwiceOnSumo(s, "static", dir, &runs);
  if (HasFatalFailure()) return;
  const std::string bags[2] = {test::ReadFile(dir + "/run0/bags.csv"),
                               test::ReadFile(dir + "/run1/bags.csv")};
  EXPECT_THAT(bags[0], ::testing::StartsWith("bag,origin,destination,arrival_s"));
  EXPECT_EQ(bags[0], bags[1]);
  const Validation v = ValidateAgainstSchema(test::ReadFile(dir + "/run0/summary.json"), dir, "summary");
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

TEST(SumoLinkPlant, RunIsDeterministicAndSummaryValidates) {
  const std::string dir = test::FreshTempDir();
  const network::Scenario s = network::LoadScenarioFromString(Ch4Text(300), test::ScenarioPath("ch4-robust"));
  std::vector<RunResult> runs;
  RunTwiceOnSumo(s, "soa", dir, &runs);
  if (HasFatalFailure()) return;
  for (const RunResult& r : runs) EXPECT_FALSE(r.kpi.gridlock);
  EXPECT_EQ(test::ReadFile(dir + "/run0/bags.csv"), test::ReadFile(dir + "/run1/bags.csv"));
  EXPECT_EQ(test::ReadFile(dir + "/run0/timeseries.csv"), test::ReadFile(dir + "/run1/timeseries.csv"));
  const Validation v = ValidateAgainstSchema(test::ReadFile(dir + "/run0/summary.json"), dir, "summary");
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

// sumo-reroute: the static controller's stations, SUMO's rerouting device for the tracks. The plant makes
// no route change of its own, so nothing of ours is refused; it needs the SUMO plant.
TEST(SumoReroute, RunsOnSumoOnlyAndMakesNoRouteChangesOfItsOwn) {
  const network::Scenario s = network::LoadScenarioFromString(Ch4Text(300), test::ScenarioPath("ch4-robust"));
  RunRequest request;
  request.plant = "sumo";
  request.controller = "sumo-reroute";
  request.out_dir = test::FreshTempDir();
  request.plots = false;
  const RunResult r = RunScenario(s, request, nullptr);
  EXPECT_EQ(r.controller, "sumo-reroute");
  EXPECT_EQ(r.kpi.bags_total, r.kpi.bags_delivered + r.kpi.bags_undelivered);
  EXPECT_GT(r.kpi.bags_delivered, 0.0);
  EXPECT_EQ(r.kpi.route_changes_refused.value_or(-1), 0);
  EXPECT_EQ(r.kpi.collisions.value_or(-1), 0);
  EXPECT_EQ(r.kpi.fleet_violations, 0);
  // Carts pass the EBS link without storing: no bag has an EBS time (bags.csv column 7).
  const std::string bags = test::ReadFile(request.out_dir + "/bags.csv");
  std::istringstream lines(bags);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 7u);
    EXPECT_EQ(f[6], "") << line;
  }
  request.plant = "flow";
  EXPECT_THROW(RunScenario(s, request, nullptr), core::InputError);
}

}  // namespace
}  // namespace bagflow::sumo_plant
