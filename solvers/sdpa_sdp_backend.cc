// SdpBackend on SDPA 7 (Debian's libsdpa-dev, a static library). SDPA's callable interface solves
//     minimise Σ c_i x_i  subject to  X = Σ_i F_i x_i − F_0 ⪰ 0,
// the LMI form of sdp_backend.h with SDPA's F_0 = −(our constant term). Two habits of SDPA shape this file:
// it prints diagnostics on std::cout (captured here, so that `--json` output stays clean) and it calls exit()
// on malformed input (prevented by validating everything before it sees the problem).
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <sdpa_call.h>

#include "core/error.h"
#include "solvers/sdp_backend.h"

namespace bagflow::solvers {
namespace {

using Clock = std::chrono::steady_clock;

// Redirects std::cout into a buffer for the lifetime of the object (SDPA's rMessage writes there).
class CoutCapture {
 public:
  CoutCapture() : previous_(std::cout.rdbuf(buffer_.rdbuf())) {}
  ~CoutCapture() { std::cout.rdbuf(previous_); }
  CoutCapture(const CoutCapture&) = delete;
  CoutCapture& operator=(const CoutCapture&) = delete;
  std::string Text() const { return buffer_.str(); }

 private:
  std::ostringstream buffer_;
  std::streambuf* previous_;
};

// (variable + 1, block, row, col) with row <= col → summed value: SDPA wants each upper-triangle entry once.
using EntryKey = std::tuple<int, int, int, int>;

std::map<EntryKey, double> SummedEntries(const SdpProblem& problem) {
  std::map<EntryKey, double> sums;
  for (int b = 0; b < static_cast<int>(problem.blocks.size()); ++b) {
    for (const SdpEntry& e : problem.blocks[b].entries) {
      const int r = std::min(e.row, e.col), c = std::max(e.row, e.col);
      sums[{e.variable + 1, b, r, c}] += e.value;
    }
  }
  return sums;
}

void LoadProblem(const SdpProblem& problem, const SdpSolveOptions& options, SDPA& sdpa) {
  sdpa.setDisplay(nullptr);
  sdpa.setResultFile(nullptr);
  sdpa.setParameterType(options.stable_parameters ? SDPA::PARAMETER_STABLE_BUT_SLOW
                                                  : SDPA::PARAMETER_DEFAULT);
  sdpa.setParameterMaxIteration(options.iteration_limit);
  sdpa.setParameterEpsilonStar(options.tolerance);
  sdpa.setParameterEpsilonDash(options.tolerance);
  // SDPA declares "unbounded" when the objective passes these bounds; its defaults (±1e5) are too tight
  // for a general interface.
  sdpa.setParameterLowerBound(-options.objective_bound);
  sdpa.setParameterUpperBound(options.objective_bound);
  sdpa.setNumThreads(1);  // deterministic, and the problems are small
  sdpa.inputConstraintNumber(problem.num_variables);
  sdpa.inputBlockNumber(static_cast<int>(problem.blocks.size()));
  for (int b = 0; b < static_cast<int>(problem.blocks.size()); ++b) {
    sdpa.inputBlockSize(b + 1, problem.blocks[b].size);
    sdpa.inputBlockType(b + 1, problem.blocks[b].kind == SdpBlockKind::kDiagonal ? SDPA::LP : SDPA::SDP);
  }
  sdpa.initializeUpperTriangleSpace();
  for (int i = 0; i < problem.num_variables; ++i) sdpa.inputCVec(i + 1, problem.cost[i]);
  for (const auto& [key, value] : SummedEntries(problem)) {
    if (value == 0.0) continue;
    const auto [k, b, r, c] = key;
    sdpa.inputElement(k, b + 1, r + 1, c + 1, k == 0 ? -value : value);
  }
  sdpa.initializeUpperTriangle();
  sdpa.initializeSolve();
}

// SDPA's phase, by its name (the callable interface's enum values and names disagree in 7.3, the names are
// the documented ones), mapped to our status. "p" is SDPA's primal: our problem in x.
ModelStatus MapPhase(const std::string& phase, double relative_gap, int iterations,
                     const SdpSolveOptions& options, std::string* note) {
  if (phase == "pdOPT") return ModelStatus::kOptimal;
  if (phase == "pINF_dFEAS" || phase == "dUNBD" || phase == "pdINF") return ModelStatus::kInfeasible;
  if (phase == "pFEAS_dINF" || phase == "pUNBD") return ModelStatus::kUnbounded;
  if ((phase == "pdFEAS" || phase == "pFEAS") && relative_gap <= options.acceptable_gap) {
    // The iterate is primal feasible and its objective within acceptable_gap of the dual one, but SDPA
    // stopped short of its own criterion: it does so on degenerate problems whose optimum has a singular
    // slack (every tight LMI has one), typically by a Cholesky breakdown of its Schur complement.
    *note = fmt::format("{} accepted as optimal (relative gap {:.3g})", phase, relative_gap);
    return ModelStatus::kOptimal;
  }
  if (iterations >= options.iteration_limit) return ModelStatus::kIterationLimit;
  return ModelStatus::kNumericalFailure;
}

Eigen::MatrixXd BlockMatrix(const double* values, int size, bool diagonal) {
  if (values == nullptr) return {};
  if (diagonal) return Eigen::Map<const Eigen::VectorXd>(values, size).asDiagonal();
  return Eigen::Map<const Eigen::MatrixXd>(values, size, size);  // column-major, as SDPA stores it
}

void Extract(const SdpProblem& problem, SDPA& sdpa, SdpSolveResult& result) {
  const double* x = sdpa.getResultXVec();
  if (x == nullptr) return;
  result.primal = Eigen::Map<const Eigen::VectorXd>(x, problem.num_variables);
  if (!result.primal.allFinite()) {
    result.primal.resize(0);
    return;
  }
  result.objective = problem.cost.dot(result.primal) + problem.objective_offset;
  result.dual_objective = sdpa.getDualObj() + problem.objective_offset;
  for (int b = 0; b < static_cast<int>(problem.blocks.size()); ++b) {
    const bool diagonal = problem.blocks[b].kind == SdpBlockKind::kDiagonal;
    // The slack is recomputed from x rather than read back, so that it is exactly F(x) of the caller's data.
    result.slacks.push_back(problem.Evaluate(b, result.primal));
    result.duals.push_back(BlockMatrix(sdpa.getResultYMat(b + 1), problem.blocks[b].size, diagonal));
  }
}

class SdpaBackend final : public SdpBackend {
 public:
  SdpSolveResult Solve(const SdpProblem& problem, const SdpSolveOptions& options) override {
    if (std::string error = problem.Validate(); !error.empty()) throw core::InputError("SdpBackend", error);
    if (std::string error = options.Validate(); !error.empty()) throw core::InputError("SdpBackend", error);
    SdpSolveResult result;
    const auto start = Clock::now();
    CoutCapture capture;
    try {
      SDPA sdpa;
      LoadProblem(problem, options, sdpa);
      sdpa.solve();
      char phase[32] = {0};
      sdpa.getPhaseString(phase);
      std::string name(phase);
      name.erase(name.find_last_not_of(' ') + 1);
      result.raw_status = static_cast<int>(sdpa.getPhaseValue());
      result.iterations = sdpa.getIteration();
      result.primal_infeasibility = sdpa.getPrimalError();
      result.dual_infeasibility = sdpa.getDualError();
      const double p = sdpa.getPrimalObj(), d = sdpa.getDualObj();
      const double gap = std::abs(p - d) / std::max(1.0, 0.5 * (std::abs(p) + std::abs(d)));
      std::string note;
      result.model_status = MapPhase(name, gap, result.iterations, options, &note);
      result.raw_message = note.empty() ? name : name + "; " + note;
      // An infeasible or unbounded problem has no point worth returning (SDPA's iterate diverges there).
      if (result.model_status != ModelStatus::kInfeasible && result.model_status != ModelStatus::kUnbounded) {
        Extract(problem, sdpa, result);
      }
      sdpa.terminate();
    } catch (const std::exception& e) {
      result.call_status = CallStatus::kBackendError;
      result.raw_message = fmt::format("SDPA threw: {}", e.what());
    } catch (...) {
      result.call_status = CallStatus::kBackendError;
      result.raw_message = "SDPA threw an unknown exception";
    }
    if (const std::string text = capture.Text(); !text.empty()) {
      std::string flat = text;
      for (char& ch : flat) ch = ch == '\n' ? ';' : ch;
      result.raw_message += " [SDPA: " + flat + "]";
    }
    result.solve_time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return result;
  }

  std::string_view name() const override { return "sdpa"; }
};

}  // namespace

std::unique_ptr<SdpBackend> MakeSdpaBackend() { return std::make_unique<SdpaBackend>(); }

}  // namespace bagflow::solvers
