/// \file
/// LpBackend on COIN-OR Clp (ClpSimplex). Clp's headers stop here.
///
/// Clp behaviour this file relies on or works around (checked against Clp 1.17.6; tests/solvers/ pin it
/// down):
///  - Clp keeps no explicit zeros: ClpModel::loadProblem copies the matrix with CoinPackedMatrix's "remove
///  gaps
///    and small elements" copy (|a| ≤ 1e-21 dropped), and modifyCoefficient(…, 0.0) deletes the element. So
///    the nonzero pattern given to Build is kept here (matrix_, stored zeros included), and Clp is handed the
///    nonzeros of the current values: at Build, and again before the first solve after a SetCoefficient
///    (ClpModel::replaceMatrix, which keeps the status arrays and with them the basis).
///  - Each dual()/primal() call counts its iterations from 0 and, with startFinishOptions 0, rebuilds its
///  work
///    arrays, row copy and scaling from the model, so bound, cost and matrix changes between solves are safe.
///  - The wall-time limit is a deadline fixed when setMaximumWallSeconds is called, so it is set right before
///  a
///    solve. A stop on time is status 3 with secondary status 9.
///  - The dual simplex gives free columns fake bounds and can end on them: "optimal" with free columns at
///  ±1e10
///    and a huge objective when the LP is unbounded, or "primal infeasible" for a feasible LP with free
///    columns. Its "dual infeasible" means only that no dual feasible point exists (the primal may be
///    unbounded or infeasible). So an optimum claimed by the dual simplex is checked here (primal feasibility
///    and complementary slackness against the true bounds), and a failed check or an infeasible / unbounded /
///    error outcome gets a second opinion from the primal simplex, started from the slack basis: started from
///    the dual's final basis it can accept the dual's mistake (0 iterations, "optimal" at the fake bounds).
///  - With no nonzero left (every row and column empty), Clp's empty-problem shortcut reports an infeasible
///    LP as status 4 ("errors"), secondary 6. An empty row whose bounds exclude 0 is detected here instead,
///    before Clp runs.
///  - For a maximisation Clp reports duals and reduced costs in the maximisation's own sense; they are
///  negated to
///    give the minimisation convention that LpBackend promises.
///  - Clp asserts (and so aborts the process) on a cost of 1e25 or a finite bound of 1e100 in
///    ClpSimplex::createRim and ClpNonLinearCost; Solve checks every number against kMaxLpMagnitude first
///    and reports a backend error instead of running Clp.
///  - Clp's setters CoinAssert lower ≤ upper, and a column with upper bound −inf crashes its dual simplex;
///  both
///    are rejected by validation before they reach Clp.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <vector>

#include <ClpConfig.h>
#include <fmt/format.h>
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinError.hpp>
#include <CoinFinite.hpp>
#include <CoinPackedMatrix.hpp>

#include "core/error.h"
#include "solvers/lp_backend.h"

namespace bagflow::solvers {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor>;
using Clock = std::chrono::steady_clock;

/// Relative tolerance of the optimality check on the dual simplex's answers. Loose on purpose: it is there to
/// catch answers that are wrong, not to grade round-off.
constexpr double kOptimalityCheckTolerance = 1e-6;

double ToClp(double value) {
  if (value == kInfinity) return COIN_DBL_MAX;
  if (value == -kInfinity) return -COIN_DBL_MAX;
  return value;
}

double FromClp(double value) {
  if (value >= COIN_DBL_MAX) return kInfinity;
  if (value <= -COIN_DBL_MAX) return -kInfinity;
  return value;
}

std::vector<double> ToClp(const Eigen::VectorXd& values) {
  std::vector<double> clp(values.size());
  std::transform(values.begin(), values.end(), clp.begin(), [](double v) { return ToClp(v); });
  return clp;
}

/// The nonzeros of `a`, column-ordered, for Clp (which keeps no explicit zeros; see the file comment).
CoinPackedMatrix NonzerosForClp(const SparseMatrix& a) {
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> rows;
  std::vector<double> values;
  starts.reserve(a.cols() + 1);
  rows.reserve(a.nonZeros());
  values.reserve(a.nonZeros());
  for (int col = 0; col < a.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
      if (it.value() == 0.0) continue;
      rows.push_back(static_cast<int>(it.row()));
      values.push_back(it.value());
    }
    starts.push_back(static_cast<CoinBigIndex>(rows.size()));
  }
  return CoinPackedMatrix(true, static_cast<int>(a.rows()), static_cast<int>(a.cols()),
                          static_cast<CoinBigIndex>(values.size()), values.data(), rows.data(), starts.data(),
                          nullptr);
}

std::string_view DescribeClpStatus(int status) {
  switch (status) {
    case -1:
      return "unknown";
    case 0:
      return "optimal";
    case 1:
      return "primal infeasible";
    case 2:
      return "dual infeasible";
    case 3:
      return "stopped on iterations or time";
    case 4:
      return "stopped due to errors";
    case 5:
      return "stopped by event handler";
  }
  return "undocumented status";
}

std::string_view DescribeClpSecondaryStatus(int secondary) {
  switch (secondary) {
    case 0:
      return "none";
    case 1:
      return "primal infeasible because dual limit reached, or probably infeasible but not proven";
    case 2:
      return "scaled problem optimal, unscaled problem has primal infeasibilities";
    case 3:
      return "scaled problem optimal, unscaled problem has dual infeasibilities";
    case 4:
      return "scaled problem optimal, unscaled problem has primal and dual infeasibilities";
    case 5:
      return "giving up in primal with flagged variables";
    case 6:
      return "empty problem check";
    case 7:
      return "postsolve says not optimal";
    case 8:
      return "bad element check";
    case 9:
      return "stopped on time";
    case 10:
      return "stopped as primal feasible";
  }
  return secondary >= 100 ? "event handler code" : "undocumented secondary status";
}

/// The one place where Clp's status codes become a ModelStatus.
ModelStatus MapClpStatus(int status, int secondary, bool time_limit_reached) {
  switch (status) {
    case 0:
      return ModelStatus::kOptimal;
    case 1:
      return ModelStatus::kInfeasible;
    case 2:
      return ModelStatus::kUnbounded;
    case 3:
      return secondary == 9 || time_limit_reached ? ModelStatus::kTimeLimit : ModelStatus::kIterationLimit;
    case 4:
      return ModelStatus::kNumericalFailure;
    case 5:  // an event handler stopped it; we install none, and it is no answer
    default:
      return ModelStatus::kNotSolved;
  }
}

bool HasPoint(ModelStatus status) {
  return status == ModelStatus::kOptimal || status == ModelStatus::kIterationLimit ||
         status == ModelStatus::kTimeLimit;
}

std::string_view AlgorithmName(LpAlgorithm algorithm) {
  switch (algorithm) {
    case LpAlgorithm::kDualSimplex:
      return "dual simplex";
    case LpAlgorithm::kPrimalSimplex:
      return "primal simplex";
    case LpAlgorithm::kAutomatic:
      return "automatic";
  }
  return "unknown algorithm";
}

/// One call of a Clp algorithm and what it said.
struct ClpRun {
  LpAlgorithm algorithm;
  int status;
  int secondary;
  int iterations;

  std::string Describe() const {
    return fmt::format("Clp {}: status {} ({}), secondary status {} ({}), {} iterations",
                       AlgorithmName(algorithm), status, DescribeClpStatus(status), secondary,
                       DescribeClpSecondaryStatus(secondary), iterations);
  }
};

/// Whether one entry (a column, or a row's activity) with its bounds and its dual in the minimisation
/// convention satisfies primal feasibility and complementary slackness: bounds within the check tolerance
/// relative to the bound, duals beyond `dual_tolerance` only at the matching active bound.
bool SatisfiesOptimality(double value, double lower, double upper, double dual, double dual_tolerance) {
  // An absent (infinite) bound is never violated and never active.
  const double lower_gap = value - lower, upper_gap = upper - value;
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  const bool lower_active = has_lower && lower_gap <= kOptimalityCheckTolerance * (1.0 + std::abs(lower));
  const bool upper_active = has_upper && upper_gap <= kOptimalityCheckTolerance * (1.0 + std::abs(upper));
  if (has_lower && lower_gap < -kOptimalityCheckTolerance * (1.0 + std::abs(lower))) return false;
  if (has_upper && upper_gap < -kOptimalityCheckTolerance * (1.0 + std::abs(upper))) return false;
  // A positive dual needs the lower bound active, a negative one the upper bound.
  if (dual > dual_tolerance && !lower_active) return false;
  if (dual < -dual_tolerance && !upper_active) return false;
  return true;
}

/// Whether the point Clp reports satisfies the LP's optimality conditions against the true bounds.
bool LooksOptimal(const ClpSimplex& model) {
  const int rows = model.numberRows(), cols = model.numberColumns();
  const double direction =
      model.optimizationDirection();  // −1 flips a maximisation's duals to our convention
  const double* cost = model.getObjCoefficients();
  double cost_scale = 1.0;
  for (int col = 0; col < cols; ++col) cost_scale = std::max(cost_scale, std::abs(cost[col]));
  const double dual_tolerance = kOptimalityCheckTolerance * cost_scale;
  for (int col = 0; col < cols; ++col) {
    if (!SatisfiesOptimality(model.getColSolution()[col], FromClp(model.getColLower()[col]),
                             FromClp(model.getColUpper()[col]), direction * model.getReducedCost()[col],
                             dual_tolerance)) {
      return false;
    }
  }
  for (int row = 0; row < rows; ++row) {
    if (!SatisfiesOptimality(model.getRowActivity()[row], FromClp(model.getRowLower()[row]),
                             FromClp(model.getRowUpper()[row]), direction * model.getRowPrice()[row],
                             dual_tolerance)) {
      return false;
    }
  }
  return true;
}

/// Whether a first answer needs the other simplex method's opinion (see the file comment): any answer but a
/// checked optimum or a limit from the dual simplex (or Clp's automatic choice), an error from the primal.
bool NeedsSecondOpinion(LpAlgorithm algorithm, int status, bool looks_optimal) {
  if (status == 3 || status == 5) return false;
  if (algorithm == LpAlgorithm::kPrimalSimplex) return status == 4;
  return status != 0 || !looks_optimal;
}

/// Which of two runs to believe: the second when it is conclusive, else a first infeasible/unbounded claim.
const ClpRun& PickAnswer(const ClpRun& first, const ClpRun& second) {
  const bool second_conclusive = second.status >= 0 && second.status <= 3;
  if (second_conclusive || !(first.status == 1 || first.status == 2)) return second;
  return first;
}

/// What the exception being handled says; call only inside a catch block.
std::string DescribeCurrentException() {
  try {
    throw;
  } catch (const CoinError& e) {
    return fmt::format("Clp threw CoinError in {}::{}: {}", e.className(), e.methodName(), e.message());
  } catch (const std::exception& e) {
    return fmt::format("Clp threw: {}", e.what());
  } catch (...) {
    return "Clp threw an exception of unknown type";
  }
}

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

class ClpLpBackend final : public LpBackend {
 public:
  ClpLpBackend() { model_.setLogLevel(0); }

  void Build(const LpProblem& problem) override;
  int num_rows() const override { return static_cast<int>(matrix_.rows()); }
  int num_cols() const override { return static_cast<int>(matrix_.cols()); }
  void SetColumnBounds(int col, double lower, double upper) override;
  void SetColumnBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) override;
  void SetRowBounds(int row, double lower, double upper) override;
  void SetRowBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) override;
  void SetCost(int col, double cost) override;
  void SetCosts(const Eigen::VectorXd& cost) override;
  void SetCoefficient(int row, int col, double value) override;
  SolveResult Solve(const LpSolveOptions& options) override;
  void ResetBasis() override { has_basis_ = false; }
  std::string_view name() const override { return "clp"; }

 private:
  void CheckIndex(std::string_view where, std::string_view kind, int index, int size) const;
  void CheckBoundVectors(std::string_view where, std::string_view kind, const Eigen::VectorXd& lower,
                         const Eigen::VectorXd& upper, int size) const;
  SolveResult SolveWithClp(const LpSolveOptions& options, Clock::time_point start);
  void PrepareSolve(const LpSolveOptions& options, bool warm);
  std::string FindInfeasibleEmptyRow(double tolerance) const;
  std::string FindOutOfRange() const;
  ClpRun Run(LpAlgorithm algorithm, bool warm, int iteration_limit);
  void FillPoint(SolveResult& result) const;

  ClpSimplex model_;
  SparseMatrix matrix_;            ///< the pattern given to Build, stored zeros included, with current values
  std::vector<int> row_nonzeros_;  ///< nonzero values per row of matrix_
  Eigen::VectorXd cost_;
  double objective_offset_ = 0.0;
  Sense sense_ = Sense::kMinimise;
  bool has_basis_ = false;       ///< a basis from an earlier solve that the next solve may start from
  bool matrix_changed_ = false;  ///< SetCoefficient since Clp last got the matrix
};

void ClpLpBackend::Build(const LpProblem& problem) {
  if (std::string error = problem.Validate(); !error.empty()) {
    throw core::InputError("LpBackend::Build", error);
  }
  matrix_ = problem.constraints;
  matrix_.makeCompressed();  // keeps stored zeros; sorted row indices per column serve SetCoefficient
  row_nonzeros_.assign(matrix_.rows(), 0);
  for (int k = 0; k < matrix_.nonZeros(); ++k)
    row_nonzeros_[matrix_.innerIndexPtr()[k]] += matrix_.valuePtr()[k] != 0.0;
  cost_ = problem.cost;
  objective_offset_ = problem.objective_offset;
  sense_ = problem.sense;
  has_basis_ = false;
  matrix_changed_ = false;
  const std::vector<double> col_lower = ToClp(problem.col_lower), col_upper = ToClp(problem.col_upper);
  const std::vector<double> row_lower = ToClp(problem.row_lower), row_upper = ToClp(problem.row_upper);
  try {
    model_.loadProblem(NonzerosForClp(matrix_), col_lower.data(), col_upper.data(), problem.cost.data(),
                       row_lower.data(), row_upper.data());
  } catch (const CoinError& e) {
    throw core::RuntimeError(
        fmt::format("Clp could not load the LP: {}::{}: {}", e.className(), e.methodName(), e.message()));
  }
  model_.setOptimizationDirection(sense_ == Sense::kMaximise ? -1.0 : 1.0);
}

void ClpLpBackend::CheckIndex(std::string_view where, std::string_view kind, int index, int size) const {
  if (index < 0 || index >= size) {
    throw core::InputError(std::string(where), fmt::format("LP {} {} is out of range (the LP has {} {}s)",
                                                           kind, index, size, kind));
  }
}

void ClpLpBackend::CheckBoundVectors(std::string_view where, std::string_view kind,
                                     const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                     int size) const {
  if (lower.size() != size || upper.size() != size) {
    throw core::InputError(std::string(where), fmt::format("{} lower and {} upper bounds for the LP's {} {}s",
                                                           lower.size(), upper.size(), size, kind));
  }
  for (int i = 0; i < size; ++i) {
    if (std::string error = ValidateBounds(fmt::format("LP {} {}", kind, i), lower[i], upper[i]);
        !error.empty()) {
      throw core::InputError(std::string(where), error);
    }
  }
}

void ClpLpBackend::SetColumnBounds(int col, double lower, double upper) {
  constexpr std::string_view kWhere = "LpBackend::SetColumnBounds";
  CheckIndex(kWhere, "column", col, num_cols());
  if (std::string error = ValidateBounds(fmt::format("LP column {}", col), lower, upper); !error.empty()) {
    throw core::InputError(std::string(kWhere), error);
  }
  model_.setColumnBounds(col, ToClp(lower), ToClp(upper));
}

void ClpLpBackend::SetColumnBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  CheckBoundVectors("LpBackend::SetColumnBounds", "column", lower, upper, num_cols());
  for (int col = 0; col < num_cols(); ++col)
    model_.setColumnBounds(col, ToClp(lower[col]), ToClp(upper[col]));
}

void ClpLpBackend::SetRowBounds(int row, double lower, double upper) {
  constexpr std::string_view kWhere = "LpBackend::SetRowBounds";
  CheckIndex(kWhere, "row", row, num_rows());
  if (std::string error = ValidateBounds(fmt::format("LP row {}", row), lower, upper); !error.empty()) {
    throw core::InputError(std::string(kWhere), error);
  }
  model_.setRowBounds(row, ToClp(lower), ToClp(upper));
}

void ClpLpBackend::SetRowBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  CheckBoundVectors("LpBackend::SetRowBounds", "row", lower, upper, num_rows());
  for (int row = 0; row < num_rows(); ++row) model_.setRowBounds(row, ToClp(lower[row]), ToClp(upper[row]));
}

void ClpLpBackend::SetCost(int col, double cost) {
  constexpr std::string_view kWhere = "LpBackend::SetCost";
  CheckIndex(kWhere, "column", col, num_cols());
  if (!std::isfinite(cost)) {
    throw core::InputError(std::string(kWhere),
                           fmt::format("LP column {}: cost {} must be finite", col, cost));
  }
  cost_[col] = cost;
  model_.setObjectiveCoefficient(col, cost);
}

void ClpLpBackend::SetCosts(const Eigen::VectorXd& cost) {
  constexpr std::string_view kWhere = "LpBackend::SetCosts";
  if (cost.size() != num_cols()) {
    throw core::InputError(std::string(kWhere),
                           fmt::format("{} costs for the LP's {} columns", cost.size(), num_cols()));
  }
  for (int col = 0; col < num_cols(); ++col) {
    if (!std::isfinite(cost[col])) {
      throw core::InputError(std::string(kWhere),
                             fmt::format("LP column {}: cost {} must be finite", col, cost[col]));
    }
  }
  cost_ = cost;
  for (int col = 0; col < num_cols(); ++col) model_.setObjectiveCoefficient(col, cost[col]);
}

void ClpLpBackend::SetCoefficient(int row, int col, double value) {
  constexpr std::string_view kWhere = "LpBackend::SetCoefficient";
  CheckIndex(kWhere, "row", row, num_rows());
  CheckIndex(kWhere, "column", col, num_cols());
  if (!std::isfinite(value)) {
    throw core::InputError(
        std::string(kWhere),
        fmt::format("LP entry (row {}, column {}): coefficient {} must be finite", row, col, value));
  }
  const int* first = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col];
  const int* last = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col + 1];
  const int* found = std::lower_bound(first, last, row);
  if (found == last || *found != row) {
    throw core::InputError(std::string(kWhere),
                           fmt::format("LP entry (row {}, column {}) is not in the nonzero pattern given to "
                                       "Build (stored zeros count); Build again to change the pattern",
                                       row, col));
  }
  double& stored = matrix_.valuePtr()[found - matrix_.innerIndexPtr()];
  if (stored == value) return;
  row_nonzeros_[row] += (value != 0.0) - (stored != 0.0);
  stored = value;
  matrix_changed_ = true;
}

SolveResult ClpLpBackend::Solve(const LpSolveOptions& options) {
  if (std::string error = options.Validate(); !error.empty()) {
    throw core::InputError("LpBackend::Solve", error);
  }
  const Clock::time_point start = Clock::now();
  SolveResult result;
  try {
    result = SolveWithClp(options, start);
  } catch (...) {
    result = SolveResult{};
    result.call_status = CallStatus::kBackendError;
    result.raw_message = DescribeCurrentException();
    has_basis_ = false;  // whatever Clp left behind is not a basis to trust
  }
  result.solve_time_ms = MillisecondsSince(start);
  return result;
}

void ClpLpBackend::PrepareSolve(const LpSolveOptions& options, bool warm) {
  if (matrix_changed_) {
    // ClpModel takes ownership of the new matrix and keeps the status arrays, so the basis survives.
    model_.replaceMatrix(new CoinPackedMatrix(NonzerosForClp(matrix_)), true);
    matrix_changed_ = false;
  }
  if (!warm && model_.statusExists()) model_.allSlackBasis(true);
  model_.setPrimalTolerance(options.primal_tolerance);
  model_.setDualTolerance(options.dual_tolerance);
  model_.setMaximumSeconds(-1.0);
  model_.setMaximumWallSeconds(std::isinf(options.time_limit_s) ? -1.0 : options.time_limit_s);
}

std::string ClpLpBackend::FindInfeasibleEmptyRow(double tolerance) const {
  for (int row = 0; row < num_rows(); ++row) {
    if (row_nonzeros_[row] != 0) continue;
    const double lower = FromClp(model_.getRowLower()[row]), upper = FromClp(model_.getRowUpper()[row]);
    if (lower > tolerance || upper < -tolerance) {
      return fmt::format(
          "LP row {} has no nonzero coefficient and its bounds [{}, {}] exclude 0, so the LP is "
          "infeasible (found before running Clp)",
          row, lower, upper);
    }
  }
  return {};
}

// The first number Clp must not see (kMaxLpMagnitude), or "" when there is none.
std::string ClpLpBackend::FindOutOfRange() const {
  auto too_large = [](double value) { return std::isfinite(value) && std::abs(value) >= kMaxLpMagnitude; };
  auto describe = [](std::string_view what, int index, std::string_view part, double value) {
    return fmt::format("LP {} {}: {} {} is beyond the solver's range (|value| < {}); Clp was not run", what,
                       index, part, value, kMaxLpMagnitude);
  };
  for (int col = 0; col < num_cols(); ++col) {
    if (too_large(cost_[col])) return describe("column", col, "cost", cost_[col]);
    const double lower = FromClp(model_.getColLower()[col]), upper = FromClp(model_.getColUpper()[col]);
    if (too_large(lower)) return describe("column", col, "lower bound", lower);
    if (too_large(upper)) return describe("column", col, "upper bound", upper);
  }
  for (int row = 0; row < num_rows(); ++row) {
    const double lower = FromClp(model_.getRowLower()[row]), upper = FromClp(model_.getRowUpper()[row]);
    if (too_large(lower)) return describe("row", row, "lower bound", lower);
    if (too_large(upper)) return describe("row", row, "upper bound", upper);
  }
  for (int col = 0; col < matrix_.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(matrix_, col); it; ++it) {
      if (too_large(it.value())) {
        return fmt::format(
            "LP entry (row {}, column {}): coefficient {} is beyond the solver's range (|value| "
            "< {}); Clp was not run",
            it.row(), col, it.value(), kMaxLpMagnitude);
      }
    }
  }
  return {};
}

ClpRun ClpLpBackend::Run(LpAlgorithm algorithm, bool warm, int iteration_limit) {
  model_.setMaximumIterations(iteration_limit);
  model_.setNumberIterations(0);
  switch (algorithm) {
    case LpAlgorithm::kDualSimplex:
      model_.dual();
      break;
    case LpAlgorithm::kPrimalSimplex:
      model_.primal();
      break;
    case LpAlgorithm::kAutomatic:
      // From scratch Clp picks the method and presolves. From a basis, initialSolve without presolve took
      // more pivots than the cold solve in tests/solvers/, so a warm solve uses the dual simplex, as Clp's
      // own re-solves do.
      if (warm) {
        model_.dual();
      } else {
        ClpSolve solve_options;
        model_.initialSolve(solve_options);
      }
      break;
  }
  return ClpRun{algorithm, model_.status(), model_.secondaryStatus(), model_.numberIterations()};
}

SolveResult ClpLpBackend::SolveWithClp(const LpSolveOptions& options, Clock::time_point start) {
  SolveResult result;
  result.warm_started = options.warm_start && has_basis_;
  PrepareSolve(options, result.warm_started);
  if (std::string reason = FindOutOfRange(); !reason.empty()) {
    result.call_status = CallStatus::kBackendError;
    result.warm_started = false;
    result.raw_status = -1;  // Clp's "unknown": it did not run
    result.raw_message = reason;
    return result;
  }
  if (std::string reason = FindInfeasibleEmptyRow(options.primal_tolerance); !reason.empty()) {
    result.model_status = ModelStatus::kInfeasible;
    result.warm_started = false;
    result.raw_status = -1;  // Clp's "unknown": it did not run
    result.raw_message = reason;
    return result;
  }
  std::vector<ClpRun> runs{Run(options.algorithm, result.warm_started, options.iteration_limit)};
  has_basis_ = true;
  std::size_t answer = 0;
  if (NeedsSecondOpinion(options.algorithm, runs[0].status, runs[0].status == 0 && LooksOptimal(model_))) {
    const LpAlgorithm other = options.algorithm == LpAlgorithm::kPrimalSimplex ? LpAlgorithm::kDualSimplex
                                                                               : LpAlgorithm::kPrimalSimplex;
    // From scratch: the first run's final state can be what is wrong (free columns parked at fake bounds).
    model_.allSlackBasis(true);
    runs.push_back(Run(other, /*warm=*/false, std::max(0, options.iteration_limit - runs[0].iterations)));
    answer = &PickAnswer(runs[0], runs[1]) == &runs[0] ? 0 : 1;
  }
  for (const ClpRun& run : runs) {
    result.iterations += run.iterations;
    result.raw_message += (result.raw_message.empty() ? "" : "; then ") + run.Describe();
  }
  if (runs.size() == 2 && answer == 0) result.raw_message += "; the first answer stands";
  result.raw_status = runs[answer].status;
  result.raw_secondary_status = runs[answer].secondary;
  const bool time_limit_reached = MillisecondsSince(start) >= 1000.0 * options.time_limit_s;
  result.model_status = MapClpStatus(result.raw_status, result.raw_secondary_status, time_limit_reached);
  // Clp's arrays hold the last run's point; a first run's answer is infeasible/unbounded and has none.
  if (HasPoint(result.model_status) && answer + 1 == runs.size()) FillPoint(result);
  return result;
}

void ClpLpBackend::FillPoint(SolveResult& result) const {
  const int rows = num_rows();
  const int cols = num_cols();
  result.primal = Eigen::Map<const Eigen::VectorXd>(model_.getColSolution(), cols);
  result.row_activity = Eigen::Map<const Eigen::VectorXd>(model_.getRowActivity(), rows);
  result.row_duals = Eigen::Map<const Eigen::VectorXd>(model_.getRowPrice(), rows);
  result.reduced_costs = Eigen::Map<const Eigen::VectorXd>(model_.getReducedCost(), cols);
  if (sense_ == Sense::kMaximise) {
    // Clp reports a maximisation's duals in its own sense; LpBackend promises the minimisation convention.
    result.row_duals = -result.row_duals;
    result.reduced_costs = -result.reduced_costs;
  }
  result.objective = cost_.dot(result.primal) + objective_offset_;
}

}  // namespace

std::unique_ptr<LpBackend> MakeClpBackend() { return std::make_unique<ClpLpBackend>(); }

std::string ClpVersion() { return CLP_VERSION; }

}  // namespace bagflow::solvers
