#pragma once
/// \file
/// What controllers see and return, in model terms (SPEC §2, §5): an Observation of the plant's state in the
/// scenario's model view, a Forecast of nominal demand (the disturbance part is never forecast), and a
/// ControlPlan of inputs over the horizon of which the plant applies the first step.

#include <string>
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

/// How a controller's step went, for controller.csv and the KPIs.
struct SolveInfo {
  double solve_ms = 0.0;      ///< wall time of the step (exempt from reproducibility)
  std::string status = "ok";  ///< "optimal", "infeasible", "time_limit", … or "ok" for heuristics
  double objective = 0.0;     ///< the predicted cost of the plan (NaN when none)
  int iterations = 0;         ///< LP/NLP solves or solver iterations
  bool fallback = false;      ///< the plan is a fallback (previous plan shifted, or SOA)
};

/// Inputs over the horizon in the model's input order; inputs[0] is applied at `first_step`.
struct ControlPlan {
  int first_step = 0;
  std::vector<Eigen::VectorXd> inputs;
  SolveInfo info;
};

/// A controller of one model view. Implementations live in mpc/.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual network::View view() const = 0;
  /// Plans from the observed state. Never throws for numerical trouble: a failed solve is reported in
  /// ControlPlan::info (status, fallback) with a usable plan.
  virtual ControlPlan Plan(const Observation& observation, const Forecast& forecast) = 0;
};

}  // namespace bagflow::model
