// Bad scenario files that once crashed a dependency, hung, overflowed an integer, were silently accepted or
// refused only by a later stage: each is refused by validation with a message naming the file, the entry,
// the value and the rule (docs/scenario-format.md, "Bounds" and "Validation rules").
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_bounds.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_link.h"
#include "tests/common/tiny_node.h"
#include "tests/network/load_errors.h"

namespace bagflow::network {
namespace {

using scenario_test::ErrorOf;

using test::Replace;
using ::testing::HasSubstr;
using ::testing::Not;

// A small valid node-view scenario: a two-track loop A⇄B with L at A and U at B.
const char* const kNode = test::kTinyNode;

// A small valid vertical-view scenario (one OD pair through one network link).
const char* kVertical = R"(
name: tiny-vertical
view: vertical
time: {dt_s: 1, duration_s: 20}
carts: {fleet: 10, initial: {L: 10}, max_speed_mps: 1}
junctions: [{id: A}, {id: B}]
tracks:
  - {id: AB, from: A, to: B, length_m: 3}
  - {id: BA, from: B, to: A, length_m: 3}
stations:
  - {id: L, kind: loading, junction: A}
  - {id: U, kind: unloading, junction: B}
demand:
  rates:
    - {from: L, to: U, bags_per_s: 0.5, start_s: 0, end_s: 10}
)";

TEST(Reliability, BaseScenariosAreValid) {
  EXPECT_NO_THROW(LoadScenarioFromString(kNode, "tiny.yaml"));
  EXPECT_NO_THROW(LoadScenarioFromString(test::kTinyLink, "tiny-link.yaml"));
  EXPECT_EQ(ErrorOf(kVertical), "(no error)");
}

struct Example {
  const char* name;
  const char* base;
  const char* from;
  const char* to;
  const char* message;  // after "bad.yaml: "
};

class IssueExample : public ::testing::TestWithParam<Example> {};

TEST_P(IssueExample, IsRefusedWithFileEntryValueAndRule) {
  const Example& e = GetParam();
  const std::string yaml = Replace(e.base, e.from, e.to);
  ASSERT_NE(yaml, e.base) << e.name << ": the replacement did not apply";
  const std::string message = ErrorOf(yaml);
  EXPECT_THAT(message, HasSubstr(std::string("bad.yaml: ") + e.message)) << e.name;
  EXPECT_LT(message.size(), 400u) << e.name;
  EXPECT_EQ(message.find('\n'), std::string::npos) << e.name;
}

INSTANTIATE_TEST_SUITE_P(
    Examples, IssueExample,
    ::testing::Values(
        // Values that made Clp or netconvert abort.
        Example{"rate_1e200", kNode, "bags_per_s: 1,", "bags_per_s: 1e200,",
                "demand: rates L→U: rate 1e+200 bags/s must be in [0, 1000] bags/s"},
        Example{"alpha1_1e300", kNode, "name: tiny", "name: tiny\ncontroller: {weights: {alpha1: 1e300}}",
                "controller: weights: alpha1 1e+300 must be in [0, 1000000]"},
        Example{"junction_inf", kNode, "{id: A, x_m: 0,", "{id: A, x_m: .inf,",
                "line 7: junctions[0] ('A').x_m: '.inf' is not a finite number"},
        Example{"junction_nan", kNode, "{id: B, x_m: 16, y_m: 0}", "{id: B, x_m: 16, y_m: .nan}",
                "line 8: junctions[1] ('B').y_m: '.nan' is not a finite number"},
        // Values that hung or blew up the memory.
        Example{"track_1e9", kNode, "to: B, length_m: 16", "to: B, length_m: 1e9",
                "track 'AB': length_m 1e+09 m must be in [0.1, 100000] m"},
        Example{"rate_1e100", kNode, "bags_per_s: 1,", "bags_per_s: 1e100,",
                "demand: rates L→U: rate 1e+100 bags/s must be in [0, 1000] bags/s"},
        // Values that overflowed an integer.
        Example{"station_time_1e10", kNode, "load_time_s: 0.5", "load_time_s: 1e10",
                "station 'L': out time 1e+10 s must be in [0, 86400] s"},
        Example{"dt_1e-10", kNode, "dt_s: 0.5", "dt_s: 1e-10",
                "time: dt_s 1e-10 s must be in [0.001, 3600] s"},
        Example{"track_5e9", kNode, "to: B, length_m: 16", "to: B, length_m: 5e9",
                "track 'AB': length_m 5e+09 m must be in [0.1, 100000] m"},
        // Silent acceptance.
        Example{"duplicate_key", kNode, "dt_s: 0.5,", "dt_s: 0.5, dt_s: -1,",
                "line 4: time.dt_s: the key is given twice in one map (first on line 4); give it once"},
        Example{"second_document", kNode, "     window_s: [2, 8]}", "     window_s: [2, 8]}\n---\nview: [",
                "line 19: not valid YAML: end of sequence flow not found"},
        Example{
            "second_valid_document", kNode, "     window_s: [2, 8]}",
            "     window_s: [2, 8]}\n---\nname: x\n",
            "line 16: a second YAML document (after '---', or where the YAML stops being one): a scenario "
            "file holds exactly one"},
        Example{"negative_node_weight", kNode, "name: tiny", "name: tiny\ncontroller: {weights: {s0: -1000}}",
                "controller: weights: s0 -1000 must be in [0, 1000000]"},
        Example{"gap_1.8e19", kNode, "gap_m: 0.1", "gap_m: 1.8e19",
                "carts: gap_m 1.8e+19 m must be in [0, 100] m"},
        Example{"accel_1e308", kNode, "max_speed_mps: 10}", "max_speed_mps: 10, accel_mps2: 1e308}",
                "carts: accel_mps2 1e+308 m/s² must be in [0.01, 100] m/s²"},
        Example{"dt_1e38", kNode, "dt_s: 0.5", "dt_s: 1e38", "time: dt_s 1e+38 s must be in [0.001, 3600] s"},
        Example{"duration_too_many_steps", kNode, "duration_s: 10", "duration_s: 900000",
                "time: duration_s 900000 s is 1.8e+06 steps of dt_s 0.5 s; a run holds at most 1e+06 steps"},
        // Rules that only a later stage applied.
        Example{"vertical_track_closure", kVertical, "name: tiny-vertical",
                "name: tiny-vertical\nfaults: [{kind: track_closure, target: AB, start_s: 1, end_s: 2}]",
                "faults: track_closure on 'AB': the vertical view has no tracks or stations to fault"},
        Example{"vertical_weight_inf", kVertical, "name: tiny-vertical",
                "name: tiny-vertical\ncontroller: {weights: {c_tw: .inf}}",
                "line 3: controller.weights.c_tw: '.inf' is not a finite number"},
        Example{"successor_contradicts_to", test::kTinyLink, "successors: [d]}", "successors: [c]}",
                "track 'n': ends at junction 'C' but its successor 'c' starts at 'D'"},
        Example{"tiny_u_max", test::kTinyLink, "controller: {u_max_carts_per_s: 4}",
                "controller: {u_max_carts_per_s: 1e-12}",
                "controller: u_max 1e-12 carts/s must be in [0.001, 1000] carts/s"},
        // Messages.
        Example{"dt_inf_rule", kNode, "dt_s: 0.5", "dt_s: .inf",
                "line 4: time.dt_s: '.inf' is not a finite number"},
        Example{"huge_integer", kNode, "fleet: 3", "fleet: 1e30",
                "line 5: carts.fleet: '1e30' is outside the integer range [-2147483647, 2147483647]"}));

// yaml-cpp 0.7's LoadAll never returned on this (a fuzzing find: a stray ',' after a block sequence), its
// memory growing by gigabytes; the loader asks its parser for two documents at most.
TEST(Reliability, AStrayCommaAfterABlockSequenceIsRefused) {
  EXPECT_THAT(
      ErrorOf("- {id: a}\n, {id: b}\n"),
      HasSubstr("bad.yaml: line 2: a second YAML document (after '---', or where the YAML stops being "
                "one): a scenario file holds exactly one"));
}

TEST(Reliability, LongValuesAreEchoedShortened) {
  const std::string long_name(100000, 'x');
  const std::string message = ErrorOf(Replace(kNode, "kind: unloading", "kind: " + long_name));
  EXPECT_THAT(message, HasSubstr("bad.yaml: "));
  EXPECT_THAT(message, HasSubstr("(100000 chars)"));
  EXPECT_LT(message.size(), 400u);
  const std::string long_id = ErrorOf(Replace(kNode, "{id: AB,", "{id: " + std::string(500, 'T') + ","));
  EXPECT_THAT(long_id, HasSubstr("(500 chars)"));
  EXPECT_LT(long_id.size(), 400u);
}

// A plain scalar with a blank line in it holds a newline; the item's label quotes it on the message's one
// line.
TEST(Reliability, AnIdWithALineBreakStaysOnOneLine) {
  const std::string message = ErrorOf(Replace(kNode, "{id: AB, from: A,", "{id: A\n\n    B,"));
  EXPECT_THAT(message, HasSubstr("from: is required"));
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// A fuzzing find: a key holding a control character, given twice, was echoed raw into a two-line message.
TEST(Reliability, ADuplicateKeyWithAControlCharacterStaysOnOneLine) {
  const std::string message = ErrorOf("name: tiny\n\"x\\ny\": 1\n\"x\\ny\": 2\n");  // a key "x<LF>y", twice
  EXPECT_THAT(message, HasSubstr("the key is given twice")) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(Reliability, DuplicateKeyNamesBothLines) {
  const std::string message = ErrorOf(Replace(kNode, "view: node", "view: node\nview: link"));
  EXPECT_THAT(message,
              HasSubstr("bad.yaml: line 4: view: the key is given twice in one map (first on line 3)"));
}

// The example scale of a large airport: 35 km of track, 4 000 carts, a run of hours.
TEST(Reliability, BoundsHoldALargeAirport) {
  std::string yaml =
      Replace(kNode, "fleet: 3, initial: {L: 2, U: 1}", "fleet: 4000, initial: {L: 3000, U: 1000}");
  yaml = Replace(yaml, "capacity_carts: 5, load", "capacity_carts: 3000, load");
  yaml = Replace(yaml, "capacity_carts: 5, unload", "capacity_carts: 1000, unload");
  yaml = Replace(yaml, "length_m: 16}\n  - {id: BA, from: B, to: A, length_m: 16}",
                 "length_m: 17500}\n  - {id: BA, from: B, to: A, length_m: 17500}");
  yaml = Replace(yaml, "x_m: 16,", "x_m: 17500,");
  yaml = Replace(yaml, "duration_s: 10", "duration_s: 14400");
  EXPECT_EQ(ErrorOf(yaml), "(no error)");
}

TEST(Reliability, EveryBoundIsFiniteAndOrdered) {
  for (const Bound& b : ScenarioBounds()) {
    EXPECT_TRUE(std::isfinite(b.min) && std::isfinite(b.max) && b.min <= b.max) << b.entry;
    EXPECT_EQ(CheckBound(b.min, b), "") << b.entry;
    EXPECT_EQ(CheckBound(b.max, b), "") << b.entry;
    EXPECT_THAT(CheckBound(b.max * 2 + 1, b), HasSubstr("must be in [")) << b.entry;
    EXPECT_EQ(CheckBound(std::nan(""), b), "must be finite") << b.entry;
  }
}

// docs/scenario-format.md's table lists every bound with the same range.
TEST(Reliability, BoundsAreDocumented) {
  const std::string doc = test::ReadFile(std::string(BAGFLOW_SOURCE_DIR) + "/docs/scenario-format.md");
  for (const Bound& b : ScenarioBounds()) {
    EXPECT_THAT(doc, HasSubstr(fmt::format("| `{}` |", b.entry))) << b.entry;
  }
}

}  // namespace
}  // namespace bagflow::network
