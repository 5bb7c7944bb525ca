// `early_unloading: refuse` on the node view's SUMO plant (docs/sumo-plant.md, "Early unloading"): a cart
// sent straight to its station before the window opens is not let into the in-spur; the plant stores it in
// the EBS when that is a successor with room, else sends it round the ring, and it is delivered after the
// window opens. One SumoSession per process at a time: every test builds and destroys its own plant.
#include <gtest/gtest.h>

#include "model/node_model.h"
#include "mpc/node_heuristics.h"
#include "mpc/sumo_reroute.h"
#include "sumo_plant/sumo_node_plant.h"
#include "tests/common/insistent_controller.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_refuse.h"
#include "tests/sumo_plant/observed_carts.h"

namespace bagflow::sumo_plant {
namespace {

using test::kRefuseRing;

// The ring of tests/common/tiny_refuse.h, loaded in the node view.
struct Ring : test::LoadedScenario<model::NodeModel> {
  explicit Ring(const std::string& text) : LoadedScenario("refuse-ring", text) {}
};

// Runs `controller` for 60 s and returns the bags' records; every step the fleet is all observed.
std::vector<BagRecord> RunRing(const Ring& ring, model::Controller& controller, bool reroute) {
  SumoPlantOptions options{test::FreshTempDir(), 1};
  options.sumo_reroute = reroute;
  SumoNodePlant plant(ring.model, options);
  for (int k = 0; k < 60; ++k) {
    model::Forecast forecast;
    forecast.first_step = k;
    forecast.demand.push_back(model::NominalDemandAtStep(ring.scenario, ring.model.demand(), k));
    const model::ControlPlan plan = controller.Plan(plant.Observe(), forecast);
    plant.Step(plan.inputs.front(), forecast.demand.front());
    EXPECT_EQ(test::ObservedNodeCarts(ring.model, plant.Observe()), 3) << "step " << k;
  }
  EXPECT_EQ(plant.fleet().collisions(), 0);
  EXPECT_EQ(plant.fleet().teleports(), 0);
  return plant.bags();
}

// U opens at 20 s and unloading takes 1 s: no bag is delivered before 21 s, and both are by 60 s.
void ExpectDeliveredInTheWindow(const std::vector<BagRecord>& bags, bool via_ebs, const std::string& what) {
  ASSERT_EQ(bags.size(), 2u) << what;
  for (const BagRecord& b : bags) {
    ASSERT_TRUE(b.delivery_s.has_value()) << what << ": bag " << b.id << " undelivered";
    EXPECT_GE(*b.delivery_s, 21.0 - 1e-6) << what << ": bag " << b.id;
    EXPECT_EQ(b.ebs_in_s.has_value(), via_ebs) << what << ": bag " << b.id;
    if (via_ebs) {
      EXPECT_LT(*b.ebs_in_s, 20.0) << what << ": bag " << b.id;
    }
  }
}

TEST(SumoEarlyUnloading, AnEarlyCartGoesToTheEbsAndIsDeliveredAfterTheWindowOpens) {
  const Ring ring(kRefuseRing);
  test::InsistentController insistent(ring.model, 19);
  ExpectDeliveredInTheWindow(RunRing(ring, insistent, false), true, "EBS beside U");
}

TEST(SumoEarlyUnloading, WithoutAnEbsTheEarlyCartGoesRoundTheRing) {
  const Ring ring(test::Replace(kRefuseRing, test::kRefuseRingEbs, ""));
  test::InsistentController insistent(ring.model, 0);
  ExpectDeliveredInTheWindow(RunRing(ring, insistent, false), false, "no EBS");
}

TEST(SumoEarlyUnloading, AcceptedEarlyCartsAreDeliveredEarly) {
  const Ring ring(test::Replace(kRefuseRing, "early_unloading: refuse", "early_unloading: accept"));
  test::InsistentController insistent(ring.model, 0);
  const std::vector<BagRecord> bags = RunRing(ring, insistent, false);
  ASSERT_EQ(bags.size(), 2u);
  for (const BagRecord& b : bags) {
    ASSERT_TRUE(b.delivery_s.has_value());
    EXPECT_LT(*b.delivery_s, 20.0);  // what refusing prevents
  }
}

TEST(SumoEarlyUnloading, SumoRerouteParksEarlyCartsInTheEbs) {
  const Ring ring(kRefuseRing);
  mpc::SumoRerouteController reroute(ring.model);
  ExpectDeliveredInTheWindow(RunRing(ring, reroute, true), true, "sumo-reroute");
}

}  // namespace
}  // namespace bagflow::sumo_plant
