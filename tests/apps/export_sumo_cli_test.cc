// `bagflow export-sumo` at the command line: the physics report (docs/sumo-export.md), --no-physics, --json,
// and bad input exiting 2.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

struct ExportCliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

ExportCliRun ExportCli(const std::string& dir, std::vector<std::string> args) {
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI, "export-sumo"};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.output_path = dir + "/cli.log";
  const core::ProcessResult r = core::RunProcess(options);
  return {r.exit_code, test::ReadFile(options.output_path)};
}

TEST(ExportSumoCli, PrintsThePhysicsReport) {
  const std::string dir = test::FreshTempDir();
  const ExportCliRun r = ExportCli(dir, {test::ScenarioPath("ch2-integrated"), "--out", dir + "/net"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // track, length, speed, model and SUMO capacity, diff, junction mean/max, u_max, then the measured flows
  EXPECT_THAT(r.output,
              ContainsRegex("2-3 +15 +10 +9 +9 +\\+0 +[0-9.]+/[0-9.]+ +6.00 +[0-9]\\.[0-9]{2} +[0-9]"));
  EXPECT_THAT(r.output, HasSubstr("at 10 m/s: from standing"));
  EXPECT_THAT(r.output, HasSubstr(dir + "/net/physics"));
}

TEST(ExportSumoCli, NoPhysicsStillPrintsTheCapacities) {
  const std::string dir = test::FreshTempDir();
  const ExportCliRun r =
      ExportCli(dir, {test::ScenarioPath("ch4-robust"), "--out", dir + "/net", "--no-physics"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ContainsRegex("\n  2 +64 +8 +48 +49 +\\+1 "));
  EXPECT_THAT(r.output, HasSubstr("origin link: a bag conveyor"));
  EXPECT_THAT(r.output, HasSubstr("not measured (--no-physics)"));
  EXPECT_THAT(r.output, Not(HasSubstr("m/s: from standing")));
}

TEST(ExportSumoCli, JsonHasEveryTrack) {
  const std::string dir = test::FreshTempDir();
  const ExportCliRun r =
      ExportCli(dir, {test::ScenarioPath("ch2-integrated"), dir + "/net", "--no-physics", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["scenario"], "ch2-integrated");
  EXPECT_FALSE(j["measured"].get<bool>());
  ASSERT_EQ(j["tracks"].size(), 10u);
  EXPECT_EQ(j["tracks"][0]["sumo_capacity_carts"], 9);
  EXPECT_TRUE(j["tracks"][0]["saturation_from_standing_carts_per_s"].is_null());
}

TEST(ExportSumoCli, BadFlagsExit2) {
  const std::string dir = test::FreshTempDir();
  const std::string ch2 = test::ScenarioPath("ch2-integrated");
  EXPECT_EQ(ExportCli(dir, {ch2, "--out", dir + "/net", "--no-such-flag"}).exit_code, 2);
  const ExportCliRun no_dir = ExportCli(dir, {ch2});
  EXPECT_EQ(no_dir.exit_code, 2);
  EXPECT_THAT(no_dir.output, HasSubstr("an output directory is required"));
  const ExportCliRun two = ExportCli(dir, {ch2, dir + "/a", "--out", dir + "/b"});
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_THAT(two.output, HasSubstr("two output directories"));
  EXPECT_EQ(ExportCli(dir, {ch2, "--out", dir + "/net", "--lane-width-m", "wide"}).exit_code, 2);
}

}  // namespace
}  // namespace bagflow
