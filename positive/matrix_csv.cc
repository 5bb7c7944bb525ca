#include "positive/matrix_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/files.h"

namespace bagflow::positive {
namespace {

// Entries and sizes the analyses take: products of a few entries stay far from overflow, and the dense
// analyses (eigenvalues, SDPs, LPs over the Krylov sequence) stay tractable.
constexpr double kMaxEntry = 1e12;
constexpr int kMaxRowsOrCols = 1000;
constexpr std::size_t kMaxCsvBytes = 64u << 20;

std::string_view Trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

/// One CSV field as a finite double, or an InputError naming the place.
double ParseEntry(std::string_view field, std::string_view source, int row, int col) {
  const std::string text(Trim(field));
  if (text.empty()) {
    throw core::InputError(std::string(source), fmt::format("row {}, column {}: empty entry", row, col));
  }
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    throw core::InputError(std::string(source), fmt::format("row {}, column {}: '{}' is not a number", row,
                                                            col, core::Shortened(text)));
  }
  if (!std::isfinite(value) || errno == ERANGE) {
    throw core::InputError(std::string(source), fmt::format("row {}, column {}: '{}' is not a finite number",
                                                            row, col, core::Shortened(text)));
  }
  if (std::abs(value) > kMaxEntry) {
    throw core::InputError(std::string(source), fmt::format("row {}, column {}: {} must be in [-1e12, 1e12]",
                                                            row, col, core::Shortened(text)));
  }
  return value;
}

std::vector<double> ParseLine(std::string_view line, std::string_view source, int row) {
  std::vector<double> values;
  std::size_t start = 0;
  int col = 1;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view field =
        line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    values.push_back(ParseEntry(field, source, row, col));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
    ++col;
  }
  return values;
}

void CheckNonnegative(const Eigen::MatrixXd& m, std::string_view source, std::string_view rule) {
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) {
      if (m(i, j) < 0.0) {
        throw core::InputError(
            std::string(source),
            fmt::format("row {}, column {}: value {} must be >= 0 ({})", i + 1, j + 1, m(i, j), rule));
      }
    }
  }
}

}  // namespace

Eigen::MatrixXd ParseMatrixCsv(std::string_view text, std::string_view source) {
  std::vector<std::vector<double>> rows;
  std::size_t start = 0;
  int line_number = 0;
  while (start <= text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::string_view line =
        text.substr(start, newline == std::string_view::npos ? std::string_view::npos : newline - start);
    ++line_number;
    const std::string_view trimmed = Trim(line);
    if (!trimmed.empty() && trimmed.front() != '#') {
      // Errors name the matrix row (data lines counted), which is what a reader of the file looks for.
      const int row = static_cast<int>(rows.size()) + 1;
      if (row > kMaxRowsOrCols) {
        throw core::InputError(std::string(source), fmt::format("more than {} rows", kMaxRowsOrCols));
      }
      rows.push_back(ParseLine(trimmed, source, row));
      if (static_cast<int>(rows.back().size()) > kMaxRowsOrCols) {
        throw core::InputError(std::string(source), fmt::format("row {} has {} entries, more than {}", row,
                                                                rows.back().size(), kMaxRowsOrCols));
      }
      if (rows.back().size() != rows.front().size()) {
        throw core::InputError(
            std::string(source),
            fmt::format("row {} (line {}) has {} entries, row 1 has {}: rows must have equal "
                        "length",
                        row, line_number, rows.back().size(), rows.front().size()));
      }
    }
    if (newline == std::string_view::npos) break;
    start = newline + 1;
  }
  if (rows.empty()) throw core::InputError(std::string(source), "no matrix rows: the file is empty");
  Eigen::MatrixXd m(rows.size(), rows.front().size());
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) m(i, j) = rows[i][j];
  }
  return m;
}

Eigen::MatrixXd ReadMatrixCsv(const std::string& path) {
  return ParseMatrixCsv(core::ReadRegularFile(path, "matrix CSV", kMaxCsvBytes), path);
}

void CheckSystemMatrix(const Eigen::MatrixXd& a, std::string_view source) {
  if (a.rows() != a.cols()) {
    throw core::InputError(std::string(source),
                           fmt::format("A is {}x{}: the system matrix must be square", a.rows(), a.cols()));
  }
  CheckNonnegative(a, source, "a positive system needs A >= 0");
}

Eigen::VectorXd CheckInputVector(const Eigen::MatrixXd& b, int n, std::string_view source) {
  if (b.cols() != 1 && b.rows() != 1) {
    throw core::InputError(
        std::string(source),
        fmt::format("b is {}x{}: the input vector must be one column or one row (single input)", b.rows(),
                    b.cols()));
  }
  const Eigen::VectorXd v = b.cols() == 1 ? Eigen::VectorXd(b.col(0)) : Eigen::VectorXd(b.row(0).transpose());
  if (v.size() != n) {
    throw core::InputError(std::string(source),
                           fmt::format("b has {} entries but A is {}x{}: sizes must match", v.size(), n, n));
  }
  CheckNonnegative(b, source, "a positive system needs b >= 0");
  if (v.maxCoeff() <= 0.0) {
    throw core::InputError(std::string(source), "b = 0: the reachable set is {0}; b needs a positive entry");
  }
  return v;
}

Eigen::MatrixXd CheckTargets(const Eigen::MatrixXd& rows, int n, std::string_view source) {
  if (rows.cols() != n) {
    throw core::InputError(
        std::string(source),
        fmt::format("targets have {} entries per row but A is {}x{}: each row is one target "
                    "vector of {} entries",
                    rows.cols(), n, n, n));
  }
  CheckNonnegative(rows, source, "targets lie in the positive orthant");
  return rows.transpose();
}

}  // namespace bagflow::positive
