#pragma once
/// \file
/// Does the reachable set contain a prescribed set (thesis §5.6)? Target reachability of a cone
/// C_obj = cone([p_1 … p_m]) or a polytope C_obj = conv([p_1 … p_m]) (Prop. 5.17: it suffices to check the
/// p_i), each p_i by LP (5.30) (Prop. 5.19) with the input sequence that steers the origin to it, and Prop.
/// 5.18's enumeration of simplicial subcones as an independent check for small N and n. Also reachability of
/// a state from a nonzero initial state with several inputs (Example 1).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "positive/cone.h"
#include "positive/reachability.h"

namespace bagflow::positive {

enum class TargetKind {
  kCone,     ///< C_obj = cone([p_1 … p_m]): the p_i are generators (rays)
  kPolytope  ///< C_obj = conv([p_1 … p_m]): the p_i are vertices
};
std::string_view ToString(TargetKind kind);

/// One target vector p.
struct TargetResult {
  Eigen::VectorXd target;           ///< p
  bool reachable = false;           ///< p ∈ Reachset_N, N the horizon
  int min_steps = 0;                ///< least k with p ∈ Reachset_k (when reachable)
  Eigen::VectorXd inputs;           ///< u(0) … u(min_steps−1) ≥ 0 with x(min_steps) = p from x(0) = 0;
                                    ///< the (5.30) solution on conmat_{min_steps}, reversed by (5.8)
  Eigen::VectorXd lp_coefficients;  ///< x ≥ 0 of LP (5.30) with M = conmat_N: M x = p (empty when
                                    ///< not reachable); x_i multiplies A^i b
  std::optional<bool> in_reachset_inf;  ///< p ∈ cone([conmat_N A_f,0 b … A_f,h−1 b]) ⊆ Reachset_∞
                                        ///< (irreducible A only); exact once k_vert^∞ ≤ N is known
  std::optional<SimplicialEnumeration> simplicial;  ///< Prop. 5.18 on M = conmat_N, when small enough
  std::string status;                               ///< one line: what is known about p
};

/// The answer for a whole target set (Prop. 5.17).
struct TargetReport {
  TargetKind kind = TargetKind::kCone;
  int horizon = 0;  ///< N: k_vert when found (then Reachset_N = Reachset_f), else max_steps
  bool horizon_is_vertex_number = false;
  std::vector<TargetResult> targets;
  bool reachable_in_finite_time = false;  ///< every p_i ∈ Reachset_N (Prop. 5.17 (a))
  int steps_for_set = 0;          ///< max_i min_steps: every point of C_obj is reachable in this many steps
  bool almost_reachable = false;  ///< Prop. 5.17 (b): every p_i ∈ Reachset_∞, some p_i ∉ Reachset_f (exact)
  std::string verdict;            ///< one line for the set
  std::vector<std::string> warnings;  ///< Prop. 5.18's enumeration disagreeing with LP (5.30)
};

/// Checks the targets (the columns of `targets`, each in R₊^n) against the reachable sets of (A, b) analysed
/// in `report` (same A, b). Throws core::InputError when a target has the wrong size or a negative entry.
TargetReport AnalyzeTargets(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                            const ReachabilityReport& report, const Eigen::MatrixXd& targets,
                            TargetKind kind);

/// Reachability of `target` from x(0) = x0 for x(t+1) = A x(t) + B u(t), u(t) ∈ R₊^m: the least k ≤ max_steps
/// with target − A^k x0 ∈ cone([B AB … A^{k−1}B]) (from (5.5)).
struct StateReachability {
  bool reachable = false;
  int steps = 0;           ///< least k (when reachable)
  Eigen::MatrixXd inputs;  ///< m × steps: column t is u(t)
};

/// Example 1's question. Throws core::InputError unless A is square, B has A's row count and x0, target have
/// n entries.
StateReachability ReachFromState(const Eigen::MatrixXd& a, const Eigen::MatrixXd& input_matrix,
                                 const Eigen::VectorXd& x0, const Eigen::VectorXd& target, int max_steps,
                                 const ConeLpOptions& options);

}  // namespace bagflow::positive
