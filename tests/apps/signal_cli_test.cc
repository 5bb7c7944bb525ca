// SIGTERM and SIGINT at the command line: a `bagflow run` signalled while it runs stops cleanly — exit code
// 130, its outputs written and summary.json's status "interrupted" (docs/outputs.md) — whenever the signal
// arrives (the test signals as soon as the run has started writing, without asserting any time).
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

namespace fs = std::filesystem;

// Starts a long SUMO run of ch4-robust (1 200 s of simulated time), waits until it has exported its
// network, sends `signal` and returns how the child ended and the run directory.
std::pair<core::ProcessResult, std::string> SignalledRun(int signal) {
  const std::string dir = test::FreshTempDir();
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI, "run",   test::ScenarioPath("ch4-robust"),
                  "--plant",   "sumo",  "--controller",
                  "static",    "--out", dir + "/r",
                  "--no-plots"};
  options.output_path = dir + "/cli.log";
  core::ChildProcess child = core::SpawnProcess(options);
  // The export is written before the closed loop starts; poll for it (a bounded number of times).
  for (int i = 0; i < 6000 && !fs::exists(dir + "/r/sumo/ch4-robust.net.xml") && !child.Poll(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  child.Signal(signal);
  return {child.Wait(), dir + "/r"};
}

void ExpectInterrupted(const core::ProcessResult& r, const std::string& run_dir) {
  EXPECT_EQ(r.exit_code, 130) << test::ReadFile(fs::path(run_dir).parent_path().string() + "/cli.log");
  ASSERT_TRUE(fs::is_regular_file(run_dir + "/summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(test::ReadFile(run_dir + "/summary.json"));
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_TRUE(fs::is_regular_file(run_dir + "/timeseries.csv"));
  EXPECT_TRUE(fs::is_regular_file(run_dir + "/bags.csv"));
}

TEST(SignalCli, SigtermEndsARunCleanlyWithItsOutputs) {
  const auto [result, run_dir] = SignalledRun(SIGTERM);
  ExpectInterrupted(result, run_dir);
}

TEST(SignalCli, SigintEndsARunCleanlyWithItsOutputs) {
  const auto [result, run_dir] = SignalledRun(SIGINT);
  ExpectInterrupted(result, run_dir);
}

}  // namespace
}  // namespace bagflow
