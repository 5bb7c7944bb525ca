#include "mpc/link_mpc.h"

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

std::string_view ToString(TerminalBox box) {
  switch (box) {
    case TerminalBox::kHard:
      return "hard";
    case TerminalBox::kSoft:
      return "soft";
    case TerminalBox::kAuto:
      return "auto";
  }
  return "?";
}

LinkMpcOptions LinkMpcOptions::FromSpec(const network::ControllerSpec& spec) {
  LinkMpcOptions o;
  o.horizon_steps = spec.horizon_steps;
  o.time_limit_s = spec.time_limit_s;
  return o;
}

std::string LinkMpcOptions::Validate() const {
  if (horizon_steps < 1) return fmt::format("horizon_steps {} must be >= 1", horizon_steps);
  if (!(time_limit_s > 0.0)) return fmt::format("time_limit_s {} must be > 0", time_limit_s);
  if (lp_iteration_limit < 1) return fmt::format("lp_iteration_limit {} must be >= 1", lp_iteration_limit);
  if (!std::isnan(terminal_slack_cost) && !(terminal_slack_cost >= 0.0 && std::isfinite(terminal_slack_cost)))
    return fmt::format("terminal_slack_cost {} must be finite and >= 0 (or NaN: r)", terminal_slack_cost);
  return terminal.Validate();
}

namespace internal {

void ApplyTerminal(const LinkTerminalDesign& design, const LinkMpcOptions& options,
                   const Eigen::VectorXd& inverse_box, LinkMpcConstraints* c) {
  if (!design.feasible) return;  // no terminal ingredients: the box row set stays empty
  c->terminal_inverse_box = inverse_box;
  c->terminal_cost = options.terminal_cost ? design.cost_weight : 0.0;
  c->terminal_slack_cost =
      std::isnan(options.terminal_slack_cost) ? design.cost_weight : options.terminal_slack_cost;
}

std::vector<Eigen::VectorXd> HistoryOf(const model::LinkModel& m, const model::Observation& obs) {
  std::vector<Eigen::VectorXd> h(m.delay_depth(), Eigen::VectorXd::Zero(m.num_inputs()));
  for (int tau = 1; tau <= m.delay_depth() && tau <= static_cast<int>(obs.past_inputs.size()); ++tau)
    h[tau - 1] = obs.past_inputs[tau - 1].cwiseMax(0.0);
  return h;
}

}  // namespace internal

model::SolveInfo SolveLinkMpcStep(LinkMpcProblem& problem, const LinkMpcOptions& options,
                                  LinkMpcPrediction* prediction) {
  const auto start = Clock::now();
  std::vector<bool> soft_passes;
  if (options.terminal_box == TerminalBox::kHard || options.terminal_box == TerminalBox::kAuto)
    soft_passes.push_back(false);
  if (options.terminal_box == TerminalBox::kSoft || options.terminal_box == TerminalBox::kAuto)
    soft_passes.push_back(true);
  model::SolveInfo info;
  info.status = model::PlanStatus::kTimeLimit;  // when no time is left for a solve
  prediction->solves = 0;
  for (const bool soft : soft_passes) {
    const double left_s = options.time_limit_s - SecondsSince(start);
    if (left_s <= 0.0) break;
    problem.SetTerminalHard(!soft);
    solvers::LpSolveOptions lp;
    lp.warm_start = options.lp_warm_start;
    lp.time_limit_s = left_s;
    lp.iteration_limit = options.lp_iteration_limit;
    if (!options.lp_warm_start) problem.ResetBasis();
    const solvers::SolveResult result = problem.Solve(lp);
    ++prediction->solves;
    info = SolveInfoOf(result);
    if (result.optimal()) {
      prediction->solution = problem.Extract(result);
      prediction->soft_terminal = soft;
      if (soft && options.terminal_box == TerminalBox::kAuto) info.reason = "soft terminal box";
      return info;
    }
    problem.ResetBasis();  // a basis from a failed solve is no good start
  }
  return info;
}

LinkMpc::LinkMpc(const model::LinkModel& model, const LinkMpcOptions& options)
    : model_(model), options_(options), cost_(model) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("link MPC options", error);
  terminal_ = DesignLinkTerminal(model, options.terminal);
  if (!terminal_.feasible)
    core::Log(core::LogLevel::kWarning, "MPC: no terminal box ({}); running without", terminal_.status);
  LinkMpcConstraints c = NominalLinkConstraints(model);
  internal::ApplyTerminal(terminal_, options_, terminal_.inverse_box, &c);
  problem_ = std::make_unique<LinkMpcProblem>(model, cost_, options.horizon_steps, c);
}

model::ControlPlan LinkMpc::Plan(const model::Observation& obs, const model::Forecast& forecast) {
  const std::vector<Eigen::VectorXd> history = internal::HistoryOf(model_, obs);
  const Eigen::VectorXd x = obs.state.cwiseMax(0.0);
  problem_->SetStep(obs.step, x, x, history, history, forecast);
  LinkMpcPrediction found;
  model::ControlPlan plan;
  plan.first_step = obs.step;
  plan.info = SolveLinkMpcStep(*problem_, options_, &found);
  plan.info.iterations = found.solves;
  if (!model::Succeeded(plan.info.status)) {
    plan.info.objective = std::numeric_limits<double>::quiet_NaN();
    return plan;
  }
  prediction_ = std::move(found);
  plan.inputs = prediction_.solution.inputs;
  plan.info.objective = prediction_.solution.objective;
  return plan;
}

}  // namespace bagflow::mpc
