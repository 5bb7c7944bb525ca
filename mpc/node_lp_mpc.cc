#include "mpc/node_lp_mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/clock.h"
#include "core/error.h"
#include "core/log.h"
#include "mpc/plan_status.h"

namespace bagflow::mpc {
namespace {

using core::Clock;
using core::SecondsSince;

}  // namespace

NodeLpMpcOptions NodeLpMpcOptions::FromSpec(const network::ControllerSpec& spec) {
  NodeLpMpcOptions o;
  o.horizon_steps = spec.horizon_steps;
  o.ilp_iterations = spec.name == "lp" ? 1 : spec.ilp_iterations;
  o.time_limit_s = spec.time_limit_s;
  o.warm_start_from_previous_plan = spec.warm_start_from_previous;
  return o;
}

std::string NodeLpMpcOptions::Validate() const {
  if (horizon_steps < 1) return fmt::format("horizon_steps {} must be >= 1", horizon_steps);
  if (ilp_iterations < 1) return fmt::format("ilp_iterations {} must be >= 1", ilp_iterations);
  if (!(time_limit_s > 0.0)) return fmt::format("time_limit_s {} must be > 0", time_limit_s);
  if (lp_iteration_limit < 1) return fmt::format("lp_iteration_limit {} must be >= 1", lp_iteration_limit);
  if (dual_pivot_budget < 1) return fmt::format("dual_pivot_budget {} must be >= 1", dual_pivot_budget);
  if (!(return_penalty >= 0.0) || !std::isfinite(return_penalty))
    return fmt::format("return_penalty {} must be finite and >= 0", return_penalty);
  return "";
}

NodeLpMpc::NodeLpMpc(const model::NodeModel& model, const NodeLpMpcOptions& options)
    : model_(model), options_(options), cost_(model) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("LP-MPC options", error);
  problem_ = std::make_unique<NodeLpProblem>(model_, cost_, options.horizon_steps, options.return_penalty);
}

// Iteration 1: A-LP at x(k); or, with footnote 3's option, along the previous prediction shifted by one step.
FrozenDelays NodeLpMpc::InitialDelays(const model::Observation& observation) const {
  const int shift = observation.step - prediction_step_;
  const auto& states = prediction_.solution.states;
  if (!options_.warm_start_from_previous_plan || states.empty() || shift < 1)
    return problem_->DelaysAt(observation.state);
  std::vector<Eigen::VectorXd> shifted{observation.state};  // x_(0)(k) = x(k)
  for (int j = 1; j < options_.horizon_steps; ++j) {
    const int from = std::min(j + shift, static_cast<int>(states.size()) - 1);
    shifted.push_back(states[from]);
  }
  return problem_->DelaysAlong(shifted);
}

// The dual simplex from the last basis is quick while the network changes little; where it is not (a step
// that rearranges much of the plan, or the first solve, from the slack basis), Clp's presolve shrinks the LP
// and a cold solve takes a fraction of the pivots (docs/lp-mpc.md, "Solving").
solvers::SolveResult NodeLpMpc::SolveLp(double left_s) {
  solvers::LpSolveOptions lp;
  lp.time_limit_s = left_s;
  lp.iteration_limit = options_.lp_iteration_limit;
  if (!options_.lp_warm_start) {
    problem_->ResetBasis();
    lp.warm_start = false;
    return problem_->Solve(lp);
  }
  lp.iteration_limit = std::min(options_.lp_iteration_limit, options_.dual_pivot_budget);
  const solvers::SolveResult attempt = problem_->Solve(lp);
  if (!attempt.ok() || attempt.model_status != solvers::ModelStatus::kIterationLimit ||
      options_.dual_pivot_budget >= options_.lp_iteration_limit)
    return attempt;
  problem_->ResetBasis();
  lp.warm_start = false;
  lp.algorithm = solvers::LpAlgorithm::kAutomatic;  // from scratch: Clp's initialSolve, with presolve
  lp.iteration_limit = options_.lp_iteration_limit - attempt.iterations;
  lp.time_limit_s = left_s - attempt.solve_time_ms / 1000.0;
  if (lp.time_limit_s <= 0.0) return attempt;
  solvers::SolveResult result = problem_->Solve(lp);
  result.iterations += attempt.iterations;
  result.solve_time_ms += attempt.solve_time_ms;
  return result;
}

model::ControlPlan NodeLpMpc::Plan(const model::Observation& observation, const model::Forecast& forecast) {
  const auto start = Clock::now();
  problem_->SetStep(observation, forecast);
  FrozenDelays delays = InitialDelays(observation);
  NodeLpPrediction found;
  model::SolveInfo failure;  // of the first solve, when it fails
  int solves = 0;
  for (int i = 1; i <= options_.ilp_iterations; ++i) {
    const double left_s = options_.time_limit_s - SecondsSince(start);
    if (left_s <= 0.0) {
      if (i == 1) failure.status = model::PlanStatus::kTimeLimit;
      break;
    }
    problem_->SetDelays(delays);
    const solvers::SolveResult result = SolveLp(left_s);
    ++solves;
    if (!result.optimal()) {
      // Keep the last optimal iteration's plan; only a failed first solve is a failure.
      if (i == 1) failure = SolveInfoOf(result);
      core::Log(core::LogLevel::kInfo, "step {}: LP solve {} ended {}", observation.step, i,
                solvers::StatusText(result));
      problem_->ResetBasis();  // a basis from a failed solve is no good start
      break;
    }
    found.solution = problem_->Extract(result);
    found.delays = delays;
    // (2.30)–(2.31): the next iteration freezes the travel times along this prediction.
    FrozenDelays next = problem_->DelaysAlong(found.solution.states);
    if (next == delays) break;  // a fixed point: further solves would return the same LP
    delays = std::move(next);
  }
  model::ControlPlan plan;
  plan.first_step = observation.step;
  if (!model::Succeeded(failure.status)) {
    plan.info = failure;
    plan.info.objective = std::numeric_limits<double>::quiet_NaN();
    plan.info.iterations = solves;
    return plan;
  }
  found.solves = solves;
  prediction_ = std::move(found);
  prediction_step_ = observation.step;
  plan.inputs = prediction_.solution.inputs;
  plan.info.status = model::PlanStatus::kOptimal;
  plan.info.objective = prediction_.solution.objective;
  plan.info.iterations = solves;
  return plan;
}

}  // namespace bagflow::mpc
