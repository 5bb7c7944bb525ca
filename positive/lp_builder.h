#pragma once
/// \file
/// Internal to positive/: a triplet-based builder for the sparse LPs of invariance.cc and terminal.cc.
/// Columns and rows are appended; coefficients are collected as triplets and summed into an Eigen sparse
/// matrix once, so building an LP is linear in its nonzeros.

#include <vector>

#include <Eigen/SparseCore>

#include "solvers/lp_backend.h"

namespace bagflow::positive::internal {

class LpBuilder {
 public:
  /// Appends `count` columns with the same bounds and cost; returns the index of the first.
  int AddColumns(int count, double lower, double upper, double cost) {
    const int first = static_cast<int>(col_lower_.size());
    col_lower_.insert(col_lower_.end(), count, lower);
    col_upper_.insert(col_upper_.end(), count, upper);
    cost_.insert(cost_.end(), count, cost);
    return first;
  }
  int AddColumn(double lower, double upper, double cost) { return AddColumns(1, lower, upper, cost); }
  void SetColumnLower(int col, double lower) { col_lower_[col] = lower; }
  /// Appends a row lower ≤ a·x ≤ upper; returns its index.
  int AddRow(double lower, double upper) {
    row_lower_.push_back(lower);
    row_upper_.push_back(upper);
    return static_cast<int>(row_lower_.size()) - 1;
  }
  /// Adds `value` to A(row, col) (repeated entries are summed).
  void Add(int row, int col, double value) {
    if (value != 0.0) triplets_.emplace_back(row, col, value);
  }
  int num_rows() const { return static_cast<int>(row_lower_.size()); }
  int num_cols() const { return static_cast<int>(col_lower_.size()); }

  solvers::LpProblem Finish(solvers::Sense sense) const {
    solvers::LpProblem lp;
    lp.constraints.resize(num_rows(), num_cols());
    lp.constraints.setFromTriplets(triplets_.begin(), triplets_.end());
    lp.row_lower = Eigen::Map<const Eigen::VectorXd>(row_lower_.data(), num_rows());
    lp.row_upper = Eigen::Map<const Eigen::VectorXd>(row_upper_.data(), num_rows());
    lp.col_lower = Eigen::Map<const Eigen::VectorXd>(col_lower_.data(), num_cols());
    lp.col_upper = Eigen::Map<const Eigen::VectorXd>(col_upper_.data(), num_cols());
    lp.cost = Eigen::Map<const Eigen::VectorXd>(cost_.data(), num_cols());
    lp.sense = sense;
    return lp;
  }

 private:
  std::vector<double> row_lower_, row_upper_, col_lower_, col_upper_, cost_;
  std::vector<Eigen::Triplet<double>> triplets_;
};

/// Which LP columns carry Y: entry e = (input k, state j) of a gain pattern has column y1 (and y2 when Y₂ is
/// a variable, else -1); Y_kj = y1 − y2.
struct GainColumns {
  std::vector<int> input, state, y1, y2;
  std::vector<std::vector<int>> of_input;  ///< [k] → entries of row k of Y
};

/// Appends the Y columns of `pattern` (n_u × n): y1 in [y1_lower, ∞), and y2 ≥ 0 when `split`.
GainColumns AddGainColumns(LpBuilder& lp, const Eigen::SparseMatrix<double>& pattern, bool split,
                           double y1_lower);
/// Adds coefficient·Y_e to `row`.
void AddY(LpBuilder& lp, const GainColumns& g, int row, int entry, double coefficient);
/// (4.6b)/(4.24b): (M P + N Y)_ij ≥ 0 on the structural nonzeros of M + N·pattern whose sign is not implied
/// (M_ij ≥ 0 and N_ik > 0 with Y ≥ 0 when `y_nonnegative`). p occupies columns p_col … p_col + n − 1.
void AddPositivityRows(LpBuilder& lp, const Eigen::SparseMatrix<double>& m,
                       const Eigen::SparseMatrix<double>& n, const GainColumns& g, int p_col,
                       bool y_nonnegative);
/// One row per row i of M: Σ_j M_ij p_j + Σ_k N_ik Σ_j Y_kj (+ extra_coefficient·x[extra_col]) ≤ upper_i.
void AddRowSums(LpBuilder& lp, const Eigen::SparseMatrix<double>& m, const Eigen::SparseMatrix<double>& n,
                const GainColumns& g, int p_col, const Eigen::VectorXd& upper, int extra_col,
                double extra_coefficient);

}  // namespace bagflow::positive::internal
