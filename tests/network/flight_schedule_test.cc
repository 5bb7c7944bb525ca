// Flight schedules (network/flight_schedule.h, docs/scenario-format.md "demand.flights"): windows, arrival
// quantiles and station shares against hand computations, and every rule that refuses a schedule.
#include "network/flight_schedule.h"

#include <cmath>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_loader.h"
#include "network/scenario_overrides.h"
#include "tests/common/test_util.h"
#include "tests/network/load_errors.h"

namespace bagflow::network {
namespace {

using scenario_test::BadCase;
using scenario_test::ErrorOf;

using test::Replace;
using ::testing::HasSubstr;

TEST(FlightSchedule, MakeupWindowIsRelativeToTheDepartureAndOpensNoEarlierThanTheRun) {
  const MakeupRules rules{800, 200};
  const TimeWindow w = MakeupWindow({"F", "U", 1000, 0, {}}, rules);
  EXPECT_DOUBLE_EQ(w.open_s, 200);
  EXPECT_DOUBLE_EQ(w.close_s, 800);
  const TimeWindow early = MakeupWindow({"F", "U", 500, 0, {}}, rules);  // opened 300 s before the run
  EXPECT_DOUBLE_EQ(early.open_s, 0);
  EXPECT_DOUBLE_EQ(early.close_s, 300);
}

TEST(FlightSchedule, TriangularQuantileMatchesTheInverseDistribution) {
  // [0, 10] with the mode at 4: F(x) = x² / 40 below 4, 1 − (10 − x)² / 60 above.
  EXPECT_DOUBLE_EQ(TriangularQuantile(0.0, 0, 4, 10), 0);
  EXPECT_DOUBLE_EQ(TriangularQuantile(0.1, 0, 4, 10), 2);                      // 2² / 40 = 0.1
  EXPECT_DOUBLE_EQ(TriangularQuantile(0.4, 0, 4, 10), 4);                      // the mode holds 40 % below it
  EXPECT_NEAR(TriangularQuantile(0.9, 0, 4, 10), 10 - std::sqrt(6.0), 1e-12);  // (10 − x)² / 60 = 0.1
  EXPECT_DOUBLE_EQ(TriangularQuantile(1.0, 0, 4, 10), 10);
  EXPECT_DOUBLE_EQ(TriangularQuantile(0.5, 0, 0, 10), 10 - std::sqrt(50.0));  // mode at the start
}

TEST(FlightSchedule, SmoothRoundRobinFollowsTheShares) {
  // Weights 3 : 1: credits (0.75, 0.25) → A; (0.5, 0.5) → A (tie: the first); (0.25, 0.75) → B; (1, 0) → A.
  EXPECT_EQ(SmoothRoundRobin({3, 1}, 4), (std::vector<int>{0, 0, 1, 0}));
  // Every prefix within one item of its exact share.
  const std::vector<double> w = {2, 5, 0, 3};
  const std::vector<int> picks = SmoothRoundRobin(w, 100);
  std::vector<int> count(w.size(), 0);
  for (std::size_t i = 0; i < picks.size(); ++i) {
    ++count[static_cast<std::size_t>(picks[i])];
    for (std::size_t k = 0; k < w.size(); ++k) EXPECT_LE(std::abs(count[k] - (i + 1) * w[k] / 10.0), 1.0);
  }
  EXPECT_EQ(count, (std::vector<int>{20, 50, 0, 30}));
}

TEST(FlightSchedule, BagsArriveAtTheCurvesMidQuantiles) {
  // Departure 1000, check-in on [100, 700] with the peak at 400: F = (x − 100)² / 180000 below 400, half
  // the mass on either side. Four bags at p = 1/8, 3/8, 5/8, 7/8.
  const CheckinRules rules{900, 600, 300, {{"A", 3}, {"B", 1}}};
  const std::vector<ManifestBag> bags = FlightBags({"KL1", "U", 1000, 4, {}}, rules);
  ASSERT_EQ(bags.size(), 4u);
  const double d = std::sqrt(0.375 * 180000);  // 259.81
  const std::vector<double> expected = {250, 100 + d, 700 - d, 550};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(bags[i].arrival_s, expected[i], 1e-9) << i;
    EXPECT_EQ(bags[i].destination, "U");
    EXPECT_EQ(bags[i].id, "KL1-" + std::to_string(i + 1));
  }
  EXPECT_EQ(bags[0].origin, "A");
  EXPECT_EQ(bags[1].origin, "A");
  EXPECT_EQ(bags[2].origin, "B");
  EXPECT_EQ(bags[3].origin, "A");
  // A flight's own shares replace the rules'; arrivals before the run wait at t = 0.
  // Departure 700: check-in on [−200, 400], peak at 100; p = 1/8 at −50 waits at 0, p = 3/8 at 59.81.
  const std::vector<ManifestBag> early = FlightBags({"E", "U", 700, 4, {{"B", 1}}}, rules);
  EXPECT_DOUBLE_EQ(early[0].arrival_s, 0);
  EXPECT_NEAR(early[1].arrival_s, -200 + d, 1e-9);
  EXPECT_EQ(early[0].origin, "B");
  EXPECT_EQ(early[1].origin, "B");
}

TEST(FlightSchedule, ADrawHasPoissonCountsTheCurvesArrivalsAndTheShares) {
  // Departure 1000, check-in on [100, 700] peaking at 400 (half the mass either side); shares A 3 : B 1.
  const FlightSchedule schedule{{800, 200},
                                {900, 600, 300, {{"A", 3}, {"B", 1}}},
                                {{"F", "U", 1000, 50, {}}, {"G", "V", 1100, 20, {}}}};
  const int seeds = 200;
  double f_bags = 0, g_bags = 0, before_peak = 0, at_a = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::vector<ManifestBag> bags = DrawScheduleBags(schedule, seed);
    std::map<std::string, int> next = {{"F", 1}, {"G", 1}};
    for (std::size_t i = 0; i < bags.size(); ++i) {
      const ManifestBag& b = bags[i];
      if (i > 0) {
        EXPECT_LE(bags[i - 1].arrival_s, b.arrival_s);  // in arrival order
      }
      const std::string flight = b.id.substr(0, 1);
      EXPECT_EQ(b.id, flight + "-" + std::to_string(next[flight]++));  // numbered in arrival order
      EXPECT_EQ(b.destination, flight == "F" ? "U" : "V");
      const double lo = flight == "F" ? 100 : 200;
      EXPECT_GE(b.arrival_s, lo);
      EXPECT_LE(b.arrival_s, lo + 600);
      if (flight == "F") {
        ++f_bags;
        before_peak += b.arrival_s < 400;
        at_a += b.origin == "A";
      } else {
        ++g_bags;
      }
    }
  }
  // Mean counts within 4 standard errors of the flights' bags (Poisson: variance = mean); F's arrivals
  // before the peak and at A within 4 standard errors of 1/2 and 3/4.
  EXPECT_NEAR(f_bags / seeds, 50, 4 * std::sqrt(50.0 / seeds));
  EXPECT_NEAR(g_bags / seeds, 20, 4 * std::sqrt(20.0 / seeds));
  EXPECT_NEAR(before_peak / f_bags, 0.5, 4 * std::sqrt(0.25 / f_bags));
  EXPECT_NEAR(at_a / f_bags, 0.75, 4 * std::sqrt(0.75 * 0.25 / f_bags));
  // One seed, one day; another seed, another.
  const auto same = [](const std::vector<ManifestBag>& a, const std::vector<ManifestBag>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].id != b[i].id || a[i].arrival_s != b[i].arrival_s || a[i].origin != b[i].origin) return false;
    }
    return true;
  };
  EXPECT_TRUE(same(DrawScheduleBags(schedule, 7), DrawScheduleBags(schedule, 7)));
  EXPECT_FALSE(same(DrawScheduleBags(schedule, 7), DrawScheduleBags(schedule, 8)));
}

TEST(FlightSchedule, AScheduleDrawsAtMostTenMillionBags) {
  FlightSchedule schedule{{800, 200}, {900, 600, 300, {{"A", 1}}}, {}};
  for (int i = 0; i < 11; ++i) schedule.flights.push_back({"F" + std::to_string(i), "U", 1000, 1000000, {}});
  EXPECT_EQ(CheckSchedule(schedule),
            "list: the flights hold 11000000 bags; a schedule draws at most 10000000");
  schedule.flights.pop_back();
  EXPECT_EQ(CheckSchedule(schedule), "");
}

// Two loading stations at A, two make-up stations at B.
const char* kBase = R"(
name: flights
view: node
time: {dt_s: 1, duration_s: 1200}
carts: {fleet: 4, initial: {L1: 2, L2: 2}}
junctions:
  - {id: A}
  - {id: B}
tracks:
  - {id: AB, from: A, to: B, length_m: 16}
  - {id: BA, from: B, to: A, length_m: 16}
stations:
  - {id: L1, kind: loading, junction: A, capacity_carts: 5}
  - {id: L2, kind: loading, junction: A, capacity_carts: 5}
  - {id: U1, kind: unloading, junction: B, capacity_carts: 5}
  - {id: U2, kind: unloading, junction: B, capacity_carts: 5}
demand:
  flights:
    makeup: {open_before_s: 800, close_before_s: 200}
    checkin: {open_before_s: 900, peak_before_s: 600, close_before_s: 300, shares: {L2: 1, L1: 3}}
    list:
      - {id: F1, station: U1, departure_s: 1000, bags: 4}
      - {id: F2, station: U2, departure_s: 1100, bags: 3, shares: {L2: 1}}
)";

TEST(FlightSchedule, ScenarioGetsTheWindowsAndTheBags) {
  const Scenario s = LoadScenarioFromString(kBase, "flights.yaml");
  const Station& u1 = s.stations[static_cast<std::size_t>(s.StationIndex("U1"))];
  const Station& u2 = s.stations[static_cast<std::size_t>(s.StationIndex("U2"))];
  ASSERT_TRUE(u1.window && u2.window);
  EXPECT_DOUBLE_EQ(u1.window->open_s, 200);
  EXPECT_DOUBLE_EQ(u1.window->close_s, 800);
  EXPECT_DOUBLE_EQ(u2.window->open_s, 300);
  EXPECT_DOUBLE_EQ(u2.window->close_s, 900);
  ASSERT_EQ(s.demand.manifest.size(), 7u);
  std::map<std::string, std::string> origin;
  for (std::size_t i = 0; i < s.demand.manifest.size(); ++i) {
    const ManifestBag& bag = s.demand.manifest[i];
    origin[bag.id] = bag.origin;
    if (i > 0) {
      EXPECT_LE(s.demand.manifest[i - 1].arrival_s, bag.arrival_s);  // in arrival order
    }
  }
  // The file's order of the shares is the round robin's tie order: credits (L2, L1) = (0.25, 0.75) → L1;
  // (0.5, 0.5) → L2, the first; (−0.25, 1.25) → L1; (0, 1) → L1.
  EXPECT_EQ(origin["F1-1"], "L1");
  EXPECT_EQ(origin["F1-2"], "L2");
  EXPECT_EQ(origin["F1-3"], "L1");
  EXPECT_EQ(origin["F1-4"], "L1");
  EXPECT_EQ(origin["F2-1"], "L2");
  EXPECT_EQ(origin["F2-3"], "L2");
  // A station's own window_s equal to its flight's is accepted.
  EXPECT_NO_THROW(LoadScenarioFromString(
      Replace(kBase, "{id: U1, kind: unloading, junction: B, capacity_carts: 5}",
              "{id: U1, kind: unloading, junction: B, capacity_carts: 5, window_s: [200, 800]}"),
      "flights.yaml"));
}

class RejectsBadSchedule : public ::testing::TestWithParam<BadCase> {};

TEST_P(RejectsBadSchedule, NamesFileEntryValueAndRule) { ExpectRefused(kBase, GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Rules, RejectsBadSchedule,
    ::testing::Values(
        BadCase{"not_unloading", "station: U2, departure_s: 1100", "station: L1, departure_s: 1100",
                "demand: flights: list: flight 'F2': station 'L1' is not an unloading station"},
        BadCase{"two_flights_one_station", "station: U2, departure_s: 1100", "station: U1, departure_s: 1100",
                "flight 'F2': station 'U1' already makes up flight 'F1'; a station has one window"},
        BadCase{"window_conflict", "{id: U1, kind: unloading, junction: B, capacity_carts: 5}",
                "{id: U1, kind: unloading, junction: B, capacity_carts: 5, window_s: [100, 800]}",
                "flight 'F1': station 'U1' gives window_s [100, 800) s, but the flight's make-up window is "
                "[200, 800) s"},
        BadCase{"share_not_loading", "shares: {L2: 1, L1: 3}", "shares: {L2: 1, U1: 3}",
                "demand: flights: checkin: shares: 'U1' is not a loading station"},
        BadCase{"flight_share_not_loading", "shares: {L2: 1}}", "shares: {X: 1}}",
                "flight 'F2': shares: 'X' is not a loading station"},
        BadCase{"shares_all_zero", "shares: {L2: 1, L1: 3}", "shares: {L2: 0, L1: 0}",
                "checkin: shares: every weight is 0"},
        BadCase{"negative_share", "shares: {L2: 1, L1: 3}", "shares: {L2: -1, L1: 3}",
                "checkin: shares: 'L2' -1 must be in [0, 1000000]"},
        BadCase{"no_shares", ", shares: {L2: 1, L1: 3}}", "}",
                "checkin: shares: is required: the loading stations' weights"},
        BadCase{"peak_outside", "peak_before_s: 600", "peak_before_s: 1000",
                "checkin: peak_before_s 1000 s must be within [close_before_s 300 s, open_before_s 900 s]"},
        BadCase{"checkin_after_makeup", "close_before_s: 300,", "close_before_s: 200,",
                "checkin: close_before_s 200 s must be > makeup: close_before_s 200 s"},
        BadCase{"makeup_inverted", "makeup: {open_before_s: 800", "makeup: {open_before_s: 100",
                "makeup: open_before_s 100 s must be > close_before_s 200 s"},
        BadCase{"offset_bound", "makeup: {open_before_s: 800", "makeup: {open_before_s: 90000",
                "demand: flights: makeup: open_before_s 90000 s must be in [0, 86400] s"},
        BadCase{"negative_bags", "bags: 4}", "bags: -1}",
                "flight 'F1': bags -1 bags must be in [0, 1000000]"},
        BadCase{"fractional_bags", "bags: 4}", "bags: 4.5}", "'4.5' is not an integer"},
        BadCase{"closed_before_run", "departure_s: 1000", "departure_s: 150",
                "flight 'F1': departure_s 150 s: its make-up closes at -50 s, not after the run starts"},
        BadCase{"duplicate_flight", "{id: F2,", "{id: F1,", "list: flight 'F1' is given twice"},
        BadCase{"comma_in_id", "{id: F2,", "{id: 'F,2',", "a flight id is 1 to 100 characters without ','"},
        BadCase{"unknown_key", "bags: 4}", "bags: 4, gate: 7}", "unknown key; expected one of: id, station"},
        BadCase{"missing_list", "    list:\n", "    flight_list:\n", "flights.flight_list: unknown key"},
        BadCase{"with_manifest", "demand:\n", "demand:\n  manifest: bags.csv\n",
                "give either a manifest or flights, not both"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(FlightSchedule, DemandFactorScalesEachFlightsBags) {
  const Scenario base = LoadScenarioFromString(kBase, "flights.yaml");
  ScenarioOverrides o;
  o.demand_factor = 1.5;
  const Scenario s = ApplyOverrides(base, o);
  EXPECT_EQ(s.demand.flights.flights[0].bags, 6);  // 4 × 1.5
  EXPECT_EQ(s.demand.flights.flights[1].bags, 5);  // 3 × 1.5 = 4.5, rounded half away from zero
  ASSERT_EQ(s.demand.manifest.size(), 11u);
  const std::vector<ManifestBag> drawn = ScheduleBags(s.demand.flights);
  for (std::size_t i = 0; i < drawn.size(); ++i) EXPECT_EQ(s.demand.manifest[i].id, drawn[i].id);
  o.demand_factor = 1e6;  // 4 million bags for F1: beyond the bound
  try {
    ApplyOverrides(base, o);
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("demand: flights: list: flight 'F1': bags"));
    EXPECT_THAT(e.what(), HasSubstr("must be in [0, 1000000] bags"));
  }
}

// scenarios/terminal.yaml takes its windows and its 930 bags from its six flights (docs/design.md,
// "terminal").
TEST(FlightSchedule, TerminalScenarioIsItsSchedule) {
  const Scenario s = LoadScenario(test::ScenarioPath("terminal"));
  EXPECT_EQ(s.demand.manifest.size(), 930u);
  const Station& m1 = s.stations[static_cast<std::size_t>(s.StationIndex("M1"))];
  ASSERT_TRUE(m1.window);
  EXPECT_DOUBLE_EQ(m1.window->open_s, 600);  // departure 2400 − 1800
  EXPECT_DOUBLE_EQ(m1.window->close_s, 2100);
  std::map<std::string, int> per_station;
  for (const ManifestBag& bag : s.demand.manifest) ++per_station[bag.origin];
  // Equal shares, and every flight a multiple of 5 bags: 186 at each check-in.
  for (const auto& [station, bags] : per_station) EXPECT_EQ(bags, 186) << station;
  EXPECT_EQ(per_station.size(), 5u);
  EXPECT_NE(s.calibration, nullptr);
}

}  // namespace
}  // namespace bagflow::network
