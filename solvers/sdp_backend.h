#pragma once
/// \file
/// The SDP backend interface (docs/architecture.md; docs/l2-two-level.md): a semidefinite program in LMI form
/// with block-diagonal structure and a linear objective, solved by SDPA (solvers/sdpa_sdp_backend.cc;
/// docs/l2-two-level.md says why SDPA). Vendor headers never appear here: this file speaks Eigen, std and our
/// own types. The result keeps the LP backend's contract: "did the call work" (CallStatus) apart from "what
/// the answer is" (ModelStatus), with the raw backend code kept for logs; an infeasible SDP is a status,
/// never an exception.
///
/// The SDP is
///     minimise   cᵀx + offset
///     subject to F_b(x) = F_b,0 + Σ_i x_i F_b,i ⪰ 0   for every block b,
/// with x ∈ ℝⁿ free and every F_b,i symmetric. A block is either a dense semidefinite block or a diagonal
/// block (a list of scalar linear inequalities f_j(x) ≥ 0, handled by the solver as an LP cone).
/// Strict inequalities (Q > 0) are the caller's business: impose F ⪰ εI with a margin of its choice.

#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "solvers/lp_backend.h"

namespace bagflow::solvers {

/// One coefficient of one matrix: F_{b,variable}(row, col) = F_{b,variable}(col, row) = value. `variable` is
/// −1 for the constant term F_{b,0}. Entries repeated for the same (variable, row, col), or given once in
/// each triangle, are summed; an off-diagonal entry always sets both triangles.
struct SdpEntry {
  int variable = -1;
  int row = 0;  ///< 0-based within the block
  int col = 0;
  double value = 0.0;
};

enum class SdpBlockKind {
  kSemidefinite,  ///< a dense symmetric block, F(x) ⪰ 0
  kDiagonal       ///< only diagonal entries: F(x)_jj ≥ 0 for every j (an LP cone)
};

struct SdpBlock {
  int size = 0;
  SdpBlockKind kind = SdpBlockKind::kSemidefinite;
  std::vector<SdpEntry> entries;

  /// Appends value · (E_rc + E_cr) / (1 + [r == c]) of `variable` (−1: the constant), i.e. one symmetric
  /// entry.
  void Add(int variable, int row, int col, double value) { entries.push_back({variable, row, col, value}); }
};

/// An SDP in LMI form (see the file comment).
struct SdpProblem {
  int num_variables = 0;
  Eigen::VectorXd cost;  ///< c, one per variable
  double objective_offset = 0.0;
  std::vector<SdpBlock> blocks;

  /// "" when consistent (sizes, indices in range, finite values, diagonal blocks without off-diagonal
  /// entries, at least one block), else the first rule broken, with the value.
  std::string Validate() const;
  /// F_b(x) as a dense symmetric matrix (diagonal blocks too), for checks and tests.
  Eigen::MatrixXd Evaluate(int block, const Eigen::VectorXd& x) const;
};

struct SdpSolveOptions {
  int iteration_limit = 200;       ///< interior-point iterations
  double tolerance = 1e-8;         ///< relative duality gap and feasibility (SDPA's epsilonStar/epsilonDash)
  double objective_bound = 1e10;   ///< |objective| beyond this is reported as unbounded
  bool stable_parameters = false;  ///< SDPA's "stable but slow" parameter set (for hard problems)
  /// A primal-feasible iterate whose objective is within this relative gap of the dual objective counts as
  /// optimal when the backend stops short of `tolerance` (a numerical breakdown near a degenerate optimum);
  /// raw_message says so. 0 = only the backend's own verdict.
  double acceptable_gap = 1e-6;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// The outcome of one SDP solve. `primal` (x) and the block values are empty unless the backend produced a
/// point (optimal, or a limit hit with a current iterate).
struct SdpSolveResult {
  CallStatus call_status = CallStatus::kOk;
  ModelStatus model_status = ModelStatus::kNotSolved;
  int raw_status = 0;                                                ///< the backend's phase code, for logs
  std::string raw_message;                                           ///< the backend's phase name, for logs
  double objective = std::numeric_limits<double>::quiet_NaN();       ///< cᵀx + offset at `primal`
  double dual_objective = std::numeric_limits<double>::quiet_NaN();  ///< the dual bound, with the offset
  Eigen::VectorXd primal;                                            ///< x, one per variable
  std::vector<Eigen::MatrixXd> slacks;                               ///< F_b(x), one per block (dense)
  std::vector<Eigen::MatrixXd> duals;  ///< the dual matrices Z_b ⪰ 0, one per block (dense)
  double primal_infeasibility = std::numeric_limits<double>::quiet_NaN();  ///< the backend's measure
  double dual_infeasibility = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  double solve_time_ms = 0.0;

  bool ok() const { return call_status == CallStatus::kOk; }
  bool optimal() const { return ok() && model_status == ModelStatus::kOptimal; }
};

/// A one-shot SDP solver. Not thread-safe; one per thread.
class SdpBackend {
 public:
  virtual ~SdpBackend() = default;
  /// Throws core::InputError when `problem.Validate()` or `options.Validate()` fails; a failure inside the
  /// backend is reported as CallStatus::kBackendError, never thrown.
  virtual SdpSolveResult Solve(const SdpProblem& problem, const SdpSolveOptions& options = {}) = 0;
  virtual std::string_view name() const = 0;
};

/// SDPA 7 (Debian's libsdpa-dev): a primal-dual interior-point method.
std::unique_ptr<SdpBackend> MakeSdpaBackend();

/// Solves `problem` once on a fresh SDPA backend.
SdpSolveResult SolveSdp(const SdpProblem& problem, const SdpSolveOptions& options = {});

}  // namespace bagflow::solvers
