#pragma once
/// \file
/// The sparse LP of the link-view MPCs (thesis (4.10), (4.21); docs/tube-mpc.md) over a fixed horizon N on
/// the compact form of the link-density model (model/link_model.h): built once, then per control step only
/// the column bounds (the base x(0) and the input history), the right-hand sides (forecast demand) and the
/// costs (the time-varying reference weights) change, and Clp re-solves warm. One LP serves MPC, TB-MPC and
/// TB-MPC with optimised tube base: the tube's tightening is fixed at construction, the base is a column
/// range (a point for MPC and TB-MPC, the box x − p ≤ v ≤ x for (4.21)). docs/tube-mpc.md has the layout.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/link_cost.h"
#include "model/link_model.h"
#include "solvers/lp_backend.h"

namespace bagflow::mpc {

/// Constraint data fixed for the controller's life, in model units (carts, bags, carts/s).
struct LinkMpcConstraints {
  Eigen::VectorXd x_lower;  ///< n: x(j) ≥ this for j = 1 … N (hard)
  /// n: a soft lower bound, x(j) + r(j) ≥ reserve for j = 1 … N, each unit of r costing reserve_cost per
  /// step (0: none). TB-MPC keeps empties in reserve on the source links this way.
  Eigen::VectorXd reserve;
  double reserve_cost = 0.0;
  Eigen::VectorXd x_upper;        ///< n: x(j) ≤ this for j = 1 … N ((4.10c) x_max, or x_max − p)
  Eigen::VectorXd outflow_upper;  ///< rows of G: G u(j) ≤ this ((4.43)–(4.45) u_max, or u_max − G K p)
  Eigen::VectorXd occupancy_upper;  ///< per LinkMpcProblem::occupancy_links(): the plant's room rule
  /// Terminal box over the augmented state ξ(N) = [x(N); u(N−1); …; u(N−d)]: ξ_a(N) · inverse_box(a) ≤ s_f,
  /// with V_f = r·s_f = r‖P_f⁻¹ξ(N)‖∞ (Prop 4.5/4.6); entries 0 are outside the box (n + n_d entries).
  Eigen::VectorXd terminal_inverse_box;
  double terminal_cost = 0.0;  ///< r
  /// Cost per unit of s_f above 1 when the box is soft (penalised slack, docs/tube-mpc.md).
  double terminal_slack_cost = 0.0;
};

/// Links with an occupancy row, in link order: every link with inflows, origin links aside (their inflow is
/// demand, which the LP cannot hold back).
std::vector<int> OccupancyLinks(const model::LinkModel& model);

/// The nominal constraints of (4.10c) for a model: x in [0, x_max], G u ≤ u_max, the plant's room, no
/// terminal box.
LinkMpcConstraints NominalLinkConstraints(const model::LinkModel& model);

/// A solution read back in model terms.
struct LinkMpcSolution {
  std::vector<Eigen::VectorXd> states;   ///< x(j), j = 0 … N (states[0] = the base v)
  std::vector<Eigen::VectorXd> inputs;   ///< u(j), j = 0 … N − 1, carts/s, clamped at 0
  std::vector<Eigen::VectorXd> history;  ///< the base's past inputs u(−τ), τ = 1 … d (history[τ − 1])
  double terminal_level = 0.0;           ///< s_f = ‖P_f⁻¹ξ(N)‖∞ (at the optimum)
  double objective = 0.0;                ///< the predicted cost (4.10b) with V_f and any slack cost
};

/// The LP, its layout and its updates. Not thread-safe.
class LinkMpcProblem {
 public:
  /// `model` and `cost` must outlive the problem. Throws core::InputError when sizes disagree.
  LinkMpcProblem(const model::LinkModel& model, const model::LinkCost& cost, int horizon_steps,
                 const LinkMpcConstraints& constraints);

  int horizon_steps() const { return horizon_; }
  int num_rows() const { return backend_->num_rows(); }
  int num_cols() const { return backend_->num_cols(); }
  /// OccupancyLinks(model), the order of LinkMpcConstraints::occupancy_upper.
  const std::vector<int>& occupancy_links() const { return occupancy_links_; }

  /// Per control step: the base ranges (x(0) in [x0_lower, x0_upper]; past input u(−τ) in
  /// [history_lower[τ − 1], history_upper[τ − 1]], τ = 1 … d), the forecast demand (bags/s; missing steps
  /// count as zero) and the weights at `step` + j. `base_cost` (n + n_d entries over ξ(0), or empty) is a
  /// cost on the base's columns, for a base that is a decision ((4.21)).
  void SetStep(int step, const Eigen::VectorXd& x0_lower, const Eigen::VectorXd& x0_upper,
               const std::vector<Eigen::VectorXd>& history_lower,
               const std::vector<Eigen::VectorXd>& history_upper, const model::Forecast& forecast,
               const Eigen::VectorXd& base_cost = {});
  /// Hard terminal box (s_f ≤ 1) or soft (s_f − 1 penalised).
  void SetTerminalHard(bool hard);

  solvers::SolveResult Solve(const solvers::LpSolveOptions& options) { return backend_->Solve(options); }
  void ResetBasis() { backend_->ResetBasis(); }
  LinkMpcSolution Extract(const solvers::SolveResult& result) const;

  /// Column of u_i(j), j = 0 … N − 1; of x_s(j), j = 0 … N; of the past input u_i(−τ), τ = 1 … d.
  int InputCol(int input, int j) const { return u0_ + j * m_ + input; }
  int StateCol(int state, int j) const { return x0_ + j * n_ + state; }
  int HistoryCol(int input, int tau) const { return h0_ + (tau - 1) * m_ + input; }
  /// Column of u_i(j) for any j ≥ −d: an input variable or a history variable.
  int InputOrHistoryCol(int input, int j) const {
    return j >= 0 ? InputCol(input, j) : HistoryCol(input, -j);
  }

 private:
  class Builder;

  const model::LinkModel& model_;
  const model::LinkCost& cost_;
  int horizon_;
  int n_ = 0, m_ = 0, d_ = 0;
  int u0_ = 0, h0_ = 0, x0_ = 0, sf_col_ = 0, slack_col_ = 0, r0_ = 0;
  std::vector<int> reserve_states_;  ///< states with a reserve; their slack r_s(j) at r0_ + (j−1)·size + i
  std::vector<int> occupancy_links_;
  std::unique_ptr<solvers::LpBackend> backend_;
  Eigen::VectorXd col_lower_, col_upper_;  ///< as last set
  double terminal_cost_ = 0.0, slack_cost_ = 0.0, reserve_cost_ = 0.0;
};

}  // namespace bagflow::mpc
