// Faults injected into whole runs (co_sim::RunScenario with RunRequest::wrap_plant / wrap_controller): a
// solver that fails every k-th solve, a plant whose simulator refuses a command mid-run, and a signal
// mid-run. Each run ends as docs/engine.md says, with its outputs so far and summary.json's status.
#include <csignal>
#include <filesystem>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "co_sim/outputs.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

namespace bagflow::co_sim {
namespace {

using ::testing::HasSubstr;

// Every call goes to the wrapped controller, except that every k-th plan is a solver's backend error.
class EveryKthFails : public model::Controller {
 public:
  EveryKthFails(std::unique_ptr<model::Controller> inner, int k) : inner_(std::move(inner)), k_(k) {}
  std::string name() const override { return inner_->name(); }
  network::View view() const override { return inner_->view(); }
  model::ControlPlan Plan(const model::Observation& obs, const model::Forecast& f) override {
    if (++calls_ % k_ != 0) return inner_->Plan(obs, f);
    model::ControlPlan failed;
    failed.first_step = obs.step;
    failed.info.status = model::PlanStatus::kBackendError;
    failed.info.reason = "injected: the LP solver failed";
    return failed;
  }
  void OnFallback(const model::Observation& obs, model::FallbackKind kind,
                  model::ControlPlan* plan) override {
    inner_->OnFallback(obs, kind, plan);
  }

 private:
  std::unique_ptr<model::Controller> inner_;
  int k_;
  int calls_ = 0;
};

// Every call goes to the wrapped plant; at step `at`, `fault` runs first (it throws, or raises a signal).
class FaultAtStep : public model::Plant {
 public:
  FaultAtStep(std::unique_ptr<model::Plant> inner, int at, std::function<void()> fault)
      : inner_(std::move(inner)), at_(at), fault_(std::move(fault)) {}
  network::View view() const override { return inner_->view(); }
  std::string kind() const override { return inner_->kind(); }
  model::Observation Observe() const override { return inner_->Observe(); }
  model::PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand) override {
    if (step_++ == at_) fault_();
    return inner_->Step(inputs, demand);
  }
  void SetTrackCapacityFactor(int track, double factor) override {
    inner_->SetTrackCapacityFactor(track, factor);
  }
  void SetTrackClosed(int track, bool closed) override { inner_->SetTrackClosed(track, closed); }
  void SetStationOutage(int station, bool out) override { inner_->SetStationOutage(station, out); }
  std::vector<std::string> RecordColumns() const override { return inner_->RecordColumns(); }
  model::PlantSnapshot Snapshot() const override { return inner_->Snapshot(); }
  double bags_arrived() const override { return inner_->bags_arrived(); }
  double bags_delivered() const override { return inner_->bags_delivered(); }
  model::PlantReport Report() const override { return inner_->Report(); }
  void WriteOutputs(const std::string& dir) const override { inner_->WriteOutputs(dir); }

 private:
  std::unique_ptr<model::Plant> inner_;
  int at_;
  std::function<void()> fault_;
  int step_ = 0;
};

RunRequest FlowRequest(const std::string& controller) {
  RunRequest request;
  request.plant = "flow";
  request.controller = controller;
  request.out_dir = test::FreshTempDir() + "/run";
  request.plots = false;
  return request;
}

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(test::ReadFile(dir + "/" + kSummaryFile));
}

TEST(FaultInjection, ASolverFailingEveryThirdSolveFallsBackAndTheRunCompletes) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  RunRequest request = FlowRequest("lp");
  request.wrap_controller = [](std::unique_ptr<model::Controller> c) -> std::unique_ptr<model::Controller> {
    return std::make_unique<EveryKthFails>(std::move(c), 3);
  };
  const RunResult r = RunScenario(s, request, nullptr);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  int failed = 0;
  for (const ControllerRecord& row : r.controller_log) {
    if (row.status.find("injected") != std::string::npos) {
      ++failed;
      EXPECT_TRUE(row.fallback);
    }
  }
  EXPECT_EQ(failed, static_cast<int>(r.controller_log.size()) / 3);
  EXPECT_EQ(r.kpi.fallbacks, failed);
  EXPECT_EQ(Summary(request.out_dir)["status"], "completed");
}

TEST(FaultInjection, ARefusedSimulatorCommandEndsTheRunWithItsOutputsSoFar) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  RunRequest request = FlowRequest("static");
  request.wrap_plant = [](std::unique_ptr<model::Plant> p) -> std::unique_ptr<model::Plant> {
    return std::make_unique<FaultAtStep>(std::move(p), 10, [] {
      throw core::RuntimeError("libsumo refused the command: vehicle.moveTo('cart7', 'AB_0', 3.5)");
    });
  };
  try {
    RunScenario(s, request, nullptr);
    FAIL() << "the run did not fail";
  } catch (const core::RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("libsumo refused the command"));
  }
  const nlohmann::json summary = Summary(request.out_dir);
  EXPECT_EQ(summary["status"], "failed");
  const RunResult kept = ReadRunDirectory(request.out_dir);
  EXPECT_EQ(kept.timeseries.rows.size(), 11u);  // the start and steps 0 … 9, recorded before step 10 failed
  EXPECT_FALSE(std::filesystem::exists(request.out_dir + "/summary.json.tmp"));
}

volatile std::sig_atomic_t signalled = 0;
extern "C" void OnSignal(int) { signalled = 1; }

TEST(FaultInjection, ASignalMidRunEndsItWithStatusInterrupted) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  RunRequest request = FlowRequest("soa");
  signalled = 0;
  const auto previous = std::signal(SIGTERM, OnSignal);
  request.interrupted = [] { return signalled != 0; };
  request.wrap_plant = [](std::unique_ptr<model::Plant> p) -> std::unique_ptr<model::Plant> {
    return std::make_unique<FaultAtStep>(std::move(p), 20, [] { std::raise(SIGTERM); });
  };
  const RunResult r = RunScenario(s, request, nullptr);
  std::signal(SIGTERM, previous);
  EXPECT_EQ(r.status, RunStatus::kInterrupted);
  EXPECT_EQ(Summary(request.out_dir)["status"], "interrupted");
  const RunResult kept = ReadRunDirectory(request.out_dir);
  EXPECT_GE(kept.timeseries.rows.size(), 21u);  // the step the signal arrived in is finished
  EXPECT_LT(kept.timeseries.rows.size(), 30u);
}

// A run directory reused: the earlier run's summary.json goes first, so an unfinished new run never passes
// for a complete one; and no temporary file is left behind.
TEST(FaultInjection, OutputsAreWrittenWholeAndTheSummaryLast) {
  const network::Scenario s = network::LoadScenario(test::ScenarioPath("ch2-integrated"));
  RunRequest request = FlowRequest("static");
  RunScenario(s, request, nullptr);
  request.wrap_plant = [](std::unique_ptr<model::Plant> p) -> std::unique_ptr<model::Plant> {
    return std::make_unique<FaultAtStep>(std::move(p), 0, [] { throw core::RuntimeError("at once"); });
  };
  EXPECT_THROW(RunScenario(s, request, nullptr), core::RuntimeError);
  EXPECT_EQ(Summary(request.out_dir)["status"], "failed");
  for (const auto& entry : std::filesystem::directory_iterator(request.out_dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace bagflow::co_sim
