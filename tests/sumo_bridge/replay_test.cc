// The replay of a SUMO run (sumo_bridge/replay.h) built from hand-made traversals: routes, stops and their
// `until` times; fleet.csv round trip; SUMO's stop-output read; the check's counts.
#include "sumo_bridge/replay.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace bagflow::sumo_bridge {
namespace {

using ::testing::HasSubstr;

Traversal Pass(const std::string& cart, const std::string& track, double entry, std::optional<double> exit,
               bool from_parking, bool to_parking, bool held = false) {
  Traversal t;
  t.cart = cart;
  t.track = track;
  t.entry_s = entry;
  t.exit_s = exit;
  t.from_parking = from_parking;
  t.to_parking = to_parking;
  t.held = held;
  return t;
}

const std::map<std::string, std::string> kAreas = {{"s", "pa_LS"}, {"d", "pa_US"}};
const std::vector<InitialStay> kFleet = {{"cart0", "LS", "pa_LS", "s"}, {"cart1", "LS", "pa_LS", "s"}};

TEST(Replay, StopsFollowTheRunWithUntilOneStepBeforeTheCartWasSeenMoving) {
  // cart0: leaves LS (seen on s at 5.1), held at the end of n until it was seen off at 9.0, parks at US
  // (seen parked at 12.3), leaves it (seen at 20.1), and is on n at the end. cart1 never moves.
  const std::vector<Traversal> passes = {
      Pass("cart0", "s", 5.1, 5.5, true, false), Pass("cart0", "n", 5.5, 9.0, false, false, true),
      Pass("cart0", "d", 9.0, 12.3, false, true), Pass("cart0", "d", 20.1, 20.4, true, false),
      Pass("cart0", "n", 20.4, std::nullopt, false, false)};
  const ReplayPlan plan = PlanReplay(kFleet, passes, kAreas, 0.1, "t");
  ASSERT_EQ(plan.vehicles.size(), 2u);
  const ReplayVehicle& v = plan.vehicles[0];
  EXPECT_EQ(v.edges, (std::vector<std::string>{"s", "n", "d", "n"}));  // the stay's edge once
  ASSERT_EQ(v.stops.size(), 4u);
  EXPECT_EQ(v.stops[0].kind, ReplayStopKind::kStart);
  EXPECT_DOUBLE_EQ(*v.stops[0].until_s, 5.0);
  EXPECT_EQ(v.stops[1].kind, ReplayStopKind::kHold);
  EXPECT_EQ(v.stops[1].edge, "n");
  EXPECT_DOUBLE_EQ(*v.stops[1].until_s, 8.9);
  EXPECT_EQ(v.stops[2].kind, ReplayStopKind::kStay);
  EXPECT_EQ(v.stops[2].parking_area, "pa_US");
  EXPECT_DOUBLE_EQ(*v.stops[2].run_arrival_s, 12.3);
  EXPECT_DOUBLE_EQ(*v.stops[2].until_s, 20.0);
  EXPECT_EQ(v.stops[3].kind, ReplayStopKind::kEnd);
  EXPECT_FALSE(v.stops[3].until_s);
  EXPECT_DOUBLE_EQ(plan.end_s, 20.4);
  // The cart that never moved stays parked in its stack.
  EXPECT_EQ(plan.vehicles[1].edges, (std::vector<std::string>{"s"}));
  ASSERT_EQ(plan.vehicles[1].stops.size(), 1u);
  EXPECT_FALSE(plan.vehicles[1].stops[0].until_s);

  const std::string xml = ReplayRoutesXml(plan, "dcv");
  EXPECT_THAT(xml, HasSubstr("<vehicle id=\"cart0\" type=\"dcv\" depart=\"0\" departPos=\"stop\">"));
  EXPECT_THAT(xml, HasSubstr("<route edges=\"s n d n\"/>"));
  EXPECT_THAT(xml, HasSubstr("<stop parkingArea=\"pa_LS\" parking=\"true\" until=\"5\"/>"));
  EXPECT_THAT(xml, HasSubstr("<stop lane=\"n_0\" until=\"8.9\"/>"));
  EXPECT_THAT(xml, HasSubstr("<stop parkingArea=\"pa_US\" parking=\"true\" until=\"20\"/>"));
  EXPECT_THAT(xml, HasSubstr("<stop lane=\"n_0\" duration=\"1e7\"/>"));
}

TEST(Replay, TraversalsThatDoNotFitTheFleetAreRefused) {
  EXPECT_THAT(
      [] { PlanReplay(kFleet, {Pass("cart9", "s", 1, 2, true, false)}, kAreas, 0.1, "t.csv"); },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("cart 'cart9' is not in the run's fleet")));
  EXPECT_THAT(
      [] { PlanReplay(kFleet, {Pass("cart0", "n", 1, 2, false, false)}, kAreas, 0.1, "t.csv"); },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("first enters track 'n' not from parking")));
  EXPECT_THAT(
      [] {
        PlanReplay(kFleet, {Pass("cart0", "s", 1, 2, true, false), Pass("cart0", "n", 2, 3, false, true)},
                   kAreas, 0.1, "t.csv");
      },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("parks on track 'n', which has no parking area")));
}

TEST(Replay, FleetCsvRoundTrips) {
  const std::string text = FleetCsv(kFleet);
  EXPECT_EQ(text, "cart,initial_station,initial_parking_area,edge\ncart0,LS,pa_LS,s\ncart1,LS,pa_LS,s\n");
  const std::vector<InitialStay> back = ParseFleetCsv(text, "fleet.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].cart, "cart1");
  EXPECT_EQ(back[1].parking_area, "pa_LS");
  EXPECT_THAT(
      [] { ParseFleetCsv("cart,edge\n", "fleet.csv"); },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("fleet.csv: no column 'initial_station'")));
}

TEST(Replay, TheCheckMatchesStopRecordsInRouteOrder) {
  const std::vector<Traversal> passes = {
      Pass("cart0", "s", 5.1, 5.5, true, false), Pass("cart0", "d", 5.5, 12.3, false, true),
      Pass("cart0", "d", 20.1, 20.4, true, false), Pass("cart0", "n", 20.4, std::nullopt, false, false)};
  const ReplayPlan plan = PlanReplay(kFleet, passes, kAreas, 0.1, "t");
  const std::vector<StopRecord> stops = ParseStopOutput(
      "<stops>\n<stopinfo id=\"cart0\" lane=\"s_0\" started=\"0.10\" ended=\"5.00\" parkingArea=\"pa_LS\"/>\n"
      "<stopinfo id=\"cart0\" lane=\"d_0\" started=\"12.70\" ended=\"20.30\" "
      "parkingArea=\"pa_US\"/>\n</stops>\n",
      "stops.xml");
  ASSERT_EQ(stops.size(), 2u);
  EXPECT_EQ(stops[1].place, "pa_US");
  ReplayCheck check = CheckReplay(plan, stops, 0, 1.0);
  EXPECT_EQ(check.stops_timed, 2);
  EXPECT_EQ(check.stops_ended, 2);
  EXPECT_EQ(check.arrivals, 1);
  EXPECT_EQ(check.arrivals_within_tolerance, 1);
  EXPECT_NEAR(check.max_arrival_error_s, 0.5, 1e-9);  // 12.7 + one step against 12.3
  EXPECT_NEAR(check.max_departure_error_s, 0.3, 1e-9);
  EXPECT_TRUE(check.passed());
  check = CheckReplay(plan, stops, 0, 0.25);
  EXPECT_FALSE(check.passed());
  ASSERT_EQ(check.worst.size(), 1u);
  EXPECT_EQ(check.worst[0], "cart0 at pa_US: parked 12.8 s, run 12.3 s");
  check = CheckReplay(plan, {stops[0]}, 1, 1.0);  // the stay never reached, and a collision
  EXPECT_EQ(check.stops_ended, 1);
  EXPECT_EQ(check.arrivals_seen, 0);
  EXPECT_FALSE(check.passed());
  EXPECT_THAT(check.worst[0], HasSubstr("never stopped there"));
  EXPECT_EQ(CountCollisions("<collisions>\n<collision time=\"3\" collider=\"a\"/>\n</collisions>"), 1);
}

}  // namespace
}  // namespace bagflow::sumo_bridge
