// Identification experiments (sumo_bridge/identification.h) against analytic ground truths on a small
// network: a straight lane's saturation flow is Krauss' v / (length + minGap + v·τ) and its jam holds the
// front of one cart more than fits (docs/sumo-plant.md, "Straddling carts"); a station whose handling is the
// bottleneck serves servers / handling time carts per second.
#include "sumo_bridge/identification.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/sumo_session.h"
#include "tests/common/tiny_node.h"
#include "tests/sumo_bridge/test_util.h"

namespace bagflow::sumo_bridge {
namespace {

using testing::FreshTempDir;
using ::testing::HasSubstr;

// The tiny loop (two 16 m tracks at 10 m/s) with stacks of 12. L loads for 5 s on one server (the parking
// area's exit takes about 1.2 s a cart, so loading is the bottleneck); U unloads for 6 s on one server.
std::string Loop() {
  return test::Replace(test::Replace(test::kTinyNode, "capacity_carts: 5, load_time_s: 0.5",
                                     "capacity_carts: 12, load_time_s: 5"),
                       "capacity_carts: 5, unload_time_s: 0.5", "capacity_carts: 12, unload_time_s: 6");
}

struct Lab {
  network::Scenario scenario = network::LoadScenarioFromString(Loop(), "loop.yaml");
  std::string dir = FreshTempDir();
  ExportResult exported;
  IdentificationOptions options;
  Lab() {
    ExportOptions eo;
    eo.output_dir = dir + "/sumo";
    exported = ExportSumo(scenario, network::NetworkGraph::Build(scenario), eo);
    options.work_dir = dir + "/experiments";
  }
};

TEST(IdentificationOptions, DefaultsValidateAndBadValuesAreRejected) {
  IdentificationOptions o;
  EXPECT_THAT(o.Validate(), HasSubstr("work_dir"));
  o.work_dir = "x";
  EXPECT_EQ(o.Validate(), "");
  o.counted_carts = 2;
  EXPECT_THAT(o.Validate(), HasSubstr("counted_carts 2 must be >= 3"));
}

// Tolerance 5 %: the discharge approaches Krauss' bound from below (start-up of each cart;
// docs/sumo-export.md measures 3.77 of 3.85 carts/s at 10 m/s).
TEST(Identify, RecoversKraussSaturationFlowJamAndHandlingRates) {
  Lab lab;
  const Identification id = IdentifyTracksAndStations(lab.scenario, lab.exported, lab.options);
  EXPECT_FALSE(SumoSession::AnyOpen());
  const double krauss = 10.0 / (1.5 + 0.1 + 10.0 * 0.1);
  ASSERT_EQ(id.tracks.size(), 2u);
  for (const TrackMeasurement& t : id.tracks) {
    EXPECT_NEAR(t.saturation_flow_carts_per_s, krauss, 0.05 * krauss) << t.track_id;
    EXPECT_LE(t.saturation_flow_carts_per_s, krauss * 1.001) << t.track_id;
    // Fronts 15.9, 14.3, …, 1.5 m on the lane and the tenth's at 0.3 m: ⌊15.9 / 1.6⌋ + 1.
    EXPECT_EQ(t.capacity_carts, 10) << t.track_id;
    EXPECT_NEAR(t.jam_spacing_m, 1.6, 0.01) << t.track_id;
  }
  ASSERT_EQ(id.stations.size(), 2u);
  EXPECT_EQ(id.stations[0].station_id, "L");
  EXPECT_NEAR(id.stations[0].out_rate_carts_per_s, 1.0 / 5.0, 0.05 / 5.0);
  EXPECT_EQ(id.stations[1].station_id, "U");
  EXPECT_NEAR(id.stations[1].in_rate_carts_per_s, 1.0 / 6.0, 0.05 / 6.0);
}

TEST(Identify, MergesShareWhatLeavesThem) {
  Lab lab;
  lab.options.merge_window_s = 30.0;
  const Identification id = Identify(lab.scenario, lab.exported, lab.options);
  ASSERT_EQ(id.merges.size(), 2u);
  const double krauss = 10.0 / 2.6;
  for (const MergeMeasurement& m : id.merges) {
    ASSERT_EQ(m.inputs.size(), 2u) << m.junction;
    double sum = 0.0;
    for (const MergeInputMeasurement& in : m.inputs) sum += in.carts_per_s;
    EXPECT_DOUBLE_EQ(sum, m.capacity_carts_per_s) << m.junction;
    // Both inputs fed beyond what one lane carries: the merge passes about one lane's flow, and never more
    // than carts bumper to bumper at minGap and full speed, v / (length + minGap).
    EXPECT_GT(m.capacity_carts_per_s, 0.8 * krauss) << m.junction;
    EXPECT_LT(m.capacity_carts_per_s, 10.0 / 1.6) << m.junction;
    // The station's out-spur has the right of way (docs/sumo-export.md, station_exit_priority).
    EXPECT_GT(m.inputs[1].carts_per_s, m.inputs[0].carts_per_s) << m.junction;
    // It takes (nearly) all at saturation, so the track yields to it: alone below one lane's flow (a cart on
    // a minor link slows to be able to stop until it sees the junction: 2.2 of 3.85 carts/s here), less
    // beside a busier out-spur, each of its carts costing the track time.
    ASSERT_TRUE(m.yield.has_value()) << m.junction;
    EXPECT_EQ(m.yield->minor, m.inputs[0].link);
    EXPECT_EQ(m.yield->major, m.inputs[1].link);
    EXPECT_GT(m.yield->alone_carts_per_s, 0.4 * krauss) << m.junction;
    EXPECT_LE(m.yield->alone_carts_per_s, 1.001 * krauss) << m.junction;
    ASSERT_EQ(m.yield->probes.size(), 4u);
    EXPECT_LT(m.yield->probes.back().minor_carts_per_s, m.yield->alone_carts_per_s) << m.junction;
    EXPECT_GT(m.yield->probes.back().major_carts_per_s, 0.3) << m.junction;  // fed at 0.4
    EXPECT_GT(m.yield->block_s, 0.0) << m.junction;
  }
  const network::Calibration c = CalibrationFrom(lab.scenario, id, 3);
  EXPECT_NO_THROW(network::ValidateCalibration(c, lab.scenario));
  ASSERT_TRUE(c.merges[0].yield.has_value());
  EXPECT_DOUBLE_EQ(c.merges[0].yield->block_s, id.merges[0].yield->block_s);
  EXPECT_EQ(c.layout_sha256, network::LayoutSha256(lab.scenario));
  EXPECT_EQ(c.seed, 3);
}

}  // namespace
}  // namespace bagflow::sumo_bridge
