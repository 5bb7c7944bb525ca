#include "sumo_bridge/traversal.h"

#include <filesystem>
#include <set>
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

// Steps `fleet` for `duration_s`, feeding `recorder`; counts the entry and exit events seen.
struct Counted {
  int entered = 0;
  int left = 0;
};
Counted StepFor(SumoFleet& fleet, TraversalRecorder& recorder, double duration_s) {
  Counted counted;
  const double end_s = fleet.time_s() + duration_s;
  while (fleet.time_s() + 1e-9 < end_s) {
    const StepEvents events = fleet.Step();
    counted.entered += static_cast<int>(events.entered.size());
    counted.left += static_cast<int>(events.left.size());
    recorder.Update(events, fleet);
  }
  return counted;
}

// The traversals of one cart, in order.
std::vector<Traversal> OfCart(const TraversalRecorder& recorder, const std::string& cart) {
  std::vector<Traversal> of;
  for (const Traversal& t : recorder.traversals()) {
    if (t.cart == cart) of.push_back(t);
  }
  return of;
}

std::vector<std::string> Tracks(const std::vector<Traversal>& traversals) {
  std::vector<std::string> tracks;
  for (const Traversal& t : traversals) tracks.push_back(t.track);
  return tracks;
}

TEST(TraversalRecorder, Ch2EntriesAndExitsAreConsistent) {
  FleetRun run("ch2-integrated");
  ASSERT_TRUE(run.spawned);
  SumoFleet& fleet = *run.fleet;
  TraversalRecorder recorder;
  Counted counted;
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(fleet.Dispatch(i, {run.Track("2-3")}, run.Station(i % 2 == 0 ? "U1" : "U2")).ok());
    ASSERT_TRUE(fleet.Dispatch(20 + i, {run.Track("10-11")}, run.Station("U2")).ok());
    const Counted c = StepFor(fleet, recorder, 0.5);
    counted.entered += c.entered;
    counted.left += c.left;
  }
  const Counted c = StepFor(fleet, recorder, 20.0);
  counted.entered += c.entered;
  counted.left += c.left;

  const std::vector<Traversal>& all = recorder.traversals();
  ASSERT_GT(counted.entered, 40);
  EXPECT_EQ(static_cast<int>(all.size()), counted.entered);
  EXPECT_EQ(recorder.entries_seen(), counted.entered);
  std::set<std::string> edges;
  double max_speed_mps = 0.0;
  for (const ExportedEdge& e : run.exported.edges) edges.insert(e.id);
  int closed = 0;
  double previous_entry_s = 0.0;
  for (const Traversal& t : all) {
    EXPECT_TRUE(edges.count(t.track)) << t.cart << " on '" << t.track << "'";
    EXPECT_GE(t.entry_s, previous_entry_s) << "in order of entry";
    previous_entry_s = t.entry_s;
    EXPECT_GE(t.carts_on_track_at_entry, t.halting_on_track_at_entry);
    EXPECT_GE(t.halting_on_track_at_entry, 0);
    if (!t.exit_s) continue;
    ++closed;
    EXPECT_GE(*t.exit_s, t.entry_s) << t.cart << " on " << t.track;
    // Seen on the lane up to one step after entering it and off it up to one step after leaving it: the cart
    // covered at least the length less one step's distance, never faster than the carts' max speed.
    const int track = run.loaded.scenario.TrackIndex(t.track);
    if (track >= 0 && !t.from_parking && !t.to_parking) {
      const network::Track& tr = run.loaded.scenario.tracks[track];
      const double v = run.loaded.scenario.TrackSpeedMps(tr);
      EXPECT_GE(*t.travel_s() + 1e-9, tr.length_m / v - run.loaded.scenario.sumo.step_s) << t.track;
      max_speed_mps = std::max(max_speed_mps, v);
    }
  }
  EXPECT_GT(max_speed_mps, 0.0);
  EXPECT_EQ(closed, counted.left);
  EXPECT_EQ(recorder.open_traversals(), counted.entered - counted.left);
  EXPECT_EQ(recorder.open_traversals(), fleet.Counts().on_track);

  // cart0: out of L1's stack (its lane is the in-spur), round to U1, parked there.
  const std::vector<Traversal> cart0 = OfCart(recorder, "cart0");
  EXPECT_THAT(Tracks(cart0), ElementsAre("L1.in", "L1.out", "2-3", "3-4", "U1.in"));
  ASSERT_EQ(cart0.size(), 5u);
  EXPECT_TRUE(cart0.front().from_parking);
  EXPECT_FALSE(cart0.front().to_parking);
  EXPECT_TRUE(cart0.back().to_parking);
  EXPECT_FALSE(cart0.back().from_parking);
  for (std::size_t i = 1; i + 1 < cart0.size(); ++i) {
    EXPECT_FALSE(cart0[i].from_parking || cart0[i].to_parking) << cart0[i].track;
    EXPECT_FALSE(cart0[i].held) << cart0[i].track;
    ASSERT_TRUE(cart0[i - 1].exit_s.has_value());
    EXPECT_LE(*cart0[i - 1].exit_s, cart0[i].entry_s);  // off one track before (or as) it is on the next
  }
}

TEST(TraversalRecorder, CountsTheQueueAtEntryAndMarksHolds) {
  FleetRun run("ch2-integrated");
  ASSERT_TRUE(run.spawned);
  SumoFleet& fleet = *run.fleet;
  TraversalRecorder recorder;
  // Three carts hold at the end of 2-3 (cart0 at the stop, the others queued behind it), then cart3 comes.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(fleet.Dispatch(i, {run.Track("2-3")}).ok());
    StepFor(fleet, recorder, 1.0);
  }
  StepFor(fleet, recorder, 10.0);
  for (int i = 0; i < 3; ++i) {
    const CartState& c = fleet.cart(i);
    ASSERT_EQ(c.track, run.Track("2-3"));
    ASSERT_LT(c.speed_mps, 0.1);
  }
  ASSERT_TRUE(fleet.Dispatch(3, {run.Track("2-3")}).ok());
  StepFor(fleet, recorder, 5.0);
  const std::vector<Traversal> cart3 = OfCart(recorder, "cart3");
  ASSERT_THAT(Tracks(cart3), ElementsAre("L1.in", "L1.out", "2-3"));
  EXPECT_EQ(cart3[2].carts_on_track_at_entry, 3);
  EXPECT_EQ(cart3[2].halting_on_track_at_entry, 3);
  const std::vector<Traversal> cart0 = OfCart(recorder, "cart0");
  ASSERT_THAT(Tracks(cart0), ElementsAre("L1.in", "L1.out", "2-3"));
  EXPECT_EQ(cart0[2].carts_on_track_at_entry, 0);
  EXPECT_TRUE(cart0[2].held);
  EXPECT_FALSE(cart0[2].exit_s.has_value());

  // Released, cart0 leaves 2-3 after having waited there > 10 s (dispatched 18 s ago); the next track is no
  // hold.
  ASSERT_TRUE(fleet.SetNextTrack(0, run.Track("3-4")).ok());
  ASSERT_TRUE(fleet.Park(0, run.Station("U1")).ok());
  StepFor(fleet, recorder, 5.0);
  const std::vector<Traversal> after = OfCart(recorder, "cart0");
  ASSERT_THAT(Tracks(after), ElementsAre("L1.in", "L1.out", "2-3", "3-4", "U1.in"));
  ASSERT_TRUE(after[2].exit_s.has_value());
  EXPECT_GT(*after[2].travel_s(), 10.0);
  EXPECT_TRUE(after[2].held);
  EXPECT_FALSE(after[3].held);
  EXPECT_TRUE(after[4].to_parking);
}

TEST(TraversalsCsv, HeaderRowsAndEmptyFieldsForOpenTraversals) {
  Traversal done;
  done.cart = "cart1";
  done.track = "2-3";
  done.entry_s = 100.1;
  done.exit_s = 101.7;
  done.carts_on_track_at_entry = 2;
  done.halting_on_track_at_entry = 1;
  done.to_parking = true;
  Traversal open;
  open.cart = "cart2";
  open.track = "a,b";
  open.entry_s = 102.0;
  open.from_parking = true;
  open.held = true;
  EXPECT_EQ(
      TraversalsCsv({done, open}),
      "cart,track,entry_s,exit_s,travel_s,carts_on_track,halting_on_track,from_parking,to_parking,held\n"
      "cart1,2-3,100.1,101.7,1.6,2,1,0,1,0\n"
      "cart2,\"a,b\",102,,,0,0,1,0,1\n");
  const std::string dir = testing::FreshTempDir();
  const std::string path = dir + "/traversals.csv";
  WriteTraversalsCsv({done}, path);
  EXPECT_EQ(testing::ReadFile(path), TraversalsCsv({done}));
  EXPECT_THROW(WriteTraversalsCsv({done}, dir + "/no/such/dir/traversals.csv"), core::RuntimeError);
}

}  // namespace
}  // namespace bagflow::sumo_bridge
