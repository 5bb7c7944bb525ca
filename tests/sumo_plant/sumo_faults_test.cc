// Faults on the SUMO node plant: a capacity drop on a track is realised by admission
// (sumo_plant/sumo_node_plant.cc, SumoNodePlant::RoomOn). Checked against the carts SUMO had on the track,
// rebuilt from traversals.csv. One SumoSession per process at a time.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "co_sim/run.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

using co_sim::RunRequest;
using co_sim::RunResult;
using co_sim::RunScenario;

// The most carts on `track` at once, from the traversals (entries and exits; an exit before an entry at the
// same time).
int MostOnTrack(const std::string& traversals_csv, const std::string& track) {
  std::istringstream in(traversals_csv);
  std::string line;
  std::getline(in, line);  // cart,track,entry_s,exit_s,...
  std::vector<std::pair<double, int>> events;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() < 4 || f[1] != track) continue;
    events.emplace_back(std::stod(f[2]), +1);
    if (!f[3].empty()) events.emplace_back(std::stod(f[3]), -1);
  }
  std::sort(events.begin(), events.end());
  int on = 0, most = 0;
  for (const auto& e : events) most = std::max(most, on += e.second);
  return most;
}

// Runs the scenario `text` (written into `dir`) on SUMO with `controller`; the run directory is dir/run.
RunResult RunOnSumo(const std::string& dir, const std::string& text, const std::string& controller) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << text;
  RunRequest request;
  request.plant = "sumo";
  request.controller = controller;
  request.out_dir = dir + "/run";
  request.plots = false;
  std::string run_dir;
  return RunScenario(network::LoadScenario(path), request, &run_dir);
}

struct Ch2Run {
  RunResult result;
  int most_on_3_4 = 0;
};

Ch2Run RunCh2(const std::string& dir, const std::string& controller, bool drop) {
  std::string text = test::ReadFile(test::ScenarioPath("ch2-integrated"));
  // Track 3-4 (15 m, capacity 9) down to ⌊0.34 × 9⌋ = 3 carts for the whole run.
  if (drop)
    text += "\nfaults:\n  - {kind: capacity_drop, target: \"3-4\", start_s: 0, end_s: 75, factor: 0.34}\n";
  Ch2Run r;
  r.result = RunOnSumo(dir, text, controller);
  r.most_on_3_4 = MostOnTrack(test::ReadFile(dir + "/run/traversals.csv"), "3-4");
  return r;
}

TEST(SumoFaults, CapacityDropKeepsTheTrackWithinItsReducedCapacity) {
  const std::string dir = test::FreshTempDir();
  const Ch2Run open = RunCh2(dir + "/open", "static", false);
  ASSERT_GT(open.most_on_3_4, 3);  // without the drop the static controller puts more carts on it
  const Ch2Run dropped = RunCh2(dir + "/drop", "static", true);
  EXPECT_LE(dropped.most_on_3_4, 3);
  EXPECT_GT(dropped.result.kpi.blocked_flow, open.result.kpi.blocked_flow);  // held back, and counted
  EXPECT_EQ(dropped.result.kpi.collisions.value_or(-1), 0);
  EXPECT_FALSE(dropped.result.kpi.gridlock);
}

TEST(SumoFaults, HoldsTooLateToStopAreCounted) {
  // The chord 11-3 (10 m) is shorter than a cart's braking distance at speed: a cart sent on it towards the
  // reduced 3-4 cannot always be held at its end and drives on; every such refused hold is counted.
  const Ch2Run dropped = RunCh2(test::FreshTempDir(), "ilp", true);
  ASSERT_TRUE(dropped.result.kpi.route_changes_refused.has_value());
  EXPECT_LE(dropped.most_on_3_4, 3 + *dropped.result.kpi.route_changes_refused);
  EXPECT_EQ(dropped.result.kpi.collisions.value_or(-1), 0);
}

// ch4-robust (link view) cut to 400 s, `controller` on SUMO, link 2 (64 m, capacity 48) down to ⌊0.05 × 48⌋ =
// 2 carts when `drop`: the most carts SUMO had on link 2 at once.
int MostOnLink2(const std::string& dir, const std::string& controller, bool drop) {
  std::string text =
      test::Replace(test::ReadFile(test::ScenarioPath("ch4-robust")), "duration_s: 1200", "duration_s: 400");
  if (drop)
    text += "\nfaults:\n  - {kind: capacity_drop, target: \"2\", start_s: 0, end_s: 400, factor: 0.05}\n";
  const RunResult r = RunOnSumo(dir, text, controller);
  EXPECT_EQ(r.kpi.collisions.value_or(-1), 0);
  EXPECT_FALSE(r.kpi.gridlock);
  EXPECT_GT(r.kpi.bags_on_time, 0.0);
  return MostOnTrack(test::ReadFile(dir + "/run/traversals.csv"), "2") -
         (drop ? r.kpi.route_changes_refused.value_or(0) : 0);
}

TEST(SumoFaults, LinkViewCapacityDropKeepsTheLinkWithinItsReducedCapacity) {
  const std::string dir = test::FreshTempDir();
  ASSERT_GT(MostOnLink2(dir + "/open", "static", false), 2);  // 5 without the drop
  EXPECT_LE(MostOnLink2(dir + "/static", "static", true), 2);
  EXPECT_LE(MostOnLink2(dir + "/mpc", "mpc", true), 2);  // the plan may want more there: the plant holds
}

}  // namespace
}  // namespace bagflow::sumo_plant
