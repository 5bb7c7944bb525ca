// The run pool (studies/run_pool.h): children from argument vectors, their exit codes and log tails, resume,
// a clean stop, and records in the order of the runs.
#include "studies/run_pool.h"

#include <csignal>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "co_sim/outputs.h"
#include "core/error.h"
#include "tests/common/test_util.h"

namespace bagflow::studies {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A summary.json a finished run leaves, with `status`, as a file the children copy into their run directory.
std::string SummaryFixture(const std::string& dir, co_sim::RunStatus status, double on_time_share) {
  co_sim::RunResult r;
  r.scenario = "fixture";
  r.plant = "flow";
  r.controller = "static";
  r.status = status;
  r.kpi.on_time_share = on_time_share;
  const std::string path = dir + "/fixture-" + std::string(co_sim::ToString(status)) + ".json";
  std::ofstream(path) << co_sim::SummaryJson(r);
  return path;
}

RunPoolOptions Quiet() {
  RunPoolOptions o;
  o.progress = false;
  o.poll_interval_s = 0.01;
  return o;
}

TEST(RunPool, RecordsSuccessFailureAndMissingSummaryInTheOrderGiven) {
  const std::string dir = test::FreshTempDir();
  const std::string summary = SummaryFixture(dir, co_sim::RunStatus::kCompleted, 0.75);
  const std::vector<PoolRun> runs = {
      {"ok", {"cp", summary, dir + "/ok/summary.json"}, dir + "/ok"},
      {"fails", {"sh", "-c", "echo first line; echo it broke >&2; exit 3"}, dir + "/fails"},
      {"no-summary", {"true"}, dir + "/no-summary"},
      {"missing-program", {dir + "/no-such-program"}, dir + "/missing-program"},
  };
  const std::vector<PoolRunRecord> records = RunPool(runs, Quiet());
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0].name, "ok");
  EXPECT_EQ(records[0].state, PoolRunState::kRan);
  ASSERT_TRUE(records[0].usable());
  EXPECT_DOUBLE_EQ(records[0].summary->kpi.on_time_share, 0.75);
  EXPECT_EQ(records[1].state, PoolRunState::kFailed);
  EXPECT_EQ(records[1].exit_code, 3);
  EXPECT_THAT(records[1].log_tail, HasSubstr("it broke"));  // stderr reaches the log
  EXPECT_FALSE(records[1].usable());
  EXPECT_EQ(records[2].state, PoolRunState::kFailed);  // exit 0 but no summary.json
  EXPECT_EQ(records[2].exit_code, 0);
  EXPECT_EQ(records[3].state, PoolRunState::kFailed);
  EXPECT_THAT(records[3].log_tail, HasSubstr("no-such-program"));

  const std::string csv = PoolRecordsCsv(records);
  EXPECT_THAT(csv, HasSubstr("name,state,exit_code,status,wall_s,run_dir,log_tail\n"));
  EXPECT_THAT(csv, HasSubstr("ok,ran,0,completed,"));
  EXPECT_THAT(csv, HasSubstr("fails,failed,3,,"));
  EXPECT_THAT(csv, HasSubstr(",it broke\n"));  // the log's last line only
}

TEST(RunPool, ArgumentsReachTheChildVerbatim) {
  const std::string dir = test::FreshTempDir();
  const std::string odd = "a b;$(echo no)'\"";
  const std::vector<PoolRun> runs = {{"echo", {"printf", "%s", odd}, dir + "/echo"}};
  RunPool(runs, Quiet());
  EXPECT_EQ(test::ReadFile(dir + "/echo/" + kRunLogFile), odd);  // no shell in between
}

TEST(RunPool, ResumeSkipsFinishedRunsAndRerunsTheOthers) {
  const std::string dir = test::FreshTempDir();
  const std::string completed = SummaryFixture(dir, co_sim::RunStatus::kCompleted, 0.5);
  const std::string interrupted = SummaryFixture(dir, co_sim::RunStatus::kInterrupted, 0.1);
  fs::create_directories(dir + "/done");
  fs::create_directories(dir + "/partial");
  fs::copy_file(completed, dir + "/done/summary.json");
  fs::copy_file(interrupted, dir + "/partial/summary.json");
  const std::vector<PoolRun> runs = {
      {"done", {"false"}, dir + "/done"},        // would fail if it ran
      {"partial", {"false"}, dir + "/partial"},  // interrupted before: run again, fails now
  };
  std::vector<PoolRunRecord> records = RunPool(runs, Quiet());
  EXPECT_EQ(records[0].state, PoolRunState::kResumed);
  EXPECT_DOUBLE_EQ(records[0].summary->kpi.on_time_share, 0.5);
  EXPECT_EQ(records[1].state, PoolRunState::kFailed);
  EXPECT_FALSE(fs::exists(dir + "/partial/summary.json"));  // the stale summary went before the run

  RunPoolOptions again = Quiet();
  again.resume = false;
  records = RunPool(runs, again);
  EXPECT_EQ(records[0].state, PoolRunState::kFailed);
}

TEST(RunPool, AStopRequestEndsTheRunningChildrenAndStartsNoMore) {
  const std::string dir = test::FreshTempDir();
  std::vector<PoolRun> runs;
  for (int i = 0; i < 4; ++i) {
    const std::string name = "sleep" + std::to_string(i);
    runs.push_back({name, {"sleep", "60"}, dir + "/" + name});
  }
  RunPoolOptions o = Quiet();
  o.jobs = 2;
  int asked = 0;
  o.stop_requested = [&asked] { return ++asked > 3; };  // after the first two started
  const std::vector<PoolRunRecord> records = RunPool(runs, o);
  EXPECT_EQ(records[0].state, PoolRunState::kInterrupted);
  EXPECT_EQ(records[1].state, PoolRunState::kInterrupted);
  EXPECT_EQ(records[0].exit_code, 128 + SIGTERM);
  EXPECT_EQ(records[2].state, PoolRunState::kNotStarted);
  EXPECT_EQ(records[3].state, PoolRunState::kNotStarted);
  EXPECT_FALSE(fs::exists(dir + "/sleep2"));
}

TEST(RunPool, BadRunsAndOptionsAreInputErrors) {
  const std::string dir = test::FreshTempDir();
  EXPECT_THAT(
      [&] {
        RunPool({{"a", {"true"}, dir + "/a"}, {"a", {"true"}, dir + "/b"}}, Quiet());
      },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("run name 'a' is given twice")));
  EXPECT_THAT(
      [&] {
        RunPool({{"a", {"true"}, dir + "/a"}, {"b", {"true"}, dir + "/a"}}, Quiet());
      },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("is given twice")));
  EXPECT_THAT(
      [&] {
        RunPool({{"a", {}, dir + "/a"}}, Quiet());
      },
      ::testing::ThrowsMessage<core::InputError>(HasSubstr("empty argument vector")));
  RunPoolOptions o = Quiet();
  o.jobs = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("--jobs 0"));
  EXPECT_EQ(RunPoolOptions{}.Validate(), "");
}

}  // namespace
}  // namespace bagflow::studies
