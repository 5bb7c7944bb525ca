#include "positive/targets.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::positive {
namespace {

/// What the analysis of one target needs besides the target.
struct TargetContext {
  const ReachabilityReport& report;
  const KrylovSequence& krylov;
  int horizon = 0;
  bool horizon_exact = false;  ///< Reachset_N = Reachset_f
  bool inf_exact = false;      ///< cone([conmat_N A_f b]) = Reachset_∞ (or Reachset_∞ = Reachset_N)
};

/// Least k with p ∈ Reachset_k and the inputs of (5.30) on conmat_k; precondition p ∈ Reachset_N.
void FindMinimalSteps(const TargetContext& ctx, TargetResult& result) {
  const ConeLpOptions& cone = ctx.report.options.cone;
  for (int k = 1; k <= ctx.horizon; ++k) {
    const ConeCombination combo =
        FindConeCombination(ctx.krylov.Conmat(k), result.target, cone, ConeObjective::kMinOneNorm);
    if (!combo.lp_ok || !combo.member) continue;
    result.min_steps = k;
    // (5.8): x(k) = Σ_s A^s b u(k−1−s), so the coefficient of A^s b is u(k−1−s).
    result.inputs.resize(k);
    for (int s = 0; s < k; ++s) result.inputs[k - 1 - s] = combo.coefficients[s];
    return;
  }
  result.min_steps = ctx.horizon;  // the LP on conmat_N said member; the per-k LPs disagree only at tolerance
  result.inputs = result.lp_coefficients.reverse();
}

std::string DescribeTarget(const TargetContext& ctx, const TargetResult& r) {
  if (r.reachable) return fmt::format("reachable in {} steps", r.min_steps);
  if (r.in_reachset_inf.value_or(false)) {
    return ctx.horizon_exact ? "almost reachable: in Reachset_inf, not in Reachset_f"
                             : fmt::format("in Reachset_inf; not reachable within {} steps", ctx.horizon);
  }
  if (ctx.inf_exact) return "not reachable: not in Reachset_inf";
  if (ctx.horizon_exact) return "not in Reachset_f; membership of Reachset_inf undetermined";
  return fmt::format("not reachable within {} steps; membership of Reachset_inf undetermined", ctx.horizon);
}

/// Prop. 5.18 against Prop. 5.19: X^i is non-empty iff (5.30) is feasible, and (5.30)'s optimum is the least
/// 1-norm over X^i (Remark 7: the feasible set is conv(X^i)).
void CrossCheckEnumeration(const TargetResult& r, int index, std::vector<std::string>& warnings) {
  if (!r.simplicial) return;
  const bool enumerated = !r.simplicial->solutions.empty();
  if (enumerated != r.reachable) {
    warnings.push_back(
        fmt::format("p{}: Prop. 5.18 finds {} simplicial subcones containing it but LP (5.30) says "
                    "{}",
                    index + 1, r.simplicial->solutions.size(), r.reachable ? "reachable" : "not"));
  } else if (enumerated) {
    const double lp = r.lp_coefficients.sum();
    if (std::abs(lp - r.simplicial->min_one_norm) > 1e-6 * std::max(lp, r.simplicial->min_one_norm)) {
      warnings.push_back(
          fmt::format("p{}: LP (5.30) optimum {:.9g} differs from Prop. 5.18's least 1-norm {:.9g}",
                      index + 1, lp, r.simplicial->min_one_norm));
    }
  }
}

TargetResult AnalyzeTarget(const TargetContext& ctx, const Eigen::VectorXd& p) {
  const ReachabilityOptions& o = ctx.report.options;
  TargetResult result;
  result.target = p;
  const Eigen::MatrixXd m = ctx.krylov.Conmat(ctx.horizon);
  // Prop. 5.19 (b): LP (5.30) with M = M_f = conmat_N.
  const ConeCombination combo = FindConeCombination(m, p, o.cone, ConeObjective::kMinOneNorm);
  result.reachable = combo.lp_ok && combo.member;
  if (result.reachable) {
    result.lp_coefficients = combo.coefficients;
    FindMinimalSteps(ctx, result);
  }
  if (ctx.report.cyclic.irreducible) {
    // M_∞ with the limit generators A_f,i b of (5.17), not Prop. 5.19's v_f,i (docs/reachability.md).
    Eigen::MatrixXd m_inf(p.size(), ctx.horizon + ctx.report.limit_generators.cols());
    m_inf << ctx.krylov.directions.leftCols(ctx.horizon), ctx.report.limit_generators;
    const ConeCombination inf = FindConeCombination(m_inf, p, o.cone);
    result.in_reachset_inf = result.reachable || (inf.lp_ok && inf.member);
  }
  const SimplicialEnumeration enumeration =
      EnumerateSimplicialSolutions(m, p, o.cone, o.max_simplicial_subsets);
  if (enumeration.ran) result.simplicial = enumeration;
  result.status = DescribeTarget(ctx, result);
  return result;
}

void Summarize(const TargetContext& ctx, TargetReport& out) {
  const bool all_finite =
      std::all_of(out.targets.begin(), out.targets.end(), [](const TargetResult& r) { return r.reachable; });
  const bool all_inf = std::all_of(out.targets.begin(), out.targets.end(), [](const TargetResult& r) {
    return r.in_reachset_inf.value_or(r.reachable);
  });
  if (all_finite) {
    out.reachable_in_finite_time = true;
    for (const TargetResult& r : out.targets) out.steps_for_set = std::max(out.steps_for_set, r.min_steps);
    out.verdict =
        out.kind == TargetKind::kPolytope
            ? fmt::format(
                  "the polytope is reachable in finite time: every point sum_i l_i p_i in at most {} "
                  "steps, with u = sum_i l_i u_i (each u_i padded with leading zeros) (Prop. 5.17 (a))",
                  out.steps_for_set)
            : fmt::format(
                  "the cone is reachable in finite time: every point sum_i c_i p_i (c >= 0) in at most "
                  "{} steps, with u = sum_i c_i u_i (leading zeros padded) (Prop. 5.17 (a))",
                  out.steps_for_set);
  } else if (all_inf && ctx.horizon_exact) {
    out.almost_reachable = true;
    out.verdict =
        "almost reachable: every target is in Reachset_inf and some is not in Reachset_f (Prop. 5.17 "
        "(b))";
  } else if (all_inf) {
    out.verdict =
        fmt::format("every target is in Reachset_inf; not all are reachable within {} steps", ctx.horizon);
  } else {
    out.verdict = ctx.inf_exact ? "not reachable: some target is not in Reachset_inf"
                                : fmt::format("not all targets are reachable within {} steps", ctx.horizon);
  }
}

}  // namespace

std::string_view ToString(TargetKind kind) { return kind == TargetKind::kCone ? "cone" : "polytope"; }

TargetReport AnalyzeTargets(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                            const ReachabilityReport& report, const Eigen::MatrixXd& targets,
                            TargetKind kind) {
  if (targets.rows() != report.n) {
    throw core::InputError(
        "targets", fmt::format("targets have {} entries but A is {}x{}", targets.rows(), report.n, report.n));
  }
  if (targets.size() > 0 && targets.minCoeff() < 0.0) {
    throw core::InputError("targets", "targets lie in the positive orthant: every entry must be >= 0");
  }
  TargetReport out;
  out.kind = kind;
  out.horizon_is_vertex_number = report.finite.vertex_number.has_value();
  out.horizon = report.finite.vertex_number.value_or(report.options.max_steps);
  const KrylovSequence krylov = ComputeKrylovSequence(a, b, out.horizon);
  TargetContext ctx{report, krylov, out.horizon, out.horizon_is_vertex_number};
  ctx.inf_exact =
      ctx.horizon_exact || (report.infinite.vertex_number && *report.infinite.vertex_number <= out.horizon);
  for (int i = 0; i < targets.cols(); ++i) {
    out.targets.push_back(AnalyzeTarget(ctx, targets.col(i)));
    CrossCheckEnumeration(out.targets.back(), i, out.warnings);
  }
  Summarize(ctx, out);
  return out;
}

StateReachability ReachFromState(const Eigen::MatrixXd& a, const Eigen::MatrixXd& input_matrix,
                                 const Eigen::VectorXd& x0, const Eigen::VectorXd& target, int max_steps,
                                 const ConeLpOptions& options) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(input_matrix.cols());
  if (a.cols() != n || input_matrix.rows() != n || x0.size() != n || target.size() != n) {
    throw core::InputError("ReachFromState",
                           fmt::format("A is {}x{}, B has {} rows, x0 {} and target {} entries: "
                                       "sizes must match",
                                       a.rows(), a.cols(), input_matrix.rows(), x0.size(), target.size()));
  }
  StateReachability out;
  Eigen::VectorXd free_motion = x0;  // A^k x0
  Eigen::MatrixXd conmat(n, 0);      // [B AB … A^{k−1}B]
  Eigen::MatrixXd next_block = input_matrix;
  for (int k = 0; k <= max_steps; ++k) {
    // (5.5): x(k) = A^k x0 + Σ_s A^s B u(k−1−s).
    const ConeCombination combo =
        FindConeCombination(conmat, target - free_motion, options, ConeObjective::kMinOneNorm);
    if (combo.lp_ok && combo.member) {
      out.reachable = true;
      out.steps = k;
      out.inputs = Eigen::MatrixXd::Zero(m, k);
      for (int s = 0; s < k; ++s) out.inputs.col(k - 1 - s) = combo.coefficients.segment(s * m, m);
      return out;
    }
    conmat.conservativeResize(n, conmat.cols() + m);
    conmat.rightCols(m) = next_block;
    next_block = a * next_block;
    free_motion = a * free_motion;
  }
  return out;
}

}  // namespace bagflow::positive
