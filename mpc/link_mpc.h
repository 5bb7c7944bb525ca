#pragma once
/// \file
/// Baseline MPC on the link-density model (thesis §4.4.1, (4.10)) with the reference weights of
/// docs/design.md, "Link-view reference weights", the terminal cost V_f = r‖P_f⁻¹ξ(N)‖∞ and the terminal box
/// X_f of Prop 4.5/4.6 (hard, soft, or hard falling back to soft; docs/design.md, "Positive systems and tube
/// MPC"). The sparse LP (mpc/link_mpc_problem.h) is built once; each control step sets the observed state and
/// input history, the forecast and the weights, and re-solves warm on Clp. Only model::Observation and
/// model::Forecast are used, so the controller runs on any link-view plant. docs/tube-mpc.md has the
/// formulation and the decisions.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "model/controller.h"
#include "model/link_cost.h"
#include "model/link_model.h"
#include "mpc/link_mpc_design.h"
#include "mpc/link_mpc_problem.h"
#include "network/scenario.h"

namespace bagflow::mpc {

/// How the terminal box enters.
enum class TerminalBox {
  kHard,  ///< ξ(N) ∈ X_f (as the thesis); infeasible when the state cannot reach it in N steps
  kSoft,  ///< s_f = ‖P_f⁻¹ξ(N)‖∞ above 1 is paid at `terminal_slack_cost` per unit (the default,
          ///< docs/tube-mpc.md)
  kAuto,  ///< hard; when that LP is infeasible, the same step is re-solved soft
};
std::string_view ToString(TerminalBox box);

/// Options shared by MPC, TB-MPC and TB-MPC with optimised base. Defaults are those of docs/design.md,
/// "ch4-robust".
struct LinkMpcOptions {
  int horizon_steps = 25;            ///< N_h
  double time_limit_s = 10.0;        ///< wall time per control step, over all LP solves
  int lp_iteration_limit = 100'000;  ///< simplex iterations per solve
  TerminalBox terminal_box = TerminalBox::kSoft;
  bool terminal_cost = true;  ///< V_f in the objective (always, docs/tube-mpc.md); off only for studies
  /// Cost per unit of s_f above 1 with the soft box, on top of V_f's r per unit; NaN: r (the slope doubles).
  double terminal_slack_cost = std::numeric_limits<double>::quiet_NaN();
  LinkTerminalOptions terminal;
  bool lp_warm_start = true;  ///< re-solve from the previous basis (off: every solve cold)

  /// N_h and the time limit from the scenario's controller section (the rest are these defaults).
  static LinkMpcOptions FromSpec(const network::ControllerSpec& spec);
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// What the last Plan call predicted, for tests and diagnostics.
struct LinkMpcPrediction {
  LinkMpcSolution solution;
  bool soft_terminal = false;  ///< solved with the soft box (kSoft, or kAuto after an infeasible hard box)
  int solves = 0;
};

/// Solves one step of a LinkMpcProblem with the terminal policy of `options` and returns how it went:
/// kOptimal (reason "soft terminal box" when kAuto fell back to the soft box) with `prediction` filled, else
/// the last solve's failure (kTimeLimit when no time was left for a solve).
model::SolveInfo SolveLinkMpcStep(LinkMpcProblem& problem, const LinkMpcOptions& options,
                                  LinkMpcPrediction* prediction);

class LinkMpc : public model::Controller {
 public:
  /// Computes the terminal ingredients and builds the LP. `model` must outlive the controller. Throws
  /// core::InputError when `options.Validate()` fails.
  LinkMpc(const model::LinkModel& model, const LinkMpcOptions& options);

  std::string name() const override { return "mpc"; }
  network::View view() const override { return network::View::kLink; }
  /// (4.10) from the observed x(k) and u(k−1 … k−d). A failed solve gives its status and no inputs (the
  /// engine falls back).
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

  const LinkMpcOptions& options() const { return options_; }
  const LinkTerminalDesign& terminal() const { return terminal_; }
  const LinkMpcProblem& problem() const { return *problem_; }
  const LinkMpcPrediction& last_prediction() const { return prediction_; }

 private:
  const model::LinkModel& model_;
  LinkMpcOptions options_;
  model::LinkCost cost_;
  LinkTerminalDesign terminal_;
  std::unique_ptr<LinkMpcProblem> problem_;
  LinkMpcPrediction prediction_;
};

namespace internal {
/// The terminal part of the LP's constraints from a design (nothing when infeasible or cost off).
void ApplyTerminal(const LinkTerminalDesign& design, const LinkMpcOptions& options,
                   const Eigen::VectorXd& inverse_box, LinkMpcConstraints* constraints);
/// past[τ − 1] = u(k − τ), τ = 1 … d, from an observation (missing lags are zero).
std::vector<Eigen::VectorXd> HistoryOf(const model::LinkModel& model, const model::Observation& observation);
}  // namespace internal

}  // namespace bagflow::mpc
