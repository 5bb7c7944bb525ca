#pragma once
/// \file
/// Terminal ingredients for (tube-based) MPC (thesis §4.4.3, Prop 4.5 / 4.6) over a terminal phase in which
/// the nominal demand is zero (docs/design.md, "Positive systems and tube MPC"): ω̄ = 0, so (4.24e) holds
/// with ū = 0 and the T-periodic family collapses to one set of inequalities in p, Y, r:
///     p > 0, A P + B₂Y ≥ 0, C P + D₁₂Y ≥ 0                                  (4.24a, b, f)
///     ((A − λI)P + B₂Y) 1 + B₁ω_M < 0                                         (4.24c)
///     0 ≤ Y 1,  G Y 1 ≤ u_max − G ū                                           (4.24d), G = I or rows
///     r > 0,  (1 − λ) r ≥ ‖q_z‖ 1ᵀC P 1 + (‖q_z‖ 1ᵀD₁₂ + ‖q_u‖ 1ᵀ) Y 1          (4.24g, h)
/// The thesis states a feasibility problem; here two LPs on one backend choose a solution: first the
/// largest box scale s with p ≥ s·shape (p ≤ box_upper), then, with s held, the least r. Y ≥ 0 (so that
/// 0 ≤ Kx ≤ u_max − ū on the whole box 0 ≤ x ≤ p, which (4.24d) alone does not give for a mixed-sign Y).
/// X_f = {‖P⁻¹x‖∞ ≤ 1}, V_f(x) = r‖P⁻¹x‖∞, terminal law u = ū + K x with K = Y P⁻¹.

#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "positive/invariance.h"

namespace bagflow::positive {

struct TerminalOptions {
  double lambda = 0.99;  ///< the contraction factor λ ∈ [0, 1)
  /// G (m × n_u): the rows on which the input bound acts; empty: G = I (m = n_u).
  SparseMatrix control_rows;
  /// u_max − G ū (m entries > 0); required.
  Eigen::VectorXd control_upper;
  Eigen::VectorXd box_shape;  ///< p ≥ s·shape (n entries ≥ 0); empty: 1
  Eigen::VectorXd box_upper;  ///< p ≤ box_upper (n entries > 0), e.g. x_max so that X_f ⊆ X; empty: none
  double output_weight_max = 1.0;  ///< ‖q_z‖_{L∞} ≥ 0
  double input_weight_max = 1.0;   ///< ‖q_u‖_{L∞} ≥ 0
  double strict_margin = 1e-6;     ///< ε of the strict inequalities
  /// Hold the box scale at this s (p ≥ s·shape) and only minimise r; NaN: maximise s first.
  double fixed_box_scale = std::numeric_limits<double>::quiet_NaN();
  /// Relative give on the box scale s when the second LP minimises r (s ≥ (1 − this)·s*).
  double scale_give = 1e-6;
  bool presolve_gain_pattern = true;  ///< as FeedbackOptions (Y ≥ 0 here)
  double verify_tol = 1e-7;
  solvers::LpSolveOptions lp{.algorithm = solvers::LpAlgorithm::kAutomatic};
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct TerminalResult {
  double lambda = 0.99;
  Eigen::VectorXd p;                                    ///< the terminal box p_f (n)
  SparseMatrix y;                                       ///< Y (n_u × n), ≥ 0
  SparseMatrix k;                                       ///< K = Y P⁻¹
  Eigen::VectorXd u_bar;                                ///< ū (n_u): zero in a phase without nominal demand
  double r = std::numeric_limits<double>::quiet_NaN();  ///< terminal-cost weight
  double r_required =
      std::numeric_limits<double>::quiet_NaN();  ///< the right side of (4.24h) / (1 − λ), recomputed
  double box_scale = std::numeric_limits<double>::quiet_NaN();  ///< s: p ≥ s·shape
  int gain_entries = 0;
  LpStats lp;                    ///< sizes; solve_ms and iterations summed over both solves
  ClosedLoopCheck verification;  ///< with λ, G and u_max − Gū (only when feasible)
  bool feasible() const { return lp.status == solvers::ModelStatus::kOptimal; }
  bool passed() const { return feasible() && verification.passed() && r >= r_required * (1 - 1e-9); }
};

/// Solves the two LPs above. Throws core::InputError for invalid system, sizes or options; an infeasible
/// LP is returned (feasible() false), not thrown.
TerminalResult ComputeTerminalSet(const PositiveSystem& system, const Eigen::VectorXd& omega_max,
                                  const TerminalOptions& options);

}  // namespace bagflow::positive
