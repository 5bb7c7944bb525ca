#include "solvers/lp_backend.h"

#include <cmath>

#include <fmt/format.h>

namespace bagflow::solvers {
namespace {

/// "" when the vector has one entry per `per` (rows or columns), else the rule broken.
std::string CheckSize(const Eigen::VectorXd& values, std::string_view name, int expected,
                      std::string_view per) {
  if (values.size() == expected) return {};
  return fmt::format("LP: {} has {} entries, expected {} (one per {})", name, values.size(), expected, per);
}

std::string CheckSizes(const LpProblem& problem) {
  const int rows = problem.num_rows();
  const int cols = problem.num_cols();
  for (const std::string& error : {CheckSize(problem.row_lower, "row_lower", rows, "row"),
                                   CheckSize(problem.row_upper, "row_upper", rows, "row"),
                                   CheckSize(problem.col_lower, "col_lower", cols, "column"),
                                   CheckSize(problem.col_upper, "col_upper", cols, "column"),
                                   CheckSize(problem.cost, "cost", cols, "column")}) {
    if (!error.empty()) return error;
  }
  return {};
}

std::string CheckCoefficients(const Eigen::SparseMatrix<double, Eigen::ColMajor>& a) {
  for (int col = 0; col < a.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double, Eigen::ColMajor>::InnerIterator it(a, col); it; ++it) {
      if (!std::isfinite(it.value())) {
        return fmt::format("LP entry (row {}, column {}): coefficient {} must be finite", it.row(), it.col(),
                           it.value());
      }
    }
  }
  return {};
}

std::string CheckBoundsAndCosts(const LpProblem& problem) {
  for (int row = 0; row < problem.num_rows(); ++row) {
    std::string error =
        ValidateBounds(fmt::format("LP row {}", row), problem.row_lower[row], problem.row_upper[row]);
    if (!error.empty()) return error;
  }
  for (int col = 0; col < problem.num_cols(); ++col) {
    std::string error =
        ValidateBounds(fmt::format("LP column {}", col), problem.col_lower[col], problem.col_upper[col]);
    if (!error.empty()) return error;
    if (!std::isfinite(problem.cost[col])) {
      return fmt::format("LP column {}: cost {} must be finite", col, problem.cost[col]);
    }
  }
  return {};
}

}  // namespace

std::string_view ToString(CallStatus status) {
  switch (status) {
    case CallStatus::kOk:
      return "ok";
    case CallStatus::kBackendError:
      return "backend error";
  }
  return "unknown call status";
}

std::string StatusText(const SolveResult& r) {
  if (!r.ok()) return fmt::format("backend error: {}", r.raw_message);
  return std::string(ToString(r.model_status));
}

std::string_view ToString(ModelStatus status) {
  switch (status) {
    case ModelStatus::kNotSolved:
      return "not solved";
    case ModelStatus::kOptimal:
      return "optimal";
    case ModelStatus::kInfeasible:
      return "infeasible";
    case ModelStatus::kUnbounded:
      return "unbounded";
    case ModelStatus::kIterationLimit:
      return "iteration limit";
    case ModelStatus::kTimeLimit:
      return "time limit";
    case ModelStatus::kNumericalFailure:
      return "numerical failure";
  }
  return "unknown model status";
}

std::string ValidateBounds(std::string_view entry, double lower, double upper) {
  if (std::isnan(lower)) return fmt::format("{}: lower bound is NaN", entry);
  if (std::isnan(upper)) return fmt::format("{}: upper bound is NaN", entry);
  if (lower == kInfinity) return fmt::format("{}: lower bound {} must be < +inf", entry, lower);
  if (upper == -kInfinity) return fmt::format("{}: upper bound {} must be > -inf", entry, upper);
  if (lower > upper) return fmt::format("{}: lower bound {} > upper bound {}", entry, lower, upper);
  return {};
}

std::string LpProblem::Validate() const {
  if (sense != Sense::kMinimise && sense != Sense::kMaximise) {
    return fmt::format("LP: sense {} is neither kMinimise nor kMaximise", static_cast<int>(sense));
  }
  if (!std::isfinite(objective_offset)) {
    return fmt::format("LP: objective_offset {} must be finite", objective_offset);
  }
  for (const std::string& error : {CheckSizes(*this), CheckCoefficients(constraints)}) {
    if (!error.empty()) return error;
  }
  return CheckBoundsAndCosts(*this);
}

std::string LpSolveOptions::Validate() const {
  if (iteration_limit < 0) {
    return fmt::format("LP options: iteration_limit {} must be >= 0", iteration_limit);
  }
  if (!(time_limit_s > 0.0)) {
    return fmt::format("LP options: time_limit_s {} must be > 0 (kInfinity for no limit)", time_limit_s);
  }
  if (!(primal_tolerance > 0.0 && primal_tolerance < 1.0)) {
    return fmt::format("LP options: primal_tolerance {} must be > 0 and < 1", primal_tolerance);
  }
  if (!(dual_tolerance > 0.0 && dual_tolerance < 1.0)) {
    return fmt::format("LP options: dual_tolerance {} must be > 0 and < 1", dual_tolerance);
  }
  if (algorithm != LpAlgorithm::kDualSimplex && algorithm != LpAlgorithm::kPrimalSimplex &&
      algorithm != LpAlgorithm::kAutomatic) {
    return fmt::format("LP options: algorithm {} is not an LpAlgorithm", static_cast<int>(algorithm));
  }
  return {};
}

SolveResult SolveLp(const LpProblem& problem, const LpSolveOptions& options) {
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(problem);
  return backend->Solve(options);
}

}  // namespace bagflow::solvers
