#include "positive/reachability.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "core/error.h"
#include "positive/matrix_csv.h"

namespace bagflow::positive {
namespace {

void CheckInputs(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const ReachabilityOptions& options) {
  if (const std::string error = options.Validate(); !error.empty()) {
    throw core::InputError("reach options", error);
  }
  CheckSystemMatrix(a, "A");
  CheckInputVector(b, static_cast<int>(a.rows()), "b");
}

/// rank conmat_n and an orthonormal basis of its range (the Krylov subspace of b, which A leaves invariant).
int KrylovRank(const KrylovSequence& krylov, int n, double rank_tol, Eigen::MatrixXd& basis) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(krylov.directions.leftCols(n), Eigen::ComputeFullU);
  const Eigen::VectorXd& sigma = svd.singularValues();
  int rank = 0;
  while (rank < sigma.size() && sigma[rank] > rank_tol * sigma[0]) ++rank;
  basis = svd.matrixU().leftCols(rank);
  return rank;
}

/// The roots of the A-annihilator of b: the eigenvalues of A restricted to the Krylov subspace (b is a cyclic
/// vector there, so the characteristic and the minimal polynomial of the restriction coincide).
std::vector<Complex> AnnihilatorRoots(const Eigen::MatrixXd& a, const Eigen::MatrixXd& basis) {
  const Eigen::MatrixXd restricted = basis.transpose() * a * basis;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(restricted, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {  // a numerical outcome, not a bug
    throw core::RuntimeError("the eigenvalue iteration did not converge on A restricted to the Krylov space");
  }
  std::vector<Complex> roots(solver.eigenvalues().data(), solver.eigenvalues().data() + restricted.rows());
  return roots;
}

/// The least k ∈ [1, max_steps] with A^k b ∈ cone([b … A^{k−1}b extra]) — (5.26) with extra empty, (5.17)
/// with extra = [A_f,0 b … A_f,h−1 b] — or nullopt. Once true it stays true (the cone is then A-invariant).
std::optional<int> SearchVertexNumber(const KrylovSequence& krylov, const Eigen::MatrixXd& extra,
                                      int max_steps, const ConeLpOptions& options,
                                      std::vector<std::string>& warnings) {
  const int n = static_cast<int>(krylov.directions.rows());
  for (int k = 1; k <= max_steps; ++k) {
    Eigen::MatrixXd m(n, k + extra.cols());
    m << krylov.directions.leftCols(k), extra;
    const ConeCombination combo = FindConeCombination(m, krylov.directions.col(k), options);
    if (!combo.lp_ok) {
      warnings.push_back(fmt::format("vertex-number LP at k = {} failed: {}", k, combo.lp_status));
      return std::nullopt;
    }
    if (combo.member) return k;
  }
  return std::nullopt;
}

void FillExtremeGenerators(const KrylovSequence& krylov, const Eigen::MatrixXd& extra, int steps,
                           const ConeLpOptions& options, ReachsetVerdict& verdict) {
  const int n = static_cast<int>(krylov.directions.rows());
  Eigen::MatrixXd m(n, steps + extra.cols());
  m << krylov.directions.leftCols(steps), extra;
  verdict.generator_steps = steps;
  for (int index : ExtremeGeneratorIndices(m, options)) {
    (index < steps ? verdict.extreme_powers : verdict.extreme_limits)
        .push_back(index < steps ? index : index - steps);
  }
}

/// Frobenius data, limit generators and the Thm 5.16 premise (irreducible A only).
void AnalyzeFrobenius(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, ReachabilityReport& report) {
  if (!report.cyclic.irreducible) return;
  const FrobeniusData frob = ComputeFrobeniusData(a, report.cyclic);
  report.frobenius_vectors = frob.v_f;
  report.limit_generators = LimitGenerators(a, b, frob);
  const ConeCombination combo = FindConeCombination(frob.v_f, b, report.options.cone);
  report.b_in_frobenius_cone = combo.lp_ok && combo.member;
}

/// Thm 5.15 (c) and Thm 5.13 (c) on spec(A₂) = σ⁻(A) (irreducible A, full rank).
void AnalyzeSpectralConditions(ReachabilityReport& report) {
  const SpectralOptions& spectral = report.options.spectral;
  const double zero = report.spectrum.zero_threshold;
  for (const Complex& z : report.spectrum.sigma_minus) {
    if (std::abs(z) > zero && std::abs(std::arg(z)) <= spectral.angle_tol_rad &&
        (!report.a2_positive_eigenvalue || std::abs(z) > std::abs(*report.a2_positive_eigenvalue))) {
      report.a2_positive_eigenvalue = z;
    }
  }
  Theorem513Check& check = report.thm513;
  check.applicable = report.cyclic.irreducible && report.full_rank;
  if (!check.applicable) return;
  const int h = report.cyclic.index_of_cyclicity;
  check.conditions = CheckRecursionConditions(report.spectrum.sigma_minus, zero, spectral, 1);
  const RecursionConditions thesis = CheckRecursionConditions(report.spectrum.sigma_minus, zero, spectral, h);
  check.thesis_c4 = thesis.c4;
  check.lemma523_m = thesis.order_d > 0 ? thesis.order_d / h : 0;
  if (thesis.c4 != check.conditions.c4) {
    report.warnings.push_back(
        fmt::format("Thm 5.13 (c4) with Mh = {} and C4 of Thm 5.26 with d = {} disagree; the verdict uses "
                    "Thm 5.26 (in exact "
                    "arithmetic d = Mh because spec(A2) is invariant under rotation by 2*pi/h)",
                    thesis.order_d, check.conditions.order_d));
  }
}

std::string DescribeThm515(const ReachabilityReport& report) {
  if (report.a2_positive_eigenvalue) {
    return fmt::format("Thm 5.15 (c) fails: A2 has the positive eigenvalue {}",
                       FormatComplex(*report.a2_positive_eigenvalue));
  }
  return "Thm 5.15 (c): A2 has no positive eigenvalue";
}

std::string DescribeThm513(const ReachabilityReport& report) {
  const RecursionConditions& c = report.thm513.conditions;
  if (!c.has_positive_root) return "Thm 5.13 (c) holds vacuously: A2 has no positive eigenvalue";
  if (!c.holds()) {
    std::string failure = c.failure;  // Thm 5.13's (c1)–(c4) are Thm 5.26's (C1)–(C4) on p_{A2}
    if (failure.rfind("(C", 0) == 0) failure[1] = 'c';
    return "Thm 5.13 " + failure + " (roots of p_A2 = spec(A2); (c4) with d of Thm 5.26)";
  }
  return fmt::format(
      "Thm 5.13 (c1)-(c4): lambda_r = {:.6g} = rho(A2), sigma^rho(A2) simple with rational angles, no "
      "lambda in sigma^-(A2) at angle 2*pi*m/{} (d = Mh, M = {}; C4 of Thm 5.26)",
      c.positive_root, c.order_d, report.thm513.lemma523_m);
}

void DecideFinite(ReachabilityReport& report) {
  ReachsetVerdict& v = report.finite;
  const bool polyhedral_26 = report.annihilator_conditions.holds();
  if (report.cyclic.irreducible && report.full_rank) {
    v.polyhedrality =
        report.a2_positive_eigenvalue ? Polyhedrality::kNotPolyhedral : Polyhedrality::kPolyhedral;
    v.decided_by = DescribeThm515(report);
    if (polyhedral_26 != !report.a2_positive_eigenvalue) {
      report.warnings.push_back("Thm 5.15 (c) and Thm 5.26 (C) on p_A disagree: " +
                                report.annihilator_conditions.failure);
    }
  } else if (report.b_in_frobenius_cone.value_or(false)) {
    v.polyhedrality = Polyhedrality::kPolyhedral;
    v.decided_by =
        fmt::format("Thm 5.16: b in cone(v_f,0 ... v_f,h-1), so Reachset_f = cone(conmat_{}(A, b))",
                    report.cyclic.index_of_cyclicity);
  } else {
    const std::string why = report.cyclic.irreducible
                                ? fmt::format("rank conmat_n = {} < n = {}", report.conmat_rank, report.n)
                                : std::string("A is reducible");
    v.polyhedrality = polyhedral_26 ? Polyhedrality::kPolyhedral : Polyhedrality::kNotPolyhedral;
    v.decided_by = fmt::format("Thm 5.26 (C) on the A-annihilator of b ({}; Thm 5.15 does not apply): {}",
                               why, polyhedral_26 ? "holds" : report.annihilator_conditions.failure);
  }
}

void DecideInfinite(ReachabilityReport& report) {
  ReachsetVerdict& v = report.infinite;
  if (report.thm513.applicable) {
    v.polyhedrality =
        report.thm513.conditions.holds() ? Polyhedrality::kPolyhedral : Polyhedrality::kNotPolyhedral;
    v.decided_by = DescribeThm513(report);
  } else if (report.finite.polyhedrality == Polyhedrality::kPolyhedral) {
    v.polyhedrality = Polyhedrality::kPolyhedral;
    v.decided_by = "Reachset_f is polyhedral, hence closed: Reachset_inf = Reachset_f";
  } else if (v.vertex_number) {
    v.polyhedrality = Polyhedrality::kPolyhedral;
    v.decided_by = fmt::format("Prop. 5.9 (5.17) by LP: A^{} b in cone([conmat_{} A_f b])", *v.vertex_number,
                               *v.vertex_number);
  } else {
    v.decided_by = report.cyclic.irreducible
                       ? fmt::format(
                             "undetermined: Thm 5.13 assumes rank conmat_n = n (here {}) and (5.17) was "
                             "not found up to k = {}",
                             report.conmat_rank, report.options.max_steps)
                       : "undetermined: Thm 5.13 assumes A irreducible";
  }
}

/// How far the direction of A^k b still is from its limit (see ReachsetVerdict::limit_distance), and a
/// warning when the vertex number found is at the LP's resolution.
void CheckResolution(const KrylovSequence& krylov, std::string_view k_name, ReachabilityReport& report,
                     ReachsetVerdict& v) {
  const int k = *v.vertex_number;
  const Eigen::VectorXd limit =
      report.cyclic.irreducible
          ? Eigen::VectorXd(report.limit_generators.col(k % report.cyclic.index_of_cyclicity))
          : Eigen::VectorXd(krylov.directions.col(k - 1));
  v.limit_distance = (krylov.directions.col(k) - limit).lpNorm<Eigen::Infinity>();
  // Distance 0 (up to round-off) means the sequence reached its limit exactly (zero eigenvalues): the
  // membership is exact. A small positive distance means A^k b merely approaches the cone.
  const double resolution = 1e4 * report.options.cone.membership_tol;
  if (v.limit_distance > 1e-12 && v.limit_distance < resolution) {
    report.warnings.push_back(
        fmt::format("{} = {} is at the LP's resolution: A^{} b is {:.1e} from its limit direction (< "
                    "1e4*membership_tol), so "
                    "'in the cone' and 'close to it' cannot be told apart; the true {} may be larger (the "
                    "spectral verdict "
                    "stands)",
                    k_name, k, k, v.limit_distance, k_name));
  }
}

/// The LP search of k_vert (5.26). It runs only when a vertex number can exist: the theorems are
/// equivalences, so after "not polyhedral" an LP "member" could only be a tolerance artefact (A^k b
/// approaches the boundary geometrically, docs/reachability.md).
void SearchFinite(const KrylovSequence& krylov, ReachabilityReport& report) {
  const ReachabilityOptions& o = report.options;
  ReachsetVerdict& v = report.finite;
  if (v.polyhedrality == Polyhedrality::kNotPolyhedral) {
    v.search = "no search: Reachset_f is not polyhedral, so k_vert does not exist";
    return;
  }
  v.vertex_number =
      SearchVertexNumber(krylov, Eigen::MatrixXd(report.n, 0), o.max_steps, o.cone, report.warnings);
  v.search = v.vertex_number ? fmt::format("A^k b in Reachset_k first at k = {}", *v.vertex_number)
                             : fmt::format("A^k b not in Reachset_k for k <= {}", o.max_steps);
  if (v.vertex_number) CheckResolution(krylov, "k_vert", report, v);
}

/// The LP search of k_vert^∞ (5.17), when A is irreducible and Thm 5.13 does not exclude it.
void SearchInfinite(const KrylovSequence& krylov, ReachabilityReport& report) {
  const ReachabilityOptions& o = report.options;
  ReachsetVerdict& v = report.infinite;
  if (!report.cyclic.irreducible) {
    v.search = "no search: the A_f,i of Def. 5.24 need A irreducible";
    return;
  }
  if (report.thm513.applicable && !report.thm513.conditions.holds()) {
    v.search = "no search: Reachset_inf is not polyhedral, so k_vert_inf does not exist";
    return;
  }
  v.vertex_number = SearchVertexNumber(krylov, report.limit_generators, o.max_steps, o.cone, report.warnings);
  v.search = v.vertex_number ? fmt::format("(5.17) first holds at k = {}", *v.vertex_number)
                             : fmt::format("(5.17) does not hold for k <= {}", o.max_steps);
  if (v.vertex_number) CheckResolution(krylov, "k_vert_inf", report, v);
}

/// The positive recursion of A (Def. 5.11). For irreducible A, Thm 5.15 (b) <=> (c) is a property of A alone,
/// so a positive eigenvalue of A2 rules it out; otherwise an LP per degree up to the bound.
void SearchRecursion(const Eigen::MatrixXd& a, ReachabilityReport& report) {
  if (report.cyclic.irreducible && report.a2_positive_eigenvalue) {
    report.recursion_note = "none exists: A2 has a positive eigenvalue (Thm 5.15 (b) <=> (c))";
    return;
  }
  report.recursion = FindPositiveRecursion(a, report.options.max_steps, report.options.cone);
  report.recursion_note = report.recursion
                              ? fmt::format("least degree {} found by LP", report.recursion->degree)
                              : fmt::format("none of degree <= {} found by LP", report.options.max_steps);
}

/// Notes on the LP searches against the verdicts (Remarks 4(a), 5: k_vert ≥ n, k_vert^∞ ≥ n − h).
void CrossCheck(ReachabilityReport& report) {
  const auto check = [&report](const ReachsetVerdict& v, std::string_view name, std::string_view k_name,
                               int lower_bound) {
    if (v.polyhedrality == Polyhedrality::kPolyhedral && !v.vertex_number) {
      report.warnings.push_back(fmt::format("{}: polyhedral, but {} > {} (the search bound)", name, k_name,
                                            report.options.max_steps));
    }
    if (report.full_rank && report.cyclic.irreducible && v.vertex_number && *v.vertex_number < lower_bound) {
      report.warnings.push_back(fmt::format("{}: the LP found {} = {} below the bound {} of Remarks 4/5",
                                            name, k_name, *v.vertex_number, lower_bound));
    }
  };
  check(report.finite, "Reachset_f", "k_vert", report.n);
  if (report.cyclic.irreducible) {
    check(report.infinite, "Reachset_inf", "k_vert_inf", report.n - report.cyclic.index_of_cyclicity);
  }
  const double resolution = 1e4 * report.options.cone.membership_tol;
  const double distance = report.finite.limit_distance;
  if (report.cyclic.irreducible && report.full_rank && report.recursion && report.finite.vertex_number &&
      !(distance > 1e-12 && distance < resolution) &&
      report.recursion->degree != *report.finite.vertex_number) {
    report.warnings.push_back(
        fmt::format("least positive-recursion degree {} differs from k_vert = {} (they "
                    "agree when rank conmat_n = n)",
                    report.recursion->degree, *report.finite.vertex_number));
  }
}

}  // namespace

std::string ReachabilityOptions::Validate() const {
  if (std::string error = spectral.Validate(); !error.empty()) return error;
  if (std::string error = cone.Validate(); !error.empty()) return error;
  if (max_steps < 1 || max_steps > 200) return fmt::format("max_steps {} must be in [1, 200]", max_steps);
  if (!(rank_tol > 0.0 && rank_tol < 1e-2)) return fmt::format("rank_tol {} must be in (0, 1e-2)", rank_tol);
  if (max_simplicial_subsets < 0) {
    return fmt::format("max_simplicial_subsets {} must be >= 0", max_simplicial_subsets);
  }
  return {};
}

Eigen::MatrixXd KrylovSequence::Conmat(int k) const {
  BAGFLOW_ASSERT(k >= 0 && k <= directions.cols(), "conmat_{} of a sequence of {}", k, directions.cols());
  return directions.leftCols(k) * norms.head(k).asDiagonal();
}

KrylovSequence ComputeKrylovSequence(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int k) {
  KrylovSequence krylov;
  krylov.directions = Eigen::MatrixXd::Zero(a.rows(), k);
  krylov.norms = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd power = b;
  double norm = 1.0;
  for (int i = 0; i < k; ++i) {
    const double scale = power.lpNorm<Eigen::Infinity>();
    if (scale == 0.0) break;  // A^i b = 0 and so are all later powers
    norm *= scale;
    if (!std::isfinite(norm)) {
      throw core::InputError("A", fmt::format("|A^{} b| overflows a double; lower the step bound", i));
    }
    krylov.directions.col(i) = power / scale;
    krylov.norms[i] = norm;
    power = a * krylov.directions.col(i);  // one step on the direction keeps the numbers of order 1
  }
  return krylov;
}

std::string_view ToString(Polyhedrality polyhedrality) {
  switch (polyhedrality) {
    case Polyhedrality::kPolyhedral:
      return "polyhedral";
    case Polyhedrality::kNotPolyhedral:
      return "not polyhedral";
    case Polyhedrality::kUndetermined:
      return "undetermined";
  }
  return "unknown";
}

std::optional<PositiveRecursion> FindPositiveRecursion(const Eigen::MatrixXd& a, int max_degree,
                                                       const ConeLpOptions& options) {
  const int n = static_cast<int>(a.rows());
  std::vector<Eigen::MatrixXd> powers{Eigen::MatrixXd::Identity(n, n)};
  for (int m = 1; m <= max_degree; ++m) {
    powers.push_back(a * powers.back());
    if (!powers.back().allFinite()) return std::nullopt;
    Eigen::MatrixXd lower(n * n, m);
    for (int i = 0; i < m; ++i) lower.col(i) = powers[i].reshaped();
    const Eigen::VectorXd target = powers[m].reshaped();
    const ConeCombination combo = FindConeCombination(lower, target, options, ConeObjective::kMinOneNorm);
    if (!combo.lp_ok || !combo.member) continue;
    PositiveRecursion recursion;
    recursion.degree = m;
    recursion.coefficients = combo.coefficients;
    const double target_norm = target.norm();
    recursion.relative_residual =
        target_norm > 0.0 ? (lower * combo.coefficients - target).norm() / target_norm : 0.0;
    return recursion;
  }
  return std::nullopt;
}

ReachabilityReport AnalyzeReachability(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                       const ReachabilityOptions& options) {
  CheckInputs(a, b, options);
  ReachabilityReport report;
  report.options = options;
  report.n = static_cast<int>(a.rows());
  report.cyclic = AnalyzeCyclicStructure(a);
  report.spectrum = PartitionSpectrum(a, report.cyclic, options.spectral);
  report.warnings = report.spectrum.warnings;
  const KrylovSequence krylov = ComputeKrylovSequence(a, b, std::max(report.n, options.max_steps + 1));
  Eigen::MatrixXd basis;
  report.conmat_rank = KrylovRank(krylov, report.n, options.rank_tol, basis);
  report.full_rank = report.conmat_rank == report.n;
  report.annihilator_roots = AnnihilatorRoots(a, basis);
  report.annihilator_conditions =
      CheckRecursionConditions(report.annihilator_roots, report.spectrum.zero_threshold, options.spectral, 1);
  AnalyzeFrobenius(a, b, report);
  AnalyzeSpectralConditions(report);
  DecideFinite(report);
  SearchFinite(krylov, report);
  SearchInfinite(krylov, report);
  DecideInfinite(report);
  SearchRecursion(a, report);
  CrossCheck(report);
  FillExtremeGenerators(krylov, Eigen::MatrixXd(report.n, 0),
                        report.finite.vertex_number.value_or(options.max_steps), options.cone, report.finite);
  if (report.cyclic.irreducible && report.infinite.vertex_number) {
    FillExtremeGenerators(krylov, report.limit_generators, *report.infinite.vertex_number, options.cone,
                          report.infinite);
  }
  return report;
}

}  // namespace bagflow::positive
