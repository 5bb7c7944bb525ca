// `bagflow stress` and relative output directories at the command line: a small study end to end on the
// flow plant (the files and their rows), bad input exiting 2, and plots drawn under a relative --out.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"

namespace bagflow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test::CliIn;
using test::CliRun;

std::size_t LineCount(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

TEST(StressCli, ASmallStudyWritesOneRowPerRunAndPerController) {
  const std::string dir = test::FreshTempDir();
  const CliRun r = CliIn(dir, {"stress", test::ScenarioPath("ch2-integrated"), "--controllers", "static,soa",
                               "--demand-factors", "0.5,1", "--fleet-factors", "0.5", "--out", "study"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("[6/6]"));  // progress on stderr, one line per run
  EXPECT_THAT(r.output, HasSubstr("capacity"));
  const std::string csv = test::ReadFile(dir + "/study/stress.csv");
  EXPECT_EQ(LineCount(csv), 1u + 2u * 2u + 2u * 1u) << csv;
  EXPECT_THAT(csv, HasSubstr("ch2-integrated,flow,soa,demand,1,1,159,ran,completed,"));
  EXPECT_EQ(LineCount(test::ReadFile(dir + "/study/capacity.csv")), 1u + 2u);
  EXPECT_EQ(LineCount(test::ReadFile(dir + "/study/runs.csv")), 1u + 6u);
  EXPECT_TRUE(fs::is_regular_file(dir + "/study/stress_demand.png")) << r.output;  // relative --out
  EXPECT_TRUE(fs::is_regular_file(dir + "/study/stress_fleet.png"));
  EXPECT_TRUE(fs::is_regular_file(dir + "/study/runs/soa-f0.5/summary.json"));

  const CliRun again =
      CliIn(dir, {"stress", test::ScenarioPath("ch2-integrated"), "--controllers", "static,soa",
                  "--demand-factors", "0.5,1", "--fleet-factors", "0.5", "--out", "study", "--no-plots"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("resumed"));  // the finished runs are not run again
}

TEST(StressCli, BadInputExits2BeforeAnyRun) {
  const std::string dir = test::FreshTempDir();
  const std::string ch2 = test::ScenarioPath("ch2-integrated");
  CliRun r = CliIn(dir, {"stress", ch2, "--controllers", "nosuch", "--out", "s"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("controller 'nosuch' is not available"));
  r = CliIn(dir, {"stress", ch2, "--controllers", "soa", "--demand-factors", "2:1:0.5", "--out", "s"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("below the start"));
  EXPECT_FALSE(fs::exists(dir + "/s/runs"));
}

TEST(RunCli, PlotsAreDrawnUnderARelativeOut) {
  const std::string dir = test::FreshTempDir();
  const CliRun r = CliIn(dir, {"run", test::ScenarioPath("ch2-integrated"), "--plant", "flow", "--controller",
                               "soa", "--out", "runs/rel"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bool png = false;
  for (const auto& e : fs::directory_iterator(dir + "/runs/rel")) png = png || e.path().extension() == ".png";
  EXPECT_TRUE(png) << r.output;
}

TEST(RunCli, ScenarioOverridesAreEchoedInTheSummary) {
  const std::string dir = test::FreshTempDir();
  const CliRun r = CliIn(dir, {"run", test::ScenarioPath("ch2-integrated"), "--plant", "flow", "--controller",
                               "soa", "--out", "o", "--no-plots", "--demand-factor", "1.5"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(test::ReadFile(dir + "/o/summary.json"), HasSubstr("\"demand_factor\": 1.5"));
  const CliRun plain = CliIn(dir, {"run", test::ScenarioPath("ch2-integrated"), "--plant", "flow",
                                   "--controller", "soa", "--out", "p", "--no-plots"});
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_THAT(test::ReadFile(dir + "/p/summary.json"), ::testing::Not(HasSubstr("scenario_overrides")));
}

}  // namespace
}  // namespace bagflow
