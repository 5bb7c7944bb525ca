#include "mpc/l2_synthesis.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace bagflow::mpc {
namespace {

using Eigen::MatrixXd;

// The SDP's variables: Q (symmetric, upper triangle or diagonal), Y (m × n or diagonal), γ, and λ (kSoft).
class Variables {
 public:
  Variables(int n, int m, bool diagonal, bool with_lambda) : n_(n), m_(m), diagonal_(diagonal) {
    q_index_ = Eigen::MatrixXi::Constant(n, n, -1);
    y_index_ = Eigen::MatrixXi::Constant(m, n, -1);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i <= j; ++i) {
        if (diagonal && i != j) continue;
        q_index_(i, j) = q_index_(j, i) = count_++;
      }
    }
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) {
        if (diagonal && i != j) continue;
        y_index_(i, j) = count_++;
      }
    }
    gamma_ = count_++;
    if (with_lambda) lambda_ = count_++;
  }

  int count() const { return count_; }
  int gamma() const { return gamma_; }
  int lambda() const { return lambda_; }
  /// The basis matrix of Q's variable v (E_ij + E_ji, or E_ii); zero when v is not one of Q's.
  MatrixXd QBasis(int v) const {
    MatrixXd e = MatrixXd::Zero(n_, n_);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        if (q_index_(i, j) == v) e(i, j) = 1.0;
    return e;
  }
  MatrixXd YBasis(int v) const {
    MatrixXd e = MatrixXd::Zero(m_, n_);
    for (int i = 0; i < m_; ++i)
      for (int j = 0; j < n_; ++j)
        if (y_index_(i, j) == v) e(i, j) = 1.0;
    return e;
  }
  bool IsQ(int v) const { return v < num_q(); }
  bool IsY(int v) const { return v >= num_q() && v < gamma_; }
  MatrixXd Q(const Eigen::VectorXd& x) const { return Gather(x, q_index_); }
  MatrixXd Y(const Eigen::VectorXd& x) const { return Gather(x, y_index_); }

 private:
  int num_q() const { return diagonal_ ? n_ : n_ * (n_ + 1) / 2; }
  static MatrixXd Gather(const Eigen::VectorXd& x, const Eigen::MatrixXi& index) {
    MatrixXd out = MatrixXd::Zero(index.rows(), index.cols());
    for (int i = 0; i < index.rows(); ++i)
      for (int j = 0; j < index.cols(); ++j)
        if (index(i, j) >= 0) out(i, j) = x[index(i, j)];
    return out;
  }

  int n_, m_;
  bool diagonal_;
  Eigen::MatrixXi q_index_, y_index_;
  int count_ = 0, gamma_ = -1, lambda_ = -1;
};

// A block is affine in the variables: Linear(Q, Y, γ, λ) + Constant, with Linear a linear map.
using LinearPart = std::function<MatrixXd(const MatrixXd& q, const MatrixXd& y, double gamma, double lambda)>;

// Adds the block Linear(vars) + constant ⪰ 0, evaluating the linear part on each variable's basis (the
// problems here are small and dense, so this is simpler than bookkeeping each product by hand).
void AddBlock(const Variables& vars, int n, int m, const LinearPart& linear, const MatrixXd& constant,
              solvers::SdpProblem& problem) {
  solvers::SdpBlock block;
  block.size = static_cast<int>(constant.rows());
  const MatrixXd zq = MatrixXd::Zero(n, n), zy = MatrixXd::Zero(m, n);
  auto add = [&](int variable, const MatrixXd& f) {
    for (int j = 0; j < f.cols(); ++j)
      for (int i = 0; i <= j; ++i)
        if (f(i, j) != 0.0) block.Add(variable, i, j, f(i, j));
  };
  add(-1, constant);
  for (int v = 0; v < vars.count(); ++v) {
    MatrixXd f;
    if (vars.IsQ(v))
      f = linear(vars.QBasis(v), zy, 0.0, 0.0);
    else if (vars.IsY(v))
      f = linear(zq, vars.YBasis(v), 0.0, 0.0);
    else if (v == vars.gamma())
      f = linear(zq, zy, 1.0, 0.0);
    else
      f = linear(zq, zy, 0.0, 1.0);
    add(v, f);
  }
  problem.blocks.push_back(std::move(block));
}

// −(3.19) ⪰ 0, with the rows ordered [x(k+1) (n); x(k) (n); d (n_d); z (n_z)].
void AddBoundedReal(const L2System& s, const Variables& vars, double margin, solvers::SdpProblem& problem) {
  const int n = s.n(), m = static_cast<int>(s.b2.cols()), nd = static_cast<int>(s.b1.cols()),
            nz = static_cast<int>(s.c1.rows());
  const int r1 = n, r2 = 2 * n, r3 = 2 * n + nd, size = 2 * n + nd + nz;
  LinearPart linear = [&, n, nd, nz](const MatrixXd& q, const MatrixXd& y, double gamma, double) {
    MatrixXd f = MatrixXd::Zero(size, size);
    f.block(0, 0, n, n) = q;
    f.block(0, r1, n, n) = -(s.a * q + s.b2 * y);
    f.block(r1, r1, n, n) = q;
    f.block(r1, r3, n, nz) = -(q * s.c1.transpose() + y.transpose() * s.d2.transpose());
    f.block(r2, r2, nd, nd) = gamma * MatrixXd::Identity(nd, nd);
    f.block(r3, r3, nz, nz) = gamma * MatrixXd::Identity(nz, nz);
    return f;  // upper triangle is what AddBlock reads
  };
  MatrixXd constant = MatrixXd::Zero(size, size);
  constant.block(0, r2, n, nd) = -s.b1;
  constant.block(r2, r3, nd, nz) = -s.d1.transpose();
  constant -= margin * MatrixXd::Identity(size, size);
  AddBlock(vars, n, m, linear, constant, problem);
}

void AddQPositive(const L2System& s, const Variables& vars, double margin, solvers::SdpProblem& problem) {
  const int n = s.n(), m = static_cast<int>(s.b2.cols());
  AddBlock(
      vars, n, m, [](const MatrixXd& q, const MatrixXd&, double, double) { return q; },
      -margin * MatrixXd::Identity(n, n), problem);
}

// (3.29) / (3.30): [[I, (γI + Q)a], [aᵀ(γI + Q), 4 + α²aᵀa]] ⪰ 0 for one row a.
void AddHardConstraint(const L2System& s, const Variables& vars, const Eigen::VectorXd& a, double alpha,
                       solvers::SdpProblem& problem) {
  const int n = s.n(), m = static_cast<int>(s.b2.cols());
  LinearPart linear = [a, n](const MatrixXd& q, const MatrixXd&, double gamma, double) {
    MatrixXd f = MatrixXd::Zero(n + 1, n + 1);
    f.block(0, n, n, 1) = gamma * a + q * a;
    return f;
  };
  MatrixXd constant = MatrixXd::Zero(n + 1, n + 1);
  constant.block(0, 0, n, n) = MatrixXd::Identity(n, n);
  constant(n, n) = 4.0 + alpha * alpha * a.squaredNorm();
  AddBlock(vars, n, m, linear, constant, problem);
}

// (3.33) / (3.34): [[(λ + α²/4)I, γI + Q], [γI + Q, 4I]] ⪰ 0.
void AddSoftBound(const L2System& s, const Variables& vars, double alpha, solvers::SdpProblem& problem) {
  const int n = s.n(), m = static_cast<int>(s.b2.cols());
  LinearPart linear = [n](const MatrixXd& q, const MatrixXd&, double gamma, double lambda) {
    MatrixXd f = MatrixXd::Zero(2 * n, 2 * n);
    f.block(0, 0, n, n) = lambda * MatrixXd::Identity(n, n);
    f.block(0, n, n, n) = gamma * MatrixXd::Identity(n, n) + q;
    return f;
  };
  MatrixXd constant = MatrixXd::Zero(2 * n, 2 * n);
  constant.block(0, 0, n, n) = 0.25 * alpha * alpha * MatrixXd::Identity(n, n);
  constant.block(n, n, n, n) = 4.0 * MatrixXd::Identity(n, n);
  AddBlock(vars, n, m, linear, constant, problem);
}

double MaxEigenvalue(const MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (symmetric + symmetric.transpose()))
      .eigenvalues()
      .maxCoeff();
}

double SpectralRadius(const MatrixXd& a) {
  return Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues().cwiseAbs().maxCoeff();
}

std::string CheckShape(const char* name, const MatrixXd& m, int rows, const char* rows_rule, int cols,
                       const char* cols_rule) {
  if (m.rows() != rows) return fmt::format("{}: {} rows, expected {} ({})", name, m.rows(), rows, rows_rule);
  if (m.cols() != cols)
    return fmt::format("{}: {} columns, expected {} ({})", name, m.cols(), cols, cols_rule);
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j)
      if (!std::isfinite(m(i, j)))
        return fmt::format("{}: entry ({}, {}) = {} must be finite", name, i + 1, j + 1, m(i, j));
  return {};
}

void FillResult(const L2System& s, const L2SynthesisOptions& o, const Variables& vars, L2SynthesisResult& r) {
  const Eigen::VectorXd& x = r.sdp.primal;
  const int n = s.n();
  r.q = vars.Q(x);
  r.y = vars.Y(x);
  r.gamma = x[vars.gamma()];
  if (vars.lambda() >= 0) r.lambda = x[vars.lambda()];
  r.objective = r.sdp.objective;
  r.p = r.q.inverse();
  r.k = r.y * r.p;
  const MatrixXd gq = r.gamma * r.q;
  r.lambda_max_gamma_q = MaxEigenvalue(gq);
  r.semi_major_axis = std::sqrt(std::max(0.0, r.lambda_max_gamma_q));
  if (vars.lambda() >= 0) r.semi_major_axis_bound = std::sqrt(std::max(0.0, r.lambda));
  if (o.form == L2ConstraintForm::kHard && o.state_constraints.rows() > 0) {
    r.max_constraint_value =
        (o.state_constraints * gq * o.state_constraints.transpose()).diagonal().maxCoeff();
  }
  if (o.alpha > 0.0) {
    const MatrixXd d = r.gamma * MatrixXd::Identity(n, n) - r.q;
    r.alpha_premise_holds = Eigen::JacobiSVD<MatrixXd>(d).singularValues().minCoeff() >= o.alpha;
  }
  r.bounded_real_max_eigenvalue = BoundedRealMaxEigenvalue(s, r.k, r.p, r.gamma);
  r.spectral_radius = SpectralRadius(s.a + s.b2 * r.k);
}

}  // namespace

L2System L2System::WithDefaults() const {
  L2System s = *this;
  const int n = this->n();
  if (s.c1.size() == 0) s.c1 = MatrixXd::Identity(n, n);
  if (s.d1.size() == 0) s.d1 = MatrixXd::Zero(s.c1.rows(), b1.cols());
  if (s.d2.size() == 0) s.d2 = MatrixXd::Zero(s.c1.rows(), b2.cols());
  return s;
}

std::string L2System::Validate() const {
  const int n = this->n();
  if (n < 1) return "A: empty";
  const int nd = static_cast<int>(b1.cols()), m = static_cast<int>(b2.cols()),
            nz = static_cast<int>(c1.rows());
  if (nd < 1) return "B1: no columns (need at least one disturbance)";
  if (m < 1) return "B2: no columns (need at least one input)";
  if (nz < 1) return "C1: no rows (need at least one controlled output)";
  for (const std::string& e :
       {CheckShape("A", a, n, "square", n, "square"), CheckShape("B1", b1, n, "the rows of A", nd, "n_d"),
        CheckShape("B2", b2, n, "the rows of A", m, "m"), CheckShape("C1", c1, nz, "n_z", n, "the rows of A"),
        CheckShape("D1", d1, nz, "the rows of C1", nd, "the columns of B1"),
        CheckShape("D2", d2, nz, "the rows of C1", m, "the columns of B2")}) {
    if (!e.empty()) return e;
  }
  return {};
}

std::string L2SynthesisOptions::Validate(int n) const {
  if (!(c_gamma > 0.0) || !std::isfinite(c_gamma)) return fmt::format("c_gamma {} must be > 0", c_gamma);
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) return fmt::format("alpha {} must be >= 0", alpha);
  if (!(q_margin > 0.0)) return fmt::format("q_margin {} must be > 0", q_margin);
  if (form == L2ConstraintForm::kHard) {
    if (state_constraints.rows() < 1) return "hard form: no state constraints a_i (3.23) given";
    if (state_constraints.cols() != n) {
      return fmt::format("state constraints: {} columns, expected {} (the states)", state_constraints.cols(),
                         n);
    }
    if (!state_constraints.allFinite()) return "state constraints: entries must be finite";
  }
  return sdp.Validate();
}

L2SynthesisResult SynthesizeL2(const L2System& system, const L2SynthesisOptions& options) {
  const L2System s = system.WithDefaults();
  if (std::string e = s.Validate(); !e.empty()) throw core::InputError("L2 synthesis", e);
  if (std::string e = options.Validate(s.n()); !e.empty()) throw core::InputError("L2 synthesis", e);
  const int n = s.n(), m = static_cast<int>(s.b2.cols());
  if (options.diagonal && m != n) {
    throw core::InputError(
        "L2 synthesis",
        fmt::format("diagonal structure needs as many inputs as states, not {} and {}", m, n));
  }
  const bool soft = options.form == L2ConstraintForm::kSoft;
  const Variables vars(n, m, options.diagonal, soft);
  solvers::SdpProblem problem;
  problem.num_variables = vars.count();
  problem.cost = Eigen::VectorXd::Zero(vars.count());
  problem.cost[vars.gamma()] = soft ? options.c_gamma : 1.0;
  if (soft) problem.cost[vars.lambda()] = 1.0;
  AddBoundedReal(s, vars, options.lmi_margin, problem);
  AddQPositive(s, vars, options.q_margin, problem);
  if (options.form == L2ConstraintForm::kHard) {
    for (int i = 0; i < options.state_constraints.rows(); ++i) {
      AddHardConstraint(s, vars, options.state_constraints.row(i).transpose(), options.alpha, problem);
    }
  }
  if (soft) AddSoftBound(s, vars, options.alpha, problem);
  L2SynthesisResult r;
  // SDPA sometimes stalls near these optima (a Cholesky breakdown of its Schur complement once the slack of
  // a tight LMI becomes singular, e.g. on the thesis' 4×4 example, whose D₂ = 0 makes the H∞ problem
  // singular). The margins keep a looser solve a valid certificate as long as the solver's feasibility error
  // stays below them, so on a numerical failure the synthesis retries with the tolerance relaxed tenfold (to
  // 1e-6 at most: at 1e-5 the error exceeds the margins and (3.16) fails), then with SDPA's stable parameter
  // set at both tolerances.
  const double base_tolerance = options.sdp.tolerance;
  const double loose_tolerance = std::min(1e-6, 10.0 * base_tolerance);
  const std::pair<double, bool> attempts[] = {{base_tolerance, options.sdp.stable_parameters},
                                              {loose_tolerance, options.sdp.stable_parameters},
                                              {base_tolerance, true},
                                              {loose_tolerance, true}};
  for (const auto& [tolerance, stable] : attempts) {
    solvers::SdpSolveOptions sdp = options.sdp;
    sdp.tolerance = tolerance;
    sdp.stable_parameters = stable;
    r.sdp = solvers::SolveSdp(problem, sdp);
    r.tolerance_used = tolerance;
    const solvers::ModelStatus st = r.sdp.model_status;
    if (!r.sdp.ok() || st == solvers::ModelStatus::kOptimal || st == solvers::ModelStatus::kInfeasible ||
        st == solvers::ModelStatus::kUnbounded) {
      break;
    }
  }
  if (r.feasible()) FillResult(s, options, vars, r);
  return r;
}

double BoundedRealMaxEigenvalue(const L2System& system, const MatrixXd& k, const MatrixXd& p, double gamma) {
  const L2System s = system.WithDefaults();
  const int n = s.n(), nd = static_cast<int>(s.b1.cols());
  const MatrixXd a = s.a + s.b2 * k, b = s.b1, c = s.c1 + s.d2 * k, d = s.d1;
  MatrixXd m(n + nd, n + nd);
  m.block(0, 0, n, n) = a.transpose() * p * a - p + c.transpose() * c / gamma;
  m.block(0, n, n, nd) = a.transpose() * p * b + c.transpose() * d / gamma;
  m.block(n, 0, nd, n) = m.block(0, n, n, nd).transpose();
  m.block(n, n, nd, nd) =
      b.transpose() * p * b + d.transpose() * d / gamma - gamma * MatrixXd::Identity(nd, nd);
  return MaxEigenvalue(m);
}

double ClosedLoopL2GainBySweep(const L2System& system, const MatrixXd& k, int points) {
  const L2System s = system.WithDefaults();
  const int n = s.n();
  const MatrixXd a = s.a + s.b2 * k, c = s.c1 + s.d2 * k;
  if (SpectralRadius(a) >= 1.0) return std::numeric_limits<double>::infinity();
  using Complex = std::complex<double>;
  auto gain_at = [&](double w) {
    const Eigen::MatrixXcd zi =
        std::exp(Complex(0.0, w)) * Eigen::MatrixXcd::Identity(n, n) - a.cast<Complex>();
    const Eigen::MatrixXcd g =
        c.cast<Complex>() * zi.partialPivLu().solve(s.b1.cast<Complex>()) + s.d1.cast<Complex>();
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0);
  };
  const double pi = std::acos(-1.0);
  double best = 0.0, best_w = 0.0;
  for (int i = 0; i <= points; ++i) {
    const double w = pi * i / points;
    if (const double g = gain_at(w); g > best) best = g, best_w = w;
  }
  // Golden-section refinement around the grid's peak: a sharp resonance can fall between grid points.
  double lo = std::max(0.0, best_w - pi / points), hi = std::min(pi, best_w + pi / points);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double w1 = hi - phi * (hi - lo), w2 = lo + phi * (hi - lo);
    if (gain_at(w1) > gain_at(w2))
      hi = w2;
    else
      lo = w1;
  }
  return std::max(best, gain_at(0.5 * (lo + hi)));
}

}  // namespace bagflow::mpc
