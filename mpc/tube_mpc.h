#pragma once
/// \file
/// Tube-based MPC on the link-density model (thesis §4.4.2; docs/tube-mpc.md): a nominal MPC (4.10) on the
/// nominal system x̄⁺ = model(x̄, ū, ω̄) with the constraints tightened by the tube 0 ≤ x − x̄ ≤ p of Thm
/// 4.2's feedback K — x̄ ≤ x_max − p, G ū ≤ u_max − G K p (row by row), the plant's room less the tube — and
/// u = ū + K(ξ − ξ̄) applied (4.16). With `optimise_base` the base is itself a decision, x − p ≤ v ≤ x
/// ((4.21), "optimised tube base"). The tube covers the loaded states and all delay states; the three
/// empty-cart queues cannot be in it (docs/positive-lps.md) and are re-based on the observation each step,
/// with a one-step margin for the feedback's extra pick-ups. Only model::Observation and model::Forecast are
/// used. docs/tube-mpc.md has the formulation, the decisions and the results.

#include <memory>
#include <string>
#include <vector>

#include "model/controller.h"
#include "model/link_cost.h"
#include "model/link_model.h"
#include "mpc/link_mpc.h"
#include "mpc/link_mpc_design.h"
#include "mpc/link_mpc_problem.h"

namespace bagflow::mpc {

struct LinkTubeMpcOptions {
  LinkMpcOptions mpc;          ///< horizon, terminal policy, limits
  LinkTubeOptions tube;        ///< the feedback's budget U
  bool optimise_base = false;  ///< (4.21): tb-mpc-opt
  /// (4.21) only: charge the error's own trajectory in the LP's objective. Without disturbance the error
  /// e = ξ − v evolves as e(j) = (A + B₂K)ʲ e (4.17), so the actual predicted cost is the nominal one plus
  /// cₑᵀ(ξ − v), cₑ = Σⱼ (A + B₂K)ʲᵀ (Cᵀw_z(k+j) + Kᵀw_u(k+j)) over the horizon — a linear cost on v.
  /// (4.21b) charges the nominal trajectory only, so without this the LP lowers v by p wherever it can to
  /// shed nominal cost, and the feedback ships the difference, early, into the destinations.
  bool charge_error = true;
  /// Steps over which cₑ sums the error's cost; longer than N_h, since an error cart takes several links
  /// (9 steps each on ch4-robust) to reach its destination, where the early-arrival weight falls.
  int error_cost_steps = 150;
  /// Cost per cart and step by which an origin's source link falls short of its reserve of empties.
  double reserve_cost = 10.0;
  /// A tube entry counts as left when e = ξ − ξ̄ is below −tol or above p + tol (carts, carts/s).
  double tube_tolerance = 1e-6;

  static LinkTubeMpcOptions FromSpec(const network::ControllerSpec& spec, bool optimise_base);
  std::string Validate() const;
};

/// What the last Plan call did, for tests and diagnostics.
struct LinkTubeStep {
  int step = -1;
  Eigen::VectorXd base;           ///< ξ̄ (n + n_d): the nominal state the LP started from (v* with (4.21))
  Eigen::VectorXd error;          ///< ξ − ξ̄
  Eigen::VectorXd nominal_input;  ///< ū(0)
  Eigen::VectorXd applied;        ///< ū(0) + K(ξ − ξ̄), after the safety clamp
  bool left_tube = false;         ///< e was outside [0, p] before the base was projected back
  int worst_entry = -1;           ///< the ξ entry furthest outside (−1: none)
  double worst_violation = 0.0;   ///< by how much (carts, carts/s)
  bool clamped = false;           ///< the feedback had to be scaled to keep G u ≤ u_max
};

class LinkTubeMpc : public model::Controller {
 public:
  /// Synthesises K and p, the terminal ingredients, and builds the tightened LP. Throws core::InputError for
  /// invalid options or when the tube LP is infeasible (no tube: nothing to run).
  LinkTubeMpc(const model::LinkModel& model, const LinkTubeMpcOptions& options);

  std::string name() const override { return options_.optimise_base ? "tb-mpc-opt" : "tb-mpc"; }
  network::View view() const override { return network::View::kLink; }
  /// A failed solve gives its status and no inputs; the nominal in force stays (the engine falls back).
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;
  /// A shifted plan is the nominal ū in force: its first input gets the feedback u = ū + K(ξ − ξ̄) on the
  /// shifted nominal state ξ̄ (4.16), and the nominal system keeps moving along the prediction it came from;
  /// after the baseline (SOA) the nominal system restarts from the next observation.
  void OnFallback(const model::Observation& observation, model::FallbackKind kind,
                  model::ControlPlan* plan) override;

  const LinkTubeMpcOptions& options() const { return options_; }
  const LinkTubeDesign& tube() const { return tube_; }
  const LinkTerminalDesign& terminal() const { return terminal_; }
  const LinkMpcConstraints& constraints() const { return constraints_; }
  const LinkMpcProblem& problem() const { return *problem_; }
  const LinkMpcPrediction& last_prediction() const { return prediction_; }
  const LinkTubeStep& last_step() const { return last_; }
  /// Steps at which the plant's state was found outside the tube (model mismatch: clipping, blocking).
  int tube_exits() const { return tube_exits_; }
  /// Steps at which the applied input had to be scaled into G u ≤ u_max.
  int clamps() const { return clamps_; }

 private:
  LinkMpcConstraints TightenedConstraints() const;
  /// ξ̄ at this step: the last prediction shifted (or ξ at the start), empties re-based, projected into
  /// [ξ − p, ξ].
  Eigen::VectorXd NominalBase(const model::Observation& obs, const Eigen::VectorXd& xi);
  /// cₑ of `charge_error` at `step`.
  Eigen::VectorXd ErrorCost(int step) const;
  Eigen::VectorXd Feedback(const Eigen::VectorXd& nominal_input, const Eigen::VectorXd& error);

  const model::LinkModel& model_;
  LinkTubeMpcOptions options_;
  model::LinkCost cost_;
  LinkTubeDesign tube_;
  LinkTerminalDesign terminal_;
  LinkMpcConstraints constraints_;
  Eigen::SparseMatrix<double> closed_loop_transpose_;  ///< (A + B₂K)ᵀ over ξ
  std::unique_ptr<LinkMpcProblem> problem_;
  LinkMpcPrediction prediction_;  ///< the nominal in force
  int prediction_step_ = -1;      ///< the step of prediction_ (-1: none; ξ̄ starts at ξ)
  LinkMpcPrediction superseded_;  ///< the nominal in force before this step's solve
  int superseded_step_ = -1;
  /// This step's ξ and nominal base ξ̄, computed before the solve; OnFallback's feedback acts on them.
  struct {
    int step = -1;
    Eigen::VectorXd xi, base;
  } held_;
  LinkTubeStep last_;
  int tube_exits_ = 0, clamps_ = 0;
};

}  // namespace bagflow::mpc
