#pragma once
/// \file
/// The LP backend interface (docs/architecture.md): build a sparse LP once; update bounds, right-hand sides,
/// costs and coefficients on the existing nonzero pattern; re-solve warm from the previous basis; rebuild
/// when the pattern changes. Vendor headers never appear here: this file speaks Eigen, std and our own types.
///
/// The LP is
///     minimise (or maximise)  cᵀx + offset
///     subject to              row_lower ≤ A x ≤ row_upper,   col_lower ≤ x ≤ col_upper,
/// with ±kInfinity for absent bounds (an equality row has row_lower == row_upper).

#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace bagflow::solvers {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The largest magnitude of a finite bound, cost or coefficient a backend is given: Clp aborts the process
/// on a cost of 1e25 or a bound of 1e100 (its own assertions), and its tolerances mean nothing far below
/// that. Solve reports an LP holding a larger number as CallStatus::kBackendError without running Clp.
inline constexpr double kMaxLpMagnitude = 1e15;

/// Did the call itself work? (Kept apart from what the answer is, as HiGHS does.)
enum class CallStatus {
  kOk,           ///< the backend ran; see ModelStatus for the answer
  kBackendError  ///< the backend failed to run (an exception inside it, an unusable model)
};

/// What the answer is.
enum class ModelStatus {
  kNotSolved,
  kOptimal,
  kInfeasible,  ///< primal infeasible
  kUnbounded,   ///< primal unbounded (dual infeasible)
  kIterationLimit,
  kTimeLimit,
  kNumericalFailure
};

std::string_view ToString(CallStatus status);
std::string_view ToString(ModelStatus status);

/// "" when [lower, upper] is a usable pair of bounds of `entry` (e.g. "LP column 3"), else the first rule
/// broken, prefixed by `entry`: no NaN, lower < +kInfinity, upper > −kInfinity, lower ≤ upper
/// ("LP column 3: lower bound 2 > upper bound 1").
std::string ValidateBounds(std::string_view entry, double lower, double upper);

/// The outcome of one solve. Vectors are empty unless the backend produced a point (optimal, or a limit hit
/// with a current iterate).
struct SolveResult {
  CallStatus call_status = CallStatus::kOk;
  ModelStatus model_status = ModelStatus::kNotSolved;
  int raw_status = 0;            ///< the backend's own primary status code, for logs
  int raw_secondary_status = 0;  ///< the backend's secondary status code, for logs
  std::string raw_message;       ///< backend-specific explanation, for logs
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< including the offset
  Eigen::VectorXd primal;                                       ///< x, one per column
  Eigen::VectorXd row_activity;                                 ///< A x, one per row
  /// Dual values of the rows in the sign convention of a minimisation: ∂objective/∂(active row bound) for a
  /// minimisation; for a maximisation, the duals of the equivalent minimisation of −cᵀx. In either sense a
  /// row at its lower bound has a dual ≥ 0 and a row at its upper bound a dual ≤ 0.
  Eigen::VectorXd row_duals;
  Eigen::VectorXd reduced_costs;  ///< one per column, c − Aᵀ·row_duals in the same (minimisation) convention
  int iterations = 0;             ///< simplex iterations of this solve
  double solve_time_ms = 0.0;  ///< wall time of this solve
  bool warm_started = false;   ///< true when the solve started from the previous basis

  bool ok() const { return call_status == CallStatus::kOk; }
  bool optimal() const { return ok() && model_status == ModelStatus::kOptimal; }
};

/// The status for logs and controller.csv: the model status ("optimal", "infeasible", …), or "backend error:
/// <message>" when the backend call itself failed.
std::string StatusText(const SolveResult& result);

enum class Sense { kMinimise, kMaximise };

/// A sparse LP. The nonzero pattern of `constraints` (explicitly stored zeros included) is the pattern on
/// which LpBackend::SetCoefficient may later change values.
struct LpProblem {
  Eigen::SparseMatrix<double, Eigen::ColMajor> constraints;  ///< A: rows × cols
  Eigen::VectorXd row_lower, row_upper;                      ///< one per row
  Eigen::VectorXd col_lower, col_upper;                      ///< one per column
  Eigen::VectorXd cost;                                      ///< c, one per column
  double objective_offset = 0.0;
  Sense sense = Sense::kMinimise;

  int num_rows() const { return static_cast<int>(constraints.rows()); }
  int num_cols() const { return static_cast<int>(constraints.cols()); }
  /// "" when consistent, else the first rule broken (sizes, NaN, lower > upper), with the value.
  std::string Validate() const;
};

/// kAutomatic lets the backend choose (Clp: initialSolve, with presolve, from scratch; the dual simplex from
/// a basis).
enum class LpAlgorithm { kDualSimplex, kPrimalSimplex, kAutomatic };

struct LpSolveOptions {
  int iteration_limit = 1'000'000;  ///< simplex iterations per solve
  double time_limit_s = kInfinity;  ///< wall time per solve
  bool warm_start = true;           ///< start from the previous basis when there is one
  LpAlgorithm algorithm = LpAlgorithm::kDualSimplex;
  double primal_tolerance = 1e-9;
  double dual_tolerance = 1e-9;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// A solver backend with the build-once / update / warm-start lifecycle. Not thread-safe; one per thread.
/// Updates between solves touch only what changed; the backend keeps its basis across them.
class LpBackend {
 public:
  virtual ~LpBackend() = default;

  /// Loads (or reloads, when the pattern changed) the whole problem and forgets any basis.
  /// Throws core::InputError when `problem.Validate()` fails.
  virtual void Build(const LpProblem& problem) = 0;

  virtual int num_rows() const = 0;
  virtual int num_cols() const = 0;

  /// Bounds of one column / of all columns. Throws core::InputError on an index out of range or bounds that
  /// ValidateBounds rejects (NaN, lower > upper, …).
  virtual void SetColumnBounds(int col, double lower, double upper) = 0;
  virtual void SetColumnBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) = 0;
  /// Bounds (right-hand sides) of one row / of all rows; they throw like SetColumnBounds.
  virtual void SetRowBounds(int row, double lower, double upper) = 0;
  virtual void SetRowBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) = 0;
  /// Objective coefficients. Throws core::InputError on an index out of range or a cost that is not finite.
  virtual void SetCost(int col, double cost) = 0;
  virtual void SetCosts(const Eigen::VectorXd& cost) = 0;
  /// Changes A(row, col), which must be in the pattern given to Build (a stored zero counts); a zero written
  /// here stays in the pattern. Throws core::InputError for an entry outside the pattern.
  virtual void SetCoefficient(int row, int col, double value) = 0;

  /// Solves from the previous basis when `options.warm_start` and one exists, else from scratch. Throws
  /// core::InputError when `options.Validate()` fails; a failure inside the backend, or a number beyond
  /// kMaxLpMagnitude, is reported as CallStatus::kBackendError, never thrown.
  virtual SolveResult Solve(const LpSolveOptions& options = {}) = 0;
  /// Forgets the basis: the next solve is cold.
  virtual void ResetBasis() = 0;

  virtual std::string_view name() const = 0;
};

/// COIN-OR Clp.
std::unique_ptr<LpBackend> MakeClpBackend();

/// The version of the Clp bagflow was built with, e.g. "1.17.6" (its CLP_VERSION).
std::string ClpVersion();

/// Builds `problem` on a fresh Clp backend and solves it once.
SolveResult SolveLp(const LpProblem& problem, const LpSolveOptions& options = {});

}  // namespace bagflow::solvers
