#pragma once
/// \file
/// Reading dense matrices from CSV files and checking them as the data of a linear positive system
/// x(t+1) = A x(t) + b u(t) (thesis (5.4)). Every failure is a core::InputError whose message names the file,
/// the row and column (1-based), the value and the rule broken.

#include <string>
#include <string_view>

#include <Eigen/Core>

namespace bagflow::positive {

/// Parses CSV text into a dense matrix: one matrix row per line, entries separated by commas (spaces around
/// them are ignored); blank lines and lines starting with '#' are skipped. `source` names the text in errors
/// (usually the file path). Throws core::InputError on a non-numeric or non-finite entry, an entry beyond
/// ±1e12, more than 1000 rows or columns, rows of unequal length, and on empty input.
Eigen::MatrixXd ParseMatrixCsv(std::string_view text, std::string_view source);

/// Reads and parses the CSV file at `path` (see ParseMatrixCsv). Throws core::InputError when the file cannot
/// be read or is not a regular file (a directory, say).
Eigen::MatrixXd ReadMatrixCsv(const std::string& path);

/// Checks that `a` is a square matrix with entries ≥ 0 (A ∈ R₊^{n×n}). Throws core::InputError naming
/// `source`, the entry and the value.
void CheckSystemMatrix(const Eigen::MatrixXd& a, std::string_view source);

/// Interprets `b` (one column of n entries, or one row of n entries) as b ∈ R₊^n for an n×n system matrix;
/// returns it as a vector. Throws core::InputError naming `source` on a size mismatch, a negative entry, or
/// b = 0 (the reachable set would be {0}).
Eigen::VectorXd CheckInputVector(const Eigen::MatrixXd& b, int n, std::string_view source);

/// Interprets `rows` as target vectors p_i ∈ R₊^n, one per row (the CSV layout of --targets), and returns
/// them as the columns of an n×m matrix. Throws core::InputError naming `source` on a row of the wrong length
/// or a negative entry.
Eigen::MatrixXd CheckTargets(const Eigen::MatrixXd& rows, int n, std::string_view source);

}  // namespace bagflow::positive
