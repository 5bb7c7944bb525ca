// bagflow compare (docs/outputs.md, "compare.csv"): rows per combination and compare.csv's exact header,
// Table 4.61's layout.
#include "studies/compare.h"

#include <gtest/gtest.h>

#include "co_sim/outputs.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::studies {
namespace {

using co_sim::CsvNumber;
using co_sim::ParseCsv;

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
                                             "on_time_share_U2",
                                             "normalised_demand",
                                             "closed_loop_cost_normalised",
                                             "warmup_s",
                                             "on_time_share_after_warmup",
                                             "controller_cost"};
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
  // The extension: nominal demand is 1 of itself; costs over the first controller's (soa: no `mpc` row).
  EXPECT_EQ(csv[1][19], "1");
  EXPECT_EQ(csv[1][20], "1");
  EXPECT_EQ(csv[2][20],
            CsvNumber(*rows[1].result.kpi.closed_loop_cost / *rows[0].result.kpi.closed_loop_cost));
  // No warm-up: the after-warm-up share is the on-time share.
  EXPECT_EQ(csv[1][21], "0");
  EXPECT_EQ(csv[1][22], csv[1][8]);
}

// `compare` takes vlp as an MPC: one row per horizon, no iterations.
TEST(Compare, VlpHasOneRowPerHorizon) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch3-single-od"));
  CompareRequest r;
  r.controllers = {"vlp"};
  r.horizons = {6, 12};
  r.ilp_iterations = {2, 4};
  r.out_dir = "DIR";
  const std::vector<CompareRow> rows = CompareRows(s, r);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "vlp-np6");
  EXPECT_EQ(rows[1].name, "vlp-np12");
  EXPECT_EQ(rows[1].horizon, 12);
}

CompareRow FakeRow(const std::string& controller, const std::string& disturbance, double bags, double cost,
                   double loss, int fallbacks) {
  CompareRow row;
  row.controller = controller;
  row.disturbance = disturbance;
  row.horizon = 25;
  row.result.kpi.bags_total = bags;
  row.result.kpi.closed_loop_cost = cost;
  row.result.kpi.loss_share = loss;
  row.result.kpi.fallbacks = fallbacks;
  return row;
}

// Table 4.61's layout: per disturbance its normalised demand, loss [%] and the closed-loop cost over MPC's.
TEST(Compare, RobustnessTableNormalisesByMpc) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch4-robust"));
  std::vector<CompareRow> rows = {
      FakeRow("tb-mpc", "nominal", 354, 90, 0, 0), FakeRow("mpc", "nominal", 354, 100, 0, 0),
      FakeRow("tb-mpc", "V", 431.88, 150, 0.003, 2), FakeRow("mpc", "V", 431.88, 200, 0.0069, 0)};
  FillNormalisedColumns(s, &rows);
  EXPECT_EQ(ReferenceController(rows), "mpc");
  EXPECT_NEAR(*rows[0].normalised_demand, 1.0, 1e-12);  // docs/design.md, "ch4-robust": 354 nominal bags
  EXPECT_NEAR(*rows[2].normalised_demand, 1.22, 1e-12);
  EXPECT_NEAR(*rows[0].cost_normalised, 0.9, 1e-12);
  EXPECT_NEAR(*rows[1].cost_normalised, 1.0, 1e-12);
  EXPECT_NEAR(*rows[2].cost_normalised, 0.75, 1e-12);
  const std::string t = RobustnessTable(rows);
  EXPECT_NE(t.find("Scenario V"), std::string::npos) << t;
  EXPECT_NE(t.find("1.22"), std::string::npos) << t;
  EXPECT_NE(t.find("0.69"), std::string::npos) << t;  // MPC's loss in %
  EXPECT_NE(t.find("0.75"), std::string::npos) << t;
  const std::string header = t.substr(0, t.find('\n'));
  EXPECT_LT(header.find("TB-MPC"), header.rfind(" MPC")) << t;  // columns in the order given
  CompareRequest r;
  r.controllers = {"mpc"};
  r.out_dir = "DIR";
  EXPECT_FALSE(UsesRobustnessTable(s, r));
  r.disturbances = {"nominal", "V"};
  EXPECT_TRUE(UsesRobustnessTable(s, r));
  EXPECT_EQ(CompareRows(s, r).back().name, "mpc-np25-V");
}

}  // namespace
}  // namespace bagflow::studies
