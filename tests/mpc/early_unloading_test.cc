// `early_unloading: refuse` on the node view's flow plant and controllers (docs/design.md, "Early
// unloading"): the plant holds early carts back until the window opens, the LP's and the NLP's plans hold
// nothing the plant would refuse, static and SOA send nothing into a refusing station.
#include <gtest/gtest.h>

#include "model/demand.h"
#include "model/node_plant.h"
#include "mpc/node_heuristics.h"
#include "mpc/node_lp_mpc.h"
#include "mpc/node_nlp_mpc.h"
#include "network/scenario_loader.h"
#include "tests/common/insistent_controller.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_refuse.h"

namespace bagflow::mpc {
namespace {

using test::kRefuseRing;

// The ring of tests/common/tiny_refuse.h, loaded in the node view.
struct Ring : test::LoadedScenario<model::NodeModel> {
  explicit Ring(const std::string& text) : LoadedScenario("refuse-ring", text) {}
  int Input(const std::string& name) const {
    const int i = model.input_names().Find(name);
    EXPECT_GE(i, 0) << "no input " << name;
    return i;
  }
};

// What a run did: per step the bags delivered at U, and the largest planned flow into a refusing input.
struct Trace {
  std::vector<double> delivered;  ///< [k]: delivered during plant step k (arrival at the stack in step k)
  double refused_plan = 0.0;      ///< max over steps and horizon of a plan's flow where the model refuses it
  double unavailable = 0.0;
  std::vector<double> into_u;  ///< [k]: the realised flow q[BC → U.in, U], carts/s
};

Trace RunRing(const Ring& ring, model::Controller& controller, int steps) {
  model::NodePlant plant(ring.model);
  Trace t;
  const int u = ring.graph.DestinationIndex("U");
  for (int k = 0; k < steps; ++k) {
    const model::Forecast forecast = model::NominalForecast(ring.scenario, ring.model.demand(), k, 8);
    const model::ControlPlan plan = controller.Plan(plant.Observe(), forecast);
    EXPECT_FALSE(plan.inputs.empty()) << controller.name() << " k = " << k;
    if (plan.inputs.empty()) return t;
    for (int j = 0; j < static_cast<int>(plan.inputs.size()); ++j) {
      for (int i = 0; i < plan.inputs[j].size(); ++i) {
        if (ring.model.Refuses(i, k + j)) t.refused_plan = std::max(t.refused_plan, plan.inputs[j][i]);
      }
    }
    const model::PlantStep step = plant.Step(plan.inputs.front(), forecast.demand.front());
    t.delivered.push_back(step.delivered_bags[u]);
    t.unavailable += step.unavailable_carts;
    t.into_u.push_back(step.realised_inputs[ring.model.input_names().Find("q[BC → U.in, U]")]);
    EXPECT_NEAR(plant.CartsTotal(), 3.0, 1e-9) << "k = " << k;
    EXPECT_NEAR(plant.bags_arrived(), plant.BagsInSystem() + plant.bags_delivered(), 1e-9) << "k = " << k;
  }
  return t;
}

double DeliveredBefore(const Trace& t, int step) {
  double sum = 0.0;
  for (int k = 0; k < step && k < static_cast<int>(t.delivered.size()); ++k) sum += t.delivered[k];
  return sum;
}

TEST(EarlyUnloading, OnlyTheStationsOwnInLinkRefusesAndOnlyBeforeItsWindow) {
  const Ring ring(kRefuseRing);
  // Window [20, 60) s at Δt = 1 s: k_open = 20; U.in's delay is the 1 s unload, so k_open + 1 = 21.
  EXPECT_EQ(ring.model.AcceptsFromStep(ring.Input("q[BC → U.in, U]")), 20);
  EXPECT_TRUE(ring.model.Refuses(ring.Input("q[BC → U.in, U]"), 19));
  EXPECT_FALSE(ring.model.Refuses(ring.Input("q[BC → U.in, U]"), 20));
  EXPECT_EQ(ring.model.AcceptsFromStep(ring.Input("q[BC → EBS.in, U]")), 0);
  EXPECT_EQ(ring.model.AcceptsFromStep(ring.Input("q[BC → CD, U]")), 0);
  EXPECT_EQ(ring.model.DueStep(ring.graph.DestinationIndex("U")), 21);
  const Ring accept(test::Replace(kRefuseRing, "early_unloading: refuse", "early_unloading: accept"));
  EXPECT_EQ(accept.model.AcceptsFromStep(accept.Input("q[BC → U.in, U]")), 0);
  EXPECT_EQ(accept.model.DueStep(accept.graph.DestinationIndex("U")), 20);
}

// Derivation: both bags leave L at k = 0 (L.out 1 step, AB 2, BC 2) and reach BC's end at k = 5. Accepted,
// they enter U.in at 5 and are delivered in step 6; refused, they queue at BC's end until k_open = 20, enter
// then, and are delivered in step 21 — on time, where accepting delivered them 14 s early.
TEST(EarlyUnloading, FlowPlantHoldsEarlyCartsUntilTheWindowOpens) {
  for (const bool refuse : {false, true}) {
    const Ring ring(refuse
                        ? kRefuseRing
                        : test::Replace(kRefuseRing, "early_unloading: refuse", "early_unloading: accept"));
    test::InsistentController insistent(ring.model, 0);
    const Trace t = RunRing(ring, insistent, 40);
    const int at = refuse ? 21 : 6;
    EXPECT_NEAR(DeliveredBefore(t, at), 0.0, 1e-12) << "refuse " << refuse;
    EXPECT_NEAR(t.delivered[at], 2.0, 1e-12) << "refuse " << refuse;
    EXPECT_NEAR(DeliveredBefore(t, 40), 2.0, 1e-12) << "refuse " << refuse;
    // What entered U.in, carts/s: both carts at once, at k = 5 accepted, at k_open = 20 refused.
    for (int k = 0; k < 40; ++k) {
      EXPECT_NEAR(t.into_u[k], k == at - 1 ? 2.0 : 0.0, 1e-12) << "refuse " << refuse << " k = " << k;
    }
  }
}

// The MPCs' plans contain nothing the plant refuses, over the whole horizon, and deliver on time.
TEST(EarlyUnloading, LpAndNlpPlansHoldNothingForTheStationBeforeItOpens) {
  const Ring ring(kRefuseRing);
  NodeLpMpcOptions lp;
  lp.ilp_iterations = 3;
  NodeLpMpc ilp(ring.model, lp);
  const Trace t = RunRing(ring, ilp, 60);
  EXPECT_EQ(t.refused_plan, 0.0);
  EXPECT_NEAR(DeliveredBefore(t, 21), 0.0, 1e-9);
  EXPECT_NEAR(DeliveredBefore(t, 60), 2.0, 1e-6);

  NodeNlpMpcOptions nlp;
  nlp.lp.ilp_iterations = 1;
  NodeNlpMpc nlp_mpc(ring.model, nlp);
  const Trace n = RunRing(ring, nlp_mpc, 30);
  EXPECT_LE(n.refused_plan, 1e-9);  // Ipopt's bounds hold to its tolerance; the LP's are exact
  EXPECT_NEAR(DeliveredBefore(n, 21), 0.0, 1e-9);
}

// Static parks the early carts in the EBS (at C, beside U) and releases them to arrive at k_open + 1; SOA
// shares them between the EBS and the ring; neither sends anything into U.in before it opens.
TEST(EarlyUnloading, StaticAndSoaSendNothingIntoARefusingStation) {
  const Ring ring(kRefuseRing);
  NodeStaticController fixed(ring.model);
  const Trace s = RunRing(ring, fixed, 60);
  EXPECT_EQ(s.refused_plan, 0.0);
  EXPECT_NEAR(DeliveredBefore(s, 21), 0.0, 1e-12);
  EXPECT_NEAR(DeliveredBefore(s, 60), 2.0, 1e-9);  // all on time
  EXPECT_NEAR(s.delivered[21], 2.0, 1e-9);         // at the first step the station allows

  NodeSoaController soa(ring.model);
  const Trace a = RunRing(ring, soa, 60);
  EXPECT_EQ(a.refused_plan, 0.0);
  EXPECT_NEAR(DeliveredBefore(a, 21), 0.0, 1e-12);
  EXPECT_NEAR(DeliveredBefore(a, 60), 2.0, 0.01);  // SOA's proportional split leaves a sliver going round
}

}  // namespace
}  // namespace bagflow::mpc
