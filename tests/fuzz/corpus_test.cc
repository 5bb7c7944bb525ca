// The fuzz target's checks over the committed corpus (fuzz/corpus/, docs/testing.md "Fuzzing"), in the
// normal suite: every file is accepted or refused as the target requires, and every accepted file runs a
// few steps on the flow plant with its view's simple and optimising controllers without an internal error.
// Runs are bounded by step counts and LP iteration counts, never by a time.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "co_sim/run.h"
#include "core/error.h"
#include "fuzz/scenario_check.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> CorpusFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(BAGFLOW_SOURCE_DIR) / "fuzz" / "corpus")) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The steps of each short run and the MPC's size: a few LP solves, each small.
constexpr int kSteps = 4;

std::vector<std::string> ControllersOf(network::View view) {
  switch (view) {
    case network::View::kNode:
      return {"static", "lp"};
    case network::View::kLink:
      return {"static", "mpc"};
    case network::View::kVertical:
      return {"vlp"};
  }
  return {};
}

TEST(FuzzCorpus, HoldsTheReferenceScenarios) {
  const std::vector<fs::path> files = CorpusFiles();
  ASSERT_GE(files.size(), 6u);
  for (const char* name : {"ch2-integrated.yaml", "ch3-single-od.yaml", "ch4-robust.yaml"}) {
    EXPECT_TRUE(std::any_of(files.begin(), files.end(), [&](const fs::path& f) {
      return f.filename() == name;
    })) << name;
  }
}

TEST(FuzzCorpus, EveryInputPassesTheTargetsChecks) {
  for (const fs::path& file : CorpusFiles()) {
    const std::string text = test::ReadFile(file.string());
    fuzz::CheckOutcome outcome;
    EXPECT_NO_THROW(
        outcome = fuzz::CheckScenarioText(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()))
        << file;
    if (!outcome.accepted) {
      EXPECT_EQ(outcome.message.rfind(fuzz::kFuzzSource, 0), 0u) << file;
    }
  }
}

TEST(FuzzCorpus, AcceptedInputsRunAFewStepsOnTheFlowPlant) {
  int runs = 0;
  for (const fs::path& file : CorpusFiles()) {
    network::Scenario s;
    try {
      s = network::LoadScenario(file.string());
    } catch (const core::InputError&) {
      continue;  // a refused input: the check above covers it
    }
    s.time.duration_s = kSteps * s.time.dt_s;
    for (const std::string& controller : ControllersOf(s.view)) {
      co_sim::RunRequest request;
      request.plant = "flow";
      request.controller = controller;
      request.out_dir = test::FreshTempDir() + "/" + file.stem().string() + "-" + controller;
      request.plots = false;
      request.horizon_steps = 3;
      request.ilp_iterations = 1;
      co_sim::RunResult r;
      ASSERT_NO_THROW(r = co_sim::RunScenario(s, request, nullptr)) << file << " " << controller;
      EXPECT_NE(r.status, co_sim::RunStatus::kFailed) << file << " " << controller;
      EXPECT_GE(r.kpi.bags_total, 0.0);
      ++runs;
    }
  }
  EXPECT_GE(runs, 6);
}

}  // namespace
}  // namespace bagflow
