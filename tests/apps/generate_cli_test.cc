// `bagflow generate` end to end (docs/generate.md): the file written and validated, the summary printed,
// exit 2 for bad input naming the parameter, the value and the rule, exit 1 when the file cannot be written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

using test::CliRun;

CliRun Generate(const std::string& dir, std::vector<std::string> args) {
  args.insert(args.begin(), "generate");
  return test::CliIn(dir, args);
}

const std::vector<std::string> kSmall = {
    "--param", "terminals=1",       "--param", "piers=1",  "--param", "checkin_per_terminal=2",
    "--param", "makeup_per_pier=2", "--param", "carts=50", "--param", "transfer_m=160"};

TEST(GenerateCli, WritesAValidScenarioAndPrintsItsSummary) {
  const std::string dir = test::FreshTempDir();
  std::vector<std::string> args = {"--preset", "custom", "--seed", "5", "--out", "sub/small.yaml"};
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  const CliRun r = Generate(dir, args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("generated   custom-s5 -> sub/small.yaml (loaded back: valid)"));
  EXPECT_THAT(r.output, HasSubstr("carts       50\n"));
  EXPECT_THAT(r.output, HasSubstr("stations    loading 2, unloading 2, storage 1, depot 1\n"));
  EXPECT_THAT(r.output, HasSubstr("demand      2 flights, "));
  EXPECT_THAT(r.output, HasSubstr("time        dt 5 s, 720 steps (3600 s)"));
  EXPECT_THAT(r.output, HasSubstr("load        0.70"));
  const CliRun v = test::CliIn(dir, {"validate", "sub/small.yaml"});
  EXPECT_EQ(v.exit_code, 0) << v.output;
  // The same command writes the same bytes.
  args[5] = "again.yaml";
  ASSERT_EQ(Generate(dir, args).exit_code, 0);
  EXPECT_EQ(test::ReadFile(dir + "/sub/small.yaml"), test::ReadFile(dir + "/again.yaml"));
}

TEST(GenerateCli, BadInputExitsTwoNamingTheParameterTheValueAndTheRule) {
  const std::string dir = test::FreshTempDir();
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"--preset", "heathrow", "--out", "x.yaml"},
       "bagflow generate: --preset 'heathrow' must be one of schiphol, denver, custom"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "gates=3"},
       "bagflow generate: --param 'gates=3': unknown parameter 'gates'; expected one of: terminals, piers"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "terminals"},
       "bagflow generate: --param 'terminals' must be KEY=VALUE"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "terminals=0"},
       "bagflow generate: --param terminals '0' must be in [1, 20]"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "terminals=2.5"},
       "bagflow generate: --param terminals '2.5' is not an integer"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "load=lots"},
       "bagflow generate: --param load 'lots' is not a number"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "view=vertical"},
       "bagflow generate: --param view 'vertical' must be one of node, link"},
      {{"--preset", "denver", "--out", "x.yaml", "--param", "transfer_m=1210"},
       "bagflow generate: transfer_m 1210 must be a multiple of 40 m"},
      {{"--preset", "custom", "--out", "x.yaml", "--param", "terminals=2"},
       "bagflow generate: --preset custom takes its sizes from --param; missing: piers, "
       "checkin_per_terminal, "
       "makeup_per_pier, carts"},
      {{"--preset", "denver", "--out", "x.yaml", "--seed", "-1"},
       "bagflow generate: --seed '-1' must be in [0, 2147483647]"},
  };
  for (const Case& c : cases) {
    const CliRun r = Generate(dir, c.args);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message));
  }
}

TEST(GenerateCli, AnUnwritableFileExitsOne) {
  const std::string dir = test::FreshTempDir();
  std::vector<std::string> args = {"--preset", "custom", "--out", "/proc/bagflow-generate/x.yaml"};
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  const CliRun r = Generate(dir, args);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bagflow: failed: bagflow generate: cannot create the directory of --out"));
}

}  // namespace
}  // namespace bagflow
