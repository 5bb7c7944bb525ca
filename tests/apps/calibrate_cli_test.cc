// `bagflow calibrate` and `--calibration FILE|none` at the command line (docs/calibration.md): a calibration
// written, loaded, refused for another layout, and deterministic for a seed.
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

struct CalibrateCliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

CalibrateCliRun Bagflow(const std::string& dir, const std::vector<std::string>& args) {
  static int run = 0;
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.output_path = dir + "/cli-" + std::to_string(++run) + ".log";
  const core::ProcessResult r = core::RunProcess(options);
  return {r.exit_code, test::ReadFile(options.output_path)};
}

// Two 16 m tracks A⇄B; each station holds 6 carts, so that every rate is measured over a few carts.
const char* kLoop = R"(
name: loop
view: node
time: {dt_s: 0.5, duration_s: 10}
carts: {fleet: 3, initial: {L: 2, U: 1}, length_m: 1.5, gap_m: 0.1, max_speed_mps: 10}
junctions:
  - {id: A, x_m: 0, y_m: 0}
  - {id: B, x_m: 16, y_m: 0}
tracks:
  - {id: AB, from: A, to: B, length_m: 16}
  - {id: BA, from: B, to: A, length_m: 16}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 6, load_time_s: 1, store_empty_time_s: 0.5}
  - {id: U, kind: unloading, junction: B, capacity_carts: 6, unload_time_s: 1, release_time_s: 0.5}
demand:
  rates:
    - {from: L, to: U, bags_per_s: 1, start_s: 0, end_s: 4}
)";

TEST(CalibrateCli, WritesALoadableDeterministicCalibration) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/loop.yaml") << kLoop;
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
