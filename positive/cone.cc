#include "positive/cone.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/SparseCore>

#include "core/error.h"

namespace bagflow::positive {
namespace {

/// M and p scaled to unit ∞-norm columns (zero columns dropped) — the conditioning step of every cone LP.
struct ScaledCone {
  Eigen::MatrixXd m_hat;        ///< n × K, the nonzero columns scaled
  std::vector<int> columns;     ///< original index of each column of m_hat
  Eigen::VectorXd column_norm;  ///< ‖M e_j‖∞ of each kept column
  Eigen::VectorXd p_hat;
  double p_norm = 0.0;
};

ScaledCone Scale(const Eigen::MatrixXd& m, const Eigen::VectorXd& p) {
  ScaledCone s;
  for (int j = 0; j < m.cols(); ++j) {
    if (m.col(j).lpNorm<Eigen::Infinity>() > 0.0) s.columns.push_back(j);
  }
  const int k = static_cast<int>(s.columns.size());
  s.m_hat.resize(m.rows(), k);
  s.column_norm.resize(k);
  for (int c = 0; c < k; ++c) {
    s.column_norm[c] = m.col(s.columns[c]).lpNorm<Eigen::Infinity>();
    s.m_hat.col(c) = m.col(s.columns[c]) / s.column_norm[c];
  }
  s.p_norm = p.lpNorm<Eigen::Infinity>();
  s.p_hat = p / s.p_norm;
  return s;
}

/// min 1ᵀ(s⁺ + s⁻) s.t. M̂x̂ + s⁺ − s⁻ = p̂, x̂, s⁺, s⁻ ≥ 0, plus a residual-budget row Σ s ≤ +∞ (tightened
/// in the second phase). Columns: x̂ (K), s⁺ (n), s⁻ (n).
solvers::LpProblem BuildResidualLp(const ScaledCone& s) {
  const int n = static_cast<int>(s.m_hat.rows());
  const int k = static_cast<int>(s.m_hat.cols());
  std::vector<Eigen::Triplet<double>> triplets;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < n; ++i) {
      if (s.m_hat(i, j) != 0.0) triplets.emplace_back(i, j, s.m_hat(i, j));
    }
  }
  for (int i = 0; i < n; ++i) {
    triplets.emplace_back(i, k + i, 1.0);
    triplets.emplace_back(i, k + n + i, -1.0);
    triplets.emplace_back(n, k + i, 1.0);
    triplets.emplace_back(n, k + n + i, 1.0);
  }
  solvers::LpProblem lp;
  lp.constraints.resize(n + 1, k + 2 * n);
  lp.constraints.setFromTriplets(triplets.begin(), triplets.end());
  lp.row_lower.resize(n + 1);
  lp.row_upper.resize(n + 1);
  lp.row_lower << s.p_hat, -solvers::kInfinity;
  lp.row_upper << s.p_hat, solvers::kInfinity;
  lp.col_lower = Eigen::VectorXd::Zero(k + 2 * n);
  lp.col_upper = Eigen::VectorXd::Constant(k + 2 * n, solvers::kInfinity);
  lp.cost = Eigen::VectorXd::Zero(k + 2 * n);
  lp.cost.tail(2 * n).setOnes();
  return lp;
}

std::string DescribeFailure(const solvers::SolveResult& result) {
  return fmt::format("{} / {} (raw {}, {}): {}", solvers::ToString(result.call_status),
                     solvers::ToString(result.model_status), result.raw_status, result.raw_secondary_status,
                     result.raw_message);
}

/// Phase 2 of FindConeCombination: (5.30) min 1ᵀx (original scale) within the phase-1 residual `budget`.
solvers::SolveResult MinimiseOneNorm(solvers::LpBackend& backend, const ScaledCone& s, double budget,
                                     const ConeLpOptions& options) {
  const int n = static_cast<int>(s.m_hat.rows());
  const int k = static_cast<int>(s.m_hat.cols());
  // x_j = x̂_j·‖p‖/‖M e_j‖, so 1ᵀx ∝ Σ x̂_j/‖M e_j‖; normalised so the largest cost is 1.
  Eigen::VectorXd cost = Eigen::VectorXd::Zero(k + 2 * n);
  cost.head(k) = s.column_norm.cwiseInverse();
  cost.head(k) /= cost.head(k).maxCoeff();
  backend.SetCosts(cost);
  backend.SetRowBounds(n, -solvers::kInfinity, budget);
  return backend.Solve(options.lp);
}

}  // namespace

std::string ConeLpOptions::Validate() const {
  if (!(membership_tol > 0.0 && membership_tol < 1e-2)) {
    return fmt::format("cone membership_tol {} must be in (0, 1e-2)", membership_tol);
  }
  return lp.Validate();
}

ConeCombination FindConeCombination(const Eigen::MatrixXd& generators, const Eigen::VectorXd& p,
                                    const ConeLpOptions& options, ConeObjective objective) {
  BAGFLOW_ASSERT(generators.rows() == p.size(), "M has {} rows, p has {} entries", generators.rows(),
                 p.size());
  ConeCombination out;
  if (p.lpNorm<Eigen::Infinity>() == 0.0) {
    out.lp_ok = out.member = true;
    out.coefficients = Eigen::VectorXd::Zero(generators.cols());
    return out;
  }
  const ScaledCone s = Scale(generators, p);
  if (s.columns.empty()) {  // cone(M) = {0} and p ≠ 0
    out.lp_ok = true;
    out.residual = s.p_hat.lpNorm<1>();
    return out;
  }
  std::unique_ptr<solvers::LpBackend> backend = solvers::MakeClpBackend();
  backend->Build(BuildResidualLp(s));
  solvers::SolveResult result = backend->Solve(options.lp);
  if (!result.optimal()) {
    out.lp_status = DescribeFailure(result);
    return out;
  }
  out.lp_ok = true;
  const int k = static_cast<int>(s.columns.size());
  out.residual = (s.m_hat * result.primal.head(k).cwiseMax(0.0) - s.p_hat).lpNorm<1>();
  out.member = out.residual <= options.membership_tol;
  if (!out.member) return out;
  if (objective == ConeObjective::kMinOneNorm) {
    const solvers::SolveResult phase2 =
        MinimiseOneNorm(*backend, s, out.residual + 0.1 * options.membership_tol, options);
    if (phase2.optimal()) {
      result = phase2;
    } else {  // keep the phase-1 point: still a valid member certificate, just not 1-norm minimal
      out.lp_status = "(5.30) phase failed, phase-1 combination kept: " + DescribeFailure(phase2);
    }
  }
  out.coefficients = Eigen::VectorXd::Zero(generators.cols());
  for (std::size_t c = 0; c < s.columns.size(); ++c) {
    out.coefficients[s.columns[c]] = std::max(0.0, result.primal[c]) * s.p_norm / s.column_norm[c];
  }
  return out;
}

std::vector<int> ExtremeGeneratorIndices(const Eigen::MatrixXd& generators, const ConeLpOptions& options) {
  std::vector<int> kept;
  for (int j = 0; j < generators.cols(); ++j) {
    if (generators.col(j).lpNorm<Eigen::Infinity>() > 0.0) kept.push_back(j);
  }
  // Removing a column that lies in the cone of the others leaves the cone unchanged, so removing them one at
  // a time leaves exactly one generator per extreme ray.
  for (int pos = static_cast<int>(kept.size()) - 1; pos >= 0 && kept.size() > 1; --pos) {
    Eigen::MatrixXd others(generators.rows(), kept.size() - 1);
    int c = 0;
    for (std::size_t q = 0; q < kept.size(); ++q) {
      if (static_cast<int>(q) != pos) others.col(c++) = generators.col(kept[q]);
    }
    const ConeCombination combo = FindConeCombination(others, generators.col(kept[pos]), options);
    if (combo.lp_ok && combo.member) kept.erase(kept.begin() + pos);
  }
  return kept;
}

namespace {

/// C(N, n) as a double (saturating), to compare with the enumeration bound.
double Binomial(int big_n, int n) {
  double value = 1.0;
  for (int i = 1; i <= n; ++i) value = value * (big_n - n + i) / i;
  return value;
}

/// Advances `subset` (ascending indices < big_n) to the next n-subset in lexicographic order; false at the
/// end.
bool NextSubset(std::vector<int>& subset, int big_n) {
  const int n = static_cast<int>(subset.size());
  int i = n - 1;
  while (i >= 0 && subset[i] == big_n - n + i) --i;
  if (i < 0) return false;
  ++subset[i];
  for (int j = i + 1; j < n; ++j) subset[j] = subset[j - 1] + 1;
  return true;
}

void AddDistinct(std::vector<Eigen::VectorXd>& solutions, const Eigen::VectorXd& x) {
  const double scale = std::max(1.0, x.lpNorm<Eigen::Infinity>());
  for (const Eigen::VectorXd& y : solutions) {
    if ((x - y).lpNorm<Eigen::Infinity>() <= 1e-9 * scale) return;
  }
  solutions.push_back(x);
}

}  // namespace

SimplicialEnumeration EnumerateSimplicialSolutions(const Eigen::MatrixXd& generators,
                                                   const Eigen::VectorXd& p, const ConeLpOptions& options,
                                                   long max_subsets) {
  SimplicialEnumeration out;
  const int n = static_cast<int>(generators.rows());
  if (p.lpNorm<Eigen::Infinity>() == 0.0) {  // p = 0: x = 0 is the vertex
    out.ran = true;
    out.solutions.push_back(Eigen::VectorXd::Zero(generators.cols()));
    return out;
  }
  const ScaledCone s = Scale(generators, p);
  const int big_n = static_cast<int>(s.m_hat.cols());
  if (big_n < n || Eigen::JacobiSVD<Eigen::MatrixXd>(s.m_hat).setThreshold(1e-12).rank() < n) {
    out.reason = fmt::format("M has rank < n = {} (Prop. 5.18 needs full row rank)", n);
    return out;
  }
  const double count = Binomial(big_n, n);
  if (count > static_cast<double>(max_subsets)) {
    out.reason = fmt::format("C({}, {}) = {:.0f} subsets exceed the bound {}", big_n, n, count, max_subsets);
    return out;
  }
  out.ran = true;
  std::vector<int> subset(n);
  for (int i = 0; i < n; ++i) subset[i] = i;
  do {
    ++out.subsets;
    Eigen::MatrixXd m_j(n, n);
    for (int i = 0; i < n; ++i) m_j.col(i) = s.m_hat.col(subset[i]);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m_j);
    if (!(lu.rcond() > 1e-12)) continue;
    const Eigen::VectorXd z = lu.solve(s.p_hat);  // (5.29): z = (M I_J)⁻¹ p
    if (z.minCoeff() < -options.membership_tol) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(generators.cols());
    for (int i = 0; i < n; ++i) {
      const int c = subset[i];
      x[s.columns[c]] = std::max(0.0, z[i]) * s.p_norm / s.column_norm[c];
    }
    AddDistinct(out.solutions, x);
  } while (NextSubset(subset, big_n));
  for (std::size_t i = 0; i < out.solutions.size(); ++i) {
    const double norm = out.solutions[i].sum();
    out.min_one_norm = i == 0 ? norm : std::min(out.min_one_norm, norm);
  }
  return out;
}

}  // namespace bagflow::positive
