// ch2-integrated on the node view's SUMO plant: the station geometry of the export, carts leaving a stack
// together, and the Observation never starting the MPC above a track's capacity (docs/sumo-plant.md). One
// SumoSession per process at a time: every test builds and destroys its own plant.

#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "model/demand.h"
#include "model/node_model.h"
#include "model/node_occupancy.h"
#include "mpc/node_heuristics.h"
#include "mpc/node_lp_mpc.h"
#include "sumo_bridge/export.h"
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

// The connections from tracks into station in-spurs, with SUMO's link state ("M" major: yields to nobody).
std::vector<std::pair<std::string, std::string>> InSpurStates(const std::string& net_path) {
  std::ifstream in(net_path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string net = text.str();
  const std::regex connection(R"re(<connection from="([^":]+)" to="([^"]+\.in)"[^>]*state="(\w)")re");
  std::vector<std::pair<std::string, std::string>> states;
  for (auto it = std::sregex_iterator(net.begin(), net.end(), connection); it != std::sregex_iterator(); ++it)
    states.push_back({(*it)[1].str() + " -> " + (*it)[2].str(), (*it)[3].str()});
  return states;
}

// Spurs to the right of the through direction: entering a station crosses no foe (in ch2 every track →
// in-spur connection is major). Pointing away from the layout's centre (left of ch2's clockwise ring), `3-4 →
// U1.in` crossed the out-spur `U1.out → 4-6` and, with the out-spurs' right of way, waited for every leaving
// cart.
TEST(SumoNodeStations, EnteringAStationCrossesNothing) {
  const Ch2 ch2(Ch2Text(10));
  sumo_bridge::ExportOptions options;
  options.output_dir = test::FreshTempDir();
  const sumo_bridge::ExportResult right = sumo_bridge::ExportSumo(ch2.scenario, ch2.graph, options);
  const auto states = InSpurStates(right.net_path);
  ASSERT_EQ(states.size(), ch2.scenario.stations.size());
  for (const auto& [connection, state] : states) EXPECT_EQ(state, "M") << connection;

  options.output_dir = test::FreshTempDir();
  options.station_right_side = false;
  const sumo_bridge::ExportResult left = sumo_bridge::ExportSumo(ch2.scenario, ch2.graph, options);
  int minor = 0;
  for (const auto& [connection, state] : InSpurStates(left.net_path)) minor += state == "m";
  EXPECT_GT(minor, 0);
}

// Carts taken spread over the stack leave it together: with the static controller (which loads every bag as
// it arrives, ~2 bags/s at L2 from t = 10 s), more carts have left the stacks within 40 s than when the
// lowest-numbered carts, standing side by side, go first (one per ~1.2 s per station).
TEST(SumoNodeStations, SpreadDeparturesLeaveTheStacksFaster) {
  const Ch2 ch2(Ch2Text(80));
  int left[2] = {0, 0};
  for (const bool spread : {false, true}) {
    SumoPlantOptions options{test::FreshTempDir(), 1};
    options.spread_departures = spread;
    SumoNodePlant plant(ch2.model, options);
    mpc::NodeStaticController controller(ch2.model);
    test::RunSteps(ch2, plant, controller, 80, [](int) {});
    for (const BagRecord& b : plant.bags()) left[spread] += b.load_s.has_value();
    EXPECT_EQ(plant.fleet().collisions(), 0);
    EXPECT_EQ(plant.fleet().teleports(), 0);
  }
  EXPECT_GT(left[1], left[0]);
}

// A cart whose front has entered a full track (its rear still on the junction) is counted at the end of the
// track it came from: ILP-MPC on ch2 never starts above a track's capacity (before: a tenth cart on 6-10's
// nine places made the ILP infeasible, 7 fallbacks), and every cart is still counted once.
TEST(SumoNodeStations, ObservedTracksStayWithinCapacity) {
  const Ch2 ch2(Ch2Text(150));
  SumoNodePlant plant(ch2.model, {test::FreshTempDir(), 1});
  mpc::NodeLpMpc controller(ch2.model, mpc::NodeLpMpcOptions::FromSpec(ch2.scenario.controller));
  const int fleet = ch2.scenario.carts.fleet;
  int over = 0;
  test::RunSteps(ch2, plant, controller, 150, [&](int k) {
    const model::Observation o = plant.Observe();
    const model::NodeOccupancy occupancy(ch2.model, o.state, o.in_transit);
    for (int l = 0; l < static_cast<int>(ch2.graph.links().size()); ++l) {
      const network::Link& link = ch2.graph.links()[l];
      if (link.kind == network::LinkKind::kTrack && occupancy.Carts(l) > link.capacity_carts + 1e-9) ++over;
    }
    ASSERT_EQ(test::ObservedNodeCarts(ch2.model, o), fleet) << "step " << k;
    ASSERT_EQ(plant.unmapped_carts(), 0) << "step " << k;
  });
  EXPECT_EQ(over, 0);
  EXPECT_EQ(plant.fleet().collisions(), 0);
  EXPECT_EQ(plant.fleet().teleports(), 0);
}

}  // namespace
}  // namespace bagflow::sumo_plant
