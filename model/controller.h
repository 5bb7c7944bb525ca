#pragma once
/// \file
/// What controllers see and return, in model terms (docs/architecture.md; docs/design.md, "Controllers:
/// common rules"): an Observation of the plant's state in the scenario's model view, a Forecast of nominal
/// demand (the disturbance part is never forecast), and a ControlPlan of inputs over the horizon of which the
/// plant applies the first step, with the typed status of the step (SolveInfo).

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "network/scenario.h"

namespace bagflow::model {

/// The state a controller sees at control step k.
struct Observation {
  network::View view = network::View::kNode;
  int step = 0;         ///< k
  double time_s = 0.0;  ///< k · Δt
  /// The model's queue state, in the order of its state IndexMap (node and vertical views: queues and stacks;
  /// link view: the queued carts x of (4.29)–(4.41)).
  Eigen::VectorXd state;
  /// Carts in transit (node and vertical views): in_transit[j] holds, per link-destination pair, the carts
  /// that reach the end of the link at step k + j, j = 0 … max delay. Empty in the link view.
  std::vector<Eigen::VectorXd> in_transit;
  /// Link view: the inputs of the last steps, past_inputs[j] = u(k − 1 − j), j = 0 … d − 1 (the delay states
  /// of (4.52)). Empty in the other views.
  std::vector<Eigen::VectorXd> past_inputs;
};

/// Nominal demand over the horizon: demand[j] is Q(k + j) per demand pair, in bags/s (averaged over the
/// step).
struct Forecast {
  int first_step = 0;
  std::vector<Eigen::VectorXd> demand;
};

/// What a controller's step came to. kOk and kOptimal are plans to apply; the others are a solver's model
/// status (solvers::SolveResult) for a solve that gave no plan, mapped from the solver's in one place
/// (mpc/plan_status.h).
enum class PlanStatus {
  kOk,       ///< a heuristic's plan (no solver)
  kOptimal,  ///< the solver's optimum
  kInfeasible,
  kUnbounded,
  kIterationLimit,
  kTimeLimit,
  kNumericalFailure,
  kNotSolved,
  kBackendError,  ///< the solver call itself failed (the reason holds the backend's message)
};

/// "ok", "optimal", "infeasible", "unbounded", "iteration limit", "time limit", "numerical failure", "not
/// solved", "backend error" (the solvers' own words for their model statuses).
std::string_view ToString(PlanStatus status);
/// kOk or kOptimal: the plan is the controller's answer.
bool Succeeded(PlanStatus status);

/// How a controller's step went, for controller.csv and the KPIs.
struct SolveInfo {
  double solve_ms = 0.0;                ///< wall time of the step (exempt from reproducibility)
  PlanStatus status = PlanStatus::kOk;  ///< kOk for heuristics
  /// What the status alone does not say: the details of a success ("smoothed=…", "feedback off") or why a
  /// solve failed (a backend's message). Empty when there is nothing to add.
  std::string reason;
  double objective = 0.0;  ///< the predicted cost of the plan (NaN when none)
  int iterations = 0;      ///< LP/NLP solves or solver iterations
  /// The plan stands in for the controller's own: the engine's fallback (docs/engine.md), or a stand-in the
  /// thesis allows the controller itself (NLP-MPC: the LP-MPC's plan when Ipopt fails, §2.3.4). Counted
  /// as a fallback either way.
  bool fallback = false;
};

/// The status as controller.csv writes it: ToString(status), then "; " and the reason when there is one
/// ("optimal", "optimal; feedback off", "backend error; <message>").
std::string StatusText(const SolveInfo& info);

/// Inputs over the horizon in the model's input order; inputs[0] is applied at `first_step`.
struct ControlPlan {
  int first_step = 0;
  std::vector<Eigen::VectorXd> inputs;
  SolveInfo info;
};

/// How the engine replaced a plan it could not use (docs/engine.md, "Fallbacks").
enum class FallbackKind {
  kShifted,   ///< the plan in force, shifted to this step
  kBaseline,  ///< the view's baseline: SOA, or the vertical view's zero flows
};

/// A controller of one model view. Implementations live in mpc/.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual network::View view() const = 0;
  /// Plans from the observed state. A failed solve is a value, never an exception: info.status says what
  /// the solver reported, and the plan has no inputs; the engine falls back. core::RuntimeError is for
  /// failures outside the model (a solver that cannot run); anything else thrown is a bug.
  virtual ControlPlan Plan(const Observation& observation, const Forecast& forecast) = 0;
  /// Called when the engine could not use this step's plan (a failed status, an exception, a controller
  /// budget exceeded) and applies `plan` instead, of the given kind. A controller whose input is a feedback
  /// around a nominal plan (tube MPC (4.16), two-level §3.5) re-applies its feedback to plan->inputs[0] and
  /// takes the plan as its nominal; a controller that remembers what it applied takes it. The default does
  /// nothing.
  virtual void OnFallback(const Observation& observation, FallbackKind kind, ControlPlan* plan) {}
};

}  // namespace bagflow::model
