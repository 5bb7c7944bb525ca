#include "sumo_bridge/export.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/sumo_bridge/test_util.h"

namespace bagflow::sumo_bridge {
namespace {

using ::testing::ElementsAre;
using testing::ExportToTemp;
using testing::FreshTempDir;
using ::testing::HasSubstr;
using testing::Load;
using ::testing::Not;
using testing::ReadFile;

std::set<std::pair<std::string, std::string>> Pairs(const std::vector<ExportedConnection>& connections) {
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& c : connections) pairs.insert({c.from_edge, c.to_edge});
  return pairs;
}

const TrackCapacity& CapacityOf(const ExportResult& r, const std::string& track) {
  const auto it = std::find_if(r.capacities.begin(), r.capacities.end(),
                               [&](const TrackCapacity& c) { return c.track_id == track; });
  EXPECT_NE(it, r.capacities.end()) << track;
  return *it;
}

// The ch4-robust transitions of docs/design.md, "ch4-robust" written out by hand: the successor list without
// the origin links 1 and 11 (bag conveyors), plus the two loading transitions 27→2 and 28→12.
std::set<std::pair<std::string, std::string>> Ch4ExpectedConnections() {
  return {{"2", "3"},   {"2", "7"},   {"3", "4"},   {"4", "5"},   {"4", "8"},   {"5", "6"},   {"6", "18"},
          {"7", "15"},  {"8", "24"},  {"24", "16"}, {"12", "13"}, {"12", "10"}, {"13", "14"}, {"14", "16"},
          {"14", "9"},  {"16", "17"}, {"17", "23"}, {"9", "25"},  {"25", "5"},  {"10", "15"}, {"15", "19"},
          {"15", "20"}, {"19", "21"}, {"21", "6"},  {"20", "22"}, {"22", "17"}, {"18", "26"}, {"23", "26"},
          {"26", "27"}, {"26", "28"}, {"27", "2"},  {"28", "12"}};
}

TEST(SumoLaneCapacity, IsTheFloorOfLengthOverCartSpace) {
  EXPECT_EQ(SumoLaneCapacity(64, 1.2, 0.1), 49);  // 49.23 (docs/design.md, "ch4-robust")
  EXPECT_EQ(SumoLaneCapacity(15, 1.5, 0.1), 9);   // 9.375 (docs/design.md, "ch2-integrated")
  EXPECT_EQ(SumoLaneCapacity(10, 1.5, 0.1), 6);   // 6.25
  EXPECT_EQ(SumoLaneCapacity(4.8, 1.5, 0.1), 3);  // 2.9999999999999996 in floating point: snaps to 3
  EXPECT_EQ(SumoLaneCapacity(1.0, 1.5, 0.1), 0);
}

TEST(ExportOptions, DefaultsValidateAndBadValuesAreNamed) {
  ExportOptions options;
  EXPECT_THAT(options.Validate(), HasSubstr("output_dir"));
  options.output_dir = "/tmp/x";
  EXPECT_EQ(options.Validate(), "");
  ExportOptions bad = options;
  bad.spur_length_m = -1;
  EXPECT_EQ(bad.Validate(), "spur_length_m -1 must be > 0");
  bad = options;
  bad.lane_width_m = 0;
  EXPECT_EQ(bad.Validate(), "lane_width_m 0 must be > 0");
  bad = options;
  bad.name = "a/b";
  EXPECT_THAT(bad.Validate(), HasSubstr("'a/b'"));
}

TEST(ExportSumo, Ch2IntegratedHasTracksPlusTwoSpursPerStation) {
  const auto loaded = Load("ch2-integrated");
  const ExportResult r = ExportToTemp(loaded);
  // 10 tracks + 2 spurs × 5 stations (L1, L2, U1, U2, EBS).
  EXPECT_EQ(r.edges.size(), 20u);
  EXPECT_EQ(r.net_edge_count, 20);
  EXPECT_EQ(r.net_connection_count, static_cast<int>(r.connections.size()));
  const auto pairs = Pairs(r.connections);
  // Through the chord and round the ring; no U-turn on the two-way chord 3↔11.
  EXPECT_TRUE(pairs.contains({"2-3", "3-4"}));
  EXPECT_TRUE(pairs.contains({"2-3", "3-11"}));
  EXPECT_TRUE(pairs.contains({"11-3", "3-4"}));
  EXPECT_FALSE(pairs.contains({"3-11", "11-3"}));
  EXPECT_FALSE(pairs.contains({"11-3", "3-11"}));
  // Station L1 at junction 2: in from 7-2, out onto 2-3, and the turn on its own spur.
  EXPECT_TRUE(pairs.contains({"7-2", "L1.in"}));
  EXPECT_TRUE(pairs.contains({"L1.in", "L1.out"}));
  EXPECT_TRUE(pairs.contains({"L1.out", "2-3"}));
  EXPECT_FALSE(pairs.contains({"L1.out", "L1.in"}));
  // Junction 3: in 2-3, 11-3; out 3-4, 3-11 → 2·2 − 1 U-turn = 3. Junction 11: in 10-11, 3-11; out 11-12,
  // 11-3 → 3. Every other junction: 1 in, 1 out, and its station (if any) adds in→spur, spur→spur, spur→out.
  // Ring junctions 2, 4, 6, 7, 10, 12: 6 track pairs; 5 stations × 3 spur connections = 15. Total 3 + 3 + 6
  // + 15.
  EXPECT_EQ(r.connections.size(), 27u);

  EXPECT_EQ(CapacityOf(r, "2-3").model_capacity_carts, 9);
  EXPECT_EQ(CapacityOf(r, "2-3").sumo_capacity_carts, 9);  // ⌊15 / 1.6⌋
  EXPECT_EQ(CapacityOf(r, "4-6").sumo_capacity_carts, 6);  // ⌊10 / 1.6⌋
  EXPECT_EQ(r.capacities.size(), 10u);

  ASSERT_EQ(r.parking_areas.size(), 5u);
  EXPECT_EQ(r.parking_areas[0].id, "pa_L1");
  EXPECT_EQ(r.parking_areas[0].edge_id, "L1.in");
  EXPECT_EQ(r.parking_areas[0].capacity_carts, 50);
  EXPECT_EQ(r.parking_areas[4].id, "pa_EBS");
  EXPECT_EQ(r.parking_areas[4].capacity_carts, 120);
}

TEST(ExportSumo, Ch2IntegratedWritesTheFilesSumoNeeds) {
  const ExportResult r = ExportToTemp(Load("ch2-integrated"));
  ASSERT_EQ(r.files_written.size(), 7u);
  for (const std::string& f : r.files_written) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  EXPECT_EQ(std::filesystem::path(r.config_path).filename(), "ch2-integrated.sumocfg");
  const std::string edges = ReadFile(r.edges_path);
  EXPECT_THAT(edges, HasSubstr(R"(<edge id="2-3" from="2" to="3" numLanes="1" length="15" speed="10")"));
  EXPECT_THAT(edges, HasSubstr(R"(<edge id="L1.in" from="2" to="L1")"));
  const std::string config = ReadFile(r.config_path);
  EXPECT_THAT(config, HasSubstr(R"(<net-file value="ch2-integrated.net.xml"/>)"));
  EXPECT_THAT(config, HasSubstr(R"(<step-length value="0.1"/>)"));
  EXPECT_THAT(config, HasSubstr(R"(<time-to-teleport value="-1"/>)"));
  EXPECT_THAT(config, HasSubstr(R"(<collision.action value="warn"/>)"));
  const std::string routes = ReadFile(r.routes_path);
  EXPECT_THAT(routes, HasSubstr(R"(length="1.5" minGap="0.1" maxSpeed="10" accel="2.5" decel="4.5")"));
  EXPECT_THAT(routes, HasSubstr(R"(emergencyDecel="9" sigma="0" tau="0.1" carFollowModel="Krauss")"));
  EXPECT_THAT(
      ReadFile(r.additional_path),
      HasSubstr(R"x(<parkingArea id="pa_U1" name="U1 (unloading)" lane="U1.in_0" startPos="0" endPos="10" )x"
                R"x(roadsideCapacity="100")x"));
  // Edge lengths in the built network are the scenario's, whatever the drawing.
  EXPECT_THAT(ReadFile(r.net_path),
              HasSubstr(R"(<edge id="3-11" from="3" to="11" priority="-1" length="10.00">)"));
}

// Two exports into different folders, made at different times, are byte-identical: the network names no
// absolute path and no date (docs/sumo-export.md, "Relocatable files").
TEST(ExportSumo, TwoExportsInDifferentFoldersAreIdentical) {
  const testing::Loaded loaded = Load("ch2-integrated");
  const std::string dir = FreshTempDir();
  ExportOptions options;
  options.output_dir = dir + "/first";
  const ExportResult first = ExportSumo(loaded.scenario, loaded.graph, options);
  options.output_dir = dir + "/second/deeper";
  const ExportResult second = ExportSumo(loaded.scenario, loaded.graph, options);
  const std::string net = ReadFile(first.net_path);
  EXPECT_EQ(net, ReadFile(second.net_path));
  EXPECT_THAT(net, Not(HasSubstr("generated on")));
  EXPECT_THAT(net, Not(HasSubstr(std::filesystem::path(first.net_path).parent_path().string())));
  EXPECT_THAT(net, HasSubstr(R"(<edge-files value="ch2-integrated.edg.xml"/>)"));
  for (const auto& [a, b] :
       {std::pair{first.config_path, second.config_path}, std::pair{first.routes_path, second.routes_path},
        std::pair{first.additional_path, second.additional_path}}) {
    EXPECT_EQ(ReadFile(a), ReadFile(b)) << a;
  }
}

TEST(ExportSumo, Ch4RobustHasEveryLinkButTheOriginLinks) {
  const ExportResult r = ExportToTemp(Load("ch4-robust"));
  EXPECT_EQ(r.edges.size(), 26u);
  EXPECT_EQ(r.net_edge_count, 26);
  for (const auto& e : r.edges) EXPECT_TRUE(e.id != "1" && e.id != "11") << e.id;
  EXPECT_EQ(Pairs(r.connections), Ch4ExpectedConnections());
  // netconvert's own output, read back: the same transitions, nothing guessed.
  EXPECT_EQ(Pairs(ReadNetFile(r.net_path).connections), Ch4ExpectedConnections());

  EXPECT_EQ(CapacityOf(r, "2").model_capacity_carts, 48);
  EXPECT_EQ(CapacityOf(r, "2").sumo_capacity_carts, 49);  // ⌊64 / 1.3⌋
  EXPECT_FALSE(CapacityOf(r, "1").exported);
  EXPECT_EQ(CapacityOf(r, "1").sumo_capacity_carts, 0);
  EXPECT_EQ(r.capacities.size(), 28u);

  std::vector<std::pair<std::string, std::string>> areas;
  for (const auto& a : r.parking_areas) areas.push_back({a.id, a.edge_id});
  EXPECT_THAT(areas,
              ElementsAre(std::pair{"pa_LS1", "27"}, std::pair{"pa_LS2", "28"}, std::pair{"pa_US1", "18"},
                          std::pair{"pa_US2", "23"}, std::pair{"pa_EBS", "15"}, std::pair{"pa_CDS", "26"}));
  EXPECT_EQ(r.parking_areas.back().capacity_carts, 300);
  EXPECT_DOUBLE_EQ(r.parking_areas.back().start_m, 54.0);  // the last 10 m of the 64 m link
}

TEST(ExportSumo, ReportsTheJunctionLengthsTheModelDoesNotHave) {
  const ExportResult r = ExportToTemp(Load("ch2-integrated"));
  // 27 connections cross a junction on an internal lane each (some two: netconvert splits lanes at foes).
  EXPECT_GE(r.internal_lane_count, 27);
  EXPECT_GT(r.internal_length_mean_m, 0.0);
  EXPECT_LT(r.internal_length_max_m, 2.5);  // narrow lanes (0.5 m) and 0.1 m junction radii keep them short
  EXPECT_LE(r.internal_length_mean_m, r.internal_length_max_m);

  auto loaded = Load("ch2-integrated");
  ExportOptions options;
  options.output_dir = FreshTempDir() + "/no-internal";
  options.internal_links = false;
  const ExportResult jumped = ExportSumo(loaded.scenario, loaded.graph, options);
  EXPECT_EQ(jumped.internal_lane_count, 0);
  EXPECT_EQ(jumped.net_edge_count, 20);
  EXPECT_EQ(Pairs(jumped.connections), Pairs(r.connections));
}

TEST(ExportSumo, VerticalViewIsRefused) {
  const auto loaded = Load("ch3-single-od");
  ExportOptions options;
  options.output_dir = FreshTempDir();
  try {
    ExportSumo(loaded.scenario, loaded.graph, options);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("export-sumo needs the node or link view; scenario 'ch3-single-od' is the "
                          "vertical view"));
    EXPECT_THAT(e.what(), HasSubstr("ch3-single-od.yaml"));
  }
}

TEST(ExportSumo, LaysOutJunctionsWithoutCoordinates) {
  const auto with_coordinates = Pairs(ExportToTemp(Load("ch2-integrated")).connections);
  auto loaded = Load("ch2-integrated");
  for (auto& j : loaded.scenario.junctions) j.x_m.reset(), j.y_m.reset();
  const ExportResult r = ExportToTemp(loaded);
  EXPECT_EQ(r.net_edge_count, 20);
  EXPECT_EQ(Pairs(r.connections), with_coordinates);
  // 8 junctions on a circle of circumference 8 × 40 m, clockwise from the top: r = 320 / 2π = 50.930 m.
  const std::string nodes = ReadFile(r.nodes_path);
  EXPECT_THAT(nodes, HasSubstr(R"(<node id="2" x="0.000" y="50.930")"));
  EXPECT_THAT(nodes, HasSubstr(R"(<node id="4" x="50.930" y="0.000")"));
}

TEST(ExportSumo, RefusesTwoJunctionsAtOnePosition) {
  auto loaded = Load("ch2-integrated");
  loaded.scenario.junctions[1].x_m = loaded.scenario.junctions[0].x_m;
  loaded.scenario.junctions[1].y_m = loaded.scenario.junctions[0].y_m;
  try {
    ExportToTemp(loaded);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("junctions '2' and '3' are both at (0, 15)"));
  }
}

TEST(ExportSumo, RefusesASuccessorThatDoesNotMeetItsTrack) {
  auto loaded = Load("ch4-robust");
  loaded.scenario.tracks[loaded.scenario.TrackIndex("27")].to = "J1";  // no longer where link 2 starts
  try {
    ExportToTemp(loaded);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("track '27' ends at junction 'J1' but its successor '2' starts at 'J2'"));
  }
}

TEST(ExportSumo, NetconvertFailureIsARuntimeErrorWithItsOutput) {
  const auto loaded = Load("ch2-integrated");
  ExportOptions options;
  options.output_dir = FreshTempDir();
  options.netconvert_path = "false";
  try {
    ExportSumo(loaded.scenario, loaded.graph, options);
    FAIL() << "no throw";
  } catch (const core::RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("netconvert failed with exit code 1"));
  }
  // A real netconvert error: an edge to a node that the node file does not have.
  options.netconvert_path = "";
  auto broken = loaded;
  broken.scenario.tracks[0].to = "nowhere";
  try {
    ExportSumo(broken.scenario, broken.graph, options);
    FAIL() << "no throw";
  } catch (const core::RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("netconvert failed"));
    EXPECT_THAT(e.what(), HasSubstr("nowhere"));  // netconvert's own message, from its log
  }
}

}  // namespace
}  // namespace bagflow::sumo_bridge
