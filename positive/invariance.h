#pragma once
/// \file
/// Robustly positively invariant boxes and L∞-optimal constrained state feedback for discrete-time linear
/// positive systems (thesis §4.3, App. 4.A), all by LP over generic sparse matrices:
///     x⁺ = A x + B₁ ω + B₂ u,   z = C x + D₁₁ ω + D₁₂ u                                   (4.3)
/// with ω ∈ W = {‖Ω⁻¹ω‖∞ ≤ 1}, Ω = diag(ω_M), boxes X = {‖P⁻¹x‖∞ ≤ 1}, P = diag(p).
///  - AnalyzeBox: Prop 4.1 (and Prop 4.7 (i) for a contraction factor λ) for the autonomous system.
///  - SynthesizeFeedback: Thm 4.2's LP (4.6) with the vertex constraints (4.6e), its two reduced forms, the
///    soft forms (4.7) and (4.8), options Y₂ = 0 and a minimum box; K* = Y P⁻¹.
///  - VerifyClosedLoop: the checks every result carries, recomputed from K and p after the solve.
/// Strict inequalities of the thesis ("< 0", "p > 0", "γ > 0") are imposed with a margin ε: "≤ −ε".
/// See docs/positive-lps.md.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "solvers/lp_backend.h"

namespace bagflow::positive {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// The matrices of (4.3). Sizes: a n×n, b1 n×n_w, b2 n×n_u, c n_z×n, d11 n_z×n_w, d12 n_z×n_u. b2 and d12 may
/// be empty (0 columns) for the autonomous system (4.1); d11 and d12 may be left empty (resized to zero).
struct PositiveSystem {
  SparseMatrix a, b1, b2, c, d11, d12;

  int n() const { return static_cast<int>(a.rows()); }
  int num_disturbances() const { return static_cast<int>(b1.cols()); }
  int num_inputs() const { return static_cast<int>(b2.cols()); }
  int num_outputs() const { return static_cast<int>(c.rows()); }
  /// Resizes empty d11 / d12 to zero matrices of the right size.
  void FillZeroFeedthrough();
  /// "" when the sizes agree and B₁ ≥ 0, D₁₁ ≥ 0 (4.3), else the first rule broken, with the value.
  std::string Validate() const;
};

/// (4.5c)/(4.6d): the smallest box containing X₀ = conv of the columns of `vertices` (n × r, one vertex a
/// column): p_min,i = max_j |vertices(i, j)|. (The thesis writes X₀ = conv(Mᵀ) with the vertices as rows of
/// M; M = I gives p_min = 1.)
Eigen::VectorXd MinimumBoxFromVertices(const Eigen::MatrixXd& vertices);

/// Prop 4.1 / Prop 4.7 (i) for the autonomous positive system (4.1) (B₂, D₁₂ ignored).
struct BoxAnalysis {
  bool positive = false;      ///< A, B₁, C, D₁₁ ≥ 0
  double max_residual = 0.0;  ///< max_i ((A − λI)p + B₁ω_M)_i; invariant (contractive) iff < 0 (4.5a)
  bool invariant = false;     ///< max_residual < 0
  bool contains_initial = false;  ///< p ≥ p_min (4.5c); true when p_min is empty
  /// ‖Cp + D₁₁ω_M‖∞: the exact ‖z‖_{L∞,W,X} when the box is invariant (App. 4.A, (4.54)); reached with
  /// x₀ = p and ω ≡ ω_M at t = 0.
  double output_bound = 0.0;
};
/// Throws core::InputError when sizes disagree (p: n, ω_M: n_w, p_min: n or empty).
BoxAnalysis AnalyzeBox(const PositiveSystem& system, const Eigen::VectorXd& p,
                       const Eigen::VectorXd& omega_max, double lambda = 1.0,
                       const Eigen::VectorXd& p_min = {});

/// How the control set U = {‖U⁻¹u‖∞ ≤ 1} enters (thesis §4.3.3, §4.3.4).
enum class ControlConstraint {
  kVertex,  ///< (4.6e): [Y₁ Y₂] S ≤ U 1 at all 2ⁿ vertices (exact for Y₁∘Y₂ = 0); n ≤ max_vertex_states
  kRowSum,      ///< first reduced form: [Y₁ Y₂] 1₂ₙ ≤ U 1 (n_u inequalities)
  kColumnNorm,  ///< second reduced form: Y = Y₁ − Y₂ free, Σᵢ ‖U⁻¹Y_{:,i}‖∞ ≤ 1
  kSoftVertex,  ///< (4.7): min γ + c_r r, [Y₁ Y₂] S ≤ r 1 at all vertices (no hard U)
  kSoftColumn,  ///< (4.8): min γ + c_r 1ᵀr, −r_i ≤ Y_{k,i} ≤ r_i (no hard U)
};
std::string_view ToString(ControlConstraint constraint);

/// Options of SynthesizeFeedback.
struct FeedbackOptions {
  ControlConstraint control = ControlConstraint::kRowSum;
  /// u_M (n_u entries > 0) for the hard forms; ignored by the soft forms.
  Eigen::VectorXd control_budget;
  double soft_weight = 1.0;  ///< c_r of (4.7), (4.8)
  bool y2_zero = false;      ///< Y₂ = 0: Y ≥ 0, hence K ≥ 0
  Eigen::VectorXd min_box;   ///< p_min of (4.6d) (n entries ≥ 0), e.g. MinimumBoxFromVertices; empty: none
  double strict_margin = 1e-6;  ///< ε of the strict inequalities
  int max_vertex_states = 14;   ///< kVertex / kSoftVertex refuse n above this (2ⁿ n_u rows)
  /// Y₂ = 0 only: drop the entries Y_{k,j} that A P + B₂ Y ≥ 0 forces to zero (a row i with A_ij = 0 whose
  /// B₂ entries are all ≤ 0 and B₂_ik < 0). Exact, and what makes ~1000-state systems small.
  bool presolve_gain_pattern = true;
  double verify_tol = 1e-7;  ///< tolerance of the ≥ 0 / ≤ checks of the verification (absolute)
  solvers::LpSolveOptions lp{.algorithm = solvers::LpAlgorithm::kAutomatic};
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// Size and time of one LP.
struct LpStats {
  int rows = 0;
  int cols = 0;
  long nonzeros = 0;
  double build_ms = 0.0;
  double solve_ms = 0.0;
  int iterations = 0;
  solvers::ModelStatus status = solvers::ModelStatus::kNotSolved;
  std::string message;  ///< the backend's message when not optimal
};

/// The checks recomputed from (K, p) after a solve (Prop 4.1 applied to the closed loop (4.4)).
struct ClosedLoopCheck {
  double lambda = 1.0;
  double min_closed_loop_entry = 0.0;  ///< min entry of A + B₂K (≥ −tol: positive)
  double min_output_entry = 0.0;       ///< min entry of C + D₁₂K (≥ −tol)
  double max_residual = 0.0;           ///< max_i ((A + B₂K − λI)p + B₁ω_M)_i (< 0: invariant)
  /// Kx over the box: max_k (|K|p)_k / u_M,k for the symmetric box |x| ≤ p (NaN without a budget), and
  /// the range of Kx over 0 ≤ x ≤ p: [min_k (K⁻p)_k, max_k (K⁺p − upper)_k] (upper = u_M or the rows' bound).
  double control_ratio = std::numeric_limits<double>::quiet_NaN();
  double min_control_on_box = 0.0;
  double max_control_excess = 0.0;  ///< max_k ((G K)⁺ p − bound)_k; ≤ tol when Kx ∈ U
  double output_bound = 0.0;        ///< ‖(C + D₁₂K)p + D₁₁ω_M‖∞
  double gamma = std::numeric_limits<double>::quiet_NaN();  ///< the LP's γ (NaN when none)
  bool positive = false, invariant = false, control_ok = false, bound_ok = false;
  bool passed() const { return positive && invariant && control_ok && bound_ok; }
  /// One line per check, "A + B2 K >= 0: min entry 0 ... ok".
  std::vector<std::string> Lines() const;
};

/// Recomputes the checks. `budget` u_M (n_u, or empty: no control check) bounds |Kx| on the symmetric box;
/// when `control_rows` (m × n_u) is given, the check is instead (G K)⁺ p ≤ `budget` (m) and K⁻p = 0-ish, i.e.
/// 0 ≤ G K x ≤ bound on 0 ≤ x ≤ p. `gamma` NaN: the bound check is skipped (passes).
ClosedLoopCheck VerifyClosedLoop(const PositiveSystem& system, const SparseMatrix& k,
                                 const Eigen::VectorXd& p, const Eigen::VectorXd& omega_max, double lambda,
                                 const Eigen::VectorXd& budget, double gamma, double tol,
                                 const SparseMatrix& control_rows = {});

/// The outcome of SynthesizeFeedback. feasible() false: `lp.status` says why (infeasible is a value).
struct FeedbackResult {
  ControlConstraint control = ControlConstraint::kRowSum;
  double gamma = std::numeric_limits<double>::quiet_NaN();  ///< the bound on ‖z‖_{L∞,W,X}
  Eigen::VectorXd p;                                        ///< the box (n)
  SparseMatrix y;                                           ///< Y = Y₁ − Y₂ (n_u × n)
  SparseMatrix k;                                           ///< K* = Y P⁻¹ (n_u × n)
  double soft_r = 0.0;   ///< (4.7)'s r, or 1ᵀr of (4.8): the bound on ‖u‖_{L∞}; 0 for hard forms
  int gain_entries = 0;  ///< free entries of Y in the LP (after the presolve)
  LpStats lp;
  ClosedLoopCheck verification;  ///< computed after the solve (only when feasible)
  bool feasible() const { return lp.status == solvers::ModelStatus::kOptimal; }
};

/// Solves Thm 4.2's LP (or (4.7)/(4.8)) for γ, p, Y: min γ (+ c_r r) s.t. (4.6b)–(4.6d) and the chosen
/// control constraint; (4.6b) is imposed only on the structural nonzeros of A P + B₂ Y and C P + D₁₂ Y whose
/// sign is not already implied. Throws core::InputError for invalid system, sizes or options (n above
/// max_vertex_states for the vertex forms); an infeasible LP is returned, not thrown.
FeedbackResult SynthesizeFeedback(const PositiveSystem& system, const Eigen::VectorXd& omega_max,
                                  const FeedbackOptions& options);

namespace internal {
/// The free entries of Y (n_u × n pattern, value 1): all, or after the Y₂ = 0 presolve of FeedbackOptions.
SparseMatrix GainPattern(const PositiveSystem& system, bool presolve);
/// Max of a vector, −∞ when empty.
double MaxOrMinusInf(const Eigen::VectorXd& v);
}  // namespace internal

}  // namespace bagflow::positive
