#pragma once
/// \file
/// Reachability from the origin of the single-input linear positive system
///     x(t+1) = A x(t) + b u(t),  x(0) = 0,  u(t) ≥ 0,  A ∈ R₊^{n×n}, b ∈ R₊^n     (thesis (5.9))
/// whose k-step reachable set is Reachset_k = cone(conmat_k(A, b)) = cone([b Ab … A^{k−1}b]) (5.13),
/// Reachset_f = ∪_k Reachset_k (5.14) and Reachset_∞ its closure (5.15).
///
/// AnalyzeReachability decides whether Reachset_f and Reachset_∞ are polyhedral, and says which condition
/// decided: Thm 5.15 (c) / Thm 5.13 (c) with the corrected C4 of Thm 5.26 (App. 5.B) when A is irreducible
/// and rank conmat_n(A, b) = n (the thesis' standing assumptions), Thm 5.16 when b lies in the cone of the
/// Frobenius eigenvectors, and otherwise Thm 5.26 applied to the A-annihilator of b (see
/// docs/reachability.md). Where a vertex number can exist, LPs search it (k_vert of (5.26), k_vert^∞ of
/// (5.17)) and a positive recursion A^m = Σ γ_i A^i (Def. 5.11) up to a bound; what the searches could not
/// confirm is reported as a warning.

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "positive/cone.h"
#include "positive/spectrum.h"

namespace bagflow::positive {

/// Options of a reachability analysis; every tolerance is reported with the result.
struct ReachabilityOptions {
  SpectralOptions spectral;  ///< tolerances of the spectral tests
  ConeLpOptions cone;        ///< LP membership tolerance and LP settings
  /// N: bound of the k_vert, k_vert^∞ and positive-recursion searches, and the target horizon when k_vert is
  /// not found (the thesis knows no a-priori bound, §5.6).
  int max_steps = 30;
  /// rank conmat_n(A, b): singular values ≤ rank_tol·σ_max of the column-scaled matrix count as zero.
  double rank_tol = 1e-9;
  /// Prop. 5.18's enumeration of simplicial subcones runs only when C(N, n) ≤ this.
  long max_simplicial_subsets = 5000;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// b, Ab, …, A^{k−1}b as unit-∞-norm directions and norms (A^k b grows like ρ^k).
struct KrylovSequence {
  Eigen::MatrixXd directions;  ///< n × k: A^i b / ‖A^i b‖∞ (zero once A^i b = 0)
  Eigen::VectorXd norms;       ///< ‖A^i b‖∞
  /// conmat_k(A, b) of (5.16) in the original scale; precondition k ≤ directions.cols().
  Eigen::MatrixXd Conmat(int k) const;
};

/// The first k powers. Throws core::InputError when ‖A^i b‖ overflows (lower the step bound).
KrylovSequence ComputeKrylovSequence(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int k);

enum class Polyhedrality { kPolyhedral, kNotPolyhedral, kUndetermined };
std::string_view ToString(Polyhedrality polyhedrality);

/// The verdict on one reachable set.
struct ReachsetVerdict {
  Polyhedrality polyhedrality = Polyhedrality::kUndetermined;
  std::string decided_by;            ///< the theorem and condition that decided, with the deciding eigenvalue
  std::optional<int> vertex_number;  ///< k_vert (Reachset_f) or k_vert^∞ (Reachset_∞), when found ≤ max_steps
  std::string search;                ///< what the LP search of the vertex number found
  /// At the vertex number k: ‖A^k b/‖A^k b‖∞ − its limit direction‖∞ (A_f,(k mod h) b for irreducible A, else
  /// the previous direction). When this is ≲ 1e4·membership_tol the LP cannot tell "in the cone" from "close
  /// to it" and a warning says so. NaN when no vertex number was found.
  double limit_distance = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> extreme_powers;  ///< i with A^i b an extreme ray of cone(M) (see generator_steps)
  std::vector<int> extreme_limits;  ///< j with A_f,j b an extreme ray (Reachset_∞ only)
  int generator_steps = 0;          ///< M = conmat_K (plus A_f b for Reachset_∞), K = vertex number or N
};

/// Thm 5.13 (c1)–(c4) on spec(A₂) = σ⁻(A), evaluated as (C1)–(C4) of Thm 5.26 on p_{A₂}.
struct Theorem513Check {
  bool applicable = false;         ///< A irreducible and rank conmat_n = n
  RecursionConditions conditions;  ///< with d of Thm 5.26 (one d for all peripheral roots of A₂)
  int lemma523_m = 0;     ///< M of Lemma 5.23: Mh = lcm(h, orders of σ^ρ(A₂)/ρ(A₂)); 0 when unused
  bool thesis_c4 = true;  ///< (c4) as printed, with Mh; equals conditions.c4 in exact arithmetic
};

/// A positive recursion A^m = Σ_{i<m} γ_i A^i, γ ≥ 0 (Def. 5.11).
struct PositiveRecursion {
  int degree = 0;                  ///< m
  Eigen::VectorXd coefficients;    ///< γ_0 … γ_{m−1} ≥ 0
  double relative_residual = 0.0;  ///< ‖A^m − Σ γ_i A^i‖_F / ‖A^m‖_F
};

/// The least-degree positive recursion of A with m ≤ max_degree, by one LP per m (membership of A^m in
/// cone(I, A, …, A^{m−1}) in R^{n²}, then (5.30)-style least 1ᵀγ), or nullopt.
std::optional<PositiveRecursion> FindPositiveRecursion(const Eigen::MatrixXd& a, int max_degree,
                                                       const ConeLpOptions& options);

/// Everything AnalyzeReachability finds.
struct ReachabilityReport {
  ReachabilityOptions options;  ///< the options used (tolerances are part of the answer)
  int n = 0;
  CyclicStructure cyclic;
  SpectralPartition spectrum;
  int conmat_rank = 0;                      ///< rank conmat_n(A, b)
  bool full_rank = false;                   ///< conmat_rank == n, the thesis' standing assumption
  Eigen::MatrixXd frobenius_vectors;        ///< v_f,j (n × h, unit ∞-norm); empty when A is reducible
  Eigen::MatrixXd limit_generators;         ///< A_f,j b (n × h, unit ∞-norm); empty when A is reducible
  std::optional<bool> b_in_frobenius_cone;  ///< Thm 5.16's premise b ∈ cone(v_f,0 … v_f,h−1)
  std::optional<Complex> a2_positive_eigenvalue;  ///< Thm 5.15 (c): the largest positive λ ∈ spec(A₂)
  Theorem513Check thm513;
  std::vector<Complex> annihilator_roots;      ///< roots of the A-annihilator of b (= spec A when full rank)
  RecursionConditions annihilator_conditions;  ///< Thm 5.26 (C) on those roots: ⇔ Reachset_f polyhedral
  ReachsetVerdict finite;                      ///< Reachset_f
  ReachsetVerdict infinite;                    ///< Reachset_∞
  std::optional<PositiveRecursion> recursion;  ///< least-degree positive recursion of A, when found
  std::string recursion_note;                  ///< how the recursion was found or ruled out
  std::vector<std::string> warnings;           ///< disagreements between tests, tolerance doubts
};

/// Analyses (A, b). Throws core::InputError when A is not square or has a negative entry, b has the wrong
/// size, a negative entry or is zero, or the options are invalid.
ReachabilityReport AnalyzeReachability(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                       const ReachabilityOptions& options = {});

}  // namespace bagflow::positive
