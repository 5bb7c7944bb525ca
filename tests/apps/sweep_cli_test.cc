// `bagflow sweep` at the command line on the flow plant: a small sweep's files, resume after a stop half way
// (nothing that completed is run again), a failing run recorded while the sweep completes (and kept with
// --no-retry), and bad sweep files exiting 2.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/process.h"
#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using SweepCliRun = test::CliRun;

SweepCliRun Sweep(const std::string& dir, std::vector<std::string> args) {
  args.insert(args.begin(), "sweep");
  return test::Bagflow(args, dir + "/sweep.log", dir);
}

std::string WriteSweep(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << "scenarios: [" << test::ScenarioPath("ch2-integrated") << "]\nplants: [flow]\n"
                      << body;
  return path;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The column `name` of a CSV's rows (no quoted commas in the fields read here).
std::vector<std::string> Column(const std::string& csv, const std::string& name) {
  const std::vector<std::string> lines = Lines(csv);
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream in(line);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    return f;
  };
  const std::vector<std::string> header = split(lines.at(0));
  const std::size_t c = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> column;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i]);
    column.push_back(c < f.size() ? f[c] : "");
  }
  return column;
}

TEST(SweepCli, ASmallSweepWritesOneRowPerRunAndOnePerGroup) {
  const std::string dir = test::FreshTempDir();
  WriteSweep(dir, "small.yaml", "controllers: [static, soa]\ndemand_factors: [0.8, 1]\n");
  const SweepCliRun r = Sweep(dir, {"small.yaml", "--out", "out", "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("[4/4]"));  // progress on stderr
  EXPECT_THAT(r.output, HasSubstr("0 failed"));
  const std::string csv = test::ReadFile(dir + "/out/sweep.csv");
  EXPECT_EQ(Lines(csv).size(), 1u + 4u) << csv;
  EXPECT_THAT(Lines(csv).at(0), HasSubstr("scenario,plant,controller,horizon,iterations,disturbance,seed,"));
  EXPECT_THAT(Lines(csv).at(0),
              HasSubstr("on_time_share_U1,on_time_share_U2,normalised_demand,"
                        "closed_loop_cost_normalised,warmup_s,on_time_share_after_warmup,controller_cost,"
                        "run,state,status,exit_code,"
                        "scenario_file,demand_factor"));
  EXPECT_THAT(Column(csv, "run"), testing::ElementsAre("static-df0.8", "static-df1", "soa-df0.8", "soa-df1"));
  EXPECT_THAT(Column(csv, "state"), testing::Each("ran"));
  EXPECT_THAT(Column(csv, "run_dir"), testing::Contains("runs/soa-df1"));  // relative to DIR
  // normalised demand: bags over the nominal bags, so the demand factor.
  EXPECT_THAT(Column(csv, "normalised_demand"), testing::ElementsAre("0.8", "1", "0.8", "1"));
  const std::string aggregate = test::ReadFile(dir + "/out/aggregate.csv");
  EXPECT_EQ(Lines(aggregate).size(), 1u + 4u);  // one seed: every group is one run
  EXPECT_THAT(Column(aggregate, "n"), testing::Each("1"));
  EXPECT_THAT(Column(aggregate, "on_time_share_std"), testing::Each(""));
  EXPECT_EQ(Column(aggregate, "on_time_share_mean"), Column(csv, "on_time_share"));
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/sweep.png")) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/runs/soa-df0.8/summary.json"));
  EXPECT_THAT(test::ReadFile(dir + "/out/runs/soa-df0.8/summary.json"), HasSubstr("\"demand_factor\""));
}

TEST(SweepCli, ARestartAfterAStopRedoesNothingThatCompleted) {
  const std::string dir = test::FreshTempDir();
  WriteSweep(dir, "resume.yaml", "controllers: [lp, ilp]\ndemand_factors: [0.8, 1, 1.2]\n");
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI, "sweep", "resume.yaml", "--out", "out", "--jobs", "1", "--no-plots"};
  options.output_path = dir + "/first.log";
  options.working_dir = dir;
  core::ChildProcess sweep = core::SpawnProcess(options);
  // Stop it once the first run completed (a run takes about a second; six of them run one at a time).
  const fs::path first = fs::path(dir) / "out/runs/lp-df0.8/summary.json";
  for (int i = 0; i < 6000 && !fs::exists(first) && !sweep.Poll(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  sweep.Signal(SIGTERM);
  const core::ProcessResult stopped = sweep.Wait();
  const std::string first_log = test::ReadFile(options.output_path);
  ASSERT_EQ(stopped.exit_code, 130) << first_log;  // stopped before the sixth run
  EXPECT_THAT(first_log, HasSubstr("stop requested"));
  const std::string runs_csv = test::ReadFile(dir + "/out/runs.csv");
  const std::vector<std::string> names = Column(runs_csv, "name"), states = Column(runs_csv, "state");
  const std::vector<std::string> statuses = Column(runs_csv, "status");
  std::vector<std::string> completed;
  std::vector<std::string> summaries;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (statuses[i] != "completed") continue;  // ran, or ended just as the stop came
    completed.push_back(names[i]);
    summaries.push_back(test::ReadFile(dir + "/out/runs/" + names[i] + "/summary.json"));
  }
  ASSERT_FALSE(completed.empty()) << runs_csv;
  ASSERT_LT(completed.size(), 6u) << runs_csv;
  EXPECT_THAT(states, testing::Contains("not started"));

  const SweepCliRun again = Sweep(dir, {"resume.yaml", "--out", "out", "--jobs", "1", "--no-plots"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const std::string csv = test::ReadFile(dir + "/out/runs.csv");
  const std::vector<std::string> names2 = Column(csv, "name"), states2 = Column(csv, "state");
  for (std::size_t k = 0; k < completed.size(); ++k) {
    const std::size_t i = std::find(names2.begin(), names2.end(), completed[k]) - names2.begin();
    ASSERT_LT(i, names2.size());
    EXPECT_EQ(states2[i], "resumed") << completed[k];
    // Not run again: its summary (with its wall-clock times) is byte for byte the one of the first pass.
    EXPECT_EQ(test::ReadFile(dir + "/out/runs/" + completed[k] + "/summary.json"), summaries[k]);
  }
  EXPECT_EQ(std::count(states2.begin(), states2.end(), "ran") + completed.size(), 6u) << csv;
}

TEST(SweepCli, AFailingRunIsRecordedAndTheSweepCompletes) {
  const std::string dir = test::FreshTempDir();
  WriteSweep(dir, "fail.yaml", "controllers: [static, soa]\n");
  // soa cannot write its summary.json: a directory with a file in it stands where it goes.
  fs::create_directories(dir + "/out/runs/soa/summary.json");
  std::ofstream(dir + "/out/runs/soa/summary.json/x") << "x";
  const SweepCliRun r = Sweep(dir, {"fail.yaml", "--out", "out", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 runs failed"));
  const std::string runs = test::ReadFile(dir + "/out/runs.csv");
  EXPECT_THAT(Column(runs, "state"), testing::ElementsAre("ran", "failed"));
  EXPECT_THAT(Column(runs, "exit_code"), testing::ElementsAre("0", "1"));
  EXPECT_THAT(Column(runs, "log_tail")[1], HasSubstr("summary.json"));  // the child's own message
  const std::string csv = test::ReadFile(dir + "/out/sweep.csv");
  EXPECT_THAT(Column(csv, "state"), testing::ElementsAre("ran", "failed"));
  EXPECT_EQ(Column(csv, "on_time_share")[1], "");  // no KPIs for the failed run
  EXPECT_THAT(Column(test::ReadFile(dir + "/out/aggregate.csv"), "failed"), testing::ElementsAre("0", "1"));
  const std::string log = test::ReadFile(dir + "/out/runs/soa/run.log");

  // --no-retry keeps it as it failed, without running it.
  const SweepCliRun kept = Sweep(dir, {"fail.yaml", "--out", "out", "--no-plots", "--no-retry"});
  ASSERT_EQ(kept.exit_code, 0) << kept.output;
  EXPECT_THAT(Column(test::ReadFile(dir + "/out/runs.csv"), "state"),
              testing::ElementsAre("resumed", "failed"));
  EXPECT_EQ(test::ReadFile(dir + "/out/runs/soa/run.log"), log);

  // Without it, a failed run is run again: with the obstacle gone it completes.
  fs::remove_all(dir + "/out/runs/soa/summary.json");
  const SweepCliRun retried = Sweep(dir, {"fail.yaml", "--out", "out", "--no-plots"});
  ASSERT_EQ(retried.exit_code, 0) << retried.output;
  EXPECT_THAT(Column(test::ReadFile(dir + "/out/runs.csv"), "state"), testing::ElementsAre("resumed", "ran"));
  EXPECT_FALSE(fs::exists(dir + "/out/runs/soa/failure.txt"));
}

TEST(SweepCli, BadSweepFilesAndScenariosExit2NamingTheEntry) {
  const std::string dir = test::FreshTempDir();
  WriteSweep(dir, "typo.yaml", "controllers: [static]\nseed: [1]\n");
  const SweepCliRun typo = Sweep(dir, {"typo.yaml", "--out", "out"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.output, HasSubstr("typo.yaml: line 4: seed: unknown key"));
  WriteSweep(dir, "view.yaml", "controllers: [static, tb-mpc]\n");
  const SweepCliRun view = Sweep(dir, {"view.yaml", "--out", "out"});
  EXPECT_EQ(view.exit_code, 2);
  EXPECT_THAT(view.output, HasSubstr("controllers: 'tb-mpc' is not available for the node view"));
  WriteSweep(dir, "set.yaml", "controllers: [static]\nset:\n  demand.poison: [true]\n");
  const SweepCliRun set = Sweep(dir, {"set.yaml", "--out", "out"});
  EXPECT_EQ(set.exit_code, 2);
  EXPECT_THAT(set.output, HasSubstr("poison"));
  EXPECT_THAT(set.output, HasSubstr("unknown key"));
  WriteSweep(dir, "dist.yaml", "controllers: [static]\ndisturbances: [XI]\n");
  const SweepCliRun dist = Sweep(dir, {"dist.yaml", "--out", "out"});
  EXPECT_EQ(dist.exit_code, 2);
  EXPECT_THAT(dist.output, HasSubstr("disturbances: 'XI'"));
  const SweepCliRun only = Sweep(dir, {"dist.yaml", "--out", "out", "--only", "seeds=2"});
  EXPECT_EQ(only.exit_code, 2);
  EXPECT_THAT(only.output, HasSubstr("--only"));
  EXPECT_FALSE(fs::exists(dir + "/out"));  // nothing ran
}

TEST(RunCli, SetChangesAScenarioFieldBeforeValidation) {
  const std::string dir = test::FreshTempDir();
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI,
                  "run",
                  test::ScenarioPath("ch2-integrated"),
                  "--plant",
                  "flow",
                  "--controller",
                  "static",
                  "--out",
                  "r",
                  "--no-plots",
                  "--set",
                  "time.sim_steps=100",
                  "--set",
                  "stations.L1.capacity_carts=30"};
  options.output_path = dir + "/run.log";
  options.working_dir = dir;
  ASSERT_EQ(core::RunProcess(options).exit_code, 0) << test::ReadFile(options.output_path);
  const std::string summary = test::ReadFile(dir + "/r/summary.json");
  EXPECT_THAT(summary, HasSubstr("\"duration_s\": 50"));
  EXPECT_THAT(summary, HasSubstr("\"time.sim_steps=100\""));  // options.scenario_settings
  options.argv = {BAGFLOW_CLI, "run",   test::ScenarioPath("ch2-integrated"),
                  "--plant",   "flow",  "--out",
                  "r2",        "--set", "time.sim_steps=-5"};
  EXPECT_EQ(core::RunProcess(options).exit_code, 2);
  EXPECT_THAT(test::ReadFile(options.output_path), HasSubstr("duration_s -2.5 s must be in"));
  options.argv = {BAGFLOW_CLI, "run", test::ScenarioPath("ch2-integrated"), "--out", "r3", "--set", "time"};
  EXPECT_EQ(core::RunProcess(options).exit_code, 2);
  EXPECT_THAT(test::ReadFile(options.output_path), HasSubstr("must be PATH=VALUE"));
  EXPECT_FALSE(fs::exists(dir + "/r2/summary.json"));
}

}  // namespace
}  // namespace bagflow
