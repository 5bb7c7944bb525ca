// Every rule that rejects a scenario, with the message asserted (docs/scenario-format.md, "Validation
// rules").
#include <fstream>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"
#include "tests/network/load_errors.h"

namespace bagflow::network {
namespace {

using scenario_test::BadCase;
using scenario_test::ErrorOf;

using ::testing::HasSubstr;

// A small valid node-view scenario: a two-track loop A⇄B with L at A and U at B.
const char* kBase = R"(
name: tiny
view: node
time: {dt_s: 0.5, duration_s: 10}
carts: {fleet: 3, initial: {L: 2, U: 1}, length_m: 1.5, gap_m: 0.1, max_speed_mps: 10}
junctions:
  - {id: A}
  - {id: B}
tracks:
  - {id: AB, from: A, to: B, length_m: 16}
  - {id: BA, from: B, to: A, length_m: 16}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 5, load_time_s: 0.5, store_empty_time_s: 0.5}
  - {id: U, kind: unloading, junction: B, capacity_carts: 5, unload_time_s: 0.5, release_time_s: 0.5,
     window_s: [2, 8]}
demand:
  rates:
    - {from: L, to: U, bags_per_s: 1, start_s: 0, end_s: 4}
)";

using test::Replace;

TEST(Validation, BaseScenarioIsValid) { EXPECT_NO_THROW(LoadScenarioFromString(kBase, "tiny.yaml")); }

class RejectsBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(RejectsBadInput, NamesFileEntryValueAndRule) { ExpectRefused(kBase, GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Rules, RejectsBadInput,
    ::testing::Values(
        BadCase{"duplicate_junction", "  - {id: B}", "  - {id: A}", "junction id 'A' is defined twice"},
        BadCase{"duplicate_track", "{id: BA,", "{id: AB,", "track id 'AB' is defined twice"},
        BadCase{"unknown_to", "{id: AB, from: A, to: B,", "{id: AB, from: A, to: J99,",
                "track 'AB': to-junction 'J99' is not defined"},
        BadCase{"unknown_from", "{id: BA, from: B,", "{id: BA, from: Q,",
                "track 'BA': from-junction 'Q' is not defined"},
        BadCase{"negative_length", "to: B, length_m: 16", "to: B, length_m: -3",
                "track 'AB': length_m -3 m must be in [0.1, 100000] m"},
        BadCase{"too_short", "to: B, length_m: 16", "to: B, length_m: 1",
                "track 'AB': length 1 m holds no cart"},
        BadCase{"zero_speed", "max_speed_mps: 10}", "max_speed_mps: 0}",
                "carts: max_speed_mps 0 m/s must be in [0.01, 100] m/s"},
        BadCase{"zero_dt", "dt_s: 0.5", "dt_s: 0", "time: dt_s 0 s must be in [0.001, 3600] s"},
        BadCase{"zero_capacity", "{id: AB, from: A, to: B, length_m: 16}",
                "{id: AB, from: A, to: B, length_m: 16, capacity_carts: 0}",
                "track 'AB': capacity_carts 0 carts must be in [1, 1000000] carts"},
        BadCase{"successor_in_node_view", "{id: AB, from: A, to: B, length_m: 16}",
                "{id: AB, from: A, to: B, length_m: 16, successors: [BA]}",
                "successors are given only in the link view"},
        BadCase{"window_reversed", "window_s: [2, 8]", "window_s: [8, 2]",
                "window [8, 2) s must open before it closes"},
        BadCase{"window_on_loading", "store_empty_time_s: 0.5}", "store_empty_time_s: 0.5, window_s: [1, 2]}",
                "window_s is for unloading stations only"},
        BadCase{"demand_unknown_station", "{from: L, to: U,", "{from: L, to: X,",
                "demand: rates L→X: to 'X' is not an unloading station"},
        BadCase{"demand_from_unloading", "{from: L, to: U,", "{from: U, to: U,",
                "from 'U' is not a loading station"},
        BadCase{"station_unknown_junction", "junction: B, capacity_carts: 5",
                "junction: Z, capacity_carts: 5", "station 'U': junction 'Z' is not defined"},
        BadCase{"fleet_mismatch", "fleet: 3", "fleet: 4", "initial carts sum to 3, but the fleet is 4"},
        BadCase{"unknown_view", "view: node", "view: graph", "'graph' is not a view"},
        BadCase{"not_a_number", "length_m: 16}", "length_m: sixteen}", "'sixteen' is not a number"},
        BadCase{"unknown_key", "load_time_s: 0.5,", "lod_time_s: 0.5,", "lod_time_s: unknown key"},
        BadCase{"unknown_kind", "kind: unloading", "kind: sorter", "'sorter' is not a station kind"},
        BadCase{"sumo_step_above_tau", "name: tiny", "name: tiny\nsumo: {step_s: 0.2, tau_s: 0.1}",
                "sumo: step_s 0.2 s must not exceed tau_s 0.1 s"},
        BadCase{"segment_reversed", "start_s: 0, end_s: 4", "start_s: 4, end_s: 1",
                "must start before it ends"},
        BadCase{"no_return_path", "  - {id: BA, from: B, to: A, length_m: 16}", "",
                "empty carts cannot return to loading station 'L'"},
        BadCase{"bad_controller", "name: tiny", "name: tiny\ncontroller: {name: magic}",
                "controller: name 'magic' is not a controller"},
        BadCase{"bad_horizon", "name: tiny", "name: tiny\ncontroller: {horizon_steps: 0}",
                "controller: horizon_steps 0 steps must be in [1, 1000] steps"},
        BadCase{"missing_manifest", "demand:\n", "demand:\n  manifest: missing-bags.csv\n",
                "demand: manifest: 'missing-bags.csv' is not a readable file"},
        BadCase{"bad_mpc_every", "name: tiny", "name: tiny\ncontroller: {mpc_every_steps: 0}",
                "controller: mpc_every_steps 0 steps must be in [1, 1000000] steps"},
        BadCase{"bad_plant", "name: tiny", "name: tiny\nplant: {kind: real}",
                "plant: kind 'real' must be sumo or flow"},
        BadCase{"fault_target", "name: tiny",
                "name: tiny\nfaults: [{kind: track_closure, target: ZZ, start_s: 1, end_s: 2}]",
                "faults: track_closure on 'ZZ': target is not a track"},
        BadCase{"surge_target", "name: tiny",
                "name: tiny\nfaults: [{kind: demand_surge, target: U, start_s: 1, end_s: 2, factor: 2}]",
                "target must be a loading station"},
        BadCase{"missing_time", "time: {dt_s: 0.5, duration_s: 10}", "", "time: is required"},
        BadCase{"early_unloading_mode", "name: tiny", "name: tiny\nearly_unloading: later",
                "early_unloading: 'later' is not a mode; expected accept or refuse"},
        BadCase{"kpi_warmup_negative", "name: tiny", "name: tiny\nkpi: {warmup_s: -1}",
                "kpi: warmup_s -1 s must be in [0, 1000000] s"},
        BadCase{"kpi_period_zero", "name: tiny", "name: tiny\nkpi: {period_s: 0}",
                "kpi: period_s 0 s must be in [0.001, 1000000] s"},
        BadCase{"kpi_period_below_step", "name: tiny", "name: tiny\nkpi: {period_s: 0.25}",
                "kpi: period_s 0.25 s must be at least time.dt_s 0.5 s"},
        BadCase{"kpi_unknown_key", "name: tiny", "name: tiny\nkpi: {warm_up_s: 10}",
                "kpi.warm_up_s: unknown key; expected one of: warmup_s, period_s"}));

// The refusal is implemented in the node view only: elsewhere the option is refused, naming the view.
TEST(Validation, EarlyUnloadingRefuseNeedsTheNodeView) {
  for (const char* name : {"ch3-single-od", "ch4-robust"}) {
    const std::string text = "early_unloading: refuse\n" + test::ReadFile(test::ScenarioPath(name));
    EXPECT_THAT(ErrorOf(text), HasSubstr("early_unloading: refuse is implemented in the node view only"))
        << name;
    EXPECT_NO_THROW(LoadScenarioFromString(
        "early_unloading: accept\n" + test::ReadFile(test::ScenarioPath(name)), test::ScenarioPath(name)))
        << name;
  }
  const Scenario refuse =
      LoadScenarioFromString("early_unloading: refuse\n" + std::string(kBase), "tiny.yaml");
  EXPECT_EQ(refuse.early_unloading, EarlyUnloading::kRefuse);
  EXPECT_EQ(LoadScenarioFromString(kBase, "tiny.yaml").early_unloading, EarlyUnloading::kAccept);
  EXPECT_DOUBLE_EQ(LoadScenarioFromString(kBase, "tiny.yaml").kpi.warmup_s, 0.0);
  EXPECT_DOUBLE_EQ(LoadScenarioFromString(kBase, "tiny.yaml").kpi.period_s, 3600.0);
}

TEST(Validation, InitialCartsOverStackCapacity) {
  const std::string yaml = Replace(Replace(kBase, "initial: {L: 2, U: 1}", "initial: {L: 0, U: 3}"),
                                   "capacity_carts: 5, unload", "capacity_carts: 2, unload");
  EXPECT_THAT(ErrorOf(yaml), HasSubstr("carts: initial: station 'U': 3 carts exceed its capacity 2"));
}

TEST(Validation, JunctionOnNoPath) {
  // C is reachable from A but leads nowhere: it lies on no path from a loading to an unloading station.
  const std::string yaml = Replace(
      Replace(kBase, "  - {id: B}", "  - {id: B}\n  - {id: C}"), "  - {id: BA, from: B, to: A, length_m: 16}",
      "  - {id: BA, from: B, to: A, length_m: 16}\n  - {id: AC, from: A, to: C, length_m: 16}");
  EXPECT_THAT(ErrorOf(yaml), HasSubstr("junction 'C' is on no path from a loading to an unloading station"));
}

TEST(Validation, UnreachableDemand) {
  // Two separate loops: L at A⇄B, U at C⇄D: U cannot be reached from L.
  const std::string yaml = Replace(
      Replace(Replace(kBase, "  - {id: B}", "  - {id: B}\n  - {id: C}\n  - {id: D}"),
              "  - {id: BA, from: B, to: A, length_m: 16}",
              "  - {id: BA, from: B, to: A, length_m: 16}\n  - {id: CD, from: C, to: D, length_m: 16}\n"
              "  - {id: DC, from: D, to: C, length_m: 16}"),
      "junction: B, capacity_carts: 5", "junction: D, capacity_carts: 5");
  EXPECT_THAT(ErrorOf(yaml), HasSubstr("unloading station 'U' cannot be reached from loading station 'L'"));
}

TEST(Validation, YamlSyntaxErrorNamesTheLine) {
  EXPECT_THAT(ErrorOf("name: x\nview: [node\n"), HasSubstr("bad.yaml: line"));
}

TEST(Validation, MissingFile) {
  try {
    LoadScenario("/nonexistent/s.yaml");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/s.yaml: cannot open the scenario file"));
  }
}

TEST(Manifest, LoadsBagsAndChecksTheirStations) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/bags.csv") << "bag_id,arrival_s,origin,destination\nb1,0.5,L,U\nb2,1.25,L,U\n";
  const Scenario s = LoadScenarioFromString(Replace(kBase, "demand:\n", "demand:\n  manifest: bags.csv\n"),
                                            dir + "/tiny.yaml");
  ASSERT_EQ(s.demand.manifest.size(), 2u);
  EXPECT_EQ(s.demand.manifest[1].id, "b2");
  EXPECT_DOUBLE_EQ(s.demand.manifest[1].arrival_s, 1.25);
  std::ofstream(dir + "/bad.csv") << "bag_id,arrival_s,origin,destination\nb1,soon,L,U\n";
  EXPECT_THAT(ErrorOf(Replace(kBase, "demand:\n", "demand:\n  manifest: " + dir + "/bad.csv\n")),
              HasSubstr("bad.csv: line 2: arrival_s 'soon' is not a number"));
  std::ofstream(dir + "/twice.csv") << "b1,0,L,U\nb1,1,L,U\n";
  EXPECT_THAT(ErrorOf(Replace(kBase, "demand:\n", "demand:\n  manifest: " + dir + "/twice.csv\n")),
              HasSubstr("twice.csv: line 2: bag id 'b1' appears twice"));
  std::ofstream(dir + "/nowhere.csv") << "b1,0,U,L\n";
  EXPECT_THAT(ErrorOf(Replace(kBase, "demand:\n", "demand:\n  manifest: " + dir + "/nowhere.csv\n")),
              HasSubstr("from 'U' is not a loading station"));
}

TEST(Validation, RatesInBagsPerMinute) {
  const Scenario s = LoadScenarioFromString(Replace(kBase, "bags_per_s: 1,", "bags_per_min: 30,"), "x.yaml");
  EXPECT_DOUBLE_EQ(s.demand.nominal[0].segments[0].bags_per_s, 0.5);
  EXPECT_THAT(ErrorOf(Replace(kBase, "bags_per_s: 1,", "bags_per_s: 1, bags_per_min: 30,")),
              HasSubstr("give either bags_per_s or bags_per_min, not both"));
}

}  // namespace
}  // namespace bagflow::network
