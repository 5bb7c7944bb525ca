#pragma once
/// \file
/// The NLP backend interface (docs/architecture.md; docs/nlp-mpc.md): a smooth NLP given by callbacks with
/// sparse first (and optionally second) derivatives, solved by Ipopt. Vendor headers never appear here: Ipopt
/// stays in solvers/ipopt_nlp_backend.cc. The result is the LP backend's SolveResult, with the same contract.
///
/// The NLP is
///     minimise  f(x)   subject to   g_lower ≤ g(x) ≤ g_upper,   x_lower ≤ x ≤ x_upper,
/// with ±kInfinity for absent bounds (an equality has g_lower == g_upper).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "solvers/lp_backend.h"

namespace bagflow::solvers {

/// A smooth NLP. Sparse matrices are given as fixed (row, col) patterns and value callbacks that fill the
/// values in pattern order.
struct NlpProblem {
  int num_vars = 0;
  int num_constraints = 0;
  Eigen::VectorXd x_lower, x_upper;  ///< one per variable
  Eigen::VectorXd g_lower, g_upper;  ///< one per constraint
  Eigen::VectorXd x_start;           ///< the starting point (warm start: the previous solution)

  std::function<double(const Eigen::VectorXd& x)> objective;
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* grad)> gradient;  ///< ∇f, num_vars
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* g)> constraints;  ///< g(x), num_constraints
  /// The Jacobian ∂g/∂x: nonzero pattern and values in pattern order.
  std::vector<int> jacobian_rows, jacobian_cols;
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* values)> jacobian;
  /// The Hessian of the Lagrangian σ∇²f + Σ λ_i ∇²g_i, lower triangle (row ≥ col) pattern and values. When
  /// `hessian` is empty the backend uses a limited-memory (L-BFGS) approximation.
  std::vector<int> hessian_rows, hessian_cols;
  std::function<void(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                     Eigen::VectorXd* values)>
      hessian;

  /// "" when consistent (sizes, bounds, callbacks present, patterns in range), else the first rule broken.
  std::string Validate() const;
};

struct NlpSolveOptions {
  int iteration_limit = 3000;       ///< Ipopt iterations
  double time_limit_s = kInfinity;  ///< wall time
  double tolerance = 1e-8;          ///< Ipopt's tol (scaled KKT error)
  int print_level = 0;              ///< Ipopt's print_level, 0 = silent
  bool limited_memory = false;      ///< L-BFGS even when a Hessian is given
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// The version of the Ipopt bagflow was built with, e.g. "3.11.9" (its IPOPT_VERSION).
std::string IpoptVersion();

/// Solves `problem` with Ipopt from problem.x_start. Throws core::InputError when the problem or the options
/// are invalid; a failure inside Ipopt is reported as CallStatus::kBackendError, never thrown.
/// SolveResult's fields: primal = x; row_activity = g(x); row_duals and reduced_costs in the LP backend's
/// minimisation convention (a constraint at its lower bound has a dual ≥ 0); iterations = Ipopt iterations;
/// warm_started = false. model_status: kOptimal for Ipopt's Solve_Succeeded and Solved_To_Acceptable_Level
/// (raw_status tells them apart).
SolveResult SolveNlpIpopt(const NlpProblem& problem, const NlpSolveOptions& options = {});

}  // namespace bagflow::solvers
