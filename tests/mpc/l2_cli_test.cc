// `bagflow synth-l2` and `bagflow two-level-study` end to end: the 4×4 example's numbers and sweep, and bad
// input (a missing file, a bad CSV entry, non-conforming dimensions, a bad range) exiting 2 with a message
// naming the file, the entry and the rule.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

using test::CliRun;

class L2Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::FreshTempDir();
    a_ = Write("a.csv",
               "0.1514,0.4377,0.7293,0.1839\n0.3958,0.3999,0.7521,0.9368\n0.9720,0.7636,0.8323,0.6137\n"
               "0.7718,0.8639,0.4821,0.6050\n");
    b1_ = Write("b1.csv", "0\n0\n-0.5881\n0.2487\n");
    b2_ = Write("b2.csv", "0.6954\n-0.2837\n-0.9723\n0.6086\n");
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  CliRun Cli(std::vector<std::string> args) {
    return test::Bagflow(args, dir_ + "/cli-" + std::to_string(++runs_) + ".log");
  }
  std::string dir_, a_, b1_, b2_;
  int runs_ = 0;
};

TEST_F(L2Cli, ThesisExamplePrintsGammaKAndTheCheck) {
  const CliRun r = Cli({"synth-l2", "--A", a_, "--B1", b1_, "--B2", b2_, "--c-gamma", "40"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gamma                  10.05"));
  EXPECT_THAT(r.output, HasSubstr("lambda_max(gamma Q)"));
  EXPECT_THAT(r.output, HasSubstr("K = Y Q^-1 (1 x 4)"));
  EXPECT_THAT(r.output, HasSubstr("<= 0, holds"));
}

TEST_F(L2Cli, SweepJsonIsMonotoneAndDrawsThePlot) {
  const std::string png = dir_ + "/tradeoff.png";
  const CliRun r = Cli({"synth-l2", "--A", a_, "--B1", b1_, "--B2", b2_, "--sweep-c-gamma", "0.1:100",
                        "--sweep-points", "7", "--plot", png, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["sweep"].size(), 7u);
  EXPECT_DOUBLE_EQ(j["sweep"][0]["c_gamma"].get<double>(), 0.1);
  for (std::size_t i = 1; i < j["sweep"].size(); ++i) {
    const auto& prev = j["sweep"][i - 1];
    const auto& cur = j["sweep"][i];
    ASSERT_TRUE(cur["feasible"].get<bool>()) << cur.dump();
    EXPECT_LE(cur["gamma"].get<double>(), prev["gamma"].get<double>() * (1 + 1e-4));
    EXPECT_GE(cur["semi_major_axis_bound"].get<double>(),
              prev["semi_major_axis_bound"].get<double>() * (1 - 1e-3));
    EXPECT_TRUE(cur["bounded_real_holds"].get<bool>());
  }
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST_F(L2Cli, MissingFileExitsTwo) {
  const CliRun r = Cli({"synth-l2", "--A", dir_ + "/nope.csv", "--B1", b1_, "--B2", b2_});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("nope.csv"));
}

TEST_F(L2Cli, BadCsvEntryExitsTwoNamingTheEntry) {
  const std::string bad = Write("bad.csv", "0\nabc\n-0.5881\n0.2487\n");
  const CliRun r = Cli({"synth-l2", "--A", a_, "--B1", bad, "--B2", b2_});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad.csv"));
  EXPECT_THAT(r.output, HasSubstr("abc"));
}

TEST_F(L2Cli, NonConformingDimensionsExitTwoNamingTheFile) {
  const std::string short_b2 = Write("b2short.csv", "0.6954\n-0.2837\n-0.9723\n");
  const CliRun r = Cli({"synth-l2", "--A", a_, "--B1", b1_, "--B2", short_b2});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("b2short.csv: B2: 3 rows, expected 4 (the rows of A)"));
  const std::string a3 = Write("a3.csv", "1,0,0\n0,1,0\n");
  const CliRun s = Cli({"synth-l2", "--A", a3, "--B1", b1_, "--B2", b2_});
  EXPECT_EQ(s.exit_code, 2) << s.output;
  EXPECT_THAT(s.output, HasSubstr("a3.csv: A: 3 columns, expected 2 (square)"));
}

TEST_F(L2Cli, BadSweepRangeAndHardFormWithoutConstraintsExitTwo) {
  const CliRun r = Cli({"synth-l2", "--A", a_, "--B1", b1_, "--B2", b2_, "--sweep-c-gamma", "100:0.1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bagflow synth-l2: --sweep-c-gamma '100:0.1': need LO < HI"));
  const CliRun h = Cli({"synth-l2", "--A", a_, "--B1", b1_, "--B2", b2_, "--form", "hard"});
  EXPECT_EQ(h.exit_code, 2) << h.output;
  EXPECT_THAT(h.output, HasSubstr("--constraints"));
}

TEST_F(L2Cli, StudyOnAScenarioOfAnotherViewExitsTwo) {
  const CliRun r = Cli({"two-level-study", test::ScenarioPath("ch2-integrated"), "--out", dir_ + "/s"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("needs the vertical view"));
}

TEST_F(L2Cli, StudyOnCh3PrintsBothControllersAndGamma) {
  const CliRun r = Cli(
      {"two-level-study", test::ScenarioPath("ch3-single-od"), "--out", dir_ + "/s", "--no-plots", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["synthesis"]["gamma_promised"].get<double>(), 2.0, 1e-3);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_LT(j["runs"][1]["l2_origin_deviation"].get<double>(),
            j["runs"][0]["l2_origin_deviation"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/s/study.json"));
}

}  // namespace
}  // namespace bagflow
