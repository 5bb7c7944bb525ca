#include "sumo_bridge/fleet.h"

#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/sumo_bridge/fleet_fixture.h"

namespace bagflow::sumo_bridge {
namespace {

using ::testing::ElementsAre;
using testing::FleetRun;
using ::testing::HasSubstr;

std::map<std::string, int> ParkedByStation(const SumoFleet& fleet) {
  std::map<std::string, int> parked;
  for (int i = 0; i < fleet.size(); ++i) {
    const CartState& c = fleet.cart(i);
    if (c.place == CartPlace::kParked) ++parked[fleet.StationId(c.station)];
  }
  return parked;
}

// Steps until `cart` is parked (or `limit_s`), collecting the tracks it entered; checks the fleet each step.
struct Trip {
  std::vector<std::string> entered;
  std::vector<std::string> parked_at;
  bool fleet_ok = true;
};
Trip DriveUntilParked(SumoFleet& fleet, int cart, double limit_s) {
  Trip trip;
  while (fleet.time_s() < limit_s) {
    const StepEvents events = fleet.Step();
    trip.fleet_ok = trip.fleet_ok && fleet.Counts().Consistent() && events.lost_carts.empty();
    for (const TrackEvent& e : events.entered) {
      if (e.cart == cart) trip.entered.push_back(fleet.TrackId(e.track));
    }
    for (const ParkingEvent& e : events.parked) {
      if (e.cart == cart) trip.parked_at.push_back(fleet.StationId(e.station));
    }
    if (!trip.parked_at.empty()) break;
  }
  return trip;
}

TEST(SumoFleet, Ch2SpawnsEveryCartInItsInitialStack) {
  FleetRun run("ch2-integrated");
  ASSERT_TRUE(run.spawned);
  const SumoFleet& fleet = *run.fleet;
  EXPECT_EQ(fleet.size(), 159);
  const FleetCounts counts = fleet.Counts();
  EXPECT_TRUE(counts.Consistent());
  EXPECT_EQ(counts.parked, 159);
  EXPECT_EQ(counts.known_to_sumo, 159);
  // carts.initial: {L1: 20, L2: 49, U1: 90, U2: 0}, cart ids in the scenario's station order.
  EXPECT_EQ(ParkedByStation(fleet), (std::map<std::string, int>{{"L1", 20}, {"L2", 49}, {"U1", 90}}));
  EXPECT_EQ(fleet.StationId(fleet.cart(0).station), "L1");
  EXPECT_EQ(fleet.StationId(fleet.cart(19).station), "L1");
  EXPECT_EQ(fleet.StationId(fleet.cart(20).station), "L2");
  EXPECT_EQ(fleet.StationId(fleet.cart(158).station), "U1");
  EXPECT_EQ(fleet.cart(158).id, "cart158");
  EXPECT_EQ(fleet.CartIndex("cart158"), 158);
  EXPECT_EQ(fleet.fleet_violations(), 0);
  EXPECT_EQ(fleet.collisions(), 0);
  EXPECT_THROW(fleet.cart(159), core::InputError);
  EXPECT_EQ(fleet.CartIndex("cart159"), -1);
}

TEST(SumoFleet, Ch4SpawnsTheWholeFleetInTheDepot) {
  FleetRun run("ch4-robust");
  ASSERT_TRUE(run.spawned);
  EXPECT_EQ(ParkedByStation(*run.fleet), (std::map<std::string, int>{{"CDS", 200}}));
  EXPECT_EQ(run.fleet->fleet_violations(), 0);
}

TEST(SumoFleet, Ch2DispatchedCartDrivesItsRouteAndParksAtItsDestination) {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  const CommandResult dispatched = fleet.Dispatch(0, run.Tracks({"2-3", "3-4"}), run.Station("U1"));
  ASSERT_TRUE(dispatched.ok()) << dispatched.message;
  EXPECT_EQ(fleet.cart(0).park_target, run.Station("U1"));
  const Trip trip = DriveUntilParked(fleet, 0, fleet.time_s() + 30.0);
  // Out of L1's stack (its lane is the in-spur), through the out-spur onto the ring, into U1's spur.
  EXPECT_THAT(trip.entered, ElementsAre("L1.in", "L1.out", "2-3", "3-4", "U1.in"));
  EXPECT_THAT(trip.parked_at, ElementsAre("U1"));
  EXPECT_TRUE(trip.fleet_ok);
  EXPECT_EQ(fleet.cart(0).place, CartPlace::kParked);
  EXPECT_EQ(ParkedByStation(fleet), (std::map<std::string, int>{{"L1", 19}, {"L2", 49}, {"U1", 91}}));
  EXPECT_EQ(fleet.collisions(), 0);
  EXPECT_EQ(fleet.teleports(), 0);
}

TEST(SumoFleet, Ch4CartGoesDepotToLoadingToUnloading) {
  FleetRun run("ch4-robust");
  SumoFleet& fleet = *run.fleet;
  ASSERT_TRUE(fleet.Dispatch(0, {run.Track("27")}, run.Station("LS1")).ok());
  Trip trip = DriveUntilParked(fleet, 0, fleet.time_s() + 30.0);
  EXPECT_THAT(trip.entered, ElementsAre("26", "27"));
  EXPECT_THAT(trip.parked_at, ElementsAre("LS1"));
  // Loaded at LS1: on from the source link 27 onto 2 (the origin link 1 is no edge), shortest path to US1.
  const CommandResult loaded = fleet.Dispatch(0, {run.Track("2")}, run.Station("US1"));
  ASSERT_TRUE(loaded.ok()) << loaded.message;
  trip = DriveUntilParked(fleet, 0, fleet.time_s() + 70.0);
  EXPECT_THAT(trip.entered, ElementsAre("27", "2", "3", "4", "5", "6", "18"));
  EXPECT_THAT(trip.parked_at, ElementsAre("US1"));
  EXPECT_TRUE(trip.fleet_ok);
  EXPECT_EQ(fleet.collisions(), 0);
  EXPECT_EQ(fleet.teleports(), 0);
}

TEST(SumoFleet, NonSuccessorTrackIsRejectedByOurCode) {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  const CommandResult bad_dispatch = fleet.Dispatch(0, {run.Track("3-4")});
  EXPECT_EQ(bad_dispatch.status, CommandStatus::kRejected);
  EXPECT_THAT(bad_dispatch.message, HasSubstr("track '3-4' does not follow track 'L1.out'"));
  ASSERT_TRUE(fleet.Dispatch(0, {run.Track("2-3")}).ok());  // holds at the end of 2-3
  while (fleet.cart(0).track != run.Track("2-3")) fleet.Step();
  const CommandResult result = fleet.SetNextTrack(0, run.Track("4-6"));
  EXPECT_EQ(result.status, CommandStatus::kRejected);
  EXPECT_THAT(result.message, HasSubstr("track '4-6' does not follow track '2-3'"));
  EXPECT_THAT(result.message, HasSubstr("successors of '2-3': 3-11, 3-4"));
  EXPECT_EQ(fleet.refused_route_changes(), 0);  // SUMO was never asked
  EXPECT_EQ(fleet.SetNextTrack(1, run.Track("2-3")).status, CommandStatus::kRejected);  // parked
  EXPECT_EQ(fleet.Dispatch(0, {run.Track("2-3")}).status, CommandStatus::kRejected);    // not parked
  EXPECT_EQ(fleet.Resume(1).status, CommandStatus::kRejected);  // nothing beyond its stack
  EXPECT_THROW(fleet.Dispatch(run.Cart("nobody"), {run.Track("2-3")}), core::InputError);
  EXPECT_EQ(fleet.Dispatch(1, {run.Track("nowhere")}).status, CommandStatus::kRejected);
}

TEST(SumoFleet, HoldingCartWaitsForItsNextTrack) {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  ASSERT_TRUE(fleet.Dispatch(0, {run.Track("2-3")}).ok());
  const double end_s = fleet.time_s() + 10.0;
  while (fleet.time_s() < end_s) fleet.Step();
  const CartState& cart = fleet.cart(0);
  EXPECT_EQ(fleet.TrackId(cart.track), "2-3");
  EXPECT_TRUE(cart.holding);
  EXPECT_LT(cart.speed_mps, 0.1);
  EXPECT_NEAR(cart.position_m, 15.0, 0.5);
  const CommandResult next = fleet.SetNextTrack(0, run.Track("3-4"));
  ASSERT_TRUE(next.ok()) << next.message;
  EXPECT_EQ(fleet.Park(0, run.Station("U1")).status, CommandStatus::kOk);
  const Trip trip = DriveUntilParked(fleet, 0, fleet.time_s() + 20.0);
  EXPECT_THAT(trip.entered, ElementsAre("3-4", "U1.in"));
  EXPECT_THAT(trip.parked_at, ElementsAre("U1"));
}

// SUMO refuses a route change that does not start at the cart's current edge as it sees it: on the junction
// after 26, towards 28 (the cart committed to 27), asking for [26, 28] is one such case.
TEST(SumoFleet, RefusedRouteChangeComesBackAsAValueAndIsCounted) {
  FleetRun run("ch4-robust");
  SumoFleet& fleet = *run.fleet;
  ASSERT_TRUE(fleet.Dispatch(0, {run.Track("27")}, run.Station("LS1")).ok());
  while (fleet.cart(0).place != CartPlace::kBetween || fleet.cart(0).track != run.Track("26")) {
    ASSERT_LT(fleet.time_s(), 400.0);
    fleet.Step();
  }
  const CommandResult result = fleet.SetNextTrack(0, run.Track("28"));
  EXPECT_EQ(result.status, CommandStatus::kRefused) << result.message;
  EXPECT_EQ(fleet.refused_route_changes(), 1);
  const Trip trip = DriveUntilParked(fleet, 0, fleet.time_s() + 30.0);
  EXPECT_THAT(trip.parked_at, ElementsAre("LS1"));  // unchanged route
}

TEST(SumoFleet, FleetConstantEveryStepWithSeveralCartsMoving) {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  const double start_s = fleet.time_s();
  int dispatched = 0;
  int steps = 0;
  while (fleet.time_s() < start_s + 15.0) {
    if (steps % 10 == 0 && dispatched < 6) {
      // Alternately from L1 (cart0…) to U1 and from L2 (cart20…) to U2.
      const bool from_l1 = dispatched % 2 == 0;
      const int cart = from_l1 ? dispatched / 2 : 20 + dispatched / 2;
      const CommandResult r = from_l1 ? fleet.Dispatch(cart, {run.Track("2-3")}, run.Station("U1"))
                                      : fleet.Dispatch(cart, {run.Track("10-11")}, run.Station("U2"));
      ASSERT_TRUE(r.ok()) << r.message;
      ++dispatched;
    }
    const StepEvents events = fleet.Step();
    ++steps;
    const FleetCounts counts = fleet.Counts();
    ASSERT_TRUE(counts.Consistent()) << "t = " << events.time_s;
    ASSERT_EQ(counts.parked + counts.on_track + counts.between, 159);
    ASSERT_TRUE(events.lost_carts.empty());
  }
  EXPECT_EQ(ParkedByStation(fleet),
            (std::map<std::string, int>{{"L1", 17}, {"L2", 46}, {"U1", 93}, {"U2", 3}}));
  EXPECT_EQ(fleet.fleet_violations(), 0);
  EXPECT_EQ(fleet.collisions(), 0);
  EXPECT_EQ(fleet.teleports(), 0);
}

// The same commands give the same per-step positions.
std::vector<std::string> Trace() {
  FleetRun run("ch2-integrated");
  SumoFleet& fleet = *run.fleet;
  std::vector<std::string> trace;
  EXPECT_TRUE(fleet.Dispatch(0, {run.Track("2-3")}, run.Station("U2")).ok());
  EXPECT_TRUE(fleet.Dispatch(1, {run.Track("2-3")}, run.Station("U1")).ok());
  EXPECT_TRUE(fleet.Dispatch(20, {run.Track("10-11")}, run.Station("EBS")).ok());
  for (int step = 0; step < 80; ++step) {
    fleet.Step();
    for (const int cart : {0, 1, 20}) {
      const CartState& c = fleet.cart(cart);
      trace.push_back(fmt::format("{} {} {} {:.6f} {:.6f}", c.id, ToString(c.place), fleet.TrackId(c.track),
                                  c.position_m, c.speed_mps));
    }
  }
  return trace;
}

TEST(SumoFleet, DeterministicForTheSameCommands) {
  const std::vector<std::string> first = Trace();
  const std::vector<std::string> second = Trace();
  EXPECT_EQ(first, second);
  EXPECT_EQ(first.size(), 240u);
}

TEST(FleetOptions, Validate) {
  EXPECT_EQ(FleetOptions{}.Validate(), "");
  FleetOptions options;
  options.halting_speed_mps = 0;
  EXPECT_THAT(options.Validate(), HasSubstr("halting_speed_mps 0"));
  options = {};
  options.cart_prefix = "";
  EXPECT_THAT(options.Validate(), HasSubstr("cart_prefix"));
}

}  // namespace
}  // namespace bagflow::sumo_bridge
