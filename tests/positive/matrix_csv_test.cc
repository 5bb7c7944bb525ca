// CSV matrices and the input checks of a positive system: every error names the file, the entry, the value
// and the rule.
#include "positive/matrix_csv.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "positive/reachability.h"

namespace bagflow::positive {
namespace {

using ::testing::HasSubstr;

/// The message of the core::InputError thrown by `f`, or "" when none is thrown.
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseMatrixCsv, ReadsRowsSkippingCommentsBlankLinesAndSpaces) {
  const Eigen::MatrixXd m = ParseMatrixCsv("# A of Example 2\n4, 4\n\n 11 ,2 \r\n", "A.csv");
  Eigen::MatrixXd expected(2, 2);
  expected << 4, 4, 11, 2;
  EXPECT_EQ(m, expected);
  EXPECT_EQ(ParseMatrixCsv("1e-3,-2.5", "x").row(0), Eigen::RowVector2d(1e-3, -2.5));
}

TEST(ParseMatrixCsv, NonNumericEntryNamesFileRowColumnAndValue) {
  const std::string message = InputErrorOf([] { ParseMatrixCsv("1,2\n3,abc\n", "A.csv"); });
  EXPECT_EQ(message, "A.csv: row 2, column 2: 'abc' is not a number");
  EXPECT_THAT(InputErrorOf([] { ParseMatrixCsv("1,2x", "b.csv"); }), HasSubstr("row 1, column 2: '2x'"));
  EXPECT_THAT(InputErrorOf([] { ParseMatrixCsv("1,,2", "b.csv"); }),
              HasSubstr("row 1, column 2: empty entry"));
  EXPECT_THAT(InputErrorOf([] { ParseMatrixCsv("nan,1", "b.csv"); }),
              HasSubstr("'nan' is not a finite number"));
  EXPECT_THAT(InputErrorOf([] { ParseMatrixCsv("1e999", "b.csv"); }), HasSubstr("not a finite number"));
}

TEST(ParseMatrixCsv, RowsOfUnequalLengthAndEmptyInput) {
  EXPECT_EQ(InputErrorOf([] { ParseMatrixCsv("1,2\n# c\n3\n", "A.csv"); }),
            "A.csv: row 2 (line 3) has 1 entries, row 1 has 2: rows must have equal length");
  EXPECT_EQ(InputErrorOf([] { ParseMatrixCsv("# nothing\n\n", "A.csv"); }),
            "A.csv: no matrix rows: the file is empty");
}

TEST(ReadMatrixCsv, ReadsAFileAndNamesAMissingOne) {
  const std::filesystem::path path = std::filesystem::path(BAGFLOW_BINARY_DIR) / "positive_test_A.csv";
  std::ofstream(path) << "0,1\n1,0\n";
  EXPECT_EQ(ReadMatrixCsv(path.string()), (Eigen::MatrixXd(2, 2) << 0, 1, 1, 0).finished());
  std::filesystem::remove(path);
  EXPECT_EQ(InputErrorOf([&] { ReadMatrixCsv(path.string()); }),
            path.string() + ": cannot open the matrix CSV: no such file");
}

TEST(CheckSystemMatrix, RejectsNonSquareAndNegativeEntries) {
  EXPECT_EQ(InputErrorOf([] { CheckSystemMatrix(Eigen::MatrixXd::Ones(2, 3), "A.csv"); }),
            "A.csv: A is 2x3: the system matrix must be square");
  Eigen::MatrixXd a = Eigen::MatrixXd::Ones(2, 2);
  a(1, 0) = -0.5;
  EXPECT_EQ(InputErrorOf([&] { CheckSystemMatrix(a, "A.csv"); }),
            "A.csv: row 2, column 1: value -0.5 must be >= 0 (a positive system needs A >= 0)");
  EXPECT_EQ(InputErrorOf([] { CheckSystemMatrix(Eigen::MatrixXd::Ones(2, 2), "A.csv"); }), "");
}

TEST(CheckInputVector, AcceptsAColumnOrARowAndRejectsMismatchNegativeAndZero) {
  EXPECT_EQ(CheckInputVector(Eigen::MatrixXd::Ones(3, 1), 3, "b.csv"), Eigen::VectorXd::Ones(3));
  EXPECT_EQ(CheckInputVector(Eigen::MatrixXd::Ones(1, 3), 3, "b.csv"), Eigen::VectorXd::Ones(3));
  EXPECT_EQ(InputErrorOf([] { CheckInputVector(Eigen::MatrixXd::Ones(3, 1), 4, "b.csv"); }),
            "b.csv: b has 3 entries but A is 4x4: sizes must match");
  EXPECT_THAT(InputErrorOf([] { CheckInputVector(Eigen::MatrixXd::Ones(2, 2), 2, "b.csv"); }),
              HasSubstr("b is 2x2: the input vector must be one column or one row"));
  EXPECT_EQ(InputErrorOf([] { CheckInputVector((Eigen::MatrixXd(2, 1) << 1, -1).finished(), 2, "b.csv"); }),
            "b.csv: row 2, column 1: value -1 must be >= 0 (a positive system needs b >= 0)");
  EXPECT_THAT(InputErrorOf([] { CheckInputVector(Eigen::MatrixXd::Zero(2, 1), 2, "b.csv"); }),
              HasSubstr("b = 0"));
}

TEST(CheckTargets, OneTargetPerRowBecomesOneColumn) {
  Eigen::MatrixXd rows(2, 3);
  rows << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(CheckTargets(rows, 3, "T.csv"), rows.transpose());
  EXPECT_EQ(InputErrorOf([&] { CheckTargets(rows, 2, "T.csv"); }),
            "T.csv: targets have 3 entries per row but A is 2x2: each row is one target vector of 2 entries");
  rows(1, 2) = -6;
  EXPECT_THAT(InputErrorOf([&] { CheckTargets(rows, 3, "T.csv"); }), HasSubstr("row 2, column 3: value -6"));
}

TEST(AnalyzeReachability, BadInputIsAnInputError) {
  EXPECT_THAT(
      InputErrorOf([] { AnalyzeReachability(Eigen::MatrixXd::Ones(2, 3), Eigen::VectorXd::Ones(2)); }),
      HasSubstr("must be square"));
  EXPECT_THAT(
      InputErrorOf([] { AnalyzeReachability(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(3)); }),
      HasSubstr("sizes must match"));
  ReachabilityOptions options;
  options.max_steps = 0;
  EXPECT_EQ(InputErrorOf(
                [&] { AnalyzeReachability(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(2), options); }),
            "reach options: max_steps 0 must be in [1, 200]");
}

TEST(ReachabilityOptions, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_EQ(ReachabilityOptions{}.Validate(), "");
  EXPECT_EQ(ConeLpOptions{}.Validate(), "");
  ReachabilityOptions o;
  o.rank_tol = 0.5;
  EXPECT_THAT(o.Validate(), HasSubstr("rank_tol 0.5"));
  o = {};
  o.cone.membership_tol = -1;
  EXPECT_THAT(o.Validate(), HasSubstr("membership_tol -1"));
  o = {};
  o.spectral.modulus_tol = 2;
  EXPECT_THAT(o.Validate(), HasSubstr("modulus_tol 2"));
  o = {};
  o.max_simplicial_subsets = -1;
  EXPECT_THAT(o.Validate(), HasSubstr("max_simplicial_subsets -1"));
}

}  // namespace
}  // namespace bagflow::positive
