// `bagflow replay RUN_DIR --check` end to end: a SUMO run of the smallest link-view network replayed by bare
// SUMO (`sumo -c`, headless) reaches every stop, parks within 1 s of the run and collides nowhere; input that
// is not a SUMO run's directory exits 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"
#include "tests/common/tiny_link.h"

namespace bagflow {
namespace {

namespace fs = std::filesystem;
using test::CliIn;
using test::CliRun;
using ::testing::HasSubstr;

TEST(ReplayCli, ASumoRunReplayedByBareSumoMatchesTheRun) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/tiny.yaml") << test::kTinyLink;
  const CliRun run = CliIn(
      dir, {"run", "tiny.yaml", "--plant", "sumo", "--controller", "static", "--out", "r", "--no-plots"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(fs::is_regular_file(dir + "/r/fleet.csv"));
  EXPECT_EQ(test::ReadFile(dir + "/r/fleet.csv").substr(0, 44),
            "cart,initial_station,initial_parking_area,ed");

  const CliRun replay = CliIn(dir, {"replay", "r", "--check"});
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  // 10 carts: each leaves LS, parks at US and leaves it, and parks at the depot for good.
  EXPECT_THAT(replay.output,
              HasSubstr("10 carts; timed stops ended 20 / 20; arrivals seen 10 / 10, within 1 s: 10"));
  EXPECT_THAT(replay.output, HasSubstr("collisions 0"));
  EXPECT_THAT(replay.output, HasSubstr("replay matches the run"));
  for (const char* file :
       {"replay.sumocfg", "replay.rou.xml", "replay.add.xml", "stops.xml", "collisions.xml"}) {
    EXPECT_TRUE(fs::is_regular_file(dir + "/r/replay/" + file)) << file;
  }
  // The configuration names the run's network relative to itself: the run directory can move.
  EXPECT_THAT(test::ReadFile(dir + "/r/replay/replay.sumocfg"),
              HasSubstr("value=\"../sumo/tiny-link.net.xml\""));
}

TEST(ReplayCli, ADirectoryThatIsNotASumoRunsIsRefused) {
  const std::string dir = test::FreshTempDir();
  CliRun r = CliIn(dir, {"replay", "nosuch"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("nosuch: not a directory"));
  fs::create_directories(dir + "/flow");
  r = CliIn(dir, {"replay", "flow"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("not the run directory of a SUMO run"));
  r = CliIn(dir, {"replay", "flow", "--tolerance-s", "-1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--tolerance-s"));
}

}  // namespace
}  // namespace bagflow
