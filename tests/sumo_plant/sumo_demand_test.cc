// Bag manifests and Poisson arrivals on the SUMO plant (sumo_plant/bag_release.h): whole ch2-integrated runs
// through RunScenario, as `bagflow run` makes them. One SumoSession per process at a time.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "co_sim/run.h"
#include "network/scenario_loader.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

using co_sim::RunRequest;
using co_sim::RunResult;
using co_sim::RunScenario;

// ch2-integrated with its demand section replaced by `demand` (YAML lines), written into `dir`.
network::Scenario Ch2WithDemand(const std::string& dir, const std::string& demand) {
  std::string text = test::ReadFile(test::ScenarioPath("ch2-integrated"));
  const std::size_t from = text.find("demand:");
  const std::size_t to = text.find("controller:");
  text = text.substr(0, from) + demand + "\n" + text.substr(to);
  const std::string path = dir + "/ch2.yaml";
  std::ofstream(path) << text;
  return network::LoadScenario(path);
}

RunResult RunStatic(const network::Scenario& s, const std::string& out, int seed) {
  RunRequest request;
  request.plant = "sumo";
  request.controller = "static";
  request.out_dir = out;
  request.seed = seed;
  request.plots = false;
  std::string dir;
  return RunScenario(s, request, &dir);
}

TEST(SumoDemand, ManifestBagsKeepTheirIdsAndTimes) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/bags.csv") << "bag_id,arrival_s,origin,destination\n"
                                      "LH400-001,0.0,L1,U1\nLH400-002,1.3,L1,U1\nKL1234-01,2.05,L2,U2\n";
  const network::Scenario s = Ch2WithDemand(dir, "demand:\n  manifest: bags.csv\n");
  const RunResult result = RunStatic(s, dir + "/run", 1);
  EXPECT_DOUBLE_EQ(result.kpi.bags_total, 3.0);
  const std::string bags = test::ReadFile(dir + "/run/bags.csv");
  EXPECT_NE(bags.find("\nLH400-001,L1,U1,0,"), std::string::npos) << bags;
  EXPECT_NE(bags.find("\nLH400-002,L1,U1,1.3,"), std::string::npos) << bags;
  EXPECT_NE(bags.find("\nKL1234-01,L2,U2,2.05,"), std::string::npos) << bags;
}

TEST(SumoDemand, PoissonArrivalsFollowTheSeedAndEveryBagIsAccountedFor) {
  const std::string dir = test::FreshTempDir();
  const std::string rates = test::ReadFile(test::ScenarioPath("ch2-integrated"));
  const std::string demand =
      "demand:\n  poisson: true\n" +
      rates.substr(rates.find("  rates:"), rates.find("controller:") - rates.find("  rates:"));
  const network::Scenario s = Ch2WithDemand(dir, demand);
  const RunResult a = RunStatic(s, dir + "/a", 1);
  const RunResult b = RunStatic(s, dir + "/b", 1);
  const RunResult c = RunStatic(s, dir + "/c", 2);
  EXPECT_EQ(test::ReadFile(dir + "/a/bags.csv"), test::ReadFile(dir + "/b/bags.csv"));
  EXPECT_NE(test::ReadFile(dir + "/a/bags.csv"), test::ReadFile(dir + "/c/bags.csv"));
  for (const RunResult* r : {&a, &c}) {
    // 95 bags expected: a Poisson total within 5 standard deviations.
    EXPECT_NEAR(r->kpi.bags_total, 95.0, 5.0 * std::sqrt(95.0));
    EXPECT_DOUBLE_EQ(r->kpi.bags_total,
                     r->kpi.bags_on_time + r->kpi.bags_early + r->kpi.bags_late + r->kpi.bags_undelivered);
  }
}

}  // namespace
}  // namespace bagflow::sumo_plant
