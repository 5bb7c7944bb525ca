// `bagflow calibrate` and `--calibration FILE|none` at the command line (docs/calibration.md): a calibration
// written, loaded, refused for another layout, and deterministic for a seed.
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_node.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

using CalibrateCliRun = test::CliRun;

CalibrateCliRun Bagflow(const std::string& dir, const std::vector<std::string>& args) {
  static int run = 0;
  return test::Bagflow(args, dir + "/cli-" + std::to_string(++run) + ".log");
}

// The tiny loop with stacks of 6, so that every rate is measured over a few carts.
std::string Loop() {
  return test::Replace(test::Replace(test::kTinyNode, "capacity_carts: 5, load", "capacity_carts: 6, load"),
                       "capacity_carts: 5, unload", "capacity_carts: 6, unload");
}

TEST(CalibrateCli, WritesALoadableDeterministicCalibration) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/loop.yaml") << Loop();
  const CalibrateCliRun r =
      Bagflow(dir, {"calibrate", dir + "/loop.yaml", "--out", dir + "/a.yaml", "--work-dir", dir + "/work"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("track AB saturation"));
  EXPECT_THAT(r.output, HasSubstr("merge A from L.out"));
  EXPECT_THAT(r.output, HasSubstr("mean |error| over"));
  const CalibrateCliRun again =
      Bagflow(dir, {"calibrate", dir + "/loop.yaml", "--out", dir + "/b.yaml", "--work-dir", dir + "/work2"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(test::ReadFile(dir + "/a.yaml"), test::ReadFile(dir + "/b.yaml"));

  const CalibrateCliRun valid =
      Bagflow(dir, {"validate", dir + "/loop.yaml", "--calibration", dir + "/a.yaml"});
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  EXPECT_THAT(valid.output, HasSubstr("calibration " + dir + "/a.yaml (layout "));
  const CalibrateCliRun none = Bagflow(dir, {"validate", dir + "/loop.yaml", "--calibration", "none"});
  EXPECT_EQ(none.exit_code, 0) << none.output;
  EXPECT_THAT(none.output, HasSubstr("calibration none (layout "));

  // Another layout refuses it, on every command that loads a scenario.
  const std::string ch2 = test::ScenarioPath("ch2-integrated");
  for (const char* command : {"validate", "run", "compare"}) {
    std::vector<std::string> args = {command, ch2, "--calibration", dir + "/a.yaml"};
    if (std::string(command) == "compare")
      args.insert(args.end(), {"--controllers", "soa", "--out", dir + "/c"});
    const CalibrateCliRun refused = Bagflow(dir, args);
    EXPECT_EQ(refused.exit_code, 2) << command << refused.output;
    EXPECT_THAT(refused.output, HasSubstr("layout_sha256")) << command;
    EXPECT_THAT(refused.output, HasSubstr("does not match scenario 'ch2-integrated'")) << command;
  }
}

TEST(CalibrateCli, BadInputExitsTwo) {
  const std::string dir = test::FreshTempDir();
  CalibrateCliRun r =
      Bagflow(dir, {"calibrate", test::ScenarioPath("ch3-single-od"), "--out", dir + "/x.yaml"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("calibrate needs the node or link view"));
  r = Bagflow(dir, {"calibrate", test::ScenarioPath("ch2-integrated")});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--out"));
  r = Bagflow(dir, {"validate", test::ScenarioPath("ch2-integrated"), "--calibration", ""});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--calibration '' is empty"));
  r = Bagflow(dir,
              {"validate", test::ScenarioPath("ch2-integrated"), "--calibration", dir + "/missing.yaml"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("missing.yaml"));
}

}  // namespace
}  // namespace bagflow
