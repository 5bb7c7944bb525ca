// The bagflow CLI end to end: exit codes (0 ok, 1 runtime failure, 2 bad input) and messages.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// The directory of the running test, made fresh by the first call of the test.
const std::string& TestDir() {
  static std::string dir, test_name;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  if (name != test_name) {
    test_name = name;
    dir = test::FreshTempDir();
  }
  return dir;
}

CliRun Cli(std::vector<std::string> args) {
  static int run = 0;
  const std::string log = TestDir() + "/cli-" + std::to_string(++run) + ".log";
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.output_path = log;
  const core::ProcessResult r = core::RunProcess(options);
  return {r.exit_code, test::ReadFile(log)};
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TestDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Cli, ValidatePrintsTheSummary) {
  const CliRun r = Cli({"validate", test::ScenarioPath("ch2-integrated")});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("view        node"));
  EXPECT_THAT(r.output, HasSubstr("tracks      10 (total length 130 m)"));
  EXPECT_THAT(r.output, HasSubstr("fleet       159 carts"));
  EXPECT_THAT(r.output, ::testing::ContainsRegex("L1 +U1 +8 +4"));
}

TEST(Cli, ValidateRejectsABadScenarioWithExitCode2) {
  const std::string path = WriteFile("bad.yaml", "view: node\ntime: {dt_s: -1, duration_s: 1}\n");
  const CliRun r = Cli({"validate", path});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad.yaml: time: dt_s -1 s must be > 0"));
}

TEST(Cli, MissingScenarioIsBadInput) {
  const CliRun r = Cli({"validate", "/nonexistent/scenario.yaml"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/scenario.yaml: cannot open the scenario file"));
}

TEST(Cli, UnknownFlagsAndMissingSubcommandAreBadInput) {
  EXPECT_EQ(Cli({"validate", "--bogus", "x"}).exit_code, 2);
  EXPECT_EQ(Cli({}).exit_code, 2);
  EXPECT_EQ(Cli({"no-such-command"}).exit_code, 2);
  const CliRun help = Cli({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("validate"));
}

TEST(Cli, ExportSumoWritesTheNetwork) {
  const std::string dir = TestDir() + "/net";
  const CliRun r = Cli({"export-sumo", test::ScenarioPath("ch4-robust"), dir});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/ch4-robust.sumocfg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/ch4-robust.net.xml"));
  EXPECT_THAT(r.output, HasSubstr("26"));
}

TEST(Cli, ExportSumoRefusesTheVerticalView) {
  const CliRun r = Cli({"export-sumo", test::ScenarioPath("ch3-single-od"), TestDir() + "/net"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("export-sumo needs the node or link view"));
}

TEST(Cli, UnwritableOutputIsARuntimeFailure) {
  const CliRun r =
      Cli({"export-sumo", test::ScenarioPath("ch2-integrated"), "/proc/bagflow-cannot-write-here"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
}

TEST(Cli, RunOnTheFlowPlantPrintsKpisAndWritesTheRunDirectory) {
  const std::string dir = TestDir() + "/run";
  const CliRun r = Cli({"run", test::ScenarioPath("ch2-integrated"), "--plant", "flow", "--controller",
                        "static", "--out", dir, "--no-plots"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bags_total               95"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/timeseries.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/controller.csv"));
}

TEST(Cli, RunRejectsBadArgumentsWithExitCode2) {
  const std::string ch2 = test::ScenarioPath("ch2-integrated");
  EXPECT_EQ(Cli({"run", ch2, "--plant", "water"}).exit_code, 2);
  EXPECT_EQ(Cli({"run", ch2, "--plant", "flow", "--controller", "magic"}).exit_code, 2);
  EXPECT_EQ(Cli({"run", ch2, "--plant", "flow", "--seed", "-3"}).exit_code, 2);
  EXPECT_EQ(Cli({"run", ch2, "--plant", "flow", "--disturbance", "IX"}).exit_code, 2);
  EXPECT_EQ(Cli({"run", ch2, "--plant", "flow", "--horizon", "x"}).exit_code, 2);
  const CliRun vertical = Cli({"run", test::ScenarioPath("ch3-single-od"), "--controller", "soa"});
  EXPECT_EQ(vertical.exit_code, 2);
  EXPECT_THAT(vertical.output, HasSubstr("not available for the vertical view"));
}

TEST(Cli, ReportNeedsARunDirectory) {
  const CliRun r = Cli({"report", TestDir()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("summary.json"));
}

}  // namespace
}  // namespace bagflow
