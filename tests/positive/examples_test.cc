// The reference systems of thesis ch. 5 (tests/data/chapter5-examples.md) and the cases where the
// implementation departs from or extends the thesis (docs/reachability.md).
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "positive/reachability.h"
#include "positive/report.h"
#include "positive/targets.h"

namespace bagflow::positive {
namespace {

using ::testing::HasSubstr;

/// x(k) from x(0) = 0 under x(t+1) = A x(t) + b u(t).
Eigen::VectorXd Simulate(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& inputs) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
  for (int t = 0; t < inputs.size(); ++t) x = a * x + b * inputs[t];
  return x;
}

/// conmat_k(A, b) computed directly, independent of KrylovSequence.
Eigen::MatrixXd Conmat(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int k) {
  Eigen::MatrixXd m(a.rows(), k);
  Eigen::VectorXd power = b;
  for (int i = 0; i < k; ++i, power = a * power) m.col(i) = power;
  return m;
}

double RelativeError(const Eigen::VectorXd& x, const Eigen::VectorXd& y) { return (x - y).norm() / y.norm(); }

bool HasEigenvalueNear(const SpectralPartition& s, Complex z, double tol) {
  for (const Complex& w : s.spectrum) {
    if (std::abs(w - z) <= tol) return true;
  }
  return false;
}

struct Example2 : ::testing::Test {
  Eigen::MatrixXd a = (Eigen::MatrixXd(2, 2) << 4, 4, 11, 2).finished();
  Eigen::VectorXd b = Eigen::Vector2d(2, 1);
  // K = {x ≥ 0 | 3x₁ − 2x₂ ≥ 0, 3x₂ − 2x₁ ≥ 0} (5.7): its edges are the lines 3x₁ = 2x₂ and 3x₂ = 2x₁, so
  // K = cone((2, 3), (3, 2)).
  Eigen::MatrixXd k_generators = (Eigen::MatrixXd(2, 2) << 2, 3, 3, 2).finished();
};

TEST_F(Example2, ConeKIsReachableInTwoSteps) {
  const ReachabilityReport r = AnalyzeReachability(a, b);
  EXPECT_TRUE(r.cyclic.irreducible);
  EXPECT_EQ(r.cyclic.index_of_cyclicity, 1);
  EXPECT_EQ(Conmat(a, b, 2), (Eigen::MatrixXd(2, 2) << 2, 12, 1, 24).finished()) << "[b, Ab] as printed";
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_THAT(r.finite.decided_by, HasSubstr("Thm 5.15 (c)"));
  // p_A = λ² − 6λ − 36 has non-positive coefficients: A² = 6A + 36I and k_vert = n = 2 (Remark 5).
  ASSERT_TRUE(r.recursion);
  EXPECT_EQ(r.recursion->degree, 2);
  EXPECT_NEAR(r.recursion->coefficients[0], 36.0, 1e-6);
  EXPECT_NEAR(r.recursion->coefficients[1], 6.0, 1e-6);
  EXPECT_EQ(r.finite.vertex_number, 2);
  EXPECT_TRUE(r.warnings.empty());

  const TargetReport t = AnalyzeTargets(a, b, r, k_generators, TargetKind::kCone);
  EXPECT_TRUE(t.horizon_is_vertex_number);
  EXPECT_TRUE(t.reachable_in_finite_time);
  EXPECT_EQ(t.steps_for_set, 2);
  ASSERT_EQ(t.targets.size(), 2u);
  // Hand: (2, 3) = 1/3 b + 1/9 Ab and (3, 2) = 4/3 b + 1/36 Ab; neither is a multiple of b (one step).
  const Eigen::Vector2d hand[] = {{1.0 / 3, 1.0 / 9}, {4.0 / 3, 1.0 / 36}};
  for (int i = 0; i < 2; ++i) {
    const TargetResult& p = t.targets[i];
    EXPECT_TRUE(p.reachable);
    EXPECT_EQ(p.min_steps, 2);
    EXPECT_NEAR((p.lp_coefficients - hand[i]).norm(), 0.0, 1e-9);
    EXPECT_NEAR((p.inputs - hand[i].reverse()).norm(), 0.0, 1e-9) << "u(0) multiplies A b, u(1) multiplies b";
    EXPECT_LT(RelativeError(Simulate(a, b, p.inputs), p.target), 1e-9);
  }
}

TEST(Example3, ReachsetInfPolyhedralReachsetFNot) {
  Eigen::MatrixXd a(3, 3);
  a << 0.9727, 0, 0.0263, 0.0388, 0.1273, 0.2156, 0, 3.4497, 0;
  const Eigen::Vector3d b(0, 1, 1);
  const ReachabilityReport r = AnalyzeReachability(a, b);
  EXPECT_TRUE(r.cyclic.irreducible);
  EXPECT_EQ(r.cyclic.index_of_cyclicity, 1) << "primitive";
  for (double lambda : {1.0, 0.9, -0.8}) EXPECT_TRUE(HasEigenvalueNear(r.spectrum, lambda, 1e-3)) << lambda;
  EXPECT_TRUE(r.full_rank);
  // A2 = diag(0.9, −0.8): p_A2 = λ² − 0.1λ − 0.72 (to the data's four decimals).
  ASSERT_EQ(r.spectrum.sigma_minus.size(), 2u);
  const Complex l1 = r.spectrum.sigma_minus[0], l2 = r.spectrum.sigma_minus[1];
  EXPECT_NEAR((l1 + l2).real(), 0.1, 1e-3);
  EXPECT_NEAR((l1 * l2).real(), -0.72, 1e-3);
  // Reachset_f: A2 has the positive eigenvalue 0.9, so Thm 5.15 (c) fails.
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kNotPolyhedral);
  EXPECT_THAT(r.finite.decided_by, HasSubstr("Thm 5.15 (c) fails"));
  EXPECT_THAT(r.finite.decided_by, HasSubstr("0.899959"));
  EXPECT_FALSE(r.finite.vertex_number);
  EXPECT_FALSE(r.recursion) << "Thm 5.15 (b) <=> (c): no positive recursion of A";
  // Reachset_∞: (c1) λ_r = 0.9 = ρ(A2); (c2) angle 0; (c3) simple; (c4) −0.8 is not at angle 2πm/(Mh), M = 1.
  ASSERT_TRUE(r.thm513.applicable);
  const RecursionConditions& c = r.thm513.conditions;
  EXPECT_TRUE(c.has_positive_root);
  EXPECT_NEAR(c.positive_root, 0.9, 1e-3);
  EXPECT_TRUE(c.c1 && c.c2 && c.c3 && c.c4);
  EXPECT_EQ(r.thm513.lemma523_m, 1);
  EXPECT_EQ(r.infinite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_THAT(r.infinite.decided_by, HasSubstr("Thm 5.13 (c1)-(c4)"));
  // p_A2 has non-positive coefficients, so Reachset_∞ is simplicial with k_vert^∞ = n − h = 2 (Remark 4 (a)):
  // Reachset_∞ = cone(b, Ab, A_f,0 b).
  EXPECT_EQ(r.infinite.vertex_number, 2);
  EXPECT_EQ(r.infinite.extreme_powers, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.infinite.extreme_limits, (std::vector<int>{0}));
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Example3, ReachsetKKeepsGrowing) {
  // Reachset_f is not polyhedral: A^k b ∉ Reachset_k for every k (checked up to 12), yet every A^k b lies in
  // the polyhedral closure cone(b, Ab, A_f,0 b).
  Eigen::MatrixXd a(3, 3);
  a << 0.9727, 0, 0.0263, 0.0388, 0.1273, 0.2156, 0, 3.4497, 0;
  const Eigen::Vector3d b(0, 1, 1);
  const ReachabilityReport r = AnalyzeReachability(a, b);
  const KrylovSequence krylov = ComputeKrylovSequence(a, b, 13);
  Eigen::MatrixXd closure(3, 3);
  closure << krylov.directions.leftCols(2), r.limit_generators;
  for (int k = 1; k <= 12; ++k) {
    const ConeCombination grow =
        FindConeCombination(krylov.directions.leftCols(k), krylov.directions.col(k), {});
    EXPECT_FALSE(grow.member) << "k = " << k << ", residual " << grow.residual;
    EXPECT_TRUE(FindConeCombination(closure, krylov.directions.col(k), {}).member) << k;
  }
}

TEST(Example4, ReachsetInfIsNotPolyhedralBecauseC1Fails) {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 0, 1, 0, 0.5, 0, 0.4, 1;
  const Eigen::Vector3d b(0, 1, 0);
  const ReachabilityReport r = AnalyzeReachability(a, b);
  EXPECT_TRUE(r.cyclic.irreducible);
  EXPECT_EQ(r.cyclic.index_of_cyclicity, 1);
  for (double lambda : {-1.05, 0.7116, 1.3383})
    EXPECT_TRUE(HasEigenvalueNear(r.spectrum, lambda, 1e-4)) << lambda;
  EXPECT_NEAR(r.spectrum.spectral_radius, 1.3383, 1e-4);
  EXPECT_NEAR(r.spectrum.rho_a2, 1.05, 1e-4);
  ASSERT_TRUE(r.thm513.applicable);
  EXPECT_FALSE(r.thm513.conditions.c1) << "0.7116 != rho(A2) = 1.05";
  EXPECT_EQ(r.infinite.polyhedrality, Polyhedrality::kNotPolyhedral);
  EXPECT_THAT(r.infinite.decided_by, HasSubstr("Thm 5.13 (c1) fails"));
  EXPECT_THAT(r.infinite.decided_by, HasSubstr("0.711638"));
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kNotPolyhedral);
  EXPECT_FALSE(r.infinite.vertex_number);
  EXPECT_TRUE(r.warnings.empty());
}

struct Example5 : ::testing::Test {
  Eigen::MatrixXd a = (Eigen::MatrixXd(4, 4) << 0, 1.6333, 1.1049, 0, 23.5667, 6.0944, 0, 0, 0, 0, 1.1225,
                       1.0672, 0, 1.6611, 0, 0.7830)
                          .finished();
  Eigen::VectorXd b = Eigen::Vector4d(0, 0, 1, 1);
};

TEST_F(Example5, PositiveRecursionOfDegreeSixAndVertexNumberSix) {
  const ReachabilityReport r = AnalyzeReachability(a, b);
  EXPECT_TRUE(r.cyclic.irreducible);
  EXPECT_EQ(r.cyclic.index_of_cyclicity, 1);
  for (Complex lambda : {Complex(10), Complex(-4), Complex(1, 1), Complex(1, -1)}) {
    EXPECT_TRUE(HasEigenvalueNear(r.spectrum, lambda, 1e-3)) << lambda;
  }
  EXPECT_TRUE(r.full_rank);
  EXPECT_FALSE(r.a2_positive_eigenvalue) << "spec(A2) = {-4, 1 ± i}";
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_EQ(r.finite.vertex_number, 6);
  EXPECT_EQ(r.finite.extreme_powers, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  ASSERT_TRUE(r.recursion);
  EXPECT_EQ(r.recursion->degree, 6) << "the LP found no positive recursion of degree <= 5";
  EXPECT_LT(r.recursion->relative_residual, 1e-9);
  // The thesis: A^6 = 166.7569 I + 16.1434 A + 39.7036 A^4 + 6.0262 A^5. The LP's least-1-norm recursion is
  // the same vertex of the feasible set (A^2 and A^3 unused); the coefficients agree to the data's precision.
  const double thesis[] = {166.7569, 16.1434, 0, 0, 39.7036, 6.0262};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.recursion->coefficients[i], thesis[i], 2e-3 * thesis[0]) << "gamma_" << i;
  }
  EXPECT_EQ(r.recursion->coefficients[2], 0.0);
  EXPECT_EQ(r.recursion->coefficients[3], 0.0);
  // The printed coefficients reproduce A^6 to their four decimals only.
  Eigen::MatrixXd powers[7] = {Eigen::MatrixXd::Identity(4, 4)};
  for (int i = 1; i <= 6; ++i) powers[i] = a * powers[i - 1];
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 6; ++i) sum += thesis[i] * powers[i];
  EXPECT_LT((powers[6] - sum).norm() / powers[6].norm(), 1e-4);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_F(Example5, Example6AllFourVerticesReachableInAtMostSixSteps) {
  const ReachabilityReport r = AnalyzeReachability(a, b);
  Eigen::MatrixXd vertices(4, 4);  // p_1 … p_4 as columns
  vertices << 1, 1, 1, 1, 3, 3, 2, 1, 1, 4, 2, 2, 1, 3, 1, 1;
  const TargetReport t = AnalyzeTargets(a, b, r, vertices, TargetKind::kPolytope);
  EXPECT_EQ(t.horizon, 6);
  EXPECT_TRUE(t.horizon_is_vertex_number);
  EXPECT_TRUE(t.reachable_in_finite_time);
  EXPECT_LE(t.steps_for_set, 6);
  EXPECT_TRUE(t.warnings.empty()) << "Prop. 5.18 and LP (5.30) agree on every vertex";
  const Eigen::MatrixXd m = Conmat(a, b, 6);  // M = [b, Ab, …, A^5 b]
  // The thesis' x_i rounded to four decimals; A^5 b is of order 1e5, so these do not reproduce p_i.
  const double thesis_x[4][6] = {{0.1209, 0.3735, 0, 0.0078, 0, 0.0001},
                                 {2.3460, 0.6165, 0.0876, 0, 0.0003, 0},
                                 {0.2989, 0.6982, 0.0473, 0, 0.0003, 0},
                                 {0.2517, 0.7798, 0.0071, 0, 0.0003, 0}};
  for (int i = 0; i < 4; ++i) {
    const TargetResult& p = t.targets[i];
    ASSERT_TRUE(p.reachable) << "p" << i + 1;
    const Eigen::VectorXd& x = p.lp_coefficients;
    ASSERT_EQ(x.size(), 6);
    EXPECT_GE(x.minCoeff(), 0.0) << "x_" << i + 1 << " >= 0";
    EXPECT_LT(RelativeError(m * x, vertices.col(i)), 1e-8) << "M x_" << i + 1 << " = p_" << i + 1;
    const Eigen::Map<const Eigen::VectorXd> rounded(thesis_x[i], 6);
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(x[j], rounded[j], 1e-4 * std::max(1.0, x[j])) << "x_" << i + 1 << " matches the thesis";
    }
    // The rounded vectors miss p_i by 3e-4 (p_2) to 29% (p_1): only the computed x certify M x = p.
    EXPECT_GT(RelativeError(m * rounded, vertices.col(i)), 1e-4);
    if (i == 0) {
      EXPECT_GT(RelativeError(m * rounded, vertices.col(i)), 0.1);
    }
    // Prop. 5.18 (C(6, 4) = 15 simplicial subcones) confirms the LP optimum independently.
    ASSERT_TRUE(p.simplicial);
    EXPECT_FALSE(p.simplicial->solutions.empty());
    EXPECT_NEAR(p.simplicial->min_one_norm, x.sum(), 1e-8 * x.sum());
    // The input sequence steers the origin to p_i in min_steps ≤ 6 steps.
    EXPECT_LE(p.min_steps, 6);
    EXPECT_GE(p.inputs.minCoeff(), 0.0);
    EXPECT_LT(RelativeError(Simulate(a, b, p.inputs), vertices.col(i)), 1e-8);
  }
  // Any point of the polytope: u = Σ λ_i u_i, each u_i padded with leading zeros to steps_for_set.
  const Eigen::Vector4d lambda(0.1, 0.2, 0.3, 0.4);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(t.steps_for_set);
  for (int i = 0; i < 4; ++i) u.tail(t.targets[i].min_steps) += lambda[i] * t.targets[i].inputs;
  EXPECT_LT(RelativeError(Simulate(a, b, u), vertices * lambda), 1e-8);
}

TEST(Example1, ReachabilityFromAStateDiffersFromReachabilityFromTheOrigin) {
  const Eigen::MatrixXd a = Eigen::Vector2d(0.5, 1.0).asDiagonal();
  const Eigen::MatrixXd input = Eigen::Vector2d(2.0, 1.0).asDiagonal();
  const Eigen::Vector2d x0(1, 1);
  // x₂ never drops below 1 from x0 = (1, 1), so (0.4, 0.4) is never reached …
  EXPECT_FALSE(ReachFromState(a, input, x0, Eigen::Vector2d(0.4, 0.4), 20, {}).reachable);
  // … though it is reachable from the origin in one step (the reachable set from 0 is R²₊).
  const StateReachability from_origin =
      ReachFromState(a, input, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.4, 0.4), 20, {});
  ASSERT_TRUE(from_origin.reachable);
  EXPECT_EQ(from_origin.steps, 1);
  EXPECT_NEAR((from_origin.inputs.col(0) - Eigen::Vector2d(0.2, 0.4)).norm(), 0.0, 1e-9);
  // One step from x0 reaches {x₁ ≥ 0.5, x₂ ≥ 1}; x₁ = 0.3 needs two steps (0.5² = 0.25 ≤ 0.3).
  const StateReachability one = ReachFromState(a, input, x0, Eigen::Vector2d(0.6, 1.5), 20, {});
  ASSERT_TRUE(one.reachable);
  EXPECT_EQ(one.steps, 1);
  EXPECT_NEAR((one.inputs.col(0) - Eigen::Vector2d(0.05, 0.5)).norm(), 0.0, 1e-9);
  const StateReachability two = ReachFromState(a, input, x0, Eigen::Vector2d(0.3, 1.0), 20, {});
  ASSERT_TRUE(two.reachable);
  EXPECT_EQ(two.steps, 2);
  Eigen::VectorXd x = x0;
  for (int t = 0; t < two.steps; ++t) x = a * x + input * two.inputs.col(t);
  EXPECT_NEAR((x - Eigen::Vector2d(0.3, 1.0)).norm(), 0.0, 1e-9);
  EXPECT_THROW(ReachFromState(a, input, Eigen::Vector3d::Zero(), Eigen::Vector2d(1, 1), 5, {}),
               core::InputError);
}

TEST(LimitCone, ReachsetInfUsesTheLimitGeneratorsNotTheFrobeniusEigenvectors) {
  // h = 2, classes {1} and {2, 3}; b = (1, 1, 0), rank conmat_3 = 3. Reachset_f = cone(b, Ab, A²b) with
  // A²b = (3, 1, 2) and A^{k+2}b ∝ A^k b: every point with x₃ = 0 is a multiple of b, so v_f,0 = e₁ is not in
  // Reachset_∞ = Reachset_f. Prop. 5.19's M_∞ = [b … A^{N−1}b v_f,0 v_f,1] (Remark 4 (b)) would contain e₁;
  // (5.17)'s [b … A^{N−1}b A_f,0 b A_f,1 b] does not (docs/reachability.md).
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 1, 1, 0, 0, 2, 0, 0;
  const Eigen::Vector3d b(1, 1, 0);
  const ReachabilityReport r = AnalyzeReachability(a, b);
  ASSERT_EQ(r.cyclic.index_of_cyclicity, 2);
  EXPECT_TRUE(r.full_rank);
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_EQ(r.finite.vertex_number, 3);
  const Eigen::Vector3d e1(1, 0, 0);
  EXPECT_NEAR((r.frobenius_vectors.col(0) - e1).norm(), 0.0, 1e-12);
  Eigen::MatrixXd thesis_m_inf(3, 5);
  thesis_m_inf << Conmat(a, b, 3), r.frobenius_vectors;
  EXPECT_TRUE(FindConeCombination(thesis_m_inf, e1, {}).member);
  const TargetReport t = AnalyzeTargets(a, b, r, e1, TargetKind::kCone);
  EXPECT_FALSE(t.targets[0].reachable);
  EXPECT_EQ(t.targets[0].in_reachset_inf, false);
  EXPECT_EQ(t.targets[0].status, "not reachable: not in Reachset_inf");
}

TEST(Theorem516, BInTheConeOfFrobeniusEigenvectorsGivesVertexNumberAtMostH) {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 1, 1, 0, 0, 2, 0, 0;
  const ReachabilityReport r = AnalyzeReachability(a, Eigen::Vector3d(1, 0, 0));  // b = v_f,0
  EXPECT_EQ(r.conmat_rank, 2);
  EXPECT_EQ(r.b_in_frobenius_cone, true);
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_THAT(r.finite.decided_by, HasSubstr("Thm 5.16"));
  EXPECT_EQ(r.finite.vertex_number, 2) << "A²b = 3b";
  // Primitive case: Reachset_f is the Perron ray, k_vert = 1.
  Eigen::MatrixXd p(2, 2);
  p << 2, 1, 1, 2;
  const ReachabilityReport ray = AnalyzeReachability(p, Eigen::Vector2d(1, 1));
  EXPECT_THAT(ray.finite.decided_by, HasSubstr("Thm 5.16"));
  EXPECT_EQ(ray.finite.vertex_number, 1);
}

TEST(AnnihilatorCriterion, DecidesReducibleSystems) {
  // Upper triangular (reducible): b = (0, 1), A^k b = (2^k − 1, 2^k) approaches the ray (1, 1) without
  // reaching it. The A-annihilator of b is (x − 1)(x − 2): the positive root 1 is below 2, (C1) fails.
  Eigen::MatrixXd a(2, 2);
  a << 1, 1, 0, 2;
  const ReachabilityReport r = AnalyzeReachability(a, Eigen::Vector2d(0, 1));
  EXPECT_FALSE(r.cyclic.irreducible);
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kNotPolyhedral);
  EXPECT_THAT(r.finite.decided_by, HasSubstr("A-annihilator of b (A is reducible"));
  EXPECT_THAT(r.finite.decided_by, HasSubstr("(C1) fails"));
  EXPECT_EQ(r.infinite.polyhedrality, Polyhedrality::kUndetermined);
  // b = (1, 1) is an eigenvector: the annihilator is x − 2 and Reachset_f is a ray.
  const ReachabilityReport ray = AnalyzeReachability(a, Eigen::Vector2d(1, 1));
  EXPECT_EQ(ray.conmat_rank, 1);
  EXPECT_EQ(ray.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_EQ(ray.finite.vertex_number, 1);
  EXPECT_EQ(ray.infinite.polyhedrality, Polyhedrality::kPolyhedral);
  // Nilpotent A: A²b = 0, polyhedral with k_vert = 2.
  Eigen::MatrixXd n(2, 2);
  n << 0, 1, 0, 0;
  const ReachabilityReport nil = AnalyzeReachability(n, Eigen::Vector2d(0, 1));
  EXPECT_EQ(nil.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_EQ(nil.finite.vertex_number, 2);
  // A Jordan block at 1: A^k b = (k, 1), the double root 1 fails (C3).
  Eigen::MatrixXd j(2, 2);
  j << 1, 1, 0, 1;
  const ReachabilityReport jordan = AnalyzeReachability(j, Eigen::Vector2d(0, 1));
  EXPECT_EQ(jordan.finite.polyhedrality, Polyhedrality::kNotPolyhedral);
  EXPECT_THAT(jordan.finite.decided_by, HasSubstr("(C3) fails"));
}

TEST(PermutationCycle, SimplicialReachableSetWithVertexNumberN) {
  // Remark 5: a cyclic matrix with h = n has p_A = λ^n − ρ^n, so A^n = ρ^n I and Reachset_f is simplicial.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 4; ++i) a((i + 1) % 4, i) = 2.0;
  const ReachabilityReport r = AnalyzeReachability(a, Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_EQ(r.cyclic.index_of_cyclicity, 4);
  EXPECT_TRUE(r.spectrum.sigma_minus.empty());
  EXPECT_EQ(r.finite.polyhedrality, Polyhedrality::kPolyhedral);
  EXPECT_EQ(r.finite.vertex_number, 4);
  ASSERT_TRUE(r.recursion);
  EXPECT_EQ(r.recursion->degree, 4);
  EXPECT_NEAR(r.recursion->coefficients[0], 16.0, 1e-6);
  EXPECT_NEAR(r.recursion->coefficients.tail(3).norm(), 0.0, 1e-9);
}

TEST(Report, TextAndJsonShowVerdictsConditionsAndTolerances) {
  Eigen::MatrixXd a(3, 3);
  a << 0.9727, 0, 0.0263, 0.0388, 0.1273, 0.2156, 0, 3.4497, 0;
  const Eigen::Vector3d b(0, 1, 1);
  const ReachabilityReport r = AnalyzeReachability(a, b);
  const TargetReport t = AnalyzeTargets(a, b, r, Eigen::Vector3d(0, 1, 1), TargetKind::kCone);
  const std::string text = FormatReport(r, t);
  EXPECT_THAT(text, HasSubstr("tolerances: modulus 0.001 (relative to rho(A)), angle 0.001 rad"));
  EXPECT_THAT(text, HasSubstr("LP membership residual 1e-09"));
  EXPECT_THAT(text, HasSubstr("index of cyclicity h = 1 (primitive)"));
  EXPECT_THAT(text, HasSubstr("Reachset_f:   not polyhedral  [Thm 5.15 (c) fails"));
  EXPECT_THAT(text, HasSubstr("Reachset_inf: polyhedral  [Thm 5.13 (c1)-(c4)"));
  EXPECT_THAT(text, HasSubstr("k_vert_inf = 2"));
  EXPECT_THAT(text, HasSubstr("p1 = (0, 1, 1): reachable in 1 steps"));
  const nlohmann::json json = nlohmann::json::parse(ReportToJson(r, t));
  EXPECT_EQ(json["tolerances"]["modulus_tol"], 1e-3);
  EXPECT_EQ(json["index_of_cyclicity"], 1);
  EXPECT_EQ(json["reachset_f"]["polyhedrality"], "not polyhedral");
  EXPECT_EQ(json["reachset_inf"]["vertex_number"], 2);
  EXPECT_EQ(json["spectrum"].size(), 3u);
  EXPECT_EQ(json["targets"]["targets"][0]["min_steps"], 1);
  EXPECT_TRUE(json["positive_recursion"].is_null());
}

}  // namespace
}  // namespace bagflow::positive
