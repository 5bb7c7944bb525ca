// The SUMO plant of the link view (sumo_plant/sumo_link_plant.h) on short ch4-robust runs. One SumoSession
// per process at a time: every test builds and destroys its own plant.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/demand.h"
#include "model/link_model.h"
#include "model/link_plant.h"
#include "mpc/link_heuristics.h"
#include "network/scenario_loader.h"
#include "sumo_plant/sumo_link_plant.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

using test::Ch4Text;

struct Ch4 : test::LoadedScenario<model::LinkModel> {
  explicit Ch4(const std::string& text) : LoadedScenario("ch4-robust", text) {}
};

// Runs the static controller on the plant for `steps` steps, calling `check` after every step.
template <typename Check>
void RunStatic(const Ch4& ch4, SumoLinkPlant& plant, int steps, Check check) {
  mpc::LinkStaticController controller(ch4.model);
  test::RunSteps(ch4, plant, controller, steps, check);
}

// Carts in an observation: the queues of carts (not bags) and the delay states, Δt · u(k − j).
double ObservedCarts(const model::LinkModel& m, const model::Observation& o) {
  double carts = 0.0;
  for (int q = 0; q < m.num_queue_states(); ++q) {
    if (m.states()[q].kind != model::LinkStateKind::kBags) carts += o.state[q];
  }
  for (const Eigen::VectorXd& u : o.past_inputs) carts += m.dt_s() * u.sum();
  return carts;
}

TEST(SumoLinkPlant, FleetConstantAndBagsConservedEveryStep) {
  const Ch4 ch4(Ch4Text(400));
  SumoLinkPlant plant(ch4.model, {test::FreshTempDir(), 1});
  const int fleet = ch4.scenario.carts.fleet;
  RunStatic(ch4, plant, 400, [&](int k) {
    ASSERT_EQ(plant.Snapshot().carts_total, fleet) << "step " << k;
    ASSERT_TRUE(plant.fleet().Counts().Consistent()) << "step " << k;
    ASSERT_EQ(plant.bags_arrived(),
              plant.BagsWaiting() + plant.BagsOnCarts() + plant.BagsStored() + plant.bags_delivered())
        << "step " << k;
    const model::Observation o = plant.Observe();
    ASSERT_NEAR(ObservedCarts(ch4.model, o), fleet, 1e-9) << "step " << k;
    ASSERT_EQ(plant.unmapped_carts(), 0) << "step " << k;
    // Within the model's room everywhere (the MPCs treat an observed state above x_max as infeasible).
    const std::vector<double> occupancy = model::LinkOccupancyOf(ch4.model, o);
    for (int l = 0; l < static_cast<int>(occupancy.size()); ++l) {
      ASSERT_LE(occupancy[l], ch4.model.LinkCapacityCarts(l) + 1e-9)
          << "step " << k << ", link " << ch4.graph.links()[l].id;
    }
  });
  EXPECT_GT(plant.bags_arrived(), 100.0);
  EXPECT_GT(plant.bags_delivered(), 0.0);  // US1's window opens at 300 s
  EXPECT_GT(plant.BagsStored() + plant.bags_delivered(), 0.0);
  EXPECT_EQ(plant.fleet().collisions(), 0);
  EXPECT_EQ(plant.fleet().teleports(), 0);
}

// The delay states rebuilt from the carts' entries: a cart dispatched from the CDS at step e is u(k − j) for
// j = k − e ≤ t_y, so at step 1 the empty sent at step 0 is in past_inputs[0] and not queued yet; it joins
// the source link's queue at step e + t_y + 1, as in (4.52).
TEST(SumoLinkPlant, DispatchedCartsAreDelayStatesUntilTheirTravelTime) {
  const Ch4 ch4(Ch4Text(20));
  SumoLinkPlant plant(ch4.model, {test::FreshTempDir(), 1});
  Eigen::VectorXd u = Eigen::VectorXd::Zero(ch4.model.num_inputs());
  const int q_in = ch4.model.input_names().Find("q_in[27]");
  ASSERT_GE(q_in, 0);
  u[q_in] = 1.0;  // one cart in the first step
  const Eigen::VectorXd no_demand = Eigen::VectorXd::Zero(ch4.model.num_disturbances());
  plant.Step(u, no_demand);
  model::Observation o = plant.Observe();
  EXPECT_DOUBLE_EQ(o.past_inputs[0][q_in], 1.0);
  EXPECT_DOUBLE_EQ(o.state[ch4.model.cds_state()], ch4.scenario.carts.fleet - 1.0);
  const int t_27 = ch4.model.inputs()[q_in].delay_steps;
  u.setZero();
  for (int k = 1; k < t_27; ++k) plant.Step(u, no_demand);
  o = plant.Observe();
  EXPECT_DOUBLE_EQ(o.past_inputs[t_27 - 1][q_in], 1.0);  // j = t_27: still in transit
  plant.Step(u, no_demand);
  o = plant.Observe();
  const int source = ch4.model.StateIndex(ch4.graph.LinkIndex("27"), -1);
  EXPECT_DOUBLE_EQ(o.state[source], 1.0);  // j = t_27 + 1: in the source link's queue
}

// A plan that sends LS1's loaded carts from link 2 onto link 3 and holds them there (no outflow from 3): no
// cart enters link 4. SUMO's lane takes ~8.1 s, the model t_3 + 1 = 9 steps; a cart that reached the end of 3
// while the model still had it in transit left it by the shortest route, with no outflow in the plan (the
// link-view MPC on ch4: 91 early bags). Near the end it is in x_{3,d}, and it waits for a plan that has it.
TEST(SumoLinkPlant, CartsLeaveALinkOnlyWithThePlansOutflow) {
  const Ch4 ch4(Ch4Text(150));
  SumoLinkPlant plant(ch4.model, {test::FreshTempDir(), 1});
  mpc::LinkStaticController controller(ch4.model);
  const int link2 = ch4.graph.LinkIndex("2"), link3 = ch4.graph.LinkIndex("3");
  std::vector<int> into3;
  for (int i = 0; i < ch4.model.num_inputs(); ++i) {
    if (ch4.model.inputs()[i].from_link == link2 && ch4.model.inputs()[i].to_link == link3)
      into3.push_back(i);
  }
  ASSERT_EQ(into3.size(), 2u);  // one per destination
  double queued_on_3 = 0.0;
  for (int k = 0; k < 150; ++k) {
    model::Forecast forecast;
    forecast.first_step = k;
    forecast.demand.push_back(model::NominalDemandAtStep(ch4.scenario, ch4.model.demand(), k));
    const model::Observation o = plant.Observe();
    Eigen::VectorXd u = controller.Plan(o, forecast).inputs.front();
    for (int i = 0; i < ch4.model.num_inputs(); ++i) {
      const model::LinkInput& in = ch4.model.inputs()[i];
      const network::LinkRole role = ch4.graph.links()[in.from_link].role;
      if (in.kind == model::LinkInputKind::kRoute && role != network::LinkRole::kOrigin) u[i] = 0.0;
    }
    for (int i : into3) u[i] = 0.8;  // everything link 2 has (u_max = 1.667 a link)
    plant.Step(u, forecast.demand.front());
    for (int d = 0; d < static_cast<int>(ch4.graph.destinations().size()); ++d)
      queued_on_3 = std::max(queued_on_3, o.state[ch4.model.StateIndex(link3, d)]);
  }
  EXPECT_GT(plant.TrackEntries(ch4.scenario.TrackIndex("3")), 5);
  EXPECT_EQ(plant.TrackEntries(ch4.scenario.TrackIndex("4")), 0);
  EXPECT_GE(queued_on_3, 1.0);
  EXPECT_EQ(plant.fleet().collisions(), 0);
}

TEST(SumoLinkPlant, AClosedTrackGetsNoNewCarts) {
  const Ch4 ch4(Ch4Text(300));
  SumoLinkPlant plant(ch4.model, {test::FreshTempDir(), 1});
  const int chord = ch4.scenario.TrackIndex("7");  // LS1's way into the EBS
  plant.SetTrackClosed(chord, true);
  RunStatic(ch4, plant, 300, [](int) {});
  EXPECT_EQ(plant.TrackEntries(chord), 0);
  EXPECT_GT(plant.TrackEntries(ch4.scenario.TrackIndex("3")), 0);
}

}  // namespace
}  // namespace bagflow::sumo_plant
