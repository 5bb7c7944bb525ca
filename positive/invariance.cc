#include "positive/invariance.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "positive/lp_builder.h"

namespace bagflow::positive {
namespace {

using internal::GainColumns;

constexpr const char* kWhere = "positive::SynthesizeFeedback";

double MinEntry(const SparseMatrix& m) {
  double lowest = 0.0;
  for (int j = 0; j < m.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(m, j); it; ++it) lowest = std::min(lowest, it.value());
  }
  return lowest;
}

SparseMatrix Positive(const SparseMatrix& m, bool positive_part) {
  SparseMatrix out = m;
  for (int j = 0; j < out.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(out, j); it; ++it) {
      it.valueRef() = positive_part ? std::max(it.value(), 0.0) : std::min(it.value(), 0.0);
    }
  }
  return out;
}

void CheckSize(const char* where, const char* what, Eigen::Index got, int want) {
  if (got != want) {
    throw core::InputError(where, fmt::format("{} has {} entries, expected {}", what, got, want));
  }
}

bool IsVertexForm(ControlConstraint c) {
  return c == ControlConstraint::kVertex || c == ControlConstraint::kSoftVertex;
}
bool IsColumnForm(ControlConstraint c) {
  return c == ControlConstraint::kColumnNorm || c == ControlConstraint::kSoftColumn;
}

GainColumns AddGainColumns(internal::LpBuilder& lp, const SparseMatrix& pattern, const FeedbackOptions& o) {
  // The vertex and row-sum forms split Y = Y₁ − Y₂ (both ≥ 0); the column forms use one free Y.
  const bool split = !IsColumnForm(o.control) && !o.y2_zero;
  const double y1_lower = (IsColumnForm(o.control) && !o.y2_zero) ? -solvers::kInfinity : 0.0;
  return internal::AddGainColumns(lp, pattern, split, y1_lower);
}

// (4.6e) / (4.7b): for every input k and vertex v ∈ {0,1}ⁿ, Σ_{v_j=1} Y₁_kj + Σ_{v_j=0} Y₂_kj ≤ bound
// (u_M,k, or r when r_col ≥ 0).
void AddVertexRows(internal::LpBuilder& lp, const GainColumns& g, int n, const Eigen::VectorXd& budget,
                   int r_col) {
  const long vertices = 1L << n;
  for (std::size_t k = 0; k < g.of_input.size(); ++k) {
    for (long v = 0; v < vertices; ++v) {
      const int row = lp.AddRow(-solvers::kInfinity, r_col >= 0 ? 0.0 : budget[k]);
      for (int e : g.of_input[k]) {
        const bool one = (v >> g.state[e]) & 1L;
        if (one) lp.Add(row, g.y1[e], 1.0);
        if (!one && g.y2[e] >= 0) lp.Add(row, g.y2[e], 1.0);
      }
      if (r_col >= 0) lp.Add(row, r_col, -1.0);
    }
  }
}

// The chosen control constraint; returns the column of the soft bound r (or the first of n), or -1.
int AddControlRows(internal::LpBuilder& lp, const GainColumns& g, int n, const FeedbackOptions& o) {
  switch (o.control) {
    case ControlConstraint::kVertex:
      AddVertexRows(lp, g, n, o.control_budget, -1);
      return -1;
    case ControlConstraint::kSoftVertex: {
      const int r = lp.AddColumn(0.0, solvers::kInfinity, o.soft_weight);
      AddVertexRows(lp, g, n, o.control_budget, r);
      return r;
    }
    case ControlConstraint::kRowSum:  // [Y₁ Y₂] 1₂ₙ ≤ U 1
      for (std::size_t k = 0; k < g.of_input.size(); ++k) {
        const int row = lp.AddRow(-solvers::kInfinity, o.control_budget[k]);
        for (int e : g.of_input[k]) {
          lp.Add(row, g.y1[e], 1.0);
          if (g.y2[e] >= 0) lp.Add(row, g.y2[e], 1.0);
        }
      }
      return -1;
    case ControlConstraint::kColumnNorm:    // |Y_kj| / u_M,k ≤ t_j, Σ t_j ≤ 1
    case ControlConstraint::kSoftColumn: {  // (4.8b): |Y_kj| ≤ r_j, cost c_r 1ᵀr
      const bool soft = o.control == ControlConstraint::kSoftColumn;
      const int t = lp.AddColumns(n, 0.0, solvers::kInfinity, soft ? o.soft_weight : 0.0);
      for (std::size_t e = 0; e < g.input.size(); ++e) {
        const double scale = soft ? 1.0 : 1.0 / o.control_budget[g.input[e]];
        for (double sign : {1.0, -1.0}) {
          const int row = lp.AddRow(-solvers::kInfinity, 0.0);
          lp.Add(row, g.y1[e], sign * scale);
          lp.Add(row, t + g.state[e], -1.0);
        }
      }
      if (!soft) {
        const int row = lp.AddRow(-solvers::kInfinity, 1.0);
        for (int j = 0; j < n; ++j) lp.Add(row, t + j, 1.0);
      }
      return soft ? t : -1;
    }
  }
  return -1;
}

void CheckSynthesisInput(const PositiveSystem& s, const Eigen::VectorXd& omega_max,
                         const FeedbackOptions& o) {
  if (const std::string e = s.Validate(); !e.empty()) throw core::InputError(kWhere, e);
  if (const std::string e = o.Validate(); !e.empty()) throw core::InputError(kWhere, e);
  CheckSize(kWhere, "omega_max", omega_max.size(), s.num_disturbances());
  if (omega_max.size() > 0 && omega_max.minCoeff() < 0) {
    throw core::InputError(kWhere, fmt::format("omega_max has a negative entry {}", omega_max.minCoeff()));
  }
  const bool hard = o.control == ControlConstraint::kVertex || o.control == ControlConstraint::kRowSum ||
                    o.control == ControlConstraint::kColumnNorm;
  if (hard) CheckSize(kWhere, "control_budget", o.control_budget.size(), s.num_inputs());
  if (o.min_box.size() > 0) CheckSize(kWhere, "min_box", o.min_box.size(), s.n());
  if (IsVertexForm(o.control) && s.n() > o.max_vertex_states) {
    throw core::InputError(kWhere, fmt::format("{} needs 2^n vertex rows: n = {} > max_vertex_states {}",
                                               ToString(o.control), s.n(), o.max_vertex_states));
  }
}

void ReadSolution(const PositiveSystem& s, const solvers::SolveResult& r, const GainColumns& g, int p_col,
                  int gamma_col, int soft_col, const FeedbackOptions& o, FeedbackResult& out) {
  out.p = r.primal.segment(p_col, s.n());
  out.gamma = r.primal[gamma_col];
  std::vector<Eigen::Triplet<double>> y, k;
  for (std::size_t e = 0; e < g.input.size(); ++e) {
    double value = r.primal[g.y1[e]] - (g.y2[e] >= 0 ? r.primal[g.y2[e]] : 0.0);
    if (o.y2_zero) value = std::max(value, 0.0);  // Y ≥ 0; drop the backend's −1e-15s
    if (value == 0.0) continue;
    y.emplace_back(g.input[e], g.state[e], value);
    k.emplace_back(g.input[e], g.state[e], value / out.p[g.state[e]]);  // K* = Y P⁻¹
  }
  out.y.resize(s.num_inputs(), s.n());
  out.y.setFromTriplets(y.begin(), y.end());
  out.k.resize(s.num_inputs(), s.n());
  out.k.setFromTriplets(k.begin(), k.end());
  if (o.control == ControlConstraint::kSoftVertex) out.soft_r = r.primal[soft_col];
  if (o.control == ControlConstraint::kSoftColumn) out.soft_r = r.primal.segment(soft_col, s.n()).sum();
}

}  // namespace

void PositiveSystem::FillZeroFeedthrough() {
  if (d11.size() == 0) d11.resize(c.rows(), b1.cols());
  if (d12.size() == 0) d12.resize(c.rows(), b2.cols());
  if (b2.size() == 0 && b2.rows() != a.rows()) b2.resize(a.rows(), 0);
}

std::string PositiveSystem::Validate() const {
  const auto dims = [](const SparseMatrix& m) { return fmt::format("{}x{}", m.rows(), m.cols()); };
  const Eigen::Index n = a.rows();
  if (a.cols() != n) return "A must be square, is " + dims(a);
  if (b1.rows() != n) return fmt::format("B1 is {}, needs {} rows", dims(b1), n);
  if (b2.rows() != n) return fmt::format("B2 is {}, needs {} rows", dims(b2), n);
  if (c.cols() != n) return fmt::format("C is {}, needs {} columns", dims(c), n);
  if (d11.rows() != c.rows() || d11.cols() != b1.cols()) return "D11 is " + dims(d11) + ", needs n_z x n_w";
  if (d12.rows() != c.rows() || d12.cols() != b2.cols()) return "D12 is " + dims(d12) + ", needs n_z x n_u";
  if (MinEntry(b1) < 0) return fmt::format("B1 must be >= 0, has entry {}", MinEntry(b1));
  if (MinEntry(d11) < 0) return fmt::format("D11 must be >= 0, has entry {}", MinEntry(d11));
  return "";
}

Eigen::VectorXd MinimumBoxFromVertices(const Eigen::MatrixXd& vertices) {
  if (vertices.cols() == 0) return Eigen::VectorXd::Zero(vertices.rows());
  return vertices.cwiseAbs().rowwise().maxCoeff();
}

BoxAnalysis AnalyzeBox(const PositiveSystem& s, const Eigen::VectorXd& p, const Eigen::VectorXd& omega_max,
                       double lambda, const Eigen::VectorXd& p_min) {
  const char* where = "positive::AnalyzeBox";
  if (const std::string e = s.Validate(); !e.empty()) throw core::InputError(where, e);
  CheckSize(where, "p", p.size(), s.n());
  CheckSize(where, "omega_max", omega_max.size(), s.num_disturbances());
  if (p_min.size() > 0) CheckSize(where, "p_min", p_min.size(), s.n());
  BoxAnalysis out;
  out.positive = MinEntry(s.a) >= 0 && MinEntry(s.c) >= 0;  // B₁, D₁₁ ≥ 0 by Validate
  const Eigen::VectorXd residual = s.a * p - lambda * p + s.b1 * omega_max;  // (4.5a)
  out.max_residual = internal::MaxOrMinusInf(residual);
  out.invariant = out.max_residual < 0;
  out.contains_initial = p_min.size() == 0 || (p - p_min).minCoeff() >= 0;  // (4.5c)
  const Eigen::VectorXd z = s.c * p + s.d11 * omega_max;                    // (4.5b)
  out.output_bound = z.size() > 0 ? z.cwiseAbs().maxCoeff() : 0.0;
  return out;
}

std::string_view ToString(ControlConstraint constraint) {
  switch (constraint) {
    case ControlConstraint::kVertex:
      return "vertex (4.6e)";
    case ControlConstraint::kRowSum:
      return "row sum [Y1 Y2] 1 <= U 1";
    case ControlConstraint::kColumnNorm:
      return "column norm sum_i |U^-1 Y_:,i|_inf <= 1";
    case ControlConstraint::kSoftVertex:
      return "soft vertex (4.7)";
    case ControlConstraint::kSoftColumn:
      return "soft column (4.8)";
  }
  return "?";
}

std::string FeedbackOptions::Validate() const {
  if (!(strict_margin > 0)) return fmt::format("strict_margin {} must be > 0", strict_margin);
  if (!(soft_weight > 0)) return fmt::format("soft_weight {} must be > 0", soft_weight);
  if (!(verify_tol >= 0)) return fmt::format("verify_tol {} must be >= 0", verify_tol);
  if (max_vertex_states < 1 || max_vertex_states > 24) {
    return fmt::format("max_vertex_states {} must be in [1, 24]", max_vertex_states);
  }
  if (control_budget.size() > 0 && !(control_budget.minCoeff() > 0)) {
    return fmt::format("control_budget must be > 0, has entry {}", control_budget.minCoeff());
  }
  if (min_box.size() > 0 && !(min_box.minCoeff() >= 0)) {
    return fmt::format("min_box must be >= 0, has entry {}", min_box.minCoeff());
  }
  return lp.Validate();
}

namespace internal {

GainColumns AddGainColumns(LpBuilder& lp, const SparseMatrix& pattern, bool split, double y1_lower) {
  GainColumns g;
  g.of_input.resize(pattern.rows());
  for (int j = 0; j < pattern.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(pattern, j); it; ++it) {
      g.of_input[it.row()].push_back(static_cast<int>(g.input.size()));
      g.input.push_back(static_cast<int>(it.row()));
      g.state.push_back(j);
      g.y1.push_back(lp.AddColumn(y1_lower, solvers::kInfinity, 0.0));
      g.y2.push_back(split ? lp.AddColumn(0.0, solvers::kInfinity, 0.0) : -1);
    }
  }
  return g;
}

void AddY(LpBuilder& lp, const GainColumns& g, int row, int entry, double coefficient) {
  lp.Add(row, g.y1[entry], coefficient);
  if (g.y2[entry] >= 0) lp.Add(row, g.y2[entry], -coefficient);
}

// (4.6b): (M P + N Y)_{ij} ≥ 0 on the structural nonzeros of M + N·pattern whose sign is not implied by
// M_ij ≥ 0 and N_ik > 0 with Y_kj ≥ 0.
void AddPositivityRows(LpBuilder& lp, const SparseMatrix& m, const SparseMatrix& n, const GainColumns& g,
                       int p_col, bool y_nonnegative) {
  const int rows = static_cast<int>(m.rows());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> n_rows = n;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> m_rows = m;
  std::vector<int> row_of(m.cols(), -1);
  std::vector<bool> implied(m.cols(), true);
  std::vector<int> touched;
  for (int i = 0; i < rows; ++i) {
    touched.clear();
    auto touch = [&](int j) {
      if (row_of[j] == -1) {
        row_of[j] = -2;
        implied[j] = true;
        touched.push_back(j);
      }
    };
    for (decltype(m_rows)::InnerIterator it(m_rows, i); it; ++it) {
      touch(static_cast<int>(it.col()));
      if (it.value() < 0) implied[it.col()] = false;
    }
    for (decltype(n_rows)::InnerIterator it(n_rows, i); it; ++it) {
      for (int e : g.of_input[it.col()]) {
        touch(g.state[e]);
        if (it.value() < 0 || !y_nonnegative) implied[g.state[e]] = false;
      }
    }
    for (int j : touched) {
      if (!implied[j]) row_of[j] = lp.AddRow(0.0, solvers::kInfinity);
    }
    for (decltype(m_rows)::InnerIterator it(m_rows, i); it; ++it) {
      if (row_of[it.col()] >= 0) lp.Add(row_of[it.col()], p_col + static_cast<int>(it.col()), it.value());
    }
    for (decltype(n_rows)::InnerIterator it(n_rows, i); it; ++it) {
      for (int e : g.of_input[it.col()]) {
        if (row_of[g.state[e]] >= 0) AddY(lp, g, row_of[g.state[e]], e, it.value());
      }
    }
    for (int j : touched) row_of[j] = -1;
  }
}

// Row i of (M P + N Y) 1 (+ extra column): Σ_j M_ij p_j + Σ_k N_ik Σ_j Y_kj, ≤ upper.
void AddRowSums(LpBuilder& lp, const SparseMatrix& m, const SparseMatrix& n, const GainColumns& g, int p_col,
                const Eigen::VectorXd& upper, int extra_col, double extra_coefficient) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> n_rows = n;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> m_rows = m;
  for (int i = 0; i < m.rows(); ++i) {
    const int row = lp.AddRow(-solvers::kInfinity, upper[i]);
    for (decltype(m_rows)::InnerIterator it(m_rows, i); it; ++it) {
      lp.Add(row, p_col + static_cast<int>(it.col()), it.value());
    }
    for (decltype(n_rows)::InnerIterator it(n_rows, i); it; ++it) {
      for (int e : g.of_input[it.col()]) AddY(lp, g, row, e, it.value());
    }
    if (extra_col >= 0) lp.Add(row, extra_col, extra_coefficient);
  }
}

double MaxOrMinusInf(const Eigen::VectorXd& v) {
  return v.size() > 0 ? v.maxCoeff() : -std::numeric_limits<double>::infinity();
}

SparseMatrix GainPattern(const PositiveSystem& s, bool presolve) {
  const int n = s.n(), nu = s.num_inputs();
  std::vector<std::vector<int>> allowed(nu);  // empty with restricted[k] false: every state
  std::vector<bool> restricted(nu, false);
  if (presolve) {
    const Eigen::SparseMatrix<double, Eigen::RowMajor> b2 = s.b2, a = s.a;
    std::vector<int> mark(n, 0);
    for (int i = 0; i < n; ++i) {
      bool nonpositive = true;
      for (decltype(b2)::InnerIterator it(b2, i); it; ++it) nonpositive = nonpositive && it.value() <= 0;
      if (!nonpositive) continue;
      // Row i: A_ij p_j + Σ_k B₂_ik Y_kj ≥ 0 with every term of the sum ≤ 0 forces Y_kj = 0 where A_ij ≤ 0.
      std::vector<int> positive_a;
      for (decltype(a)::InnerIterator it(a, i); it; ++it) {
        if (it.value() > 0) positive_a.push_back(static_cast<int>(it.col()));
      }
      for (decltype(b2)::InnerIterator it(b2, i); it; ++it) {
        if (it.value() >= 0) continue;
        const int k = static_cast<int>(it.col());
        if (!restricted[k]) {
          restricted[k] = true;
          allowed[k] = positive_a;
          continue;
        }
        for (int j : positive_a) mark[j] = 1;
        std::erase_if(allowed[k], [&](int j) { return mark[j] == 0; });
        for (int j : positive_a) mark[j] = 0;
      }
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < nu; ++k) {
    if (restricted[k]) {
      for (int j : allowed[k]) entries.emplace_back(k, j, 1.0);
    } else {
      for (int j = 0; j < n; ++j) entries.emplace_back(k, j, 1.0);
    }
  }
  SparseMatrix pattern(nu, n);
  pattern.setFromTriplets(entries.begin(), entries.end());
  return pattern;
}

}  // namespace internal

ClosedLoopCheck VerifyClosedLoop(const PositiveSystem& s, const SparseMatrix& k, const Eigen::VectorXd& p,
                                 const Eigen::VectorXd& omega_max, double lambda,
                                 const Eigen::VectorXd& budget, double gamma, double tol,
                                 const SparseMatrix& control_rows) {
  ClosedLoopCheck c;
  c.lambda = lambda;
  c.gamma = gamma;
  const SparseMatrix closed = s.a + s.b2 * k;  // (4.4)
  const SparseMatrix output = s.c + s.d12 * k;
  c.min_closed_loop_entry = MinEntry(closed);
  c.min_output_entry = MinEntry(output);
  c.positive = c.min_closed_loop_entry >= -tol && c.min_output_entry >= -tol;
  c.max_residual = internal::MaxOrMinusInf(closed * p - lambda * p + s.b1 * omega_max);  // (4.22b)
  c.invariant = c.max_residual < 0;
  const Eigen::VectorXd z = output * p + s.d11 * omega_max;
  c.output_bound = z.size() > 0 ? z.cwiseAbs().maxCoeff() : 0.0;
  c.bound_ok = std::isnan(gamma) || c.output_bound <= gamma + tol;
  const Eigen::VectorXd low = Positive(k, false) * p;  // min of Kx over 0 ≤ x ≤ p
  c.min_control_on_box = low.size() > 0 ? low.minCoeff() : 0.0;
  c.control_ok = true;
  if (budget.size() > 0 && control_rows.size() == 0) {
    const Eigen::VectorXd high = Positive(k, true) * p;
    const Eigen::VectorXd magnitude = SparseMatrix(k.cwiseAbs()) * p;  // max |Kx| over |x| ≤ p
    c.control_ratio = magnitude.size() > 0 ? magnitude.cwiseQuotient(budget).maxCoeff() : 0.0;
    c.max_control_excess = internal::MaxOrMinusInf(high - budget);
    c.control_ok = c.control_ratio <= 1.0 + tol;
  } else if (budget.size() > 0) {
    const Eigen::VectorXd high = Positive(control_rows * k, true) * p;
    c.max_control_excess = internal::MaxOrMinusInf(high - budget);
    c.control_ok = c.max_control_excess <= tol && c.min_control_on_box >= -tol;
  }
  return c;
}

std::vector<std::string> ClosedLoopCheck::Lines() const {
  const auto verdict = [](bool ok) { return ok ? "ok" : "FAILED"; };
  std::vector<std::string> lines;
  lines.push_back(fmt::format("A + B2 K >= 0, C + D12 K >= 0: min entries {:.3g}, {:.3g} ... {}",
                              min_closed_loop_entry, min_output_entry, verdict(positive)));
  lines.push_back(fmt::format("(A + B2 K - {} I) p + B1 w_M < 0: max {:.3g} ... {}", lambda, max_residual,
                              verdict(invariant)));
  if (!std::isnan(control_ratio)) {
    lines.push_back(fmt::format("K x in U on the box: max_k (|K| p)_k / u_M,k = {:.6g} ... {}", control_ratio,
                                verdict(control_ok)));
  } else {
    lines.push_back(
        fmt::format("K x in U on 0 <= x <= p: min K x {:.3g}, max excess over the bound {:.3g} ... {}",
                    min_control_on_box, max_control_excess, verdict(control_ok)));
  }
  if (!std::isnan(gamma)) {
    lines.push_back(fmt::format("bound |(C + D12 K) p + D11 w_M|_inf = {:.6g} <= gamma = {:.6g} ... {}",
                                output_bound, gamma, verdict(bound_ok)));
  } else {
    lines.push_back(fmt::format("output bound |(C + D12 K) p + D11 w_M|_inf = {:.6g}", output_bound));
  }
  return lines;
}

FeedbackResult SynthesizeFeedback(const PositiveSystem& system, const Eigen::VectorXd& omega_max,
                                  const FeedbackOptions& o) {
  CheckSynthesisInput(system, omega_max, o);
  const auto start = std::chrono::steady_clock::now();
  const int n = system.n();
  const double eps = o.strict_margin;
  FeedbackResult out;
  out.control = o.control;
  internal::LpBuilder lp;
  const int p_col = lp.AddColumns(n, eps, solvers::kInfinity, 0.0);  // p > 0
  for (int i = 0; i < o.min_box.size(); ++i)
    lp.SetColumnLower(p_col + i, std::max(eps, o.min_box[i]));       // (4.6d)
  const int gamma_col = lp.AddColumn(eps, solvers::kInfinity, 1.0);  // γ > 0
  const GainColumns g =
      AddGainColumns(lp, internal::GainPattern(system, o.y2_zero && o.presolve_gain_pattern), o);
  out.gain_entries = static_cast<int>(g.input.size());
  const bool y_nonnegative = o.y2_zero;  // otherwise Y = Y₁ − Y₂ (or a free Y) takes either sign
  internal::AddPositivityRows(lp, system.a, system.b2, g, p_col, y_nonnegative);   // (4.6b) left
  internal::AddPositivityRows(lp, system.c, system.d12, g, p_col, y_nonnegative);  // (4.6b) right
  SparseMatrix a_minus_i = system.a;
  for (int i = 0; i < n; ++i) a_minus_i.coeffRef(i, i) -= 1.0;
  // (4.6c), first block row: ((A − I)P + B₂Y) 1 + B₁ω_M ≤ −ε.
  internal::AddRowSums(lp, a_minus_i, system.b2, g, p_col, (-(system.b1 * omega_max).array() - eps).matrix(),
                       -1, 0.0);
  // (4.6c), second block row: (CP + D₁₂Y) 1 + D₁₁ω_M − γ1 ≤ −ε.
  internal::AddRowSums(lp, system.c, system.d12, g, p_col, (-(system.d11 * omega_max).array() - eps).matrix(),
                       gamma_col, -1.0);
  const int soft_col = AddControlRows(lp, g, n, o);
  const solvers::LpProblem problem = lp.Finish(solvers::Sense::kMinimise);
  out.lp.rows = problem.num_rows();
  out.lp.cols = problem.num_cols();
  out.lp.nonzeros = problem.constraints.nonZeros();
  out.lp.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const solvers::SolveResult r = solvers::SolveLp(problem, o.lp);
  out.lp.solve_ms = r.solve_time_ms;
  out.lp.iterations = r.iterations;
  out.lp.status = r.ok() ? r.model_status : solvers::ModelStatus::kNumericalFailure;
  if (!r.optimal()) {
    out.lp.message = fmt::format("{} / {}: {}", solvers::ToString(r.call_status),
                                 solvers::ToString(r.model_status), r.raw_message);
    return out;
  }
  ReadSolution(system, r, g, p_col, gamma_col, soft_col, o, out);
  const bool hard = o.control == ControlConstraint::kVertex || o.control == ControlConstraint::kRowSum ||
                    o.control == ControlConstraint::kColumnNorm;
  out.verification = VerifyClosedLoop(system, out.k, out.p, omega_max, 1.0,
                                      hard ? o.control_budget : Eigen::VectorXd(), out.gamma, o.verify_tol);
  return out;
}

}  // namespace bagflow::positive
