// The SUMO plant of the node view (sumo_plant/sumo_node_plant.h) on a short ch2-integrated run. One
// SumoSession per process at a time: every test builds and destroys its own plant.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/demand.h"
#include "model/node_model.h"
#include "model/node_occupancy.h"
#include "mpc/node_heuristics.h"
#include "mpc/node_lp_mpc.h"
#include "network/scenario_loader.h"
#include "sumo_plant/sumo_node_plant.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"
#include "tests/sumo_plant/observed_carts.h"

namespace bagflow::sumo_plant {
namespace {

using test::Ch2Text;

struct Ch2 : test::LoadedScenario<model::NodeModel> {
  explicit Ch2(const std::string& text) : LoadedScenario("ch2-integrated", text) {}
};

// Runs `controller` on the plant for `steps` steps, calling `check` after every step.
template <typename Check>
void RunController(const Ch2& ch2, SumoNodePlant& plant, model::Controller& controller, int steps,
                   Check check) {
  test::RunSteps(ch2, plant, controller, steps, check);
}

// The same with the static controller.
template <typename Check>
void RunStatic(const Ch2& ch2, SumoNodePlant& plant, int steps, Check check) {
  mpc::NodeStaticController controller(ch2.model);
  RunController(ch2, plant, controller, steps, check);
}

TEST(SumoNodePlant, FleetConstantAndBagsConservedEveryStep) {
  const Ch2 ch2(Ch2Text(60));
  SumoNodePlant plant(ch2.model, {test::FreshTempDir(), 1});
  const int fleet = ch2.scenario.carts.fleet;
  RunStatic(ch2, plant, 60, [&](int k) {
    const model::PlantSnapshot snap = plant.Snapshot();
    ASSERT_EQ(snap.carts_total, fleet) << "step " << k;
    ASSERT_TRUE(plant.fleet().Counts().Consistent()) << "step " << k;
    ASSERT_EQ(plant.bags_arrived(),
              plant.BagsWaiting() + plant.BagsOnCarts() + plant.BagsStored() + plant.bags_delivered())
        << "step " << k;
    // The observation holds every cart (stacks, EBS, track queues, in transit).
    const model::Observation o = plant.Observe();
    ASSERT_EQ(test::ObservedNodeCarts(ch2.model, o), fleet) << "step " << k;
    ASSERT_EQ(plant.unmapped_carts(), 0) << "step " << k;
  });
  EXPECT_GT(plant.bags_arrived(), 20.0);
  EXPECT_GT(plant.bags_delivered(), 0.0);
  EXPECT_EQ(plant.fleet().collisions(), 0);
  EXPECT_EQ(plant.fleet().teleports(), 0);
}

// Admission at station in-spurs: a station's carts (stack or EBS + its spurs, as the Observation counts them)
// never exceed its capacity, with the static controller and with ILP-MPC. Without admission and with the
// out-spurs minor at their junctions, U1 held 101 of 100 carts from step 51 on (static; ILP: step 97).
TEST(SumoNodePlant, StationCartsNeverExceedCapacity) {
  const Ch2 ch2(Ch2Text(110));
  for (const bool exit_priority : {false, true}) {
    for (const std::string name : {"static", "ilp"}) {
      SumoPlantOptions options{test::FreshTempDir(), 1};
      options.station_exit_priority = exit_priority;
      SumoNodePlant plant(ch2.model, options);
      std::unique_ptr<model::Controller> controller;
      if (name == "static") {
        controller = std::make_unique<mpc::NodeStaticController>(ch2.model);
      } else {
        controller = std::make_unique<mpc::NodeLpMpc>(
            ch2.model, mpc::NodeLpMpcOptions::FromSpec(ch2.scenario.controller));
      }
      int peak_u1 = 0;
      const int u1 = ch2.scenario.StationIndex("U1");
      RunController(ch2, plant, *controller, 110, [&](int k) {
        const model::Observation o = plant.Observe();
        const model::NodeOccupancy occupancy(ch2.model, o.state, o.in_transit);
        for (int st = 0; st < static_cast<int>(ch2.scenario.stations.size()); ++st) {
          ASSERT_EQ(plant.StationCarts(st), occupancy.StationCarts(st));
          ASSERT_LE(plant.StationCarts(st), ch2.scenario.stations[st].capacity_carts)
              << name << ", exit priority " << exit_priority << ", step " << k << ", station "
              << ch2.scenario.stations[st].id;
        }
        peak_u1 = std::max(peak_u1, plant.StationCarts(u1));
      });
      EXPECT_GE(peak_u1, 90) << name;  // U1 starts with 90 carts
      EXPECT_EQ(plant.fleet().collisions(), 0) << name << ", exit priority " << exit_priority;
    }
  }
}

TEST(SumoNodePlant, AClosedTrackGetsNoNewCarts) {
  const Ch2 ch2(Ch2Text(60));
  SumoNodePlant plant(ch2.model, {test::FreshTempDir(), 1});
  const int chord = ch2.scenario.TrackIndex("3-11");
  plant.SetTrackClosed(chord, true);
  RunStatic(ch2, plant, 60, [](int) {});
  EXPECT_EQ(plant.TrackEntries(chord), 0);
  EXPECT_GT(plant.TrackEntries(ch2.scenario.TrackIndex("2-3")), 0);
}

}  // namespace
}  // namespace bagflow::sumo_plant
