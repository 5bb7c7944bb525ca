#pragma once
/// \file
/// Polyhedral cones cone(M) = {M x | x ≥ 0} ⊆ R₊^n given by generators (the columns of M), decided by LP:
/// membership with the minimum-1-norm combination of LP (5.30) (Prop. 5.19), pruning to the extreme rays, and
/// Prop. 5.18's enumeration of simplicial subcones for small sizes. Generic matrices; the LP runs on the
/// solvers::LpBackend interface (Clp).
///
/// Scaling: columns of A^k b grow like ρ^k, so every LP sees the columns of M and the point p scaled to unit
/// ∞-norm; results are mapped back to the original scale.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "solvers/lp_backend.h"

namespace bagflow::positive {

/// Tolerances and LP settings of the cone LPs.
struct ConeLpOptions {
  /// p ∈ cone(M) when ‖M̂x̂ − p̂‖₁ ≤ membership_tol at the LP's least-residual x̂ ≥ 0 (recomputed in double
  /// precision from the returned point), with M̂'s columns and p̂ scaled to unit ∞-norm. Exact memberships
  /// give residuals ~1e-15; a generator sequence converging to a limit ray (a non-polyhedral cone) gives
  /// residuals that shrink geometrically with k, so a looser tolerance turns into false memberships at
  /// smaller k (docs/reachability.md).
  double membership_tol = 1e-9;
  /// Passed to every LP solve; tolerances tighter than the backend defaults because membership_tol is small.
  solvers::LpSolveOptions lp{.primal_tolerance = 1e-10, .dual_tolerance = 1e-10};
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

enum class ConeObjective {
  kFeasibility,  ///< any x ≥ 0 with M x ≈ p
  kMinOneNorm    ///< LP (5.30): the x ≥ 0 with M x ≈ p minimising 1ᵀx (original scale)
};

/// The answer to "is p ∈ cone(M)?".
struct ConeCombination {
  bool lp_ok = false;            ///< every LP reached optimality (else see lp_status; member is false)
  bool member = false;           ///< p ∈ cone(M) up to membership_tol
  double residual = 0.0;         ///< ‖M̂x̂ − p̂‖₁ at the least-residual x̂ (see membership_tol)
  Eigen::VectorXd coefficients;  ///< x ≥ 0 (one per column of M, original scale) with M x ≈ p; empty when
                                 ///< not a member
  std::string lp_status;         ///< the backend's status when !lp_ok
};

/// Decides p ∈ cone(M) for M ∈ R^{n×N}, p ∈ R^n (two LPs: the least residual, then, for kMinOneNorm, (5.30)
/// within that residual). Zero columns of M get coefficient 0; p = 0 is always a member with x = 0.
ConeCombination FindConeCombination(const Eigen::MatrixXd& generators, const Eigen::VectorXd& p,
                                    const ConeLpOptions& options,
                                    ConeObjective objective = ConeObjective::kFeasibility);

/// Indices (ascending) of the columns of M that generate the extreme rays of cone(M): zero columns and every
/// column in the cone of the others are removed, one at a time from the last column to the first, so of
/// parallel columns the first is kept. Columns whose LP fails are kept (conservative).
std::vector<int> ExtremeGeneratorIndices(const Eigen::MatrixXd& generators, const ConeLpOptions& options);

/// Prop. 5.18: the solutions x = I_J (M I_J)⁻¹ p ≥ 0 over the n-subsets J of the N columns with M I_J
/// nonsingular — the vertices of {x ≥ 0 | M x = p} (Remark 7).
struct SimplicialEnumeration {
  bool ran = false;                        ///< false when M has rank < n or C(N, n) > max_subsets
  std::string reason;                      ///< why it did not run
  long subsets = 0;                        ///< C(N, n) subsets examined
  std::vector<Eigen::VectorXd> solutions;  ///< X^i of (5.29), distinct, original scale
  double min_one_norm = 0.0;  ///< min 1ᵀx over the solutions (= LP (5.30)'s optimum); 0 when none
};

/// Enumerates Prop. 5.18's simplicial subcones containing p. A subset counts when its scaled columns have
/// reciprocal condition number > 1e-12 and its solution is ≥ −tol (scaled); tol = options.membership_tol.
SimplicialEnumeration EnumerateSimplicialSolutions(const Eigen::MatrixXd& generators,
                                                   const Eigen::VectorXd& p, const ConeLpOptions& options,
                                                   long max_subsets);

}  // namespace bagflow::positive
