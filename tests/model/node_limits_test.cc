// The node view's limits with a calibration (model/node_limits.h, docs/calibration.md "What the models
// take"), hand-computed on a triangle, and the node plant keeping them.
#include "model/node_limits.h"

#include <memory>

#include <gtest/gtest.h>

#include "model/node_plant.h"
#include "network/calibration.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "tests/common/tiny_triangle.h"

namespace bagflow::model {
namespace {

// A→B→C→A of 30 m tracks, Δt = 1 s; L at A with 6 carts and 5 bags for U at C; u_max 100 carts/s.
using test::kTriangle;

struct Calibrated {
  explicit Calibrated(bool with_calibration, bool with_yield = false)
      : scenario(network::LoadScenarioFromString(kTriangle, "t.yaml")) {
    if (with_calibration) {
      auto c = std::make_shared<network::Calibration>();
      c->layout_sha256 = network::LayoutSha256(scenario);
      c->stations = {{"L", 1.0, 0.5}, {"U", 0.8, 0.9}};
      c->tracks = {{"AB", 2.0, 12, 2.0}, {"BC", 3.0, 15, 2.0}, {"CA", 3.0, 15, 2.0}};
      c->merges = {{"A", 1.5, {{"CA", 1.0}, {"L.out", 0.5}}}, {"C", 3.0, {{"BC", 3.0}, {"U.out", 0.0}}}};
      if (with_yield) c->merges[1].yield = network::MergeYield{"BC", "U.out", 2.0, 2.0};
      network::ValidateCalibration(*c, scenario);
      scenario.calibration = c;
    }
    graph = std::make_unique<network::NetworkGraph>(network::NetworkGraph::Build(scenario));
    model = std::make_unique<NodeModel>(NodeModel::Build(scenario, *graph));
  }
  int Input(const std::string& name) const { return model->input_names().Find(name); }
  network::Scenario scenario;
  std::unique_ptr<network::NetworkGraph> graph;
  std::unique_ptr<NodeModel> model;
};

const NodeInputGroup* Group(const NodeLimits& limits, const std::string& name) {
  for (const NodeInputGroup& g : limits.groups) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

TEST(NodeLimits, WithoutACalibrationEveryTrackDischargesUMax) {
  const Calibrated t(false);
  const NodeLimits limits = NodeLimitsOf(*t.model);
  EXPECT_TRUE(limits.groups.empty());
  for (double d : limits.discharge_carts_per_s) EXPECT_DOUBLE_EQ(d, 100.0);
  EXPECT_EQ(t.graph->links()[t.graph->LinkIndex("AB")].capacity_carts, 15);  // ⌊30 / 2⌋
}

TEST(NodeLimits, ACalibrationBoundsTracksStationsAndMerges) {
  const Calibrated t(true);
  const NodeLimits limits = NodeLimitsOf(*t.model);
  EXPECT_DOUBLE_EQ(limits.discharge_carts_per_s[t.graph->LinkIndex("AB")], 2.0);
  EXPECT_DOUBLE_EQ(limits.discharge_carts_per_s[t.graph->LinkIndex("BC")], 3.0);
  EXPECT_DOUBLE_EQ(limits.discharge_carts_per_s[t.graph->LinkIndex("L.out")], 100.0);  // virtual: u_max
  EXPECT_EQ(t.graph->links()[t.graph->LinkIndex("AB")].capacity_carts, 12);
  ASSERT_EQ(limits.groups.size(), 6u);  // out and in of L and U, merges A and C
  const NodeInputGroup* out_l = Group(limits, "out[L]");
  ASSERT_NE(out_l, nullptr);
  EXPECT_DOUBLE_EQ(out_l->limit_carts_per_s, 0.5);
  EXPECT_EQ(out_l->inputs, std::vector<int>{t.Input("dispatch[L, U]")});
  const NodeInputGroup* in_u = Group(limits, "in[U]");
  ASSERT_NE(in_u, nullptr);
  EXPECT_EQ(in_u->inputs, std::vector<int>{t.Input("q[BC → U.in, U]")});
  const NodeInputGroup* merge_a = Group(limits, "merge[A]");
  ASSERT_NE(merge_a, nullptr);
  EXPECT_DOUBLE_EQ(merge_a->limit_carts_per_s, 1.5);
  for (int i : merge_a->inputs) {
    const std::string& from = t.graph->links()[t.model->inputs()[i].from_link].id;
    EXPECT_TRUE(from == "CA" || from == "L.out") << from;
  }
}

// 5 carts/s commanded out of L: the thesis' plant dispatches them (u_max 100), the calibrated one L's 0.5.
TEST(NodeLimits, ThePlantDispatchesNoFasterThanTheStationsOutRate) {
  for (const bool calibrated : {false, true}) {
    const Calibrated t(calibrated);
    NodePlant plant(*t.model);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<int>(t.model->inputs().size()));
    u[t.Input("dispatch[L, U]")] = 5.0;
    const PlantStep r = plant.Step(u, Eigen::VectorXd::Zero(t.model->demand().size()));
    EXPECT_DOUBLE_EQ(r.realised_inputs[t.Input("dispatch[L, U]")], calibrated ? 0.5 : 5.0);
    EXPECT_DOUBLE_EQ(r.unavailable_carts, calibrated ? 4.5 : 0.0);
  }
}

// Merge C's minor BC yields to U's empties on U.out: BC passes at most 2·(1 − 2·q_U.out) carts/s.
TEST(NodeLimits, AYieldRowTakesTheMinorsRoutesAndItsMajors) {
  const Calibrated t(true, true);
  const NodeLimits limits = NodeLimitsOf(*t.model);
  ASSERT_EQ(limits.yields.size(), 1u);
  const NodeYieldRow& y = limits.yields[0];
  EXPECT_EQ(y.name, "yield[C]");
  for (int i : y.minor) EXPECT_EQ(t.graph->links()[t.model->inputs()[i].from_link].id, "BC");
  for (int i : y.major) EXPECT_EQ(t.graph->links()[t.model->inputs()[i].from_link].id, "U.out");
  EXPECT_FALSE(y.minor.empty());
  EXPECT_FALSE(y.major.empty());
  EXPECT_DOUBLE_EQ(y.MinorLimit(0.0), 2.0);
  EXPECT_DOUBLE_EQ(y.MinorLimit(0.25), 1.0);
  EXPECT_DOUBLE_EQ(y.MinorLimit(0.8), 0.0);  // never below 0
  EXPECT_TRUE(NodeLimitsOf(*Calibrated(true).model).yields.empty());
}

// Every input asked for 100 carts/s for 60 steps: in each step the minor passes no more than the major leaves
// it, and the loaded carts that meet U's empties at C are held back at least once.
TEST(NodeLimits, ThePlantLetsTheMinorPassOnlyWhatTheMajorLeavesIt) {
  const Calibrated t(true, true);
  const NodeYieldRow y = NodeLimitsOf(*t.model).yields.at(0);
  NodePlant plant(*t.model);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(static_cast<int>(t.model->inputs().size()), 100.0);
  int held = 0;
  for (int k = 0; k < 60; ++k) {
    const PlantStep r = plant.Step(u, Eigen::VectorXd::Zero(t.model->demand().size()));
    double minor = 0.0, major = 0.0;
    for (int i : y.minor) minor += r.realised_inputs[i];
    for (int i : y.major) major += r.realised_inputs[i];
    EXPECT_LE(minor, y.MinorLimit(major) + 1e-9) << "step " << k;
    held += major > 0.0 && minor < 2.0 && y.MinorLimit(major) < 2.0 && minor > 0.0;
  }
  EXPECT_GT(held, 0);
}

}  // namespace
}  // namespace bagflow::model
