// SUMO's own detectors (sumo_bridge/detectors.h): their outputs as SUMO 1.15 writes them parsed into
// numbers, bad files refused with the interval and attribute named, and the export's detector entries
// accepted by SUMO, which then writes one interval per detector and period.
#include "sumo_bridge/detectors.h"

#include <filesystem>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/process.h"
#include "sumo_bridge/export.h"
#include "tests/sumo_bridge/test_util.h"

namespace bagflow::sumo_bridge {
namespace {

using testing::FreshTempDir;
using ::testing::HasSubstr;
using testing::Load;
using testing::ReadFile;

// Two intervals of a lane-area detector and one of a loop, as SUMO 1.15 wrote them on a 100 m lane at
// 8 m/s with a vehicle stopped half-way (the header comment holds the configuration, with tags of its own).
constexpr char kE2[] = R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- generated on 2026-12-18 19:05:00 by Eclipse SUMO sumo Version 1.15.0
<configuration><input><net-file value="n.net.xml"/></input></configuration>
-->
<detector xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/det_e2_file.xsd">
   <interval begin="0.00" end="10.00" id="e2_e1" sampledSeconds="107.40" nVehEntered="21" nVehLeft="0"
       nVehSeen="21" meanSpeed="6.12" meanTimeLoss="1.01" meanOccupancy="12.89" maxOccupancy="25.20"
       meanMaxJamLengthInVehicles="0.13" meanMaxJamLengthInMeters="0.16" maxJamLengthInVehicles="4"
       maxJamLengthInMeters="5.10" jamLengthInVehiclesSum="13" jamLengthInMetersSum="16.21"
       meanHaltingDuration="0.82" maxHaltingDuration="1.70" haltingDurationSum="7.40"
       meanIntervalHaltingDuration="0.82" maxIntervalHaltingDuration="1.70" intervalHaltingDurationSum="7.40"
       startedHalts="9.00" meanVehicleNumber="10.74" maxVehicleNumber="21" />
   <interval begin="0.00" end="10.00" id="e2_e2" sampledSeconds="0.00" nVehEntered="0" nVehLeft="0"
       nVehSeen="0" meanSpeed="-1.00" meanTimeLoss="-1.00" meanOccupancy="0.00" maxOccupancy="0.00"
       meanMaxJamLengthInVehicles="0.00" meanMaxJamLengthInMeters="0.00" maxJamLengthInVehicles="0"
       maxJamLengthInMeters="0.00" jamLengthInVehiclesSum="0" jamLengthInMetersSum="0.00"
       meanHaltingDuration="0.00" maxHaltingDuration="0.00" haltingDurationSum="0.00"
       meanIntervalHaltingDuration="0.00" maxIntervalHaltingDuration="0.00" intervalHaltingDurationSum="0.00"
       startedHalts="0.00" meanVehicleNumber="0.00" maxVehicleNumber="0" />
</detector>
)";
constexpr char kE1[] = R"(<?xml version="1.0" encoding="UTF-8"?>
<detector xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/det_e1_file.xsd">
    <interval begin="20.00" end="30.00" id="e1_e1" nVehContrib="2" flow="720.00" occupancy="13.77"
        speed="2.04" harmonicMeanSpeed="2.03" length="1.20" nVehEntered="3"/>
</detector>
)";

TEST(DetectorIds, NameTheEdgeBothWays) {
  EXPECT_EQ(LaneAreaDetectorId("2-3"), "e2_2-3");
  EXPECT_EQ(InductionLoopId("26"), "e1_26");
  EXPECT_EQ(DetectorEdge("e2_2-3"), "2-3");
  EXPECT_EQ(DetectorEdge("e1_26"), "26");
  EXPECT_EQ(DetectorEdge("loop_26"), "");
  EXPECT_EQ(DetectorEdge("e2_"), "");
}

TEST(ParseLaneAreaOutput, ReadsEveryIntervalInFileOrder) {
  const std::vector<LaneAreaInterval> v = ParseLaneAreaOutput(kE2, "e2.xml");
  ASSERT_EQ(v.size(), 2u);  // the configuration inside the header comment is no interval
  EXPECT_EQ(v[0].id, "e2_e1");
  EXPECT_EQ(v[0].edge, "e1");
  EXPECT_DOUBLE_EQ(v[0].begin_s, 0.0);
  EXPECT_DOUBLE_EQ(v[0].end_s, 10.0);
  EXPECT_DOUBLE_EQ(v[0].sampled_s, 107.4);
  EXPECT_EQ(v[0].entered, 21);
  EXPECT_EQ(v[0].left, 0);
  EXPECT_EQ(v[0].seen, 21);
  EXPECT_DOUBLE_EQ(v[0].mean_speed_mps, 6.12);
  EXPECT_DOUBLE_EQ(v[0].mean_occupancy_pct, 12.89);
  EXPECT_DOUBLE_EQ(v[0].max_occupancy_pct, 25.2);
  EXPECT_DOUBLE_EQ(v[0].mean_vehicles, 10.74);  // = sampledSeconds / 10 s, to SUMO's 2 decimals
  EXPECT_NEAR(v[0].mean_vehicles, v[0].sampled_s / (v[0].end_s - v[0].begin_s), 0.005);
  EXPECT_EQ(v[0].max_vehicles, 21);
  EXPECT_EQ(v[0].started_halts, 9);
  EXPECT_EQ(v[1].edge, "e2");
  EXPECT_DOUBLE_EQ(v[1].mean_speed_mps, -1.0);  // no vehicle seen
}

TEST(ParseInductionLoopOutput, ReadsFlowAndCounts) {
  const std::vector<InductionLoopInterval> v = ParseInductionLoopOutput(kE1, "e1.xml");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].edge, "e1");
  EXPECT_EQ(v[0].vehicles, 2);
  EXPECT_DOUBLE_EQ(v[0].flow_per_h, 720.0);  // 2 vehicles in 10 s
  EXPECT_DOUBLE_EQ(v[0].flow_per_h, v[0].vehicles * 3600.0 / (v[0].end_s - v[0].begin_s));
  EXPECT_DOUBLE_EQ(v[0].occupancy_pct, 13.77);
  EXPECT_DOUBLE_EQ(v[0].speed_mps, 2.04);
  EXPECT_DOUBLE_EQ(v[0].vehicle_length_m, 1.2);
  EXPECT_EQ(v[0].entered, 3);
}

TEST(ParseDetectorOutput, MissingOrBadAttributesAreNamed) {
  try {
    ParseInductionLoopOutput(R"(<interval begin="0" end="10" id="e1_a" flow="1" occupancy="0" speed="-1"
                                  length="-1" nVehEntered="0"/>)",
                             "e1.xml");
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("e1.xml: interval 0 (detector 'e1_a'): nVehContrib is missing"));
  }
  try {
    ParseLaneAreaOutput(R"(<interval begin="x" end="10" id="e2_a"/>)", "e2.xml");
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("begin 'x' is not a number"));
  }
  EXPECT_TRUE(ParseLaneAreaOutput("<detector></detector>", "e2.xml").empty());
}

TEST(DetectorEntriesXml, CoversTheLaneAndEndsAtItsEnd) {
  const std::string xml = DetectorEntriesXml("26", 64, 10);
  EXPECT_THAT(xml, HasSubstr(R"(<laneAreaDetector id="e2_26" lane="26_0" pos="0" endPos="64" period="10" )"
                             R"(file="e2.xml")"));
  EXPECT_THAT(xml,
              HasSubstr(R"(<inductionLoop id="e1_26" lane="26_0" pos="63.9" period="10" file="e1.xml")"));
}

// SUMO accepts the export's detectors and writes one interval per detector and period (no vehicles: all 0).
TEST(ExportDetectors, SumoWritesTheirOutputsNextToTheAdditionalFile) {
  const testing::Loaded ch4 = Load("ch4-robust");
  ExportOptions options;
  options.output_dir = FreshTempDir();
  options.detectors = true;
  options.detector_period_s = 5;
  const ExportResult r = ExportSumo(ch4.scenario, ch4.graph, options);
  EXPECT_EQ(r.lane_area_output_path, options.output_dir + "/e2.xml");
  EXPECT_EQ(r.induction_loop_output_path, options.output_dir + "/e1.xml");
  core::ProcessOptions sumo;
  sumo.argv = {"sumo", "-c", r.config_path, "--end", "10", "--no-step-log"};
  sumo.environment = {{"SUMO_HOME", "/usr/share/sumo"}};
  sumo.output_path = options.output_dir + "/sumo.log";
  ASSERT_EQ(core::RunProcess(sumo).exit_code, 0) << ReadFile(sumo.output_path);
  const auto e2 = ParseLaneAreaOutput(ReadFile(r.lane_area_output_path), r.lane_area_output_path);
  const auto e1 =
      ParseInductionLoopOutput(ReadFile(r.induction_loop_output_path), r.induction_loop_output_path);
  EXPECT_EQ(e2.size(), 2 * r.edges.size());  // [0, 5) and [5, 10) for each of the 26 edges
  EXPECT_EQ(e1.size(), 2 * r.edges.size());
  std::set<std::string> edges;
  for (const LaneAreaInterval& v : e2) {
    edges.insert(v.edge);
    EXPECT_EQ(v.seen, 0);
  }
  EXPECT_EQ(edges.size(), r.edges.size());
}

TEST(ExportDetectors, OffByDefault) {
  const testing::Loaded ch4 = Load("ch4-robust");
  const ExportResult r = testing::ExportToTemp(ch4);
  EXPECT_EQ(r.lane_area_output_path, "");
  EXPECT_THAT(ReadFile(r.additional_path), ::testing::Not(HasSubstr("Detector")));
}

}  // namespace
}  // namespace bagflow::sumo_bridge
