// Calibration files (docs/calibration.md): the layout hash, loading through a scenario and the command
// line's choice, and every rule that refuses a file, with the message asserted.
#include "network/calibration.h"

#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/sha256.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_node.h"

namespace bagflow::network {
namespace {

using test::Replace;
using ::testing::HasSubstr;

// Two merges: A (BA and L.out) and B (AB and U.out).
const char* const kNode = test::kTinyNode;

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Calibration TinyCalibration(const Scenario& s) {
  Calibration c;
  c.scenario_name = s.name;
  c.layout_sha256 = LayoutSha256(s);
  c.seed = 7;
  c.stations = {{"L", 0.8, 0.75}, {"U", 0.9, 0.7}};
  c.tracks = {{"AB", 3.77, 11, 1.6}, {"BA", 3.76, 11, 1.6}};
  c.merges = {{"A", 3.0, {{"BA", 2.0}, {"L.out", 1.0}}}, {"B", 3.5, {{"AB", 3.5}, {"U.out", 0.0}}}};
  c.merges[1].yield = MergeYield{"U.out", "AB", 3.3, 2.5};
  c.travel_time = TravelTimeCalibration{"jam", 120, 0.625, 3.1, 0.5, 2.25, 0.4, 2.5};
  return c;
}

// The scenario file with `calibration: tiny.calibration.yaml` and that file from `calibration_text`, in a
// fresh folder; the path of the scenario.
std::string WriteScenarioWith(const std::string& calibration_text) {
  const std::string dir = test::FreshTempDir();
  Write(dir + "/tiny.yaml", std::string(kNode) + "calibration: tiny.calibration.yaml\n");
  Write(dir + "/tiny.calibration.yaml", calibration_text);
  return dir + "/tiny.yaml";
}

std::string ErrorOfCalibration(const std::string& text) {
  const Scenario s = LoadScenarioFromString(kNode, "tiny.yaml");
  try {
    LoadCalibrationFromString(text, "cal.yaml", s);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

class CalibrationFile : public ::testing::Test {
 protected:
  Scenario scenario_ = LoadScenarioFromString(kNode, "tiny.yaml");
  std::string good_ = CalibrationYaml(TinyCalibration(scenario_));
};

TEST_F(CalibrationFile, WrittenTextReadsBackTheSameFigures) {
  const Calibration c = LoadCalibrationFromString(good_, "cal.yaml", scenario_);
  EXPECT_EQ(c.source_path, "cal.yaml");
  EXPECT_EQ(c.scenario_name, "tiny");
  EXPECT_EQ(c.seed, 7);
  ASSERT_EQ(c.stations.size(), 2u);
  EXPECT_DOUBLE_EQ(c.Station("L")->in_rate_carts_per_s, 0.8);
  EXPECT_DOUBLE_EQ(c.Station("U")->out_rate_carts_per_s, 0.7);
  EXPECT_EQ(c.Station("X"), nullptr);
  EXPECT_DOUBLE_EQ(c.Track("BA")->saturation_flow_carts_per_s, 3.76);
  EXPECT_EQ(c.Track("AB")->capacity_carts, 11);
  EXPECT_DOUBLE_EQ(c.Track("AB")->jam_spacing_m, 1.6);
  ASSERT_EQ(c.merges.size(), 2u);
  EXPECT_EQ(c.merges[0].inputs[1].link, "L.out");
  EXPECT_DOUBLE_EQ(c.merges[1].inputs[1].capacity_carts_per_s, 0.0);
  EXPECT_FALSE(c.merges[0].yield.has_value());
  ASSERT_TRUE(c.merges[1].yield.has_value());
  EXPECT_EQ(c.merges[1].yield->minor, "U.out");
  EXPECT_EQ(c.merges[1].yield->major, "AB");
  EXPECT_DOUBLE_EQ(c.merges[1].yield->alone_carts_per_s, 3.3);
  EXPECT_DOUBLE_EQ(c.merges[1].yield->block_s, 2.5);
  ASSERT_TRUE(c.travel_time.has_value());
  EXPECT_EQ(c.travel_time->traversals, 120);
  EXPECT_DOUBLE_EQ(c.travel_time->bpr_beta, 2.5);
}

TEST_F(CalibrationFile, MergesAreTheJunctionsTwoOrMoreSumoLinksEnter) {
  const std::vector<MergeLayout> merges = MergesOf(scenario_);
  ASSERT_EQ(merges.size(), 2u);
  EXPECT_EQ(merges[0].junction, "A");
  EXPECT_EQ(merges[0].inputs, (std::vector<std::string>{"BA", "L.out"}));
  EXPECT_EQ(merges[1].inputs, (std::vector<std::string>{"AB", "U.out"}));
  EXPECT_EQ(CalibratedTracksOf(scenario_), (std::vector<std::string>{"AB", "BA"}));
}

// The hash covers the layout and the cart type, not demand, windows or the controller.
TEST_F(CalibrationFile, LayoutHashCoversLayoutAndCartTypeOnly) {
  const std::string text = LayoutText(scenario_);
  EXPECT_THAT(text, HasSubstr("track AB A B length_m 16 speed_mps 10 successors []\n"));
  EXPECT_THAT(text, HasSubstr("station L loading junction A link  origin  source  capacity 5 servers 1 in_s "
                              "0.5 out_s 0.5\n"));
  EXPECT_EQ(LayoutSha256(scenario_), core::Sha256Hex(text));
  const std::string same[] = {
      Replace(kNode, "bags_per_s: 1,", "bags_per_s: 2,"),
      Replace(kNode, "window_s: [2, 8]", "window_s: [3, 9]"),
      Replace(kNode, "duration_s: 10", "duration_s: 20") + "controller: {weights: {alpha1: 5}}\n",
      Replace(kNode, "length_m: 16}", "length_m: 16, capacity_carts: 4}"),
  };
  for (const std::string& yaml : same) {
    EXPECT_EQ(LayoutSha256(LoadScenarioFromString(yaml, "x.yaml")), LayoutSha256(scenario_)) << yaml;
  }
  const std::string other[] = {
      Replace(kNode, "length_m: 16}", "length_m: 17}"),
      Replace(kNode, "gap_m: 0.1", "gap_m: 0.2"),
      Replace(kNode, "max_speed_mps: 10", "max_speed_mps: 9"),
      Replace(kNode, "capacity_carts: 5, load", "capacity_carts: 6, load"),
      Replace(kNode, "load_time_s: 0.5", "load_time_s: 1"),
      Replace(kNode, "x_m: 16", "x_m: 17"),
      std::string(kNode) + "sumo: {tau_s: 0.2}\n",
  };
  for (const std::string& yaml : other) {
    EXPECT_NE(LayoutSha256(LoadScenarioFromString(yaml, "x.yaml")), LayoutSha256(scenario_)) << yaml;
  }
}

TEST_F(CalibrationFile, ScenarioLoadsItsCalibrationRelativeToItsFile) {
  const std::string path = WriteScenarioWith(good_);
  const Scenario s = LoadScenario(path);
  ASSERT_NE(s.calibration, nullptr);
  EXPECT_THAT(s.calibration_path, HasSubstr("tiny.calibration.yaml"));
  EXPECT_DOUBLE_EQ(s.calibration->Track("AB")->saturation_flow_carts_per_s, 3.77);
  ASSERT_EQ(s.source_files.size(), 2u);
  EXPECT_EQ(s.source_files[1].sha256, core::Sha256Hex(good_));
}

TEST_F(CalibrationFile, CommandLineChoiceOverridesTheScenarios) {
  const std::string path = WriteScenarioWith(good_);
  const Scenario none = LoadScenario(path, std::string(kNoCalibration));
  EXPECT_EQ(none.calibration, nullptr);
  EXPECT_EQ(none.calibration_path, "");
  EXPECT_EQ(none.source_files.size(), 1u);
  // A calibration for a scenario that names none.
  const std::string dir = test::FreshTempDir();
  Write(dir + "/plain.yaml", kNode);
  Write(dir + "/other.yaml", good_);
  const Scenario chosen = LoadScenario(dir + "/plain.yaml", dir + "/other.yaml");
  ASSERT_NE(chosen.calibration, nullptr);
  EXPECT_EQ(chosen.calibration->source_path, dir + "/other.yaml");
  // `none` also drops a calibration that would be refused.
  const std::string bad = WriteScenarioWith(Replace(good_, "layout_sha256: ", "layout_sha256: 0"));
  EXPECT_EQ(LoadScenario(bad, std::string(kNoCalibration)).calibration, nullptr);
}

TEST_F(CalibrationFile, HashMismatchIsRefused) {
  const std::string longer = Replace(kNode, "length_m: 16}", "length_m: 17}");
  const Scenario other = LoadScenarioFromString(longer, "longer.yaml");
  try {
    LoadCalibrationFromString(good_, "cal.yaml", other);
    FAIL() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(fmt::format("cal.yaml: layout_sha256 '{}' does not match scenario 'tiny' "
                                                "(longer.yaml: layout_sha256 {})",
                                                LayoutSha256(scenario_), LayoutSha256(other))));
    EXPECT_THAT(e.what(), HasSubstr("run bagflow calibrate again"));
  }
}

TEST_F(CalibrationFile, MissingFileIsRefusedWithTheScenario) {
  const std::string dir = test::FreshTempDir();
  Write(dir + "/tiny.yaml", std::string(kNode) + "calibration: nowhere.yaml\n");
  try {
    LoadScenario(dir + "/tiny.yaml");
    FAIL() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + "/tiny.yaml: calibration: '"));
    EXPECT_THAT(e.what(), HasSubstr("where.yaml"));  // the long path is quoted shortened
    EXPECT_THAT(e.what(), HasSubstr("' is not a readable file (resolved against the scenario's folder)"));
  }
}

TEST_F(CalibrationFile, BadValuesAreRefusedNamingEntryValueAndRule) {
  const struct {
    std::string from, to, message;
  } cases[] = {
      {"saturation_flow_carts_per_s: 3.77", "saturation_flow_carts_per_s: 0",
       "cal.yaml: tracks: 'AB': saturation_flow_carts_per_s 0 carts/s must be in [0.001, 1000] carts/s"},
      {"capacity_carts: 11", "capacity_carts: 0",
       "cal.yaml: tracks: 'AB': capacity_carts 0 carts must be in [1, 1000000] carts"},
      {"capacity_carts: 11", "capacity_carts: 1.5",
       "cal.yaml: line 10: tracks[0] ('AB').capacity_carts: '1.5' "
       "is not an integer"},
      {"jam_spacing_m: 1.6", "jam_spacing_m: -1",
       "cal.yaml: tracks: 'AB': jam_spacing_m -1 m must be in [0.01, "
       "200] m"},
      {"in_rate_carts_per_s: 0.8", "in_rate_carts_per_s: .nan",
       "cal.yaml: line 7: stations[0] ('L').in_rate_carts_per_s: '.nan' is not a finite number"},
      {"out_rate_carts_per_s: 0.75", "out_rate_carts_per_s: 2000",
       "cal.yaml: stations: 'L': out_rate_carts_per_s 2000 carts/s must be in [0.001, 1000] carts/s"},
      {"{id: \"U\", in", "{id: \"X\", in", "cal.yaml: stations: 'X': is not a station of 'tiny'"},
      {"{id: \"U\", in", "{id: \"L\", in", "cal.yaml: stations: 'L': is given twice"},
      {"{id: \"BA\", sat", "{id: \"CD\", sat", "cal.yaml: tracks: 'CD': is not a track of 'tiny'"},
      {"seed: 7", "seed: -1", "cal.yaml: seed -1 must be in [0, 2147483647]"},
      {"format: bagflow-calibration-1", "format: bagflow-calibration-2",
       "cal.yaml: line 2: format: 'bagflow-calibration-2' is not bagflow-calibration-1, the format this "
       "bagflow "
       "reads"},
      {"seed: 7", "seed: 7\nextra: 1", "cal.yaml: line 2: extra: unknown key; expected one of: format,"},
      {"junction: \"B\"", "junction: \"Q\"",
       "cal.yaml: merges: 'Q': is not a merge of 'tiny' (a junction where two or more links enter)"},
      {"{link: \"U.out\"", "{link: \"BA\"",
       "cal.yaml: merges: 'B': input 'BA': does not enter the junction; its inputs are AB, U.out"},
      {"capacity_carts_per_s: 3\n", "capacity_carts_per_s: 3.2\n",
       "cal.yaml: merges: 'A': the inputs' capacities sum to 3 carts/s, not the merge's 3.2 carts/s (within "
       "1 %)"},
      {"minor: \"U.out\"", "minor: \"BA\"",
       "cal.yaml: merges: 'B': yield: minor 'BA' does not enter the junction; its inputs are AB, U.out"},
      {"minor: \"U.out\"", "minor: \"AB\"",
       "cal.yaml: merges: 'B': yield: minor and major are both 'AB'; they are two inputs"},
      {"block_s: 2.5", "block_s: -1", "cal.yaml: merges: 'B': yield: block_s -1 s must be in [0, 1000] s"},
      {"alone_carts_per_s: 3.3", "alone_carts_per_s: 0",
       "cal.yaml: merges: 'B': yield: alone_carts_per_s 0 carts/s must be in [0.001, 1000] carts/s"},
      {"block_s: 2.5}", "block_s: 2.5, extra: 1}", "yield.extra: unknown key"},
      {"experiment: jam", "experiment: wave", "cal.yaml: travel_time: experiment 'wave' must be jam or ramp"},
      {"bpr_beta: 2.5", "bpr_beta: 0.1", "cal.yaml: travel_time: bpr_beta 0.1 must be in [0.5, 20]"},
  };
  for (const auto& c : cases) {
    EXPECT_THAT(ErrorOfCalibration(Replace(good_, c.from, c.to)), HasSubstr(c.message)) << c.to;
  }
}

TEST_F(CalibrationFile, EveryStationTrackAndMergeInputMustAppear) {
  EXPECT_THAT(ErrorOfCalibration(Replace(good_,
                                         "  - {id: \"U\", in_rate_carts_per_s: 0.9, out_rate_carts_per_s: "
                                         "0.7}\n",
                                         "")),
              HasSubstr("cal.yaml: stations: station 'U' is missing; every station has its rates"));
  EXPECT_THAT(ErrorOfCalibration(Replace(good_,
                                         "  - {id: \"BA\", saturation_flow_carts_per_s: 3.76, "
                                         "capacity_carts: 11, jam_spacing_m: 1.6}\n",
                                         "")),
              HasSubstr("cal.yaml: tracks: track 'BA' is missing; every SUMO track has its figures"));
  EXPECT_THAT(ErrorOfCalibration(Replace(good_, "      - {link: \"L.out\", capacity_carts_per_s: 1}\n", "")),
              HasSubstr("cal.yaml: merges: 'A': input 'L.out' is missing"));
  EXPECT_EQ(ErrorOfCalibration(Replace(good_, "travel_time:", "unused:")).substr(0, 8), "cal.yaml");
}

}  // namespace
}  // namespace bagflow::network
