// The engine on the flow plants with the heuristic baselines: SOA's split by hand, faults, seeded
// reproducibility, bag accounting.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/outputs.h"
#include "co_sim/run.h"
#include "core/sha256.h"
#include "model/node_model.h"
#include "mpc/node_heuristics.h"
#include "network/scenario_loader.h"
#include "tests/co_sim/schema_check.h"
#include "tests/common/test_util.h"
#include "tests/common/tiny_refuse.h"

namespace bagflow::co_sim {
namespace {

// L at A; A→B 30 m (3 steps at 10 m/s, Δt = 1 s); at B the EBS and the track B→C to U at C; C→A back.
const char* kWithEbs = R"(
name: ebs-diverge
view: node
time: {dt_s: 1, duration_s: 60}
carts: {fleet: 10, initial: {L: 10}, length_m: 1.5, gap_m: 0.5, max_speed_mps: 10}
junctions: [{id: A}, {id: B}, {id: C}]
tracks:
  - {id: AB, from: A, to: B, length_m: 30}
  - {id: BC, from: B, to: C, length_m: 30}
  - {id: CA, from: C, to: A, length_m: 30}
stations:
  - {id: L, kind: loading, junction: A, capacity_carts: 10, load_time_s: 1, store_empty_time_s: 1}
  - {id: U, kind: unloading, junction: C, capacity_carts: 10,
     unload_time_s: 1, release_time_s: 1, window_s: [20, 40]}
  - {id: E, kind: storage, junction: B, capacity_carts: 10, store_time_s: 1, release_time_s: 1}
demand:
  rates: [{from: L, to: U, bags_per_s: 0.5, start_s: 0, end_s: 10}]
controller: {name: soa, u_max_carts_per_s: 2}
plant: {kind: flow}
)";

struct Node {
  explicit Node(const std::string& yaml)
      : scenario(network::LoadScenarioFromString(yaml, "test.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::NodeModel::Build(scenario, graph)) {}
  model::Observation Empty() const {
    model::Observation o;
    o.state = Eigen::VectorXd::Zero(static_cast<int>(model.states().size()));
    o.in_transit.assign(model.max_delay_steps() + 1,
                        Eigen::VectorXd::Zero(static_cast<int>(model.link_dests().size())));
    return o;
  }
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::NodeModel model;
};

TEST(NodeSoa, SplitAtADivergeWithTheEbsCandidateByHand) {
  Node n(kWithEbs);
  mpc::NodeSoaController soa(n.model);
  const int u = n.graph.DestinationIndex("U");
  const int pair = n.model.PairIndex(n.graph.LinkIndex("AB"), u);
  const auto& leaving = n.model.InputsLeaving(pair);
  ASSERT_EQ(leaving.size(), 2u);
  // At t = 0, window opens at 20 s. Via BC: t* = BC 3 + U.in 1 = 4 s, deviation |0 + 4 − 20| = 16.
  // Via the EBS: t* = E.in 1 + E.out 1 + BC 3 + U.in 1 = 6 s, deviation 14. Shares ∝ 1/16 and 1/14.
  const std::vector<double> shares = soa.Shares(n.Empty(), pair);
  for (std::size_t c = 0; c < leaving.size(); ++c) {
    const bool to_ebs = n.model.inputs()[leaving[c]].to_link == n.graph.LinkIndex("E.in");
    EXPECT_NEAR(shares[c], to_ebs ? 16.0 / 30.0 : 14.0 / 30.0, 1e-12);
  }
  // A full BC gets nothing: the EBS takes it all.
  model::Observation full = n.Empty();
  full.state[n.model.state_names().Find("x[BC, U]")] =
      n.graph.links()[n.graph.LinkIndex("BC")].capacity_carts;
  const std::vector<double> blocked = soa.Shares(full, pair);
  for (std::size_t c = 0; c < leaving.size(); ++c) {
    const bool to_ebs = n.model.inputs()[leaving[c]].to_link == n.graph.LinkIndex("E.in");
    EXPECT_DOUBLE_EQ(blocked[c], to_ebs ? 1.0 : 0.0);
  }
}

TEST(NodeSoa, ClearanceTimeOfEquation233) {
  Node n(kWithEbs);
  mpc::NodeSoaController soa(n.model);
  model::Observation obs = n.Empty();
  const int bc = n.graph.LinkIndex("BC");
  const int pair = n.model.PairIndex(bc, n.graph.DestinationIndex("U"));
  obs.state[n.model.state_names().Find("x[BC, U]")] = 3.0;  // queue: 3 / q_max = 1.5 s
  obs.in_transit[1][pair] = 1.0;                            // 1 cart arriving in 1 step
  obs.in_transit[3][pair] = 1.0;                            // 1 cart arriving in 3 steps
  // (2.33): 3/2 + Δt·(1·1 + 1·3)/2 + 2/2 = 1.5 + 2 + 1 = 4.5 s.
  EXPECT_DOUBLE_EQ(soa.ClearanceTime(obs, bc), 4.5);
  EXPECT_DOUBLE_EQ(soa.ClearanceTime(obs, n.graph.LinkIndex("E.in")), 0.0);  // no waiting at the EBS
}

RunResult RunText(const std::string& yaml, const std::string& controller, const std::string& dir,
                  const std::string& disturbance = "nominal") {
  const network::Scenario s = network::LoadScenarioFromString(yaml, "test.yaml");
  RunRequest request;
  request.plant = "flow";
  request.controller = controller;
  request.out_dir = dir;
  request.plots = false;
  request.disturbance = disturbance;
  return RunScenario(s, request, nullptr);
}

int Column(const RunResult& r, const std::string& name) {
  const auto& c = r.timeseries.columns;
  const auto it = std::find(c.begin(), c.end(), name);
  EXPECT_NE(it, c.end()) << name;
  return static_cast<int>(it - c.begin());
}

TEST(Engine, BagsTotalIsDeliveredPlusUndelivered) {
  const RunResult r = RunText(kWithEbs, "soa", test::FreshTempDir());
  EXPECT_NEAR(r.kpi.bags_total, 5.0, 1e-12);
  EXPECT_NEAR(r.kpi.bags_total, r.kpi.bags_delivered + r.kpi.bags_undelivered, 1e-9);
  EXPECT_NEAR(r.kpi.bags_delivered, r.kpi.bags_on_time + r.kpi.bags_early + r.kpi.bags_late, 1e-9);
  double per_destination = 0.0;
  for (const auto& d : r.per_destination) per_destination += d.bags_total;
  EXPECT_NEAR(per_destination, r.kpi.bags_total, 1e-9);
  EXPECT_EQ(r.kpi.fleet_violations, 0);
  EXPECT_EQ(r.kpi.capacity_violations, 0);
  EXPECT_TRUE(r.kpi.closed_loop_cost.has_value());
}

// The manifest is the demand, and the run's provenance names the scenario and the manifest it references,
// each with the SHA-256 of what was read.
TEST(Engine, ABagManifestIsTheDemandAndInTheProvenance) {
  const std::string dir = test::FreshTempDir();
  const std::string manifest = "bag_id,arrival_s,origin,destination\nb1,0,L,U\nb2,2.5,L,U\nb3,12,L,U\n";
  std::ofstream(dir + "/bags.csv") << manifest;
  std::string yaml =
      test::Replace(kWithEbs, "  rates: [{from: L, to: U, bags_per_s: 0.5, start_s: 0, end_s: 10}]",
                    "  manifest: bags.csv");
  const network::Scenario s = network::LoadScenarioFromString(yaml, dir + "/manifest.yaml");
  RunRequest request;
  request.plant = "flow";
  request.controller = "static";
  request.out_dir = dir + "/run";
  request.plots = false;
  const RunResult r = RunScenario(s, request, nullptr);
  EXPECT_NEAR(r.kpi.bags_total, 3.0, 1e-12);
  EXPECT_NEAR(r.kpi.bags_delivered, 3.0, 1e-9);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  using File = std::pair<std::string, std::string>;
  EXPECT_EQ(r.provenance.files, (std::vector<File>{{dir + "/manifest.yaml", core::Sha256Hex(yaml)},
                                                   {dir + "/bags.csv", core::Sha256Hex(manifest)}}));
  EXPECT_EQ(r.provenance.sumo_version.rfind("1.", 0), 0u) << r.provenance.sumo_version;
  EXPECT_FALSE(r.provenance.clp_version.empty());
  EXPECT_FALSE(r.provenance.ipopt_version.empty());
  EXPECT_FALSE(r.provenance.bagflow_commit.empty());
  EXPECT_EQ(ReadRunDirectory(request.out_dir).provenance.files, r.provenance.files);
}

TEST(Engine, TrackClosureStopsInflowOnlyInsideItsInterval) {
  const std::string yaml =
      std::string(kWithEbs) + "faults: [{kind: track_closure, target: BC, start_s: 5, end_s: 25}]\n";
  const RunResult r = RunText(yaml, "static", test::FreshTempDir());
  const int bc = Column(r, "track[BC]");
  // Rows are steps: inside [5, 25) the carts on BC never grow, and they do grow after it.
  for (int k = 6; k < 25; ++k) EXPECT_LE(r.timeseries.rows[k][bc], r.timeseries.rows[k - 1][bc] + 1e-12) << k;
  double after = 0.0;
  for (int k = 25; k < 40; ++k) after = std::max(after, r.timeseries.rows[k][bc]);
  EXPECT_GT(after, 0.0);
  EXPECT_GT(r.kpi.blocked_flow, 0.0);
}

TEST(Engine, CapacityDropLimitsTheTrackOnlyInsideItsInterval) {
  std::string base = kWithEbs;
  base.replace(base.find("bags_per_s: 0.5"), 15, "bags_per_s: 2.0");  // enough bags to fill AB
  const RunResult free_run = RunText(base, "static", test::FreshTempDir() + "/free");
  const RunResult dropped =
      RunText(base + "faults: [{kind: capacity_drop, target: AB, start_s: 0, end_s: 8, factor: 0.1}]\n",
              "static", test::FreshTempDir() + "/dropped");
  const int ab = Column(dropped, "track[AB]");
  const double capacity = 15.0;  // 30 m / 2 m
  for (int k = 1; k <= 8; ++k) EXPECT_LE(dropped.timeseries.rows[k][ab], 0.1 * capacity + 1e-9) << k;
  double free_peak = 0.0;
  for (int k = 1; k <= 8; ++k) free_peak = std::max(free_peak, free_run.timeseries.rows[k][ab]);
  EXPECT_GT(free_peak, 0.1 * capacity);  // without the fault the track carries more
  EXPECT_NEAR(dropped.kpi.bags_delivered, free_run.kpi.bags_delivered, 1e-9);  // and it recovers after
}

TEST(Engine, StationOutageStopsItsUnloading) {
  const std::string yaml =
      std::string(kWithEbs) + "faults: [{kind: station_outage, target: U, start_s: 0, end_s: 30}]\n";
  const RunResult r = RunText(yaml, "soa", test::FreshTempDir());
  const int inflow = Column(r, "inflow[U]");
  for (int k = 0; k < 30; ++k) EXPECT_DOUBLE_EQ(r.timeseries.rows[k][inflow], 0.0) << k;
  double later = 0.0;
  for (int k = 30; k < 60; ++k) later += r.timeseries.rows[k][inflow];
  EXPECT_GT(later, 0.0);
}

TEST(Engine, OneSeedGivesIdenticalTimeSeries) {
  const std::string scenario = test::ReadFile(test::ScenarioPath("ch4-robust"));
  const std::string dir = test::FreshTempDir();
  RunText(scenario, "soa", dir + "/a", "V");
  RunText(scenario, "soa", dir + "/b", "V");
  const std::string a = test::ReadFile(dir + "/a/timeseries.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, test::ReadFile(dir + "/b/timeseries.csv"));
}

TEST(Engine, DisturbanceRaisesDemandToTheTableTarget) {
  const std::string scenario = test::ReadFile(test::ScenarioPath("ch4-robust"));
  const RunResult nominal = RunText(scenario, "static", test::FreshTempDir() + "/n");
  const RunResult v = RunText(scenario, "static", test::FreshTempDir() + "/v", "V");
  EXPECT_NEAR(nominal.kpi.bags_total, 354.0, 1e-6);
  EXPECT_NEAR(v.kpi.bags_total / nominal.kpi.bags_total, 1.22, 1e-6);  // Table 4.61, scenario V
}

TEST(Engine, ReferenceRunsWriteSummariesThatValidate) {
  const std::string dir = test::FreshTempDir();
  for (const std::string name : {"ch2-integrated", "ch4-robust"}) {
    for (const std::string controller : {"soa", "static"}) {
      const std::string run_dir = dir + "/" + name + "-" + controller;
      const RunResult r = RunText(test::ReadFile(test::ScenarioPath(name)), controller, run_dir);
      EXPECT_NEAR(r.kpi.bags_total, r.kpi.bags_delivered + r.kpi.bags_undelivered, 1e-9) << name;
      EXPECT_EQ(r.kpi.fleet_violations, 0) << name;
      const Validation v =
          ValidateAgainstSchema(test::ReadFile(run_dir + "/summary.json"), dir, name + controller);
      EXPECT_EQ(v.exit_code, 0) << name << " " << controller << ": " << v.output;
    }
  }
}

// docs/outputs.md, "KPIs after the warm-up", by hand. tests/common/tiny_refuse.h's ring A→B→C→D→A of 20 m
// tracks (2 steps each at Δt = 1 s), L at A, U at C, station times 1 s, without its EBS, 6 carts at L. One
// bag a second arrives on [0, 6) s; static loads it in the step it arrives (k = 0 … 5) and it is delivered
// 6 steps later (L.out 1, AB 2, BC 2, U.in 1): at steps 6, 7, 8, 9, 10, 11. Window [9, 11): early 6, 7, 8;
// on time 9, 10; late 11. Warm-up 7.5 s counts steps ≥ ⌈7.5⌉ = 8: early 1, on time 2, late 1, undelivered
// 0, share 2/4. Periods of 9 s in a 15 s run: [0, 9) holds steps 6–8 (3 bags, 3 / (9/3600) = 1200 bags/h),
// [9, 15) steps 9–11 (3 bags, 1800 bags/h).
std::string WarmupRing() {
  std::string text =
      test::Replace(test::kRefuseRing, "early_unloading: refuse\ntime: {dt_s: 1, duration_s: 80}",
                    "time: {dt_s: 1, duration_s: 15}\nkpi: {warmup_s: 7.5, period_s: 9}");
  text = test::Replace(text, "fleet: 3, initial: {L: 3}", "fleet: 6, initial: {L: 6}");
  text = test::Replace(text, "window_s: [20, 60]", "window_s: [9, 11]");
  text = test::Replace(text, test::kRefuseRingEbs, "");
  return test::Replace(text, "initial_bags: [{from: L, to: U, bags: 2}]",
                       "rates: [{from: L, to: U, bags_per_s: 1, start_s: 0, end_s: 6}]");
}

TEST(Engine, KpisAfterTheWarmupAndThroughputPerPeriodByHand) {
  const std::string dir = test::FreshTempDir();
  const RunResult r = RunText(WarmupRing(), "static", dir + "/run");
  EXPECT_NEAR(r.kpi.bags_early, 3.0, 1e-9);  // the totals count every delivery
  EXPECT_NEAR(r.kpi.bags_on_time, 2.0, 1e-9);
  EXPECT_NEAR(r.kpi.bags_late, 1.0, 1e-9);
  const WarmupKpi& w = r.kpi.by_time;
  EXPECT_TRUE(r.kpi.by_time_written);
  EXPECT_DOUBLE_EQ(w.warmup_s, 7.5);
  EXPECT_NEAR(w.after.bags_early, 1.0, 1e-9);
  EXPECT_NEAR(w.after.bags_on_time, 2.0, 1e-9);
  EXPECT_NEAR(w.after.bags_late, 1.0, 1e-9);
  EXPECT_NEAR(w.after.bags_undelivered, 0.0, 1e-9);
  EXPECT_NEAR(w.after.bags_total, 4.0, 1e-9);
  EXPECT_NEAR(w.after.on_time_share, 0.5, 1e-9);
  ASSERT_EQ(w.throughput_by_period.size(), 2u);
  EXPECT_DOUBLE_EQ(w.throughput_by_period[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(w.throughput_by_period[0].end_s, 9.0);
  EXPECT_NEAR(w.throughput_by_period[0].bags_delivered, 3.0, 1e-9);
  EXPECT_NEAR(w.throughput_by_period[0].bags_per_h, 1200.0, 1e-6);
  EXPECT_DOUBLE_EQ(w.throughput_by_period[1].start_s, 9.0);
  EXPECT_DOUBLE_EQ(w.throughput_by_period[1].end_s, 15.0);
  EXPECT_NEAR(w.throughput_by_period[1].bags_delivered, 3.0, 1e-9);
  EXPECT_NEAR(w.throughput_by_period[1].bags_per_h, 1800.0, 1e-6);
  // summary.json carries them, validates against the schema and reads back.
  const Validation v = ValidateAgainstSchema(test::ReadFile(dir + "/run/summary.json"), dir, "warmup");
  EXPECT_EQ(v.exit_code, 0) << v.output;
  const RunResult back = ReadRunDirectory(dir + "/run");
  EXPECT_TRUE(back.kpi.by_time_written);
  EXPECT_NEAR(back.kpi.by_time.after.on_time_share, 0.5, 1e-12);
  ASSERT_EQ(back.kpi.by_time.throughput_by_period.size(), 2u);
  EXPECT_NEAR(back.kpi.by_time.throughput_by_period[1].bags_per_h, 1800.0, 1e-6);
  EXPECT_THAT(KpiTable(r), ::testing::HasSubstr("after warm-up"));
  EXPECT_THAT(KpiTable(r), ::testing::HasSubstr("throughput [9, 15) s"));
}

// Without a `kpi` section the summary has none of its keys (what it always was), and the after-warm-up
// figures are the totals.
TEST(Engine, NoKpiSectionWritesNoWarmupKeys) {
  const std::string dir = test::FreshTempDir();
  const std::string text = test::Replace(WarmupRing(), "kpi: {warmup_s: 7.5, period_s: 9}\n", "");
  const RunResult r = RunText(text, "static", dir + "/run");
  EXPECT_FALSE(r.kpi.by_time_written);
  EXPECT_NEAR(r.kpi.by_time.after.on_time_share, r.kpi.on_time_share, 1e-12);
  EXPECT_NEAR(r.kpi.by_time.after.bags_total, r.kpi.bags_total, 1e-12);
  const std::string summary = test::ReadFile(dir + "/run/summary.json");
  EXPECT_THAT(summary, ::testing::Not(::testing::HasSubstr("after_warmup")));
  EXPECT_THAT(summary, ::testing::Not(::testing::HasSubstr("warmup_s")));
  EXPECT_THAT(KpiTable(r), ::testing::Not(::testing::HasSubstr("after warm-up")));
}

TEST(Engine, UnknownControllerOrDisturbanceIsBadInput) {
  EXPECT_THROW(RunText(kWithEbs, "magic", test::FreshTempDir()), core::InputError);
  try {
    RunText(kWithEbs, "soa", test::FreshTempDir(), "IX");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("disturbance 'IX' is not defined"));
  }
}

}  // namespace
}  // namespace bagflow::co_sim
