// The bagflow CLI end to end: exit codes (0 ok, 1 runtime failure, 2 bad input) and messages.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_node.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

using test::CliRun;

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
  return test::Bagflow(args, log);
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
  EXPECT_THAT(r.output, HasSubstr("bad.yaml: time: dt_s -1 s must be in [0.001, 3600] s"));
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

// Bad command-line numbers and names: exit 2 and a message naming the command, the option, the value and
// the rule.
struct BadArgs {
  std::vector<std::string> args;
  std::string message;
};

TEST(Cli, BadNumbersAndNamesAreRefusedWithTheirRule) {
  const std::string ch2 = test::ScenarioPath("ch2-integrated");
  const std::vector<BadArgs> cases = {
      {{"run", ch2, "--plant", "flow", "--seed", "-1"},
       "bagflow run: --seed '-1' must be in [0, 2147483647]"},
      {{"run", ch2, "--plant", "flow", "--seed", "abc"}, "bagflow run: --seed 'abc' is not an integer"},
      {{"run", ch2, "--plant", "flow", "--horizon", "0"}, "bagflow run: --horizon '0' must be in [1, 1000]"},
      {{"run", ch2, "--plant", "flow", "--horizon", "100000"},
       "bagflow run: --horizon '100000' must be in [1, 1000]"},
      {{"run", ch2, "--plant", "flow", "--ilp-iterations", "0"},
       "bagflow run: --ilp-iterations '0' must be in [1, 100]"},
      {{"run", ch2, "--plant", "flow", "--out", ""}, "bagflow run: --out '' is empty"},
      {{"compare", ch2, "--controllers", "", "--out", TestDir() + "/c"},
       "bagflow compare: --controllers: an empty name in the list"},
      {{"compare", ch2, "--controllers", "soa,,lp", "--out", TestDir() + "/c"},
       "bagflow compare: --controllers: an empty name in the list"},
      {{"compare", ch2, "--controllers", "soa", "--horizons", "0", "--out", TestDir() + "/c"},
       "bagflow compare: --horizons '0' must be in [1, 1000]"},
  };
  for (const BadArgs& c : cases) {
    const CliRun r = Cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message));
    EXPECT_LT(r.output.size(), 600u) << r.output;
  }
}

TEST(Cli, SynthL2RefusesAnEntryBeyondItsRange) {
  const std::string data = std::string(BAGFLOW_SOURCE_DIR) + "/tests/data/l2-4x4/";
  const std::string a =
      WriteFile("A.csv", "1e308,0.4,0.7,0.2\n0.4,0.4,0.7,0.9\n0.9,0.7,0.8,0.6\n0.7,0.8,0.4,0.6\n");
  const CliRun r = Cli({"synth-l2", "--A", a, "--B1", data + "B1.csv", "--B2", data + "B2.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("A.csv: row 1, column 1: 1e308 must be in [-1e12, 1e12]"));
}

TEST(Cli, ADirectoryIsNotACsv) {
  const std::string data = std::string(BAGFLOW_SOURCE_DIR) + "/tests/data/l2-4x4/";
  const CliRun r = Cli({"reach", "--A", TestDir(), "--b", data + "B2.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(TestDir() + ": is a directory, not a matrix CSV"));
}

TEST(Cli, ValidateRefusesADuplicateKeyWithExitCode2) {
  const std::string path =
      WriteFile("twice.yaml", "view: node\ntime: {dt_s: 0.5, dt_s: -1, duration_s: 1}\n");
  const CliRun r = Cli({"validate", path});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("twice.yaml: line 2: time.dt_s: the key is given twice in one map"));
}

TEST(Cli, DiagnoseOfARunWithoutPredictionsExits2NamingTheFile) {
  const std::string scenario = WriteFile("tiny.yaml", test::kTinyNode);
  const std::string out = TestDir() + "/static";
  ASSERT_EQ(Cli({"run", scenario, "--plant", "flow", "--controller", "static", "--no-plots", "--out", out})
                .exit_code,
            0);
  const CliRun r = Cli({"diagnose", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr(out + "/predictions.csv: missing"));
}

TEST(Cli, DiagnoseOfAnMpcRunPrintsItsTable) {
  const std::string scenario = WriteFile("tiny.yaml", test::kTinyNode);
  const std::string out = TestDir() + "/lp";
  ASSERT_EQ(
      Cli({"run", scenario, "--plant", "flow", "--controller", "lp", "--no-plots", "--out", out}).exit_code,
      0);
  const CliRun r = Cli({"diagnose", out, "--gnuplot", ""});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("prediction error, k = 1"));
  EXPECT_TRUE(std::filesystem::is_regular_file(out + "/diagnose.csv"));
}

}  // namespace
}  // namespace bagflow
