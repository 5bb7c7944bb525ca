#include "sumo_bridge/measurement.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sumo_bridge/gridlock.h"
#include "tests/sumo_bridge/fleet_fixture.h"

namespace bagflow::sumo_bridge {
namespace {

using testing::FleetRun;
using ::testing::HasSubstr;

TEST(FleetMeter, CountsMatchWhatWasDispatched) {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  FleetMeter meter(run.loaded.scenario, run.exported);
  Measurement m = meter.Take(fleet);
  EXPECT_EQ(m.tracks.size(), 20u);
  EXPECT_EQ(m.Stack("L2")->parked, 49);
  EXPECT_EQ(m.Stack("L2")->capacity_carts, 50);
  EXPECT_EQ(m.Stack("U1")->parked, 90);
  EXPECT_EQ(m.Stack("U2")->parked, 0);

  // Three carts from L2 onto 10-11, held at its end (no park target), tagged by destination.
  const char* tags[] = {"U1", "U2", "U1"};
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(fleet.Dispatch(20 + k, {run.Track("10-11")}).ok());
    fleet.SetDestinationTag(20 + k, tags[k]);
  }
  const double end_s = fleet.time_s() + 15.0;
  while (fleet.time_s() < end_s) meter.Record(fleet, fleet.Step());
  m = meter.Take(fleet);
  EXPECT_NEAR(m.window_s, 15.0, 1e-6);
  const TrackMeasurement* track = m.Track("10-11");
  ASSERT_NE(track, nullptr);
  EXPECT_EQ(track->carts, 3);
  EXPECT_EQ(track->halting, 3);  // queued at its end
  EXPECT_EQ(track->entered, 3);
  EXPECT_EQ(track->carts_by_tag, (TagCounts{{"U1", 2}, {"U2", 1}}));
  EXPECT_EQ(track->halting_by_tag, (TagCounts{{"U1", 2}, {"U2", 1}}));
  EXPECT_EQ(track->entered_by_tag, (TagCounts{{"U1", 2}, {"U2", 1}}));
  EXPECT_EQ(m.Track("L2.out")->entered, 3);
  EXPECT_EQ(m.Track("L2.out")->carts, 0);
  EXPECT_EQ(m.Track("2-3")->entered, 0);
  EXPECT_EQ(m.Stack("L2")->parked, 46);
  EXPECT_EQ(m.between, 0);
  EXPECT_EQ(m.pending, 0);

  // The entries restart with each Take.
  meter.Record(fleet, fleet.Step());
  m = meter.Take(fleet);
  EXPECT_EQ(m.Track("10-11")->entered, 0);
  EXPECT_EQ(m.Track("10-11")->carts, 3);
  EXPECT_EQ(m.Track("nope"), nullptr);
}

TEST(GridlockDetector, ReportsWhereNothingMovesAfterTheTimeout) {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  GridlockOptions options;
  options.timeout_s = 5.0;
  GridlockDetector detector(options);
  EXPECT_FALSE(detector.Update(fleet).gridlock);  // everything parked: nobody has somewhere to go
  ASSERT_TRUE(fleet.Dispatch(0, {run.Track("2-3")}).ok());
  ASSERT_TRUE(fleet.Dispatch(1, {run.Track("2-3")}).ok());
  GridlockReport report;
  double first_still_s = -1;
  const double limit_s = fleet.time_s() + 60.0;
  while (!report.gridlock && fleet.time_s() < limit_s) {
    fleet.Step();
    report = detector.Update(fleet);
    if (report.still_for_s > 0 && first_still_s < 0) first_still_s = fleet.time_s();
  }
  ASSERT_TRUE(report.gridlock);
  EXPECT_EQ(report.track, "2-3");
  EXPECT_EQ(report.halting_on_track, 2);
  EXPECT_EQ(report.stuck_carts, 2);
  EXPECT_NEAR(report.still_for_s, 5.0, 0.15);
  EXPECT_GT(first_still_s, 0.0);
  EXPECT_THAT(report.message, HasSubstr("track '2-3' (2 carts)"));
  // A next track frees them: no gridlock once they move.
  ASSERT_TRUE(fleet.SetNextTrack(0, run.Track("3-4")).ok());
  fleet.Step();
  fleet.Step();
  EXPECT_FALSE(detector.Update(fleet).gridlock);
}

TEST(GridlockOptions, Validate) {
  EXPECT_EQ(GridlockOptions{}.Validate(), "");
  EXPECT_DOUBLE_EQ(GridlockOptions{}.timeout_s, 60.0);
  GridlockOptions options;
  options.timeout_s = -1;
  EXPECT_THAT(options.Validate(), HasSubstr("timeout_s -1"));
  EXPECT_THROW(GridlockDetector{options}, core::InputError);
}

}  // namespace
}  // namespace bagflow::sumo_bridge
