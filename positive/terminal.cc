#include "positive/terminal.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "positive/lp_builder.h"

namespace bagflow::positive {
namespace {

constexpr const char* kWhere = "positive::ComputeTerminalSet";

void CheckTerminalInput(const PositiveSystem& s, const Eigen::VectorXd& omega_max, const TerminalOptions& o) {
  if (const std::string e = s.Validate(); !e.empty()) throw core::InputError(kWhere, e);
  if (const std::string e = o.Validate(); !e.empty()) throw core::InputError(kWhere, e);
  const auto check = [](const char* what, Eigen::Index got, Eigen::Index want) {
    if (got != want)
      throw core::InputError(kWhere, fmt::format("{} has {} entries, expected {}", what, got, want));
  };
  check("omega_max", omega_max.size(), s.num_disturbances());
  const Eigen::Index rows = o.control_rows.size() > 0 ? o.control_rows.rows() : s.num_inputs();
  if (o.control_rows.size() > 0) check("control_rows (columns)", o.control_rows.cols(), s.num_inputs());
  check("control_upper", o.control_upper.size(), rows);
  if (o.box_shape.size() > 0) check("box_shape", o.box_shape.size(), s.n());
  if (o.box_upper.size() > 0) check("box_upper", o.box_upper.size(), s.n());
}

struct TerminalColumns {
  int p = 0, s = 0, r = 0;
  internal::GainColumns g;
};

// Builds the rows of (4.24) listed in terminal.h.
solvers::LpProblem BuildTerminalLp(const PositiveSystem& sys, const Eigen::VectorXd& omega_max,
                                   const TerminalOptions& o, TerminalColumns& c) {
  const int n = sys.n();
  const double eps = o.strict_margin;
  internal::LpBuilder lp;
  c.p = lp.AddColumns(n, eps, solvers::kInfinity, 0.0);  // (4.24a)
  c.s = lp.AddColumn(0.0, solvers::kInfinity, -1.0);     // first LP: maximise s
  c.r = lp.AddColumn(eps, solvers::kInfinity, 0.0);      // (4.24g)
  c.g = internal::AddGainColumns(lp, internal::GainPattern(sys, o.presolve_gain_pattern), false, 0.0);
  internal::AddPositivityRows(lp, sys.a, sys.b2, c.g, c.p, true);   // (4.24b)
  internal::AddPositivityRows(lp, sys.c, sys.d12, c.g, c.p, true);  // (4.24f)
  SparseMatrix a_minus = sys.a;
  for (int i = 0; i < n; ++i) a_minus.coeffRef(i, i) -= o.lambda;
  internal::AddRowSums(lp, a_minus, sys.b2, c.g, c.p, (-(sys.b1 * omega_max).array() - eps).matrix(), -1,
                       0.0);  // (4.24c)
  // (4.24d) with ū = 0: G Y 1 ≤ u_max − G ū (Y ≥ 0 gives 0 ≤ Y 1).
  const SparseMatrix identity = [&] {
    SparseMatrix i(sys.num_inputs(), sys.num_inputs());
    i.setIdentity();
    return i;
  }();
  const SparseMatrix& g_rows = o.control_rows.size() > 0 ? o.control_rows : identity;
  const SparseMatrix no_states(g_rows.rows(), n);
  internal::AddRowSums(lp, no_states, g_rows, c.g, c.p, o.control_upper, -1, 0.0);
  // p ≥ s·shape.
  for (int i = 0; i < n; ++i) {
    const int row = lp.AddRow(0.0, solvers::kInfinity);
    lp.Add(row, c.p + i, 1.0);
    lp.Add(row, c.s, -(o.box_shape.size() > 0 ? o.box_shape[i] : 1.0));
  }
  // (4.24h): ‖q_z‖ 1ᵀ(C P + D₁₂ Y) 1 + ‖q_u‖ 1ᵀ Y 1 − (1 − λ) r ≤ 0.
  const Eigen::RowVectorXd ones_z = Eigen::RowVectorXd::Ones(sys.num_outputs());
  const SparseMatrix cost_c = (o.output_weight_max * ones_z * sys.c).sparseView();
  const Eigen::RowVectorXd u_weight = o.output_weight_max * ones_z * sys.d12 +
                                      o.input_weight_max * Eigen::RowVectorXd::Ones(sys.num_inputs());
  const SparseMatrix cost_u = u_weight.sparseView();
  internal::AddRowSums(lp, cost_c, cost_u, c.g, c.p, Eigen::VectorXd::Zero(1), c.r, -(1.0 - o.lambda));
  solvers::LpProblem problem = lp.Finish(solvers::Sense::kMinimise);
  for (int i = 0; i < o.box_upper.size(); ++i) problem.col_upper[c.p + i] = o.box_upper[i];
  return problem;
}

void ReadTerminalSolution(const PositiveSystem& sys, const solvers::SolveResult& r, const TerminalColumns& c,
                          TerminalResult& out) {
  out.p = r.primal.segment(c.p, sys.n());
  out.r = r.primal[c.r];
  out.box_scale = r.primal[c.s];
  std::vector<Eigen::Triplet<double>> y, k;
  for (std::size_t e = 0; e < c.g.input.size(); ++e) {
    const double value = std::max(r.primal[c.g.y1[e]], 0.0);  // Y ≥ 0; drop the backend's −1e-15s
    if (value == 0.0) continue;
    y.emplace_back(c.g.input[e], c.g.state[e], value);
    k.emplace_back(c.g.input[e], c.g.state[e], value / out.p[c.g.state[e]]);  // K = Y P⁻¹
  }
  out.y.resize(sys.num_inputs(), sys.n());
  out.y.setFromTriplets(y.begin(), y.end());
  out.k.resize(sys.num_inputs(), sys.n());
  out.k.setFromTriplets(k.begin(), k.end());
}

}  // namespace

std::string TerminalOptions::Validate() const {
  if (!(lambda >= 0 && lambda < 1)) return fmt::format("lambda {} must be in [0, 1)", lambda);
  if (!(strict_margin > 0)) return fmt::format("strict_margin {} must be > 0", strict_margin);
  if (!(scale_give >= 0 && scale_give < 1)) return fmt::format("scale_give {} must be in [0, 1)", scale_give);
  if (!(output_weight_max >= 0)) return fmt::format("output_weight_max {} must be >= 0", output_weight_max);
  if (!(input_weight_max >= 0)) return fmt::format("input_weight_max {} must be >= 0", input_weight_max);
  if (control_upper.size() == 0) return "control_upper (u_max - G u_bar) is required";
  if (!(control_upper.minCoeff() > 0)) {
    return fmt::format("control_upper must be > 0, has entry {}", control_upper.minCoeff());
  }
  if (box_shape.size() > 0 && !(box_shape.minCoeff() >= 0)) {
    return fmt::format("box_shape must be >= 0, has entry {}", box_shape.minCoeff());
  }
  if (!std::isnan(fixed_box_scale) && !(fixed_box_scale >= 0)) {
    return fmt::format("fixed_box_scale {} must be >= 0", fixed_box_scale);
  }
  if (box_upper.size() > 0 && !(box_upper.minCoeff() > 0)) {
    return fmt::format("box_upper must be > 0, has entry {}", box_upper.minCoeff());
  }
  return lp.Validate();
}

TerminalResult ComputeTerminalSet(const PositiveSystem& system, const Eigen::VectorXd& omega_max,
                                  const TerminalOptions& o) {
  CheckTerminalInput(system, omega_max, o);
  const auto start = std::chrono::steady_clock::now();
  TerminalResult out;
  out.lambda = o.lambda;
  out.u_bar = Eigen::VectorXd::Zero(system.num_inputs());
  TerminalColumns c;
  solvers::LpProblem problem = BuildTerminalLp(system, omega_max, o, c);
  const bool fixed = !std::isnan(o.fixed_box_scale);
  if (fixed) {  // one LP: s held, least r
    problem.col_lower[c.s] = problem.col_upper[c.s] = o.fixed_box_scale;
    problem.cost[c.s] = 0.0;
    problem.cost[c.r] = 1.0;
  }
  out.gain_entries = static_cast<int>(c.g.input.size());
  out.lp.rows = problem.num_rows();
  out.lp.cols = problem.num_cols();
  out.lp.nonzeros = problem.constraints.nonZeros();
  out.lp.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto backend = solvers::MakeClpBackend();
  backend->Build(problem);
  solvers::SolveResult r = backend->Solve(o.lp);
  out.lp.solve_ms = r.solve_time_ms;
  out.lp.iterations = r.iterations;
  if (r.optimal() && !fixed) {
    // Second LP: hold the box scale, minimise r.
    const double scale = r.primal[c.s];
    backend->SetColumnBounds(c.s, scale * (1.0 - o.scale_give), solvers::kInfinity);
    backend->SetCost(c.s, 0.0);
    backend->SetCost(c.r, 1.0);
    r = backend->Solve(o.lp);
    out.lp.solve_ms += r.solve_time_ms;
    out.lp.iterations += r.iterations;
  }
  out.lp.status = r.ok() ? r.model_status : solvers::ModelStatus::kNumericalFailure;
  if (!r.optimal()) {
    out.lp.message = fmt::format("{} / {}: {}", solvers::ToString(r.call_status),
                                 solvers::ToString(r.model_status), r.raw_message);
    return out;
  }
  ReadTerminalSolution(system, r, c, out);
  // G = I by default: the one-sided check 0 ≤ Kx ≤ u_max on 0 ≤ x ≤ p, not Thm 4.2's symmetric |Kx|.
  SparseMatrix g_rows = o.control_rows;
  if (g_rows.size() == 0) {
    g_rows.resize(system.num_inputs(), system.num_inputs());
    g_rows.setIdentity();
  }
  out.verification = VerifyClosedLoop(system, out.k, out.p, omega_max, o.lambda, o.control_upper,
                                      std::numeric_limits<double>::quiet_NaN(), o.verify_tol, g_rows);
  const Eigen::VectorXd kp = out.k * out.p;
  const double stage =
      o.output_weight_max * ((system.c + system.d12 * out.k) * out.p).sum() + o.input_weight_max * kp.sum();
  out.r_required = stage / (1.0 - o.lambda);  // (4.24h)
  return out;
}

}  // namespace bagflow::positive
