#pragma once
/// \file
/// LP-MPC on the vertical-queue model (thesis §3.3, (3.5)–(3.13), App. 3.A; docs/vertical-lp-mpc.md):
/// time-window queue weights (3.6), flow weights (3.8), energy (3.9) and the switching penalty (3.10)
/// through auxiliary variables s ≥ |Δq| (Remark R2). The sparse LP is built once in the constructor; each
/// control step rewrites the fixed x(k), the right-hand sides (demand, carts in transit, the last applied
/// input) and the costs, and re-solves warm on Clp. docs/vertical-lp-mpc.md has the formulation and the
/// decisions.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/vertical_model.h"
#include "network/scenario.h"
#include "solvers/lp_backend.h"

namespace bagflow::mpc {

/// The cost coefficients of (3.6)–(3.11) on a vertical model. k_{v,d} is the nominal (shortest-route) travel
/// time from node v to destination d in steps.
class VerticalCost {
 public:
  /// `model` must outlive the cost.
  VerticalCost(const model::VerticalModel& model, const network::VerticalCostWeights& weights);

  /// C^tw_{v,d}(k) of (3.6) for queue `queue` (index into model.queues()).
  double TimeWindowWeight(int queue, int k) const;
  /// C^flow_{v,d}(k) of (3.8) for input `input`, with v its track's start node.
  double FlowWeight(int input, int k) const;
  /// Per queue: C^tw(k) (n_x).
  Eigen::VectorXd QueueWeights(int k) const;
  /// Per input: α₁·C^flow(k) + α₂, the weight of q(k) in (3.11) apart from switching (n_u).
  Eigen::VectorXd InputWeights(int k) const;
  /// Per input: the extra nominal travel time, in steps, of its track over the best one from the same node
  /// (0 on a shortest route).
  const Eigen::VectorXd& DetourSteps() const { return detour_steps_; }
  /// (3.11) with the queues after the step: Σ C^tw(k+1)·x(k+1) + Σ (α₁C^flow(k) + α₂)·q(k) +
  /// α₃Σ|q(k) − q(k−1)|.
  double Stage(int k, const Eigen::VectorXd& queues_after, const Eigen::VectorXd& inputs,
               const Eigen::VectorXd& previous_inputs) const;
  const network::VerticalCostWeights& weights() const { return weights_; }

 private:
  const model::VerticalModel& model_;
  network::VerticalCostWeights weights_;
  std::vector<int> queue_steps_;   ///< k_{v,d} per queue
  std::vector<int> input_steps_;   ///< k_{v,d} of each input's start node
  std::vector<int> open_, close_;  ///< k_d^open, k_d^close per destination
  Eigen::VectorXd detour_steps_;
};

/// Options of VerticalLpMpc. Defaults are Table 3.1's.
struct VerticalLpMpcOptions {
  int horizon_steps = 12;                ///< N_p
  double u_max_carts_per_s = 4.0;        ///< upper bound on every q_{v,w,d}
  network::VerticalCostWeights weights;  ///< α₁…α₃, c₁^flow, c₂^flow, c^tw
  /// Tie-break the thesis' cost leaves open: weight per carts/s and per step of detour (DetourSteps) on a
  /// flow. (3.7)–(3.9) price a flow by its start node only, so a flow onto a longer route costs the same
  /// inside the horizon; this small term (≪ α₂) makes the LP prefer the shortest route. 0 = the thesis.
  double detour_weight = 0.1;
  double time_limit_s = 10.0;        ///< wall time per control step
  int lp_iteration_limit = 100'000;  ///< simplex iterations per solve
  bool lp_warm_start = true;         ///< re-solve from the previous basis

  /// N_p, u_max, the weights and the time limit from the scenario's controller section.
  static VerticalLpMpcOptions FromSpec(const network::ControllerSpec& spec);
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// A solution of the LP in model terms.
struct VerticalLpSolution {
  std::vector<Eigen::VectorXd> queues;     ///< x(k + j), j = 0 … N_p (queues[0] = observed)
  std::vector<Eigen::VectorXd> inputs;     ///< q(k + j), j = 0 … N_p − 1, carts/s, clamped to [0, u_max]
  std::vector<Eigen::VectorXd> switching;  ///< the auxiliary s(k + j) ≥ |q(k + j) − q(k + j − 1)|
  Eigen::VectorXd previous_input;          ///< q(k − 1) the first switching term was measured against
  double objective = 0.0;                  ///< the predicted cost (3.12) (with the detour tie-break)
};

/// The vertical-queue LP-MPC, `vlp`.
class VerticalLpMpc : public model::Controller {
 public:
  /// Builds the LP. `model` must outlive the controller. Throws core::InputError when the options are
  /// invalid.
  VerticalLpMpc(const model::VerticalModel& model, const VerticalLpMpcOptions& options);
  ~VerticalLpMpc() override;

  std::string name() const override { return "vlp"; }
  network::View view() const override { return network::View::kVertical; }
  /// Solves (3.13). A failed solve gives its status and no inputs (the engine falls back).
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;
  /// Takes the engine's plan as the one in force: its input at k − 1 enters the switching cost at k.
  void OnFallback(const model::Observation& observation, model::FallbackKind kind,
                  model::ControlPlan* plan) override;

  const VerticalLpMpcOptions& options() const { return options_; }
  const VerticalCost& cost() const { return cost_; }
  int num_rows() const;
  int num_cols() const;
  /// The prediction of the last successful solve.
  const VerticalLpSolution& last_solution() const { return solution_; }

 private:
  class Layout;
  Eigen::VectorXd PreviousInput(int step) const;
  void SetStep(const model::Observation& observation, const model::Forecast& forecast,
               const Eigen::VectorXd& previous_input);
  VerticalLpSolution Extract(const solvers::SolveResult& result, const Eigen::VectorXd& previous_input) const;

  const model::VerticalModel& model_;
  VerticalLpMpcOptions options_;
  VerticalCost cost_;
  std::unique_ptr<Layout> layout_;
  std::unique_ptr<solvers::LpBackend> backend_;
  VerticalLpSolution solution_;
  model::ControlPlan previous_;  ///< the plan in force: the last one returned, or the engine's fallback
};

/// Zero flows: every cart stays in its queue. The engine's last-resort fallback in the vertical view (there
/// is no SOA there); always feasible, since (3.1) has no capacities.
class VerticalHoldController : public model::Controller {
 public:
  explicit VerticalHoldController(const model::VerticalModel& model) : model_(model) {}
  std::string name() const override { return "hold"; }
  network::View view() const override { return network::View::kVertical; }
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

 private:
  const model::VerticalModel& model_;
};

}  // namespace bagflow::mpc
