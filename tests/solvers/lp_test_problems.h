#pragma once
/// \file
/// LPs shared by the solver tests: a builder for small hand-checked LPs and a seeded random LP that is
/// feasible and bounded by construction.

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/SparseCore>

#include "solvers/lp_backend.h"

namespace bagflow::solvers::test_lps {

using Entry = Eigen::Triplet<double>;

/// rows × cols LP with the given entries (zeros are stored, i.e. part of the pattern), free rows, columns in
/// [0, +inf) and zero costs; tests then set what they need.
inline LpProblem MakeProblem(int rows, int cols, const std::vector<Entry>& entries) {
  LpProblem problem;
  problem.constraints.resize(rows, cols);
  problem.constraints.setFromTriplets(entries.begin(), entries.end());
  problem.row_lower = Eigen::VectorXd::Constant(rows, -kInfinity);
  problem.row_upper = Eigen::VectorXd::Constant(rows, kInfinity);
  problem.col_lower = Eigen::VectorXd::Zero(cols);
  problem.col_upper = Eigen::VectorXd::Constant(cols, kInfinity);
  problem.cost = Eigen::VectorXd::Zero(cols);
  return problem;
}

/// A random sparse LP that a known point satisfies. Rows are ≤, ≥, ranged or equality rows around A·x_ref
/// (the kind of each row is fixed by the seed), so a new reference point moves the right-hand sides while the
/// LP stays feasible; every column is boxed in [0, 10], so it is bounded.
class RandomFeasibleLp {
 public:
  RandomFeasibleLp(unsigned seed, int rows, int cols) : rng_(seed) {
    std::uniform_real_distribution<double> unit(0.0, 1.0), coefficient(-1.0, 1.0);
    std::vector<Entry> entries;
    for (int row = 0; row < rows; ++row) {
      entries.emplace_back(row, row % cols, 1.0 + unit(rng_));  // no empty row
      for (int col = 0; col < cols; ++col) {
        if (col != row % cols && unit(rng_) < 0.03) entries.emplace_back(row, col, coefficient(rng_));
      }
    }
    problem_ = MakeProblem(rows, cols, entries);
    problem_.col_upper.setConstant(10.0);
    for (int col = 0; col < cols; ++col) problem_.cost[col] = coefficient(rng_);
    kinds_.resize(rows);
    slack_.resize(rows);
    for (int row = 0; row < rows; ++row) {
      const double u = unit(rng_);
      kinds_[row] = u < 0.6   ? Kind::kUpper
                    : u < 0.8 ? Kind::kLower
                    : u < 0.9 ? Kind::kRanged
                              : Kind::kEquality;
      slack_[row] = 2.0 * unit(rng_);
    }
    x_ref_ = Eigen::VectorXd::NullaryExpr(cols, [&] { return 10.0 * unit(rng_); });
    UpdateRowBounds();
  }

  const LpProblem& problem() const { return problem_; }
  /// The point that satisfies every row and column bound.
  const Eigen::VectorXd& reference_point() const { return x_ref_; }

  /// Moves the reference point by up to ±`step` per column (staying in the box) and recomputes the row
  /// bounds.
  void Perturb(double step) {
    std::uniform_real_distribution<double> delta(-step, step);
    for (double& x : x_ref_) x = std::clamp(x + delta(rng_), 0.0, 10.0);
    UpdateRowBounds();
  }

 private:
  enum class Kind { kUpper, kLower, kRanged, kEquality };

  void UpdateRowBounds() {
    const Eigen::VectorXd activity = problem_.constraints * x_ref_;
    for (int row = 0; row < problem_.num_rows(); ++row) {
      const double a = activity[row], s = slack_[row];
      double& lower = problem_.row_lower[row];
      double& upper = problem_.row_upper[row];
      switch (kinds_[row]) {
        case Kind::kUpper:
          lower = -kInfinity, upper = a + s;
          break;
        case Kind::kLower:
          lower = a - s, upper = kInfinity;
          break;
        case Kind::kRanged:
          lower = a - s, upper = a + s;
          break;
        case Kind::kEquality:
          lower = upper = a;
          break;
      }
    }
  }

  std::mt19937 rng_;
  LpProblem problem_;
  std::vector<Kind> kinds_;
  std::vector<double> slack_;
  Eigen::VectorXd x_ref_;
};

/// Largest violation of the rows and column bounds of `problem` at `x`.
inline double MaxViolation(const LpProblem& problem, const Eigen::VectorXd& x) {
  const Eigen::VectorXd activity = problem.constraints * x;
  const Eigen::VectorXd row_violation =
      (problem.row_lower - activity).cwiseMax(activity - problem.row_upper).cwiseMax(0.0);
  const Eigen::VectorXd col_violation = (problem.col_lower - x).cwiseMax(x - problem.col_upper).cwiseMax(0.0);
  return std::max(row_violation.maxCoeff(), col_violation.maxCoeff());
}

}  // namespace bagflow::solvers::test_lps
