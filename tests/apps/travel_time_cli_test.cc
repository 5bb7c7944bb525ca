// `bagflow travel-time` at the command line: bad input exits 2 with a message naming it, before any SUMO run.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

using TravelTimeCliRun = test::CliRun;

TravelTimeCliRun TravelTimeCli(std::vector<std::string> args) {
  const std::string dir = test::FreshTempDir();
  args.insert(args.begin(), "travel-time");
  args.insert(args.end(), {"--out", dir + "/out"});
  return test::Bagflow(args, dir + "/cli.log");
}

TEST(TravelTimeCli, MissingScenarioArgumentIsBadInput) {
  const TravelTimeCliRun r = TravelTimeCli({});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("SCENARIO"));
}

TEST(TravelTimeCli, BadNumbersAreBadInput) {
  const std::string ch2 = test::ScenarioPath("ch2-integrated");
  TravelTimeCliRun r = TravelTimeCli({ch2, "--bins", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bagflow travel-time: --bins '0' must be in [1, 100]"));
  r = TravelTimeCli({ch2, "--peak-factor", "-1"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bagflow travel-time: --peak-factor '-1' must be in [1e-06, 1000]"));
  r = TravelTimeCli({ch2, "--bins", "many"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = TravelTimeCli({ch2, "--experiment", "flood"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--experiment 'flood' must be jam or ramp"));
  r = TravelTimeCli({ch2, "--bottleneck-speed", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bagflow travel-time: --bottleneck-speed '0' must be in [0.001, 100]"));
}

TEST(TravelTimeCli, UnknownScenarioOrControllerIsBadInput) {
  TravelTimeCliRun r = TravelTimeCli({test::ScenarioPath("no-such-scenario")});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no-such-scenario"));
  r = TravelTimeCli({test::ScenarioPath("ch2-integrated"), "--controller", "nosuch"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("controller 'nosuch' is not available"));
  // The vertical view has no SUMO plant (and no static controller): refused, never run.
  r = TravelTimeCli({test::ScenarioPath("ch3-single-od")});
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace bagflow
