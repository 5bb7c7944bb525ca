// The run directory (docs/outputs.md): summary.json with every key and its schema, the CSV files,
// reading back, ComputeStats, and the gnuplot plots.
#include "co_sim/outputs.h"
#include "tests/co_sim/schema_check.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "co_sim/plots.h"
#include "co_sim/run.h"
#include "co_sim/run_result.h"
#include "core/error.h"
#include "core/process.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::co_sim {
namespace {

using bagflow::test::FreshTempDir;
using bagflow::test::ReadFile;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- a hand-built run -------------------------------------------------------------------------------------

// Two unloading stations listed "Z9" before "A1" (not alphabetical, to catch a sorted map), windows
// [600, 1200) and [900, 1500) s; dt 10 s over 1800 s. The inflows are bumps around the windows.
TimeSeries HandTimeSeries() {
  TimeSeries ts;
  ts.columns = {"step",    "t_s",        "bag[L1]",    "bag[L2]",    "stack[L1]", "stack[Z9]", "ebs[E1]",
                "ebs[E2]", "inflow[Z9]", "inflow[A1]", "track[T,1]", "blocked",   "cost"};
  for (int k = 0; k < 180; ++k) {
    const double t = 10.0 * k;
    auto bump = [t](double centre, double width) {
      return 0.4 * std::exp(-0.5 * std::pow((t - centre) / width, 2));
    };
    ts.rows.push_back({static_cast<double>(k), t, 30.0 * std::exp(-t / 600.0), 20.0 * std::exp(-t / 400.0),
                       4.0 - 2.0 * std::exp(-t / 300.0), 1.0 + 0.01 * k, 6.0 * bump(700.0, 200.0),
                       3.0 * bump(1100.0, 150.0), bump(850.0, 180.0), bump(1250.0, 150.0),
                       2.0 + std::sin(t / 100.0), 0.0, k % 10 == 0 ? kNaN : 0.5 * k});
  }
  return ts;
}

std::vector<ControllerRecord> HandControllerLog() {
  std::vector<ControllerRecord> log;
  for (int k = 0; k < 180; k += 3) {
    const bool fallback = k == 90;
    log.push_back({k, 10.0 * k, 2.0 + 0.5 * std::sin(0.3 * k) + (k == 60 ? 9.0 : 0.0),
                   fallback ? "time limit, \"fallback\" used" : "optimal", fallback ? kNaN : 100.0 - 0.5 * k,
                   fallback ? 0 : 3, fallback});
  }
  return log;
}

// The flow-plant flavour: every SUMO-only KPI is nullopt.
RunResult HandFlowRun() {
  RunResult r;
  r.scenario = "hand-made";
  r.plant = "flow";
  r.controller = "soa";
  r.seed = 7;
  r.options.view = "node";
  r.options.dt_s = 10.0;
  r.options.duration_s = 1800.0;
  r.options.control_every_steps = 3;
  Kpi& k = r.kpi;
  k.bags_total = 120.5;
  k.bags_delivered = 118.0;
  k.bags_on_time = 100.0;
  k.bags_early = 8.0;
  k.bags_late = 10.0;
  k.bags_undelivered = 2.5;
  k.on_time_share = 100.0 / 120.5;
  k.loss_share = 12.5 / 120.5;
  k.closed_loop_cost = 1234.5;
  k.cart_km_loaded = 12.25;
  k.cart_km_empty = 3.5;
  k.peak_ebs = 2.4;
  k.peak_link_queue = 3.0;
  k.capacity_violations = 1;
  k.blocked_flow = 0.75;
  k.fallbacks = 1;
  k.throughput_bags_per_h = 236.0;
  k.controller_ms = Stats{1.5, 2.0, 2.25, 11.0, 11.5};
  r.per_destination = {{"Z9", 60.5, 50.0, 4.0, 5.0, 1.5, 50.0 / 60.5, 600.0, 1200.0},
                       {"A1", 60.0, 50.0, 4.0, 5.0, 1.0, 50.0 / 60.0, 900.0, 1500.0}};
  r.timeseries = HandTimeSeries();
  r.controller_log = HandControllerLog();
  return r;
}

// The SUMO flavour: every optional KPI set, a gridlock, horizon and ILP iterations.
RunResult HandSumoRun() {
  RunResult r = HandFlowRun();
  r.plant = "sumo";
  r.controller = "ilp-mpc";
  r.options.horizon = 8;
  r.options.ilp_iterations = 3;
  r.options.sumo_step_s = 0.5;
  r.options.disturbance = "IV";
  r.kpi.teleports = 0;
  r.kpi.collisions = 2;
  r.kpi.route_changes_refused = 5;
  r.kpi.system_time_s = Stats{30.0, 95.0, 101.5, 180.0, 240.0};
  r.kpi.gridlock = true;
  r.kpi.gridlock_t_s = 1500.0;
  r.kpi.gridlock_where = "track 'T,1' (3 carts)";
  r.status = RunStatus::kGridlock;
  r.provenance = {
      "0123abc-dirty",
      "1.15.0",
      "1.17.6",
      "3.11.9",
      {{"scenarios/hand.yaml", std::string(64, 'a')}, {"scenarios/bags.csv", std::string(64, '0')}}};
  return r;
}

// ---- comparing runs ---------------------------------------------------------------------------------------

// Equal, with NaN equal to NaN.
void ExpectSameNumber(double a, double b, const std::string& what) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << what << ": " << a << " vs " << b;
  } else {
    EXPECT_DOUBLE_EQ(a, b) << what;
  }
}

void ExpectSameStats(const std::optional<Stats>& a, const std::optional<Stats>& b, const std::string& what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (!a) return;
  EXPECT_EQ(a->min, b->min) << what;
  EXPECT_EQ(a->median, b->median) << what;
  EXPECT_EQ(a->mean, b->mean) << what;
  EXPECT_EQ(a->p95, b->p95) << what;
  EXPECT_EQ(a->max, b->max) << what;
}

void ExpectSameKpi(const Kpi& a, const Kpi& b) {
  EXPECT_EQ(a.bags_total, b.bags_total);
  EXPECT_EQ(a.bags_delivered, b.bags_delivered);
  EXPECT_EQ(a.bags_on_time, b.bags_on_time);
  EXPECT_EQ(a.bags_early, b.bags_early);
  EXPECT_EQ(a.bags_late, b.bags_late);
  EXPECT_EQ(a.bags_undelivered, b.bags_undelivered);
  EXPECT_EQ(a.on_time_share, b.on_time_share);  // JSON keeps a double exactly (17 significant digits)
  EXPECT_EQ(a.loss_share, b.loss_share);
  EXPECT_EQ(a.closed_loop_cost, b.closed_loop_cost);
  EXPECT_EQ(a.cart_km_loaded, b.cart_km_loaded);
  EXPECT_EQ(a.cart_km_empty, b.cart_km_empty);
  EXPECT_EQ(a.peak_ebs, b.peak_ebs);
  EXPECT_EQ(a.peak_link_queue, b.peak_link_queue);
  EXPECT_EQ(a.capacity_violations, b.capacity_violations);
  EXPECT_EQ(a.blocked_flow, b.blocked_flow);
  EXPECT_EQ(a.fleet_violations, b.fleet_violations);
  EXPECT_EQ(a.teleports, b.teleports);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.route_changes_refused, b.route_changes_refused);
  EXPECT_EQ(a.fallbacks, b.fallbacks);
  EXPECT_EQ(a.throughput_bags_per_h, b.throughput_bags_per_h);
  ExpectSameStats(a.system_time_s, b.system_time_s, "system_time_s");
  ExpectSameStats(a.controller_ms, b.controller_ms, "controller_ms");
  EXPECT_EQ(a.gridlock, b.gridlock);
  EXPECT_EQ(a.gridlock_t_s, b.gridlock_t_s);
  EXPECT_EQ(a.gridlock_where, b.gridlock_where);
}

void ExpectSameSummary(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.plant, b.plant);
  EXPECT_EQ(a.controller, b.controller);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.options.view, b.options.view);
  EXPECT_EQ(a.options.dt_s, b.options.dt_s);
  EXPECT_EQ(a.options.horizon, b.options.horizon);
  EXPECT_EQ(a.options.ilp_iterations, b.options.ilp_iterations);
  EXPECT_EQ(a.options.disturbance, b.options.disturbance);
  EXPECT_EQ(a.options.sumo_step_s, b.options.sumo_step_s);
  EXPECT_EQ(a.options.duration_s, b.options.duration_s);
  EXPECT_EQ(a.options.control_every_steps, b.options.control_every_steps);
  ExpectSameKpi(a.kpi, b.kpi);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.provenance.bagflow_commit, b.provenance.bagflow_commit);
  EXPECT_EQ(a.provenance.sumo_version, b.provenance.sumo_version);
  EXPECT_EQ(a.provenance.clp_version, b.provenance.clp_version);
  EXPECT_EQ(a.provenance.ipopt_version, b.provenance.ipopt_version);
  EXPECT_EQ(a.provenance.files, b.provenance.files);
  ASSERT_EQ(a.per_destination.size(), b.per_destination.size());
  for (std::size_t i = 0; i < a.per_destination.size(); ++i) {
    const DestinationKpi& x = a.per_destination[i];
    const DestinationKpi& y = b.per_destination[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.bags_total, y.bags_total);
    EXPECT_EQ(x.bags_on_time, y.bags_on_time);
    EXPECT_EQ(x.bags_early, y.bags_early);
    EXPECT_EQ(x.bags_late, y.bags_late);
    EXPECT_EQ(x.bags_undelivered, y.bags_undelivered);
    EXPECT_EQ(x.on_time_share, y.on_time_share);
    ExpectSameNumber(x.window_open_s, y.window_open_s, x.id + " window open");
    ExpectSameNumber(x.window_close_s, y.window_close_s, x.id + " window close");
  }
}

// CSV numbers keep 10 significant digits.
void ExpectSameCsvNumber(double written, double read, const std::string& what) {
  if (std::isnan(written)) {
    EXPECT_TRUE(std::isnan(read)) << what;
  } else {
    EXPECT_NEAR(read, written, 1e-9 * std::max(1.0, std::abs(written))) << what;
  }
}

// ---- ComputeStats ---------------------------------------------------------------------------------------

TEST(ComputeStats, EmptyIsNullopt) { EXPECT_FALSE(ComputeStats({}).has_value()); }

TEST(ComputeStats, HandExampleWithNearestRankP95) {
  // Sorted: 1 2 3 4 5 6 7 8 9 10; mean 5.5; median (5 + 6) / 2; p95 rank ⌈0.95 · 10⌉ = 10 → 10.
  const std::optional<Stats> s = ComputeStats({7, 1, 3, 5, 9, 2, 8, 4, 6, 10});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->min, 1.0);
  EXPECT_EQ(s->max, 10.0);
  EXPECT_DOUBLE_EQ(s->mean, 5.5);
  EXPECT_EQ(s->median, 5.5);
  EXPECT_EQ(s->p95, 10.0);
}

TEST(ComputeStats, P95RankIsExactAtMultiplesOfTwenty) {
  // 1 … 20: rank ⌈0.95 · 20⌉ = 19 exactly (not 20, which a floating-point ceil of 19.000000000000004 gives).
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  const std::optional<Stats> s = ComputeStats(v);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->p95, 19.0);
  EXPECT_EQ(s->median, 10.5);
  // 1 … 21: rank ⌈19.95⌉ = 20; odd count, the median is the middle value 11.
  v.push_back(21);
  EXPECT_EQ(ComputeStats(v)->p95, 20.0);
  EXPECT_EQ(ComputeStats(v)->median, 11.0);
}

TEST(ComputeStats, SmallSamples) {
  const Stats one = *ComputeStats({4.25});
  EXPECT_EQ(one.min, 4.25);
  EXPECT_EQ(one.median, 4.25);
  EXPECT_EQ(one.mean, 4.25);
  EXPECT_EQ(one.p95, 4.25);
  EXPECT_EQ(one.max, 4.25);
  const Stats three = *ComputeStats({3, 1, 2});  // rank ⌈2.85⌉ = 3
  EXPECT_EQ(three.p95, 3.0);
  EXPECT_EQ(three.median, 2.0);
}

// ---- summary.json -------------------------------------------------------------------------------------

std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  return keys;
}

Json WrittenSummary(const RunResult& run, const std::string& dir) {
  WriteRunDirectory(run, dir);
  return Json::parse(ReadFile(dir + "/summary.json"));
}

TEST(Summary, HasEveryKeyOfSpecSection9InOrder) {
  const Json j = WrittenSummary(HandFlowRun(), FreshTempDir());
  EXPECT_THAT(Keys(j), ElementsAre("scenario", "plant", "controller", "seed", "options", "kpi",
                                   "per_destination", "status", "provenance"));
  EXPECT_THAT(Keys(j["provenance"]),
              ElementsAre("bagflow_commit", "sumo_version", "clp_version", "ipopt_version", "files"));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_THAT(Keys(j["options"]), ElementsAre("view", "dt_s", "horizon", "ilp_iterations", "disturbance",
                                              "sumo_step_s", "duration_s", "control_every_steps",
                                              "controller_cost"));  // the extension after §9's keys
  EXPECT_THAT(Keys(j["kpi"]), ElementsAreArray({"bags_total",
                                                "bags_delivered",
                                                "bags_on_time",
                                                "bags_early",
                                                "bags_late",
                                                "bags_undelivered",
                                                "on_time_share",
                                                "loss_share",
                                                "closed_loop_cost",
                                                "cart_km_loaded",
                                                "cart_km_empty",
                                                "peak_ebs",
                                                "peak_link_queue",
                                                "capacity_violations",
                                                "blocked_flow",
                                                "fleet_violations",
                                                "teleports",
                                                "collisions",
                                                "route_changes_refused",
                                                "fallbacks",
                                                "throughput_bags_per_h",
                                                "system_time_s",
                                                "controller_ms",
                                                "gridlock",
                                                "gridlock_t_s",
                                                "gridlock_where"}));
  EXPECT_THAT(Keys(j["kpi"]["controller_ms"]), ElementsAre("min", "median", "mean", "p95", "max"));
  for (const char* id : {"Z9", "A1"}) {
    EXPECT_THAT(Keys(j["per_destination"][id]),
                ElementsAre("bags_total", "bags_on_time", "bags_early", "bags_late", "bags_undelivered",
                            "on_time_share", "window_s"))
        << id;
  }
  EXPECT_EQ(j["scenario"], "hand-made");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["kpi"]["bags_total"], 120.5);
  EXPECT_EQ(j["kpi"]["capacity_violations"], 1);
  EXPECT_TRUE(j["kpi"]["capacity_violations"].is_number_integer());
  EXPECT_EQ(j["kpi"]["gridlock"], false);
  EXPECT_EQ(j["per_destination"]["Z9"]["window_s"], Json::array({600.0, 1200.0}));
}

TEST(Summary, NulloptIsWrittenAsNullNeverLeftOut) {
  const Json j = WrittenSummary(HandFlowRun(), FreshTempDir());
  for (const char* key : {"horizon", "ilp_iterations", "sumo_step_s"}) {
    ASSERT_TRUE(j["options"].contains(key)) << key;
    EXPECT_TRUE(j["options"][key].is_null()) << key;
  }
  for (const char* key : {"teleports", "collisions", "route_changes_refused", "system_time_s", "gridlock_t_s",
                          "gridlock_where"}) {
    ASSERT_TRUE(j["kpi"].contains(key)) << key;
    EXPECT_TRUE(j["kpi"][key].is_null()) << key;
  }
  EXPECT_FALSE(j["kpi"]["closed_loop_cost"].is_null());

  RunResult no_controller = HandFlowRun();
  no_controller.kpi.closed_loop_cost.reset();
  no_controller.kpi.controller_ms.reset();
  const Json k = WrittenSummary(no_controller, FreshTempDir());
  EXPECT_TRUE(k["kpi"]["closed_loop_cost"].is_null());
  EXPECT_TRUE(k["kpi"]["controller_ms"].is_null());
}

TEST(Summary, OptionalKpisAreWrittenWhenSet) {
  const Json j = WrittenSummary(HandSumoRun(), FreshTempDir());
  EXPECT_EQ(j["options"]["horizon"], 8);
  EXPECT_EQ(j["options"]["ilp_iterations"], 3);
  EXPECT_EQ(j["options"]["sumo_step_s"], 0.5);
  EXPECT_EQ(j["kpi"]["teleports"], 0);
  EXPECT_EQ(j["kpi"]["collisions"], 2);
  EXPECT_EQ(j["kpi"]["system_time_s"]["p95"], 180.0);
  EXPECT_EQ(j["kpi"]["gridlock_where"], "track 'T,1' (3 carts)");
}

TEST(Summary, StatusAndProvenanceFilesInOrder) {
  const Json j = WrittenSummary(HandSumoRun(), FreshTempDir());
  EXPECT_EQ(j["status"], "gridlock");
  EXPECT_EQ(j["provenance"]["bagflow_commit"], "0123abc-dirty");
  EXPECT_EQ(j["provenance"]["sumo_version"], "1.15.0");
  EXPECT_THAT(Keys(j["provenance"]["files"]), ElementsAre("scenarios/hand.yaml", "scenarios/bags.csv"));
  EXPECT_EQ(j["provenance"]["files"]["scenarios/bags.csv"], std::string(64, '0'));
}

TEST(Summary, StatusIsReadWhenPresentAndChecked) {
  Json j = Json::parse(SummaryJson(HandSumoRun()));
  j.erase("status");
  j.erase("provenance");
  const RunResult without = ParseSummaryJson(j.dump(), "old.json");
  EXPECT_EQ(without.status, RunStatus::kCompleted);
  EXPECT_EQ(without.provenance.bagflow_commit, "unknown");
  j["status"] = "crashed";
  EXPECT_THAT([&] { ParseSummaryJson(j.dump(), "bad.json"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr(
                  "bad.json: 'status': 'crashed' must be completed, interrupted, failed or gridlock")));
  for (RunStatus status :
       {RunStatus::kCompleted, RunStatus::kInterrupted, RunStatus::kFailed, RunStatus::kGridlock})
    EXPECT_EQ(ParseRunStatus(ToString(status)), status);
}

TEST(Summary, PerDestinationKeepsScenarioOrder) {
  const std::string dir = FreshTempDir();
  WriteRunDirectory(HandFlowRun(), dir);
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_LT(summary.find("\"Z9\""), summary.find("\"A1\""));
  EXPECT_THAT(Keys(Json::parse(summary)["per_destination"]), ElementsAre("Z9", "A1"));
  EXPECT_EQ(ReadRunDirectory(dir).per_destination[0].id, "Z9");
}

TEST(Summary, WindowIsLeftOutWhenNotFinite) {
  RunResult run = HandFlowRun();
  run.per_destination[1].window_open_s = kNaN;
  const Json j = WrittenSummary(run, FreshTempDir());
  EXPECT_FALSE(j["per_destination"]["A1"].contains("window_s"));
  EXPECT_TRUE(j["per_destination"]["Z9"].contains("window_s"));
}

TEST(Summary, ANanKpiIsABugButTheRecordedRunIsKept) {
  const std::string dir = FreshTempDir();
  RunResult run = HandFlowRun();
  run.kpi.loss_share = kNaN;
  try {
    WriteRunDirectory(run, dir);
    FAIL() << "no InternalError";
  } catch (const core::InternalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("kpi.loss_share"));
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/timeseries.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/controller.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));  // summary.json marks a complete directory
}

// ---- reading back -------------------------------------------------------------------------------------

TEST(RunDirectory, CreatesNestedDirectoriesAndWritesTheThreeFiles) {
  const std::string dir = FreshTempDir() + "/a/b/run";
  WriteRunDirectory(HandFlowRun(), dir);
  for (const char* file : {"summary.json", "timeseries.csv", "controller.csv"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + file)) << file;
  }
}

TEST(RunDirectory, ReadsBackWhatWasWritten) {
  const std::string base = FreshTempDir();
  for (const RunResult& run : {HandFlowRun(), HandSumoRun()}) {
    const std::string dir = base + "/" + run.plant;
    WriteRunDirectory(run, dir);
    const RunResult back = ReadRunDirectory(dir);
    ExpectSameSummary(run, back);
    EXPECT_EQ(back.timeseries.columns, run.timeseries.columns);
    ASSERT_EQ(back.timeseries.rows.size(), run.timeseries.rows.size());
    for (std::size_t r = 0; r < run.timeseries.rows.size(); ++r) {
      for (std::size_t c = 0; c < run.timeseries.columns.size(); ++c) {
        ExpectSameCsvNumber(run.timeseries.rows[r][c], back.timeseries.rows[r][c],
                            fmt::format("row {} column {}", r, run.timeseries.columns[c]));
      }
    }
    ASSERT_EQ(back.controller_log.size(), run.controller_log.size());
    for (std::size_t i = 0; i < run.controller_log.size(); ++i) {
      const ControllerRecord& a = run.controller_log[i];
      const ControllerRecord& b = back.controller_log[i];
      EXPECT_EQ(a.step, b.step);
      ExpectSameCsvNumber(a.t_s, b.t_s, "t_s");
      ExpectSameCsvNumber(a.solve_ms, b.solve_ms, "solve_ms");
      EXPECT_EQ(a.status, b.status);
      ExpectSameCsvNumber(a.objective, b.objective, "objective");
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_EQ(a.fallback, b.fallback);
    }
    // Writing what was read gives the same bytes: the formats are stable.
    const std::string again = base + "/again-" + run.plant;
    WriteRunDirectory(back, again);
    for (const char* file : {"summary.json", "timeseries.csv", "controller.csv"}) {
      EXPECT_EQ(ReadFile(again + "/" + file), ReadFile(dir + "/" + file)) << file;
    }
  }
}

TEST(RunDirectory, WithoutSummaryIsAnInputError) {
  const std::string dir = FreshTempDir();
  try {
    ReadRunDirectory(dir);
    FAIL() << "no InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), dir);
    EXPECT_THAT(e.detail(), HasSubstr("no summary.json"));
  }
  EXPECT_THROW(ReadRunDirectory(dir + "/missing"), core::InputError);
}

TEST(RunDirectory, MalformedFilesNameTheFileAndTheEntry) {
  const std::string dir = FreshTempDir();
  WriteRunDirectory(HandFlowRun(), dir);
  Json j = Json::parse(ReadFile(dir + "/summary.json"));
  j["kpi"].erase("fallbacks");
  j["options"]["horizon"] = "eight";
  std::ofstream(dir + "/summary.json") << j.dump(2);
  try {
    ReadRunDirectory(dir);
    FAIL() << "no InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.where(), dir + "/summary.json");
    EXPECT_THAT(e.detail(), HasSubstr("'options.horizon': \"eight\" must be an integer"));
  }
  j["options"]["horizon"] = nullptr;
  std::ofstream(dir + "/summary.json") << j.dump(2);
  EXPECT_THAT([&] { ReadRunDirectory(dir); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("'kpi.fallbacks': missing")));
  EXPECT_THAT([] { ParseTimeSeriesCsv("step,t_s\n0,0\n1,x\n", "ts.csv"); },
              ::testing::ThrowsMessage<core::InputError>(
                  HasSubstr("ts.csv: line 3: column 't_s': 'x' is not a number")));
  EXPECT_THAT([] { ParseTimeSeriesCsv("step,t_s\n0\n", "ts.csv"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("record 2: 1 fields, the header has 2")));
}

// ---- CSV
// ---------------------------------------------------------------------------------------------------

TEST(Csv, NumbersAreFixedLocaleIndependentAndNanIsEmpty) {
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(12.0), "12");
  EXPECT_EQ(CsvNumber(-3.5), "-3.5");
  EXPECT_EQ(CsvNumber(1e-12), "1e-12");
  EXPECT_EQ(CsvNumber(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(CsvNumber(123456789012.0), "1.23456789e+11");
  EXPECT_EQ(CsvNumber(kNaN), "");
}

TEST(Csv, FieldsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(CsvField("optimal"), "optimal");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField(""), "");
}

TEST(Csv, ControllerStatusWithACommaAndAQuoteIsQuoted) {
  const std::vector<ControllerRecord> log = {{0, 0.0, 1.25, "optimal", 42.0, 3, false},
                                             {1, 10.0, 2.5, "infeasible, \"fallback\"", kNaN, 4, true}};
  const std::string text = ControllerCsv(log);
  EXPECT_EQ(text,
            "step,t_s,solve_ms,status,objective,iterations,fallback\n"
            "0,0,1.25,optimal,42,3,0\n"
            "1,10,2.5,\"infeasible, \"\"fallback\"\"\",,4,1\n");
  const std::vector<ControllerRecord> back = ParseControllerCsv(text, "controller.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].status, "infeasible, \"fallback\"");
  EXPECT_TRUE(std::isnan(back[1].objective));
  EXPECT_TRUE(back[1].fallback);
  EXPECT_FALSE(back[0].fallback);
}

TEST(Csv, TimeSeriesHeaderIsQuotedAndNanIsAnEmptyField) {
  TimeSeries ts;
  ts.columns = {"step", "t_s", "track[T,1]", "cost"};
  ts.rows = {{0, 0, 1.5, kNaN}, {1, 2.5, 0.1, 7}};
  EXPECT_EQ(TimeSeriesCsv(ts), "step,t_s,\"track[T,1]\",cost\n0,0,1.5,\n1,2.5,0.1,7\n");
  const TimeSeries back = ParseTimeSeriesCsv(TimeSeriesCsv(ts), "ts.csv");
  EXPECT_EQ(back.columns, ts.columns);
  EXPECT_TRUE(std::isnan(back.rows[0][3]));
  EXPECT_EQ(back.rows[1][2], 0.1);
}

TEST(Csv, ParserFollowsRfc4180) {
  using Records = std::vector<std::vector<std::string>>;
  EXPECT_EQ(ParseCsv("a,b\r\n\"x,\"\"y\"\"\",\r\n", "t"), (Records{{"a", "b"}, {"x,\"y\"", ""}}));
  EXPECT_EQ(ParseCsv("\"two\nlines\",z", "t"), (Records{{"two\nlines", "z"}}));  // no final line break
  EXPECT_EQ(ParseCsv("", "t"), Records{});
  EXPECT_EQ(ParseCsv("\"\"\n", "t"), (Records{{""}}));
  EXPECT_THAT([] { ParseCsv("a\n\"open,\nb", "f.csv"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("f.csv: line 2: unterminated quote")));
  EXPECT_THAT([] { ParseCsv("\"a\"b,c\n", "f.csv"); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("line 1: text after a closing quote")));
}

// ---- the JSON schema
// ----------------------------------------------------------------------------------------

TEST(Schema, WrittenSummariesValidate) {
  const std::string dir = FreshTempDir();
  for (const RunResult& run : {HandFlowRun(), HandSumoRun()}) {
    const Validation v = ValidateAgainstSchema(SummaryJson(run), dir, run.plant);
    EXPECT_EQ(v.exit_code, 0) << run.plant << ": " << v.output;
  }
}

TEST(Schema, ARemovedKeyFailsValidation) {
  const std::string dir = FreshTempDir();
  const Json good = Json::parse(SummaryJson(HandFlowRun()));
  const std::vector<std::vector<std::string>> removals = {{"kpi"},
                                                          {"seed"},
                                                          {"kpi", "teleports"},
                                                          {"kpi", "controller_ms"},
                                                          {"kpi", "on_time_share"},
                                                          {"options", "horizon"},
                                                          {"per_destination", "Z9", "bags_late"},
                                                          {"kpi", "controller_ms", "p95"},
                                                          {"status"},
                                                          {"provenance", "files"}};
  for (const auto& path : removals) {
    Json bad = good;
    Json* parent = &bad;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) parent = &(*parent)[path[i]];
    ASSERT_EQ(parent->erase(path.back()), 1u);
    const std::string name = fmt::format("without-{}", fmt::join(path, "."));
    const Validation v = ValidateAgainstSchema(bad.dump(2), dir, name);
    EXPECT_EQ(v.exit_code, 1) << name << ": " << v.output;
    EXPECT_THAT(v.output, HasSubstr("'" + path.back() + "' is a required property")) << name;
  }
}

TEST(Schema, IsStrictExceptInOptions) {
  const std::string dir = FreshTempDir();
  const Json good = Json::parse(SummaryJson(HandFlowRun()));
  Json extra_option = good;
  extra_option["options"]["time_limit_s"] = 1.0;  // docs/outputs.md: options is open
  EXPECT_EQ(ValidateAgainstSchema(extra_option.dump(), dir, "extra-option").exit_code, 0);

  auto expect_invalid = [&](const std::string& name, const std::function<void(Json&)>& change) {
    Json bad = good;
    change(bad);
    const Validation v = ValidateAgainstSchema(bad.dump(), dir, name);
    EXPECT_EQ(v.exit_code, 1) << name << ": " << v.output;
  };
  expect_invalid("extra-kpi", [](Json& j) { j["kpi"]["speed"] = 1.0; });
  expect_invalid("extra-top", [](Json& j) { j["notes"] = "x"; });
  expect_invalid("extra-destination", [](Json& j) { j["per_destination"]["A1"]["late"] = 1.0; });
  expect_invalid("bad-plant", [](Json& j) { j["plant"] = "real"; });
  expect_invalid("share-above-1", [](Json& j) { j["kpi"]["on_time_share"] = 1.5; });
  expect_invalid("fractional-count", [](Json& j) { j["kpi"]["fallbacks"] = 1.5; });
  expect_invalid("stats-half", [](Json& j) { j["kpi"]["controller_ms"] = {{"mean", 1.0}, {"p95", 2.0}}; });
  expect_invalid("window-3", [](Json& j) { j["per_destination"]["A1"]["window_s"] = {1.0, 2.0, 3.0}; });
  expect_invalid("gridlock-without-time", [](Json& j) { j["kpi"]["gridlock"] = true; });
  expect_invalid("where-without-gridlock", [](Json& j) { j["kpi"]["gridlock_where"] = "T1"; });
  expect_invalid("bad-status", [](Json& j) { j["status"] = "done"; });
  expect_invalid("extra-provenance", [](Json& j) { j["provenance"]["host"] = "x"; });
  expect_invalid("short-sha256", [](Json& j) { j["provenance"]["files"]["a.yaml"] = "abc"; });
  // docs/outputs.md, "KPIs after the warm-up": its four keys come together or not at all.
  expect_invalid("warmup-alone", [](Json& j) { j["kpi"]["warmup_s"] = 60.0; });
}

// The fenced ```json block under "## JSON Schema of summary.json" in docs/outputs.md.
std::string SchemaInDocs() {
  const std::string doc = ReadFile(std::string(BAGFLOW_SOURCE_DIR) + "/docs/outputs.md");
  const std::size_t section = doc.find("## JSON Schema of summary.json");
  if (section == std::string::npos) return "";
  const std::size_t begin = doc.find("```json\n", section);
  if (begin == std::string::npos) return "";
  const std::size_t end = doc.find("\n```", begin + 8);
  return doc.substr(begin + 8, end - begin - 8);
}

TEST(Schema, DocsEmbedTheSameSchema) {
  const std::string embedded = SchemaInDocs();
  ASSERT_FALSE(embedded.empty())
      << "docs/outputs.md has no ```json block under '## JSON Schema of summary.json'";
  EXPECT_EQ(Json::parse(embedded), Json::parse(ReadFile(SchemaPath())));
}

// ---- plots
// ---------------------------------------------------------------------------------------------------

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

bool IsPng(const std::string& path) { return ReadFile(path).starts_with("\x89PNG\r\n\x1a\n"); }

TEST(Plots, DrawsOnePngPerFigure) {
  if (!OnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed (Debian: gnuplot-nox)";
  const std::string dir = FreshTempDir();
  WriteRunDirectory(HandFlowRun(), dir);
  const std::vector<std::string> pngs = MakePlots(dir);
  std::vector<std::string> names;
  for (const std::string& p : pngs) names.push_back(std::filesystem::path(p).filename().string());
  EXPECT_THAT(names, ElementsAre("inflow_Z9.png", "inflow_A1.png", "ebs.png", "stacks.png", "bag_queues.png",
                                 "controller_time.png"));
  for (const std::string& p : pngs) EXPECT_TRUE(IsPng(p)) << p;
  const std::string script = ReadFile(dir + "/plots.gp");
  EXPECT_THAT(script, HasSubstr("set terminal pngcairo"));
  EXPECT_THAT(script, HasSubstr("rect from 600, graph 0 to 1200, graph 1"));  // Z9's window shaded
  EXPECT_TRUE(std::filesystem::exists(dir + "/plots.log"));
  // Re-drawing (what `bagflow report` does) gives the same list.
  EXPECT_EQ(MakePlots(dir), pngs);
}

TEST(Plots, LeavesOutFiguresWithoutData) {
  if (!OnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed (Debian: gnuplot-nox)";
  const std::string dir = FreshTempDir() + "/run with 'odd' name";
  RunResult run = HandFlowRun();
  run.timeseries.columns = {"step", "t_s", "inflow[Z9]", "inflow[A1]"};
  for (auto& row : run.timeseries.rows) row = {row[0], row[1], row[8], kNaN};  // A1 never recorded
  run.controller_log.clear();
  WriteRunDirectory(run, dir);
  const std::vector<std::string> pngs = MakePlots(dir);
  ASSERT_EQ(pngs.size(), 1u);
  EXPECT_EQ(pngs[0], dir + "/inflow_Z9.png");
  EXPECT_TRUE(IsPng(pngs[0]));
}

TEST(Plots, GnuplotFailureIsARuntimeErrorNamingTheLog) {
  const std::string dir = FreshTempDir();
  WriteRunDirectory(HandFlowRun(), dir);
  for (const std::string program : {"false", "/nonexistent/gnuplot"}) {
    try {
      MakePlots(dir, {.gnuplot = program});
      FAIL() << program << ": no RuntimeError";
    } catch (const core::RuntimeError& e) {
      EXPECT_THAT(e.what(), HasSubstr(dir + "/plots.log")) << program;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));  // the run itself is untouched
}

TEST(Plots, NotARunDirectoryIsAnInputError) {
  const std::string dir = FreshTempDir();
  EXPECT_THAT([&] { MakePlots(dir); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("no summary.json")));
  EXPECT_THAT([&] { MakePlots(dir, {.width_px = 5}); },
              ::testing::ThrowsMessage<core::InputError>(HasSubstr("width_px: 5 must be in [100, 10000]")));
}

// Fig. 4.65's figure from link-view runs (SOA here: fast): one panel per run, every unloading station's
// inflow, the windows shaded; the script is kept next to the PNG.
TEST(Compare, UnloadingFlowFigureHasOnePanelPerRun) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch4-robust"));
  const std::string dir = test::FreshTempDir();
  std::vector<FlowPanel> panels;
  for (const std::string disturbance : {"nominal", "V"}) {
    RunRequest run;
    run.plant = "flow";
    run.controller = "soa";
    run.disturbance = disturbance;
    run.plots = false;
    run.out_dir = dir + "/soa-" + disturbance;
    RunScenario(s, run, nullptr);
    panels.push_back({run.out_dir, "SOA: " + disturbance});
  }
  MakeUnloadingFlowFigure(dir + "/flows.png", panels);
  EXPECT_FALSE(test::ReadFile(dir + "/flows.png").empty());
  const std::string script = test::ReadFile(dir + "/flows.gp");
  EXPECT_NE(script.find("set multiplot layout 2,1"), std::string::npos) << script;
  EXPECT_NE(script.find("SOA: V"), std::string::npos);
  EXPECT_NE(script.find("rect from 300, graph 0 to 900"), std::string::npos) << script;  // US1's window
  EXPECT_NE(script.find("rect from 450, graph 0.5 to 1050"), std::string::npos) << script;
  EXPECT_THROW(MakeUnloadingFlowFigure(dir + "/none.png", {}), core::InputError);
}

}  // namespace
}  // namespace bagflow::co_sim
