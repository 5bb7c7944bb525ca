// The capacity study (studies/stress.h): the factor ranges, the runs it builds, the capacity rule and the
// shape of stress.csv and capacity.csv.
#include "studies/stress.h"

#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/outputs.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::studies {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

std::size_t Fields(const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; }

TEST(ParseFactors, RangesAndLists) {
  EXPECT_THAT(ParseFactors("0.5:1.0:0.1", "--f"), ElementsAre(0.5, 0.6, 0.7, 0.8, 0.9, 1.0));
  EXPECT_THAT(ParseFactors("1:1:0.5", "--f"), ElementsAre(1.0));
  EXPECT_THAT(ParseFactors("0.5,2", "--f"), ElementsAre(0.5, 2.0));
  EXPECT_THAT([] { ParseFactors("1:0.5:0.1", "--f"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("below the start")));
  EXPECT_THAT([] { ParseFactors("0.5:1:0", "--f"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("step 0 must be > 0")));
  EXPECT_THAT([] { ParseFactors("0,1", "--f"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("factor 0 must be > 0")));
  EXPECT_THAT([] { ParseFactors("x", "--f"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("'x' is not a number")));
}

// A point of the study as it comes back from a run with the given KPIs.
StressPoint Point(const std::string& controller, const std::string& curve, double demand, double fleet_factor,
                  int fleet, double on_time, double throughput) {
  StressPoint p;
  p.controller = controller;
  p.curve = curve;
  p.demand_factor = demand;
  p.fleet_factor = fleet_factor;
  p.fleet = fleet;
  p.record.name = controller + "-" + curve;
  p.record.state = PoolRunState::kRan;
  co_sim::RunResult r;
  r.kpi.on_time_share = on_time;
  r.kpi.loss_share = 1.0 - on_time;
  r.kpi.throughput_bags_per_h = throughput;
  r.kpi.bags_total = 100;
  p.record.summary = r;
  p.on_time_share = on_time;
  p.loss_share = 1.0 - on_time;
  p.throughput_bags_per_h = throughput;
  return p;
}

TEST(StressCapacities, FirstDropBelow95PercentOfTheFirstFactor) {
  const std::vector<StressPoint> points = {
      Point("soa", "demand", 0.5, 1, 10, 1.00, 100),  Point("soa", "demand", 1.0, 1, 10, 0.96, 200),
      Point("soa", "demand", 1.5, 1, 10, 0.90, 250),  Point("soa", "demand", 2.0, 1, 10, 0.99, 240),
      Point("soa", "fleet", 1.0, 0.5, 5, 0.50, 100),  Point("soa", "fleet", 1.0, 1.0, 10, 0.96, 200),
      Point("soa", "fleet", 1.0, 1.5, 15, 0.98, 200), Point("static", "demand", 0.5, 1, 10, 0.8, 90),
      Point("static", "demand", 1.0, 1, 10, 0.79, 95)};
  const std::vector<StressCapacity> caps = StressCapacities(points);
  ASSERT_EQ(caps.size(), 2u);
  EXPECT_EQ(caps[0].controller, "soa");
  EXPECT_DOUBLE_EQ(*caps[0].reference_on_time_share, 1.0);
  EXPECT_DOUBLE_EQ(*caps[0].capacity_demand_factor, 1.5);  // the first below 0.95, not the recovery after
  // 0.96 → 0.90 crosses 0.95 a sixth of the way: 1.0 + 0.5 / 6.
  EXPECT_NEAR(*caps[0].capacity_interpolated, 1.0 + 0.5 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(*caps[0].saturation_throughput_bags_per_h, 250);
  EXPECT_DOUBLE_EQ(*caps[0].saturation_demand_factor, 1.5);
  EXPECT_EQ(*caps[0].fleet_95, 10);                          // 0.96 ≥ 0.95 × 0.98
  EXPECT_FALSE(caps[1].capacity_demand_factor.has_value());  // 0.79 ≥ 0.95 × 0.8: none in the range
  EXPECT_FALSE(caps[1].fleet_95.has_value());
}

TEST(StressCsv, OneRowPerRunAndOneColumnPerHeaderField) {
  network::Scenario scenario;
  scenario.name = "s";
  std::vector<StressPoint> points = {Point("soa", "demand", 0.5, 1, 10, 1.0, 100),
                                     Point("soa", "fleet", 1.0, 0.5, 5, 0.5, 80)};
  points[1].record.summary.reset();  // a failed run: empty KPI fields
  points[1].on_time_share.reset();
  points[1].loss_share.reset();
  points[1].throughput_bags_per_h.reset();
  points[1].record.state = PoolRunState::kFailed;
  const std::vector<std::string> lines = Lines(StressCsv(scenario, "flow", points));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(
      lines[0],
      "scenario,plant,controller,curve,demand_factor,fleet_factor,fleet,state,status,bags_total,"
      "bags_delivered,on_time_share,loss_share,throughput_bags_per_h,delay_s,system_time_mean_s,gridlock,"
      "run_dir");
  for (const std::string& line : lines) EXPECT_EQ(Fields(line), Fields(lines[0])) << line;
  EXPECT_THAT(lines[1], HasSubstr("s,flow,soa,demand,0.5,1,10,ran,completed,100,"));
  EXPECT_THAT(lines[2], HasSubstr("s,flow,soa,fleet,1,0.5,5,failed,,,,,,,"));

  const std::vector<std::string> cap = Lines(CapacityCsv(scenario, "flow", StressCapacities(points)));
  ASSERT_EQ(cap.size(), 2u);
  EXPECT_EQ(Fields(cap[1]), Fields(cap[0]));
  EXPECT_THAT(cap[0], HasSubstr("capacity_demand_factor"));
}

TEST(StressPoints, OneBagflowRunPerControllerAndFactor) {
  const network::Scenario scenario = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  StressRequest request;
  request.scenario_path = "x.yaml";
  request.controllers = {"static", "soa"};
  request.demand_factors = {0.5, 1.0, 1.5};
  request.fleet_factors = {0.5, 1.0};
  request.out_dir = "out";
  const std::vector<StressPoint> points = StressPoints(scenario, request);
  ASSERT_EQ(points.size(), 2u * 3u + 2u * 2u);
  EXPECT_EQ(points[0].record.name, "static-d0.5");
  EXPECT_EQ(points[0].record.run_dir, "out/runs/static-d0.5");
  EXPECT_EQ(points[6].curve, "fleet");
  EXPECT_EQ(points[6].record.name, "static-f0.5");
  EXPECT_EQ(points[7].fleet, scenario.carts.fleet);
  EXPECT_LT(points[6].fleet, scenario.carts.fleet);
}

}  // namespace
}  // namespace bagflow::studies
