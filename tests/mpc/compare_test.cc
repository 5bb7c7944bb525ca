// bagflow compare (issue 5, SPEC §9): rows per combination and compare.csv's exact header.
#include "co_sim/compare.h"

#include <gtest/gtest.h>

#include "co_sim/outputs.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::co_sim {
namespace {

TEST(Compare, RowsPerCombinationThatApplies) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  CompareRequest r;
  r.controllers = {"soa", "lp", "ilp"};
  r.horizons = {2, 4};
  r.ilp_iterations = {2, 6};
  r.out_dir = "DIR";
  std::vector<std::string> names;
  for (const CompareRow& row : CompareRows(s, r)) names.push_back(row.name);
  EXPECT_EQ(names, (std::vector<std::string>{"soa", "lp-np2", "lp-np4", "ilp-np2-it2", "ilp-np2-it6",
                                             "ilp-np4-it2", "ilp-np4-it6"}));
  r.out_dir = "";
  EXPECT_EQ(r.Validate(), "--out DIR is required");
}

TEST(Compare, CsvHeaderIsExactlySpecSection9) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  CompareRequest r;
  r.controllers = {"soa", "lp"};
  r.horizons = {2};
  r.out_dir = test::FreshTempDir();
  const std::vector<CompareRow> rows = RunCompare(s, r);
  const auto csv = ParseCsv(test::ReadFile(r.out_dir + "/compare.csv"), "compare.csv");
  ASSERT_EQ(csv.size(), 3u);
  const std::vector<std::string> expected = {"scenario",
                                             "plant",
                                             "controller",
                                             "horizon",
                                             "iterations",
                                             "disturbance",
                                             "seed",
                                             "closed_loop_cost",
                                             "on_time_share",
                                             "loss_share",
                                             "controller_ms_min",
                                             "controller_ms_median",
                                             "controller_ms_mean",
                                             "controller_ms_p95",
                                             "controller_ms_max",
                                             "fallbacks",
                                             "run_dir",
                                             "on_time_share_U1",
                                             "on_time_share_U2"};
  EXPECT_EQ(csv[0], expected);
  EXPECT_EQ(csv[1][2], "soa");
  EXPECT_EQ(csv[1][3], "");  // no horizon
  EXPECT_EQ(csv[1][4], "");
  EXPECT_EQ(csv[1][5], "nominal");
  EXPECT_EQ(csv[2][2], "lp");
  EXPECT_EQ(csv[2][3], "2");
  EXPECT_EQ(csv[2][4], "1");
  EXPECT_EQ(csv[2][16], r.out_dir + "/lp-np2");
  EXPECT_FALSE(test::ReadFile(r.out_dir + "/lp-np2/summary.json").empty());
}

}  // namespace
}  // namespace bagflow::co_sim
