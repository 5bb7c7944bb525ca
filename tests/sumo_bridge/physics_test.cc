// The export's physics report (sumo_bridge/physics.h): the lane flows SUMO achieves, measured by a short real
// SUMO run, and the per-track table. One SumoSession per process at a time: each measurement opens and
// closes its own.
#include "sumo_bridge/physics.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sumo_bridge/sumo_session.h"
#include "tests/sumo_bridge/test_util.h"

namespace bagflow::sumo_bridge {
namespace {

using testing::ExportToTemp;
using testing::FreshTempDir;
using ::testing::HasSubstr;
using testing::Load;

PhysicsOptions Options() {
  PhysicsOptions o;
  o.work_dir = FreshTempDir() + "/physics";
  return o;
}

TEST(PhysicsOptions, DefaultsValidateAndBadValuesAreRejected) {
  EXPECT_EQ(Options().Validate(), "");
  PhysicsOptions o = Options();
  o.work_dir.clear();
  EXPECT_THAT(o.Validate(), HasSubstr("work_dir"));
  o = Options();
  o.queue_carts = 2;
  EXPECT_THAT(o.Validate(), HasSubstr("queue_carts 2"));
  o = Options();
  o.skip_first = 39;
  EXPECT_THAT(o.Validate(), HasSubstr("skip_first 39"));
  const auto loaded = Load("ch2-integrated");
  EXPECT_THROW(MeasureLaneFlows(loaded.scenario, ExportToTemp(loaded), o), core::InputError);
}

// ch2: every track runs at 10 m/s with 1.5 m carts and 0.1 m minGap. A lane can never carry more than
// v / (length + gap) = 6.25 carts/s (carts bumper to bumper at minGap, at full speed), and Krauss keeps a gap
// of at least v·tau at speed: v / (1.6 + 1.0) = 3.85 carts/s.
TEST(MeasureLaneFlows, Ch2SaturationFlowIsPositiveAndBelowTheBounds) {
  const auto loaded = Load("ch2-integrated");
  const PhysicsOptions o = Options();
  const std::vector<LaneFlow> flows = MeasureLaneFlows(loaded.scenario, ExportToTemp(loaded), o);
  ASSERT_EQ(flows.size(), 1u);
  const LaneFlow& f = flows[0];
  EXPECT_DOUBLE_EQ(f.speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(f.jam_spacing_bound_carts_per_s, 10.0 / 1.6);
  EXPECT_NEAR(f.krauss_bound_carts_per_s, 10.0 / 2.6, 1e-12);
  EXPECT_GT(f.saturation_from_standing_carts_per_s, 0.0);
  EXPECT_LT(f.saturation_from_standing_carts_per_s, f.jam_spacing_bound_carts_per_s);
  EXPECT_LE(f.saturation_from_standing_carts_per_s, f.krauss_bound_carts_per_s * 1.001);
  EXPECT_GT(f.free_flow_carts_per_s, 0.0);
  EXPECT_LE(f.free_flow_carts_per_s, f.krauss_bound_carts_per_s * 1.001);
  EXPECT_EQ(f.queue_counted, o.queue_carts - o.skip_first);
  EXPECT_EQ(f.platoon_counted, o.platoon_carts - o.skip_first);
  EXPECT_GT(f.queue_exit_speed_mps, 0.0);
  EXPECT_LE(f.queue_exit_speed_mps, 10.0 + 1e-9);
  EXPECT_FALSE(SumoSession::AnyOpen());  // closed before returning
  EXPECT_TRUE(std::filesystem::exists(o.work_dir + "/physics.net.xml"));
}

TEST(MeasureLaneFlows, RefusesWhileAnotherSessionIsOpen) {
  const auto loaded = Load("ch2-integrated");
  const ExportResult exported = ExportToTemp(loaded);
  SumoSessionOptions so;
  so.config_path = exported.config_path;
  SumoSession open = SumoSession::Start(so);
  EXPECT_THROW(MeasureLaneFlows(loaded.scenario, exported, Options()), core::RuntimeError);
  open.Close();
}

// Without a measurement the table still has every track's capacities and junction lengths.
TEST(MakePhysicsReport, TracksWithCapacitiesAndJunctionLengths) {
  const auto loaded = Load("ch4-robust");
  const ExportResult exported = ExportToTemp(loaded);
  const PhysicsReport report = MakePhysicsReport(loaded.scenario, exported, {});
  ASSERT_EQ(report.tracks.size(), loaded.scenario.tracks.size());
  for (const TrackPhysics& t : report.tracks) {
    EXPECT_EQ(t.flow, -1) << t.track_id;
    EXPECT_EQ(t.model_capacity_carts, 48) << t.track_id;
    EXPECT_NEAR(t.model_u_max_carts_per_s, 100.0 / 60.0, 1e-9) << t.track_id;
    if (t.track_id == "1" || t.track_id == "11") {  // origin links: bag conveyors
      EXPECT_FALSE(t.exported);
      continue;
    }
    EXPECT_EQ(t.sumo_capacity_carts, 49) << t.track_id;
    EXPECT_GT(t.junction_mean_m, 0.0) << t.track_id;
    EXPECT_LE(t.junction_mean_m, t.junction_max_m) << t.track_id;
  }
  const PhysicsReport measured = MakePhysicsReport(loaded.scenario, exported, {LaneFlow{8.0, 3.0, 2.5}});
  EXPECT_EQ(measured.tracks[1].flow, 0);
}

}  // namespace
}  // namespace bagflow::sumo_bridge
