// Cone membership by LP, (5.30), pruning to extreme rays and Prop. 5.18's enumeration on hand-checked cones.
#include "positive/cone.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bagflow::positive {
namespace {

using ::testing::HasSubstr;

Eigen::MatrixXd Columns(std::initializer_list<std::initializer_list<double>> columns) {
  const int cols = static_cast<int>(columns.size());
  const int rows = static_cast<int>(columns.begin()->size());
  Eigen::MatrixXd m(rows, cols);
  int j = 0;
  for (const auto& column : columns) {
    int i = 0;
    for (double v : column) m(i++, j) = v;
    ++j;
  }
  return m;
}

TEST(FindConeCombination, MemberWithItsCoefficients) {
  const Eigen::MatrixXd m = Columns({{1, 0}, {0, 1}});
  const ConeCombination c = FindConeCombination(m, Eigen::Vector2d(1, 2), ConeLpOptions{});
  ASSERT_TRUE(c.lp_ok);
  EXPECT_TRUE(c.member);
  EXPECT_LT(c.residual, 1e-12);
  EXPECT_NEAR((c.coefficients - Eigen::Vector2d(1, 2)).norm(), 0.0, 1e-9);
}

TEST(FindConeCombination, NonMemberHasAPositiveResidual) {
  const Eigen::MatrixXd m = Columns({{2, 1}, {1, 2}});  // the cone between slopes 1/2 and 2
  const ConeCombination c = FindConeCombination(m, Eigen::Vector2d(1, 0), ConeLpOptions{});
  ASSERT_TRUE(c.lp_ok);
  EXPECT_FALSE(c.member);
  EXPECT_GT(c.residual, 0.1);
  EXPECT_EQ(c.coefficients.size(), 0);
  EXPECT_FALSE(FindConeCombination(m, Eigen::Vector2d(1, -1), ConeLpOptions{}).member);
}

TEST(FindConeCombination, MinOneNormIsLp530InTheOriginalScale) {
  // p = (1, 1) = (1,0) + (0,1) (1-norm 2) = 0.5·(2,2) (1-norm 0.5): (5.30) picks the latter.
  const Eigen::MatrixXd m = Columns({{1, 0}, {0, 1}, {2, 2}});
  const ConeCombination c =
      FindConeCombination(m, Eigen::Vector2d(1, 1), ConeLpOptions{}, ConeObjective::kMinOneNorm);
  ASSERT_TRUE(c.member);
  EXPECT_NEAR((c.coefficients - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-9);
}

TEST(FindConeCombination, BadlyScaledColumnsAreHandled) {
  // Columns like A^k b span 10^{−6} … 10^{12}; scaling keeps the LP well conditioned.
  const Eigen::MatrixXd m = Columns({{1e12, 0, 1e12}, {0, 1e-6, 1e-6}, {0, 0, 3}});
  const Eigen::Vector3d x(2e-12, 5e5, 0.25);
  const Eigen::Vector3d p = m * x;
  const ConeCombination c = FindConeCombination(m, p, ConeLpOptions{});
  ASSERT_TRUE(c.member);
  EXPECT_NEAR((m * c.coefficients - p).norm() / p.norm(), 0.0, 1e-9);
  EXPECT_NEAR((c.coefficients - x).cwiseQuotient(x).lpNorm<Eigen::Infinity>(), 0.0, 1e-6);
}

TEST(FindConeCombination, ZeroTargetAndZeroColumns) {
  const Eigen::MatrixXd m = Columns({{0, 0}, {1, 1}});
  const ConeCombination zero = FindConeCombination(m, Eigen::Vector2d::Zero(), ConeLpOptions{});
  EXPECT_TRUE(zero.member);
  EXPECT_EQ(zero.coefficients, Eigen::Vector2d::Zero());
  const ConeCombination c = FindConeCombination(m, Eigen::Vector2d(3, 3), ConeLpOptions{});
  ASSERT_TRUE(c.member);
  EXPECT_NEAR((c.coefficients - Eigen::Vector2d(0, 3)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(
      FindConeCombination(Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d(1, 0), ConeLpOptions{}).member);
}

TEST(ExtremeGeneratorIndices, RemovesInteriorZeroAndRepeatedGenerators) {
  // In R²₊: (1,0) and (0,1) are extreme; (1,1) and (2,1) are inside; (2,0) repeats the ray of (1,0); 0 is no
  // ray.
  const Eigen::MatrixXd m = Columns({{1, 1}, {1, 0}, {0, 0}, {2, 1}, {0, 1}, {2, 0}});
  EXPECT_EQ(ExtremeGeneratorIndices(m, ConeLpOptions{}), (std::vector<int>{1, 4}));
}

TEST(ExtremeGeneratorIndices, ASquarePyramidKeepsItsFourEdges) {
  // The thesis' 4×4 example of a polyhedral cone (§5.2.1): every column is an extreme ray.
  Eigen::MatrixXd m(4, 5);
  m << 1, 0, 0, 1, 1, 1, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 1, 1;
  EXPECT_EQ(ExtremeGeneratorIndices(m, ConeLpOptions{}), (std::vector<int>{0, 1, 2, 3}))
      << "the fifth column (1,1,1,1) is the sum of columns 1 and 3";
}

TEST(EnumerateSimplicialSolutions, VerticesOfTheFeasibleSetAndTheLpOptimum) {
  const Eigen::MatrixXd m = Columns({{1, 0}, {0, 1}, {2, 2}, {3, 1}});
  const Eigen::Vector2d p(2, 1);
  const SimplicialEnumeration e = EnumerateSimplicialSolutions(m, p, ConeLpOptions{}, 100);
  ASSERT_TRUE(e.ran) << e.reason;
  EXPECT_EQ(e.subsets, 6);
  // p lies in cone{e1,e2}, cone{e1,(2,2)}, cone{e2,(3,1)}, cone{(2,2),(3,1)} and not in cone{e1,(3,1)}
  // (slopes 0 … 1/3 < 1/2) nor cone{e2,(2,2)} (slopes ≥ 1).
  EXPECT_EQ(e.solutions.size(), 4u);
  for (const Eigen::VectorXd& x : e.solutions) {
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_NEAR((m * x - p).norm(), 0.0, 1e-12);
  }
  const ConeCombination lp = FindConeCombination(m, p, ConeLpOptions{}, ConeObjective::kMinOneNorm);
  ASSERT_TRUE(lp.member);
  EXPECT_NEAR(e.min_one_norm, lp.coefficients.sum(), 1e-9) << "(5.30) attains its optimum at a vertex";
  EXPECT_NEAR(e.min_one_norm, 0.75, 1e-12)
      << "hand: the four vertices have 1-norms 3, 3/2, 1 and 3/4 (p = 0.25·(2,2) + 0.5·(3,1))";
}

TEST(EnumerateSimplicialSolutions, RefusesRankDeficientOrLargeProblems) {
  const SimplicialEnumeration rank =
      EnumerateSimplicialSolutions(Columns({{1, 1}, {2, 2}}), Eigen::Vector2d(1, 1), ConeLpOptions{}, 100);
  EXPECT_FALSE(rank.ran);
  EXPECT_THAT(rank.reason, HasSubstr("rank"));
  const SimplicialEnumeration big = EnumerateSimplicialSolutions(
      Eigen::MatrixXd::Random(3, 30).cwiseAbs(), Eigen::Vector3d(1, 1, 1), ConeLpOptions{}, 100);
  EXPECT_FALSE(big.ran);
  EXPECT_THAT(big.reason, HasSubstr("C(30, 3) = 4060 subsets exceed the bound 100"));
}

}  // namespace
}  // namespace bagflow::positive
