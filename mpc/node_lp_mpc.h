#pragma once
/// \file
/// LP-MPC (thesis §2.3.2, assumption A-LP, (2.28)–(2.29)) and iterated-LP MPC (§2.3.3, (2.30)–(2.31)) on the
/// node model, with the cost (2.18)–(2.27) and the decisions of docs/lp-mpc.md. The sparse LP
/// (mpc/node_lp_problem.h) is built once in the constructor; each control step rewrites its bounds,
/// right-hand sides, costs and delay taps and re-solves warm on Clp. docs/lp-mpc.md has the formulation and
/// the decisions.

#include <memory>
#include <string>
#include <vector>

#include "model/controller.h"
#include "model/node_cost.h"
#include "model/node_model.h"
#include "mpc/node_lp_problem.h"
#include "network/scenario.h"

namespace bagflow::mpc {

/// Options of NodeLpMpc. Defaults are the default controller (docs/design.md, "Controllers: common rules")
/// (ILP-MPC, N_p = 8, 3 LP solves per step).
struct NodeLpMpcOptions {
  int horizon_steps = 8;                       ///< N_p
  int ilp_iterations = 3;                      ///< LP solves per step at most; 1 = LP-MPC (A-LP)
  double time_limit_s = 10.0;                  ///< wall time per control step, over all LP solves
  int lp_iteration_limit = 100'000;            ///< simplex iterations per LP solve
  bool warm_start_from_previous_plan = false;  ///< footnote 3: first linearisation along the last prediction
  bool lp_warm_start = true;                   ///< re-solve from the previous basis (off: every solve cold)
  /// With lp_warm_start: dual simplex pivots a solve may take before it is abandoned for a cold solve with
  /// presolve (docs/lp-mpc.md, "Solving").
  int dual_pivot_budget = 1'000;
  /// Cost of one cart sent back from a station out-link's end to its stack (the slack that keeps the LP
  /// feasible when the track after the station is full); far above any weight of (2.18).
  double return_penalty = 1000.0;

  /// Takes N_p, iterations, time limit and the warm-start option from the scenario's controller section.
  static NodeLpMpcOptions FromSpec(const network::ControllerSpec& spec);
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// What the last Plan call predicted, for tests and diagnostics.
struct NodeLpPrediction {
  NodeLpSolution solution;  ///< of the last successful LP solve
  FrozenDelays delays;      ///< the travel times that solve was built with
  int solves = 0;           ///< LP solves in the step
};

class NodeLpMpc : public model::Controller {
 public:
  /// Builds the LP for `options.horizon_steps`. `model` must outlive the controller. Throws
  /// core::InputError when `options.Validate()` fails.
  NodeLpMpc(const model::NodeModel& model, const NodeLpMpcOptions& options);

  /// "lp" when ilp_iterations is 1, else "ilp".
  std::string name() const override { return options_.ilp_iterations == 1 ? "lp" : "ilp"; }
  network::View view() const override { return network::View::kNode; }
  /// Solves up to ilp_iterations LPs; iteration 1 freezes the travel times at x(k) (A-LP), iteration i at
  /// the trajectory of iteration i − 1 (2.30), stopping early when they no longer change. A failed first
  /// solve gives its status and no inputs (the engine falls back); a later failed solve keeps the plan of
  /// the iteration before.
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

  const NodeLpMpcOptions& options() const { return options_; }
  const NodeLpProblem& problem() const { return *problem_; }
  /// The prediction of the last Plan call (empty before the first successful one).
  const NodeLpPrediction& last_prediction() const { return prediction_; }

 private:
  FrozenDelays InitialDelays(const model::Observation& observation) const;
  /// One LP solve within `left_s` (docs/lp-mpc.md, "Solving").
  solvers::SolveResult SolveLp(double left_s);

  const model::NodeModel& model_;
  NodeLpMpcOptions options_;
  model::NodeCost cost_;
  std::unique_ptr<NodeLpProblem> problem_;
  NodeLpPrediction prediction_;
  int prediction_step_ = -1;  ///< the step of prediction_ (footnote 3's warm start), -1 before the first
};

}  // namespace bagflow::mpc
