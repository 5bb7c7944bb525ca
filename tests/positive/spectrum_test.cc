// Perron–Frobenius structure and the root conditions of Thm 5.26 against hand-known matrices and root sets.
#include "positive/spectrum.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

namespace bagflow::positive {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

/// The cyclic permutation e_i → e_{i+1} scaled by `weight` (A(i, i+1) = weight).
Eigen::MatrixXd Cycle(int n, double weight = 1.0) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) a(i, (i + 1) % n) = weight;
  return a;
}

TEST(CyclicStructure, PermutationCycleHasIndexN) {
  for (int n : {1, 2, 3, 5}) {
    const CyclicStructure c = AnalyzeCyclicStructure(Cycle(n));
    EXPECT_TRUE(c.irreducible) << n;
    EXPECT_EQ(c.index_of_cyclicity, n) << n;
    for (int i = 0; i < n; ++i) EXPECT_EQ(c.cyclic_class[i], i) << "A(i, i+1) > 0 puts i+1 one class later";
  }
}

TEST(CyclicStructure, PositiveDiagonalMakesPrimitive) {
  Eigen::MatrixXd a = Cycle(4);
  a(2, 2) = 0.1;  // a loop: cycle lengths 1 and 4
  EXPECT_EQ(AnalyzeCyclicStructure(a).index_of_cyclicity, 1);
}

TEST(CyclicStructure, BipartiteGraphHasIndexTwo) {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 1, 1, 0, 0, 2, 0, 0;  // cycles 1-2-1 and 1-3-1
  const CyclicStructure c = AnalyzeCyclicStructure(a);
  ASSERT_TRUE(c.irreducible);
  EXPECT_EQ(c.index_of_cyclicity, 2);
  EXPECT_EQ(c.cyclic_class, (std::vector<int>{0, 1, 1}));
}

TEST(CyclicStructure, ThreeClassesOfTwoStates) {
  // Classes {0,1} → {2,3} → {4,5} → {0,1}: every cycle has length 3m.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(6, 6);
  a.block(0, 2, 2, 2) << 1, 2, 3, 1;
  a.block(2, 4, 2, 2) << 1, 1, 0, 2;
  a.block(4, 0, 2, 2) << 2, 0, 1, 1;
  const CyclicStructure c = AnalyzeCyclicStructure(a);
  ASSERT_TRUE(c.irreducible);
  EXPECT_EQ(c.index_of_cyclicity, 3);
  const SpectralPartition p = PartitionSpectrum(a, c, SpectralOptions{});
  EXPECT_EQ(p.peripheral_count, 3);
  EXPECT_TRUE(p.warnings.empty());
  ASSERT_EQ(p.sigma_rho.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(std::abs(p.sigma_rho[j] - std::polar(p.spectral_radius, 2 * kPi * j / 3)), 0.0, 1e-9);
  }
}

TEST(CyclicStructure, ReducibleMatrices) {
  Eigen::MatrixXd upper(2, 2);
  upper << 1, 1, 0, 2;
  EXPECT_FALSE(AnalyzeCyclicStructure(upper).irreducible);
  EXPECT_EQ(AnalyzeCyclicStructure(upper).index_of_cyclicity, 0);
  EXPECT_FALSE(AnalyzeCyclicStructure(Eigen::MatrixXd::Zero(1, 1)).irreducible) << "Def. 5.20: A = 0";
  EXPECT_FALSE(AnalyzeCyclicStructure(Eigen::MatrixXd::Zero(3, 3)).irreducible);
  Eigen::MatrixXd one(1, 1);
  one << 2.0;
  EXPECT_TRUE(AnalyzeCyclicStructure(one).irreducible);
  EXPECT_EQ(AnalyzeCyclicStructure(one).index_of_cyclicity, 1);
}

TEST(SpectralPartition, WeightedCycleHasRootsOfUnityAndEmptyA2) {
  const Eigen::MatrixXd a = Cycle(4, 2.0);  // A^4 = 16 I: spec = 2·{1, i, −1, −i}
  const CyclicStructure c = AnalyzeCyclicStructure(a);
  const SpectralPartition p = PartitionSpectrum(a, c, SpectralOptions{});
  EXPECT_NEAR(p.spectral_radius, 2.0, 1e-12);
  EXPECT_EQ(p.sigma_rho.size(), 4u);
  EXPECT_TRUE(p.sigma_minus.empty());
  EXPECT_EQ(p.rho_a2, 0.0);
}

TEST(SpectralPartition, Example3SpectrumToFourDecimals) {
  Eigen::MatrixXd a(3, 3);
  a << 0.9727, 0, 0.0263, 0.0388, 0.1273, 0.2156, 0, 3.4497, 0;
  const SpectralPartition p = PartitionSpectrum(a, AnalyzeCyclicStructure(a), SpectralOptions{});
  ASSERT_EQ(p.spectrum.size(), 3u);
  EXPECT_NEAR(p.spectrum[0].real(), 1.0, 1e-3);
  EXPECT_NEAR(p.spectrum[1].real(), 0.9, 1e-3);
  EXPECT_NEAR(p.spectrum[2].real(), -0.8, 1e-3);
  ASSERT_EQ(p.sigma_minus.size(), 2u);
  EXPECT_NEAR(p.rho_a2, 0.9, 1e-3);
  ASSERT_EQ(p.sigma_rho_a2.size(), 1u);
  EXPECT_NEAR(p.sigma_rho_a2[0].real(), 0.9, 1e-3);
}

TEST(FrobeniusData, PerronVectorsAndLimitProjectorOfAnImprimitiveMatrix) {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 1, 1, 0, 0, 2, 0, 0;  // spec = {±√3, 0}
  const CyclicStructure c = AnalyzeCyclicStructure(a);
  const FrobeniusData f = ComputeFrobeniusData(a, c);
  EXPECT_NEAR(f.rho, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR((a * f.right - f.rho * f.right).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.transpose() * f.left - f.rho * f.left).norm(), 0.0, 1e-12);
  EXPECT_GT(f.right.minCoeff(), 0.0);
  EXPECT_GT(f.left.minCoeff(), 0.0);
  // v_f,j are eigenvectors of A^h at ρ^h with disjoint supports (hand: e1 and (0, 1, 2)/2).
  const Eigen::MatrixXd a2 = a * a;
  for (int j = 0; j < 2; ++j) EXPECT_NEAR((a2 * f.v_f.col(j) - 3.0 * f.v_f.col(j)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.v_f.col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.v_f.col(1) - Eigen::Vector3d(0, 0.5, 1)).norm(), 0.0, 1e-12);
  // A_f,0 = lim (A/ρ)^{2k}: here (A/ρ)^2 is already a projector on the ρ^h part (the 0 eigenvalue dies).
  const Eigen::MatrixXd power = a2 * a2 / 9.0;
  EXPECT_NEAR((f.limit_projector - power).norm(), 0.0, 1e-12);
}

TEST(FrobeniusData, LimitProjectorOfAPrimitiveMatrixIsTheLimitOfPowers) {
  Eigen::MatrixXd a(3, 3);
  a << 0.5, 1, 0, 0.2, 0.1, 0.7, 1, 0, 0.3;
  const FrobeniusData f = ComputeFrobeniusData(a, AnalyzeCyclicStructure(a));
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(3, 3);
  for (int k = 0; k < 400; ++k) power = power * a / f.rho;
  EXPECT_NEAR((f.limit_projector - power).norm(), 0.0, 1e-9);
}

TEST(RootOfUnityOrder, RecognisesRationalAnglesWithinTheBound) {
  const SpectralOptions o;
  EXPECT_EQ(RootOfUnityOrder({2.0, 0.0}, o), 1);
  EXPECT_EQ(RootOfUnityOrder({-0.8, 0.0}, o), 2);
  EXPECT_EQ(RootOfUnityOrder(std::polar(3.0, 2 * kPi / 3), o), 3);
  EXPECT_EQ(RootOfUnityOrder({1.0, 1.0}, o), 8);
  EXPECT_EQ(RootOfUnityOrder(std::polar(1.0, 2 * kPi * 5 / 24), o), 24);
  EXPECT_EQ(RootOfUnityOrder(std::polar(1.0, 2 * kPi / 25), o), 0) << "order above max_root_of_unity_order";
  EXPECT_EQ(RootOfUnityOrder(std::polar(1.0, 1.0), o), 0)
      << "1 rad is 8 mrad from 2*pi*3/19, the nearest q <= 24";
  // The limit of deciding rationality in floating point: 0.3 rad is 0.8 mrad from 2*pi/21, inside the angle
  // tolerance, so it counts as a 21st root of unity; a tighter angle tolerance separates them.
  EXPECT_EQ(RootOfUnityOrder(std::polar(1.0, 0.3), o), 21);
  SpectralOptions tight;
  tight.angle_tol_rad = 1e-4;
  EXPECT_EQ(RootOfUnityOrder(std::polar(1.0, 0.3), tight), 0);
}

TEST(RecursionConditions, Example3RootsOfA2Hold) {
  const RecursionConditions c = CheckRecursionConditions({0.9, -0.8}, 1e-3, SpectralOptions{});
  EXPECT_TRUE(c.has_positive_root);
  EXPECT_DOUBLE_EQ(c.positive_root, 0.9);
  EXPECT_TRUE(c.holds()) << c.failure;
  EXPECT_EQ(c.order_d, 1);
}

TEST(RecursionConditions, Example4FailsC1) {
  const RecursionConditions c = CheckRecursionConditions({-1.05, 0.7116}, 1e-3, SpectralOptions{});
  EXPECT_FALSE(c.c1);
  EXPECT_THAT(c.failure, HasSubstr("(C1)"));
  EXPECT_THAT(c.failure, HasSubstr("0.7116"));
}

TEST(RecursionConditions, NoPositiveRootHoldsVacuously) {
  const RecursionConditions c = CheckRecursionConditions({-4.0, {1, 1}, {1, -1}}, 1e-2, SpectralOptions{});
  EXPECT_FALSE(c.has_positive_root);
  EXPECT_TRUE(c.holds());
}

TEST(RecursionConditions, IrrationalAngleOnThePeripheryFailsC2) {
  const RecursionConditions c =
      CheckRecursionConditions({1.0, std::polar(1.0, 1.0), std::polar(1.0, -1.0)}, 1e-3, SpectralOptions{});
  EXPECT_FALSE(c.c2);
  EXPECT_THAT(c.failure, HasSubstr("(C2)"));
}

TEST(RecursionConditions, DoublePeripheralRootFailsC3) {
  const RecursionConditions c = CheckRecursionConditions({2.0, 2.0, -0.5}, 1e-3, SpectralOptions{});
  EXPECT_FALSE(c.c3);
  EXPECT_THAT(c.failure, HasSubstr("(C3)"));
}

TEST(RecursionConditions, SmallerPositiveRootFailsC4) {
  // r = 2 alone on its circle (d = 1) and another positive root 0.5 = s·1.
  const RecursionConditions c = CheckRecursionConditions({2.0, 0.5}, 1e-3, SpectralOptions{});
  EXPECT_FALSE(c.c1) << "0.5 is a positive root below max |root|";
  EXPECT_FALSE(c.c4);
}

TEST(RecursionConditions, C4UsesOneOrderForAllPeripheralRoots) {
  // App. 5.B: peripheral roots r·{1, −1, e^{±2πi/3}} have orders 2 and 3. Thm 5.12's C4 took k per group
  // (k = 2: no roots at angles 0, π; k = 3: none at 0, ±2π/3) and would accept 0.5·e^{±iπ/3}; Thm 5.26 takes
  // d = lcm = 6, and e^{iπ/3} is a 6th root of unity, so (C4) fails.
  const std::vector<Complex> roots{1.0,
                                   -1.0,
                                   std::polar(1.0, 2 * kPi / 3),
                                   std::polar(1.0, -2 * kPi / 3),
                                   std::polar(0.5, kPi / 3),
                                   std::polar(0.5, -kPi / 3)};
  const RecursionConditions c = CheckRecursionConditions(roots, 1e-3, SpectralOptions{});
  EXPECT_TRUE(c.c1 && c.c2 && c.c3);
  EXPECT_EQ(c.order_d, 6);
  EXPECT_FALSE(c.c4);
  EXPECT_THAT(c.failure, HasSubstr("(C4)"));
  // Without the π/3 roots the same periphery passes.
  const std::vector<Complex> periphery(roots.begin(), roots.begin() + 4);
  EXPECT_TRUE(CheckRecursionConditions(periphery, 1e-3, SpectralOptions{}).holds());
}

TEST(RecursionConditions, BaseOrderGivesTheThesisMh) {
  // Lemma 5.23 folds h into the order: with h = 2 and A2's periphery {r} (order 1), Mh = 2.
  const RecursionConditions c = CheckRecursionConditions({1.0, -0.5}, 1e-3, SpectralOptions{}, 2);
  EXPECT_EQ(c.order_d, 2);
  EXPECT_FALSE(c.c4) << "-0.5 = s·ω with ω² = 1";
  EXPECT_TRUE(CheckRecursionConditions({1.0, -0.5}, 1e-3, SpectralOptions{}, 1).c4);
}

TEST(RecursionConditions, ZeroRootsAreNeitherPositiveNorOfTheFormSOmega) {
  const RecursionConditions c = CheckRecursionConditions({1.0, 1e-9, -1e-9, 0.0}, 1e-6, SpectralOptions{});
  EXPECT_TRUE(c.holds()) << c.failure;
}

TEST(SpectralOptions, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_EQ(SpectralOptions{}.Validate(), "");
  SpectralOptions o;
  o.modulus_tol = 0.0;
  EXPECT_THAT(o.Validate(), HasSubstr("modulus_tol 0"));
  o = {};
  o.angle_tol_rad = 1.0;
  EXPECT_THAT(o.Validate(), HasSubstr("angle_tol_rad 1"));
  o = {};
  o.max_root_of_unity_order = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("max_root_of_unity_order 0"));
}

TEST(FormatComplex, RealAndComplexValues) {
  EXPECT_EQ(FormatComplex({0.9, 0.0}), "0.9");
  EXPECT_EQ(FormatComplex({1.0, -1.0}), "1 - 1i");
  EXPECT_EQ(FormatComplex({-0.0, 0.0}), "0");
}

}  // namespace
}  // namespace bagflow::positive
