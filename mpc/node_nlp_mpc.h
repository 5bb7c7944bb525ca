#pragma once
/// \file
/// NLP-MPC on the node model (thesis §2.3.4, (2.32); docs/nlp-mpc.md): the LP-MPC's problem with the frozen
/// 0/1 delay taps replaced by the smooth delay relaxation — a flow entering track l at k + j with fractional
/// delay τ_l(x(j)) = clamp((s_l − x_l(j)·l_DCV)/(v·Δt), 1, k_l^free) arrives at k + j + d with weight
/// w_d(τ) = max(0, 1 − |τ − d|) — so arrivals are bilinear in (flow, queue); everything else is the LP's.
/// Solved by Ipopt (exact sparse Jacobian, L-BFGS Hessian) from the LP-MPC (or ILP-MPC) plan.
/// docs/nlp-mpc.md has the formulation, the bound and the decisions.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/node_model.h"
#include "mpc/node_lp_mpc.h"
#include "network/scenario.h"

namespace bagflow::mpc {

/// Options of NodeNlpMpc.
struct NodeNlpMpcOptions {
  /// The starting LP-MPC / ILP-MPC: horizon N_p, LP solves per step (1 = start from A-LP), and the wall time
  /// of the whole step (LP solves and the NLP solve).
  NodeLpMpcOptions lp;
  int nlp_iteration_limit = 100;  ///< Ipopt iterations per step
  double nlp_tolerance = 1e-6;    ///< Ipopt's tol

  /// The LP-MPC options from the scenario's controller section (ilp_iterations as given there).
  static NodeNlpMpcOptions FromSpec(const network::ControllerSpec& spec);
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// What the last Plan call predicted. Costs are (2.27) with normalisers 1 plus any return penalty over the
/// horizon, NaN when not computed.
struct NodeNlpPrediction {
  double smoothed_cost = std::numeric_limits<double>::quiet_NaN();  ///< NLP plan, smoothed model (Ipopt's f)
  double exact_cost = std::numeric_limits<double>::quiet_NaN();  ///< NLP plan re-simulated with ⌈τ⌉ (2.15)
  double lp_cost = std::numeric_limits<double>::quiet_NaN();     ///< the starting LP plan, LP's prediction
  double lp_exact_cost = std::numeric_limits<double>::quiet_NaN();  ///< the LP plan re-simulated with ⌈τ⌉
  double exact_min_state = std::numeric_limits<double>::quiet_NaN();  ///< NLP plan, exact re-simulation
  int nlp_iterations = 0;
  bool nlp_used = false;  ///< false: the plan is the LP's (the NLP failed, or the LP fell back)
};

/// A re-simulation of a plan (inputs and returns as planned) through the node model's equations with the
/// exact travel times ⌈τ⌉ (2.15) along the re-simulated queues, from the observed state.
struct NodeExactReplay {
  double cost = 0.0;  ///< (2.27) plus return penalty, the LP's cost vector on the replayed columns
  double min_state =
      0.0;  ///< the smallest replayed state (< 0: the plan overdraws a queue in the exact model)
  std::vector<Eigen::VectorXd> states;  ///< x(k + j), j = 0 … N_p
};

class NodeNlpMpc : public model::Controller {
 public:
  /// Builds the LP-MPC and the NLP's pattern. `model` must outlive the controller. Throws core::InputError
  /// when `options.Validate()` fails.
  NodeNlpMpc(const model::NodeModel& model, const NodeNlpMpcOptions& options);
  ~NodeNlpMpc() override;

  std::string name() const override { return "nlp"; }
  network::View view() const override { return network::View::kNode; }
  /// Plans with the LP-MPC, then solves the smoothed NLP from its plan. info.objective is the smoothed cost;
  /// info.status is kOptimal with the reason "smoothed=…; exact=…; lp=…; lp_exact=…" (the exact costs by
  /// NodeExactReplay). A failed LP-MPC solve is returned as it is (no inputs: the engine falls back); a
  /// failed NLP solve returns the LP-MPC's plan, optimal for this step's LP, as the controller's own
  /// stand-in: fallback = true, reason "nlp <status>: lp plan".
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

  /// Replays the LP column vector `columns` (as set by the last Plan) with exact delays.
  NodeExactReplay ReplayExact(const Eigen::VectorXd& columns) const;

  const NodeNlpMpcOptions& options() const { return options_; }
  const NodeLpMpc& lp_mpc() const { return lp_mpc_; }
  const NodeNlpPrediction& last_prediction() const { return prediction_; }

 private:
  class Smoothed;

  const model::NodeModel& model_;
  NodeNlpMpcOptions options_;
  NodeLpMpc lp_mpc_;
  std::unique_ptr<Smoothed> nlp_;
  NodeNlpPrediction prediction_;
};

}  // namespace bagflow::mpc
