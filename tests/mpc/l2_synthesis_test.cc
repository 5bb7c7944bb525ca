// L2-gain synthesis (thesis §3.4): on random stable systems the gain K's closed loop satisfies the
// bounded-real inequality (3.16) with the returned P, and its L2 gain computed independently (a frequency
// sweep written here, not the library's) does not exceed γ; the hard forms keep ε_γ inside the polytope; the
// 4×4 example after (3.34) trades γ against the semi-major-axis bound monotonically in c_γ.
#include <cmath>
#include <complex>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "mpc/l2_synthesis.h"

namespace bagflow::mpc {
namespace {

using Eigen::MatrixXd;

// sup over a uniform grid of 4001 frequencies of σ_max(G(e^{jω})), by the eigenvalues of GᴴG (an independent
// route from the library's SVD and refinement). A grid can only underestimate the supremum, which is the safe
// side for "does not exceed γ".
double GridL2Gain(const MatrixXd& a, const MatrixXd& b, const MatrixXd& c, const MatrixXd& d) {
  using C = std::complex<double>;
  const int n = static_cast<int>(a.rows());
  double best = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    const double w = std::acos(-1.0) * i / 4000.0;
    const Eigen::MatrixXcd m = std::polar(1.0, w) * Eigen::MatrixXcd::Identity(n, n) - a.cast<C>();
    const Eigen::MatrixXcd g = c.cast<C>() * m.fullPivLu().inverse() * b.cast<C>() + d.cast<C>();
    const Eigen::MatrixXcd gh = g.adjoint() * g;
    best = std::max(best,
                    std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(gh).eigenvalues().maxCoeff()));
  }
  return best;
}

double SpectralRadius(const MatrixXd& a) {
  return Eigen::EigenSolver<MatrixXd>(a).eigenvalues().cwiseAbs().maxCoeff();
}

L2System RandomStableSystem(std::mt19937& rng, int n, int m, int nd, bool with_d2) {
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random = [&](int r, int c) {
    MatrixXd x(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) x(i, j) = normal(rng);
    return x;
  };
  L2System s;
  s.a = random(n, n);
  s.a *= 0.9 / SpectralRadius(s.a);  // stable, as the test's premise
  s.b1 = random(n, nd);
  s.b2 = random(n, m);
  if (with_d2) {
    s.c1 = MatrixXd::Zero(n + m, n);
    s.c1.topRows(n) = MatrixXd::Identity(n, n);
    s.d1 = MatrixXd::Zero(n + m, nd);
    s.d2 = MatrixXd::Zero(n + m, m);
    s.d2.bottomRows(m) = 0.5 * MatrixXd::Identity(m, m);
  }
  return s;
}

void ExpectCertificate(const L2System& system, const L2SynthesisResult& r) {
  ASSERT_TRUE(r.feasible()) << r.sdp.raw_message;
  const L2System s = system.WithDefaults();
  // (3.16) with P = Q⁻¹: ≤ 0 up to the solver's tolerance, scaled by the size of the terms.
  const double scale = 1.0 + r.p.norm() + r.gamma;
  EXPECT_LE(r.bounded_real_max_eigenvalue, 1e-6 * scale);
  EXPECT_LT(SpectralRadius(s.a + s.b2 * r.k), 1.0);
  const double gain = GridL2Gain(s.a + s.b2 * r.k, s.b1, s.c1 + s.d2 * r.k, s.d1);
  EXPECT_LE(gain, r.gamma * (1.0 + 1e-5) + 1e-7) << "promised " << r.gamma;
  // The library's own sweep agrees with this one to the grid's resolution.
  EXPECT_NEAR(ClosedLoopL2GainBySweep(system, r.k), gain, 1e-3 * (1.0 + gain));
}

TEST(L2Synthesis, RandomStableSystemsMeetTheBoundedRealInequalityAndTheirGain) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 8; ++trial) {
    const int n = 2 + trial % 4, m = 1 + trial % 2, nd = 1 + (trial / 2) % 2;
    const L2System s = RandomStableSystem(rng, n, m, nd, trial % 3 == 0);
    for (L2ConstraintForm form : {L2ConstraintForm::kNone, L2ConstraintForm::kSoft}) {
      L2SynthesisOptions o;
      o.form = form;
      o.c_gamma = 10.0;
      SCOPED_TRACE(testing::Message()
                   << "trial " << trial << " n " << n << " form " << static_cast<int>(form));
      const L2SynthesisResult r = SynthesizeL2(s, o);
      ExpectCertificate(s, r);
      if (form == L2ConstraintForm::kSoft) {
        EXPECT_LE(r.lambda_max_gamma_q, r.lambda * (1 + 1e-6) + 1e-7);  // (3.27)–(3.33): λ bounds λ_max(γQ)
      }
    }
  }
}

TEST(L2Synthesis, HardConstraintsKeepTheEllipsoidInsideThePolytope) {
  std::mt19937 rng(5);
  const L2System s = RandomStableSystem(rng, 3, 2, 1, false);
  L2SynthesisOptions o;
  o.form = L2ConstraintForm::kNone;
  const L2SynthesisResult free = SynthesizeL2(s, o);
  ASSERT_TRUE(free.feasible());
  o.form = L2ConstraintForm::kHard;
  o.state_constraints = MatrixXd::Identity(3, 3) * 0.5;  // |x_i| ≤ 2 from above
  const L2SynthesisResult hard = SynthesizeL2(s, o);
  ExpectCertificate(s, hard);
  EXPECT_LE(hard.max_constraint_value, 1.0 + 1e-6);  // (3.25) holds, via the conservative (3.29)
  EXPECT_GE(hard.gamma, free.gamma - 1e-6);          // constraints cannot lower the optimum
}

TEST(L2Synthesis, ImpossibleHardConstraintsAreReportedInfeasible) {
  L2System s;
  s.a = MatrixXd::Identity(2, 2) * 0.5;
  s.b1 = MatrixXd::Ones(2, 1);
  s.b2 = (MatrixXd(2, 1) << 1, 0).finished();
  L2SynthesisOptions o;
  o.form = L2ConstraintForm::kHard;
  // a = 10·e₂: needs 100·γQ₂₂ < 1 while the uncontrolled x₂ is driven by d with gain ≥ 1, and (3.29) needs
  // (γ + Q₂₂)·10 ≤ 2 with γ ≥ 1: infeasible.
  o.state_constraints = (MatrixXd(1, 2) << 0, 10).finished();
  const L2SynthesisResult r = SynthesizeL2(s, o);
  EXPECT_TRUE(r.sdp.ok());
  EXPECT_FALSE(r.feasible());
  EXPECT_EQ(r.sdp.model_status, solvers::ModelStatus::kInfeasible) << r.sdp.raw_message;
}

L2System ThesisExample() {
  L2System s;
  s.a = (MatrixXd(4, 4) << 0.1514, 0.4377, 0.7293, 0.1839, 0.3958, 0.3999, 0.7521, 0.9368, 0.9720, 0.7636,
         0.8323, 0.6137, 0.7718, 0.8639, 0.4821, 0.6050)
            .finished();
  s.b1 = (MatrixXd(4, 1) << 0, 0, -0.5881, 0.2487).finished();
  s.b2 = (MatrixXd(4, 1) << 0.6954, -0.2837, -0.9723, 0.6086).finished();
  return s;
}

TEST(L2Synthesis, ThesisExampleTradeOffIsMonotoneInCGamma) {
  const L2System s = ThesisExample();
  double last_gamma = std::numeric_limits<double>::infinity(), last_bound = 0.0, first_gamma = 0.0;
  for (double c : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    L2SynthesisOptions o;
    o.c_gamma = c;
    const L2SynthesisResult r = SynthesizeL2(s, o);
    SCOPED_TRACE(testing::Message() << "c_gamma " << c);
    ExpectCertificate(s, r);
    // Optimal points of c·γ + λ: γ falls and λ (the semi-major-axis bound) grows as c grows. The curve is
    // flat at small c (λ moves by 1e-4 relative from c = 0.1 to 1) and SDPA's accuracy on this singular
    // problem (D₂ = 0) is about that, hence the tolerance.
    EXPECT_LE(r.gamma, last_gamma * (1 + 1e-4));
    EXPECT_GE(r.semi_major_axis_bound, last_bound * (1 - 1e-3));
    EXPECT_LE(r.semi_major_axis, r.semi_major_axis_bound * (1 + 1e-6) + 1e-6);
    if (c == 0.1) first_gamma = r.gamma;
    last_gamma = r.gamma;
    last_bound = r.semi_major_axis_bound;
  }
  L2SynthesisOptions o;
  o.form = L2ConstraintForm::kNone;
  const L2SynthesisResult best = SynthesizeL2(s, o);
  ASSERT_TRUE(best.feasible());
  EXPECT_LE(best.gamma, last_gamma + 1e-5);  // c_γ → ∞ approaches the unconstrained optimum from above
  EXPECT_GT(first_gamma - last_gamma, 0.1);  // and the trade-off is real: γ falls across [0.1, 100]
}

TEST(L2Synthesis, TighterVariantWithAlphaLowersTheBound) {
  const L2System s = ThesisExample();
  L2SynthesisOptions o;
  o.c_gamma = 10.0;
  const L2SynthesisResult plain = SynthesizeL2(s, o);
  o.alpha = 0.5;
  const L2SynthesisResult tight = SynthesizeL2(s, o);
  ASSERT_TRUE(plain.feasible() && tight.feasible());
  EXPECT_LT(tight.objective, plain.objective);  // (3.34) relaxes (3.33) by α²/4
  ExpectCertificate(s, tight);
}

TEST(L2Synthesis, DiagonalStructureGivesADiagonalGain) {
  L2System s;
  s.a = MatrixXd::Identity(3, 3);
  s.b1 = (MatrixXd(3, 1) << 1.4, 0, 0).finished();
  s.b2 = 1.4 * (MatrixXd(3, 3) << -1, 0, 0, 1, -1, 0, 0, 1, -1).finished();
  L2SynthesisOptions o;
  o.diagonal = true;
  const L2SynthesisResult r = SynthesizeL2(s, o);
  ExpectCertificate(s, r);
  EXPECT_NEAR((r.k - MatrixXd(r.k.diagonal().asDiagonal())).norm(), 0.0, 1e-12);
}

TEST(L2Synthesis, BadDimensionsAreInputErrorsNamingTheMatrix) {
  L2System s = ThesisExample();
  s.b2 = MatrixXd::Ones(3, 1);
  try {
    SynthesizeL2(s, {});
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("B2: 3 rows, expected 4 (the rows of A)"));
  }
  L2SynthesisOptions o;
  o.c_gamma = -1;
  EXPECT_THAT(o.Validate(4), testing::HasSubstr("c_gamma -1 must be > 0"));
  EXPECT_EQ(L2SynthesisOptions{}.Validate(4), "");
}

}  // namespace
}  // namespace bagflow::mpc
