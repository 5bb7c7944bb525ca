// Prop 4.1 against brute-force simulation, Thm 4.2's LP and its reduced / soft forms on seeded random
// positive systems (each solution re-checked by simulation, independently of the LP), infeasible budgets as
// values, and one synthesis on ch4-robust's link model (docs/design.md, "ch4-robust").
#include "positive/invariance.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/error.h"
#include "model/link_model.h"
#include "mpc/link_positive_system.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::positive {
namespace {

class Random {
 public:
  explicit Random(unsigned seed) : gen_(seed) {}
  double Uniform(double lo = 0.0, double hi = 1.0) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  Eigen::MatrixXd Positive(int rows, int cols, double zero_probability) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) m(i, j) = Uniform() < zero_probability ? 0.0 : Uniform();
    }
    return m;
  }
  /// Uniform in the box |v_i| ≤ bound_i (or 0 ≤ v ≤ bound when nonnegative).
  Eigen::VectorXd InBox(const Eigen::VectorXd& bound, bool nonnegative = false) {
    Eigen::VectorXd v(bound.size());
    for (int i = 0; i < bound.size(); ++i) v[i] = bound[i] * Uniform(nonnegative ? 0.0 : -1.0, 1.0);
    return v;
  }
  /// A vertex of the box |v| ≤ bound.
  Eigen::VectorXd Vertex(const Eigen::VectorXd& bound) {
    Eigen::VectorXd v(bound.size());
    for (int i = 0; i < bound.size(); ++i) v[i] = Uniform() < 0.5 ? -bound[i] : bound[i];
    return v;
  }

 private:
  std::mt19937 gen_;
};

double SpectralRadius(const Eigen::MatrixXd& a) { return a.eigenvalues().cwiseAbs().maxCoeff(); }

// A positive system x⁺ = A x + B₁ω + B₂u with ρ(A) = rho (open loop possibly unstable) and inputs that drain
// state k (B₂_kk = −1) and pass half of it on to state k + 1 (mod n), like a link's outflow.
PositiveSystem RandomSystem(Random& rnd, int n, double rho) {
  Eigen::MatrixXd a = rnd.Positive(n, n, 0.6);
  a.diagonal().array() += 0.5;
  a *= rho / SpectralRadius(a);
  const int nu = n, nw = 2, nz = 2;
  Eigen::MatrixXd b2 = Eigen::MatrixXd::Zero(n, nu);
  for (int k = 0; k < nu; ++k) {
    b2(k, k) = -1.0;
    b2((k + 1) % n, k) += 0.5;
  }
  PositiveSystem s;
  s.a = a.sparseView();
  s.b1 = rnd.Positive(n, nw, 0.3).sparseView();
  s.b2 = b2.sparseView();
  s.c = rnd.Positive(nz, n, 0.3).sparseView();
  s.d11 = (0.1 * rnd.Positive(nz, nw, 0.5)).sparseView();
  s.FillZeroFeedthrough();
  return s;
}

// Simulates the closed loop x⁺ = (A + B₂K)x + B₁ω from vertices and random points of the box with ω random
// in W (vertices of W half the time); returns false when x leaves the box, |Kx| exceeds `budget` or ‖z‖∞
// exceeds `gamma`.
::testing::AssertionResult SimulateClosedLoop(Random& rnd, const PositiveSystem& s, const FeedbackResult& f,
                                              const Eigen::VectorXd& omega_max, const Eigen::VectorXd& budget,
                                              int runs, int steps) {
  const Eigen::MatrixXd closed = Eigen::MatrixXd(s.a) + Eigen::MatrixXd(s.b2) * Eigen::MatrixXd(f.k);
  const Eigen::MatrixXd k = f.k;
  const Eigen::MatrixXd c = s.c, d11 = s.d11, b1 = s.b1;
  const double tol = 1e-7;
  for (int run = 0; run < runs; ++run) {
    Eigen::VectorXd x = run % 2 == 0 ? rnd.Vertex(f.p) : rnd.InBox(f.p);
    for (int t = 0; t < steps; ++t) {
      const Eigen::VectorXd w = rnd.Uniform() < 0.5 ? rnd.Vertex(omega_max) : rnd.InBox(omega_max);
      const Eigen::VectorXd z = c * x + d11 * w;
      if (z.cwiseAbs().maxCoeff() > f.gamma + tol) {
        return ::testing::AssertionFailure() << "|z| " << z.cwiseAbs().maxCoeff() << " > gamma " << f.gamma;
      }
      const Eigen::VectorXd u = k * x;
      if (budget.size() > 0 && (u.cwiseAbs() - budget).maxCoeff() > tol) {
        return ::testing::AssertionFailure() << "|Kx| exceeds U by " << (u.cwiseAbs() - budget).maxCoeff();
      }
      x = closed * x + b1 * w;
      if ((x.cwiseAbs() - f.p).maxCoeff() > tol) {
        return ::testing::AssertionFailure() << "left the box at t " << t + 1;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Prop41, BoundIsReachedWithOmegaMaxFromP) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Random rnd(seed);
    const int n = 6;
    PositiveSystem s = RandomSystem(rnd, n, 0.8);
    s.b2.resize(n, 0);
    s.FillZeroFeedthrough();
    s.d12.resize(s.c.rows(), 0);
    const Eigen::VectorXd omega_max = Eigen::VectorXd::Constant(2, 0.7);
    // An invariant box: (I − A) p = B₁ω_M + 0.1·1 gives (A − I)p + B₁ω_M = −0.1·1 < 0 (4.5a).
    const Eigen::MatrixXd a = s.a;
    const Eigen::VectorXd p =
        (Eigen::MatrixXd::Identity(n, n) - a)
            .lu()
            .solve(Eigen::VectorXd(s.b1 * omega_max) + Eigen::VectorXd::Constant(n, 0.1));
    const BoxAnalysis box = AnalyzeBox(s, p, omega_max, 1.0, 0.5 * p);
    ASSERT_TRUE(box.positive);
    EXPECT_TRUE(box.invariant);
    EXPECT_NEAR(box.max_residual, -0.1, 1e-9);
    EXPECT_TRUE(box.contains_initial);
    EXPECT_FALSE(AnalyzeBox(s, p, omega_max, 1.0, 2.0 * p).contains_initial);
    // x₀ = p, ω ≡ ω_M: ‖z(0)‖∞ = ‖Cp + D₁₁ω_M‖∞ and z(t) only decreases from there (4.54).
    Eigen::VectorXd x = p;
    double max_z = 0.0;
    for (int t = 0; t < 200; ++t) {
      const Eigen::VectorXd z = s.c * x + s.d11 * omega_max;
      if (t == 0) {
        EXPECT_NEAR(z.cwiseAbs().maxCoeff(), box.output_bound, 1e-12);
      }
      max_z = std::max(max_z, z.cwiseAbs().maxCoeff());
      x = s.a * x + s.b1 * omega_max;
    }
    EXPECT_NEAR(max_z, box.output_bound, 1e-12);
    // Any x₀ in the box and ω ∈ W: stays inside, ‖z‖∞ ≤ the bound.
    for (int run = 0; run < 50; ++run) {
      Eigen::VectorXd y = rnd.InBox(p);
      for (int t = 0; t < 100; ++t) {
        const Eigen::VectorXd w = rnd.InBox(omega_max);
        ASSERT_LE((s.c * y + s.d11 * w).cwiseAbs().maxCoeff(), box.output_bound + 1e-12);
        y = s.a * y + s.b1 * w;
        ASSERT_LE((y.cwiseAbs() - p).maxCoeff(), 1e-12);
      }
    }
    // A box too small is not invariant, and simulation from it with ω_M leaves it.
    const Eigen::VectorXd small = 0.5 * p;
    const BoxAnalysis not_invariant = AnalyzeBox(s, small, omega_max);
    EXPECT_FALSE(not_invariant.invariant);
    EXPECT_GT(((s.a * small + s.b1 * omega_max) - small).maxCoeff(), 0.0);
  }
}

TEST(Thm42, RandomSystemsOfSeveralSizesAreVerified) {
  for (int n : {3, 6, 12, 40}) {
    for (unsigned seed : {11u, 12u}) {
      Random rnd(seed + 100 * n);
      const PositiveSystem s = RandomSystem(rnd, n, 1.05);  // unstable in open loop
      const Eigen::VectorXd omega_max = Eigen::VectorXd::Constant(2, 0.2);
      for (bool y2_zero : {false, true}) {
        FeedbackOptions o;
        o.control_budget = Eigen::VectorXd::Constant(s.num_inputs(), 20.0);
        o.min_box = Eigen::VectorXd::Constant(n, 0.1);
        o.y2_zero = y2_zero;
        const FeedbackResult f = SynthesizeFeedback(s, omega_max, o);
        ASSERT_TRUE(f.feasible()) << "n " << n << " seed " << seed << ": " << f.lp.message;
        EXPECT_TRUE(f.verification.passed()) << "n " << n << "\n"
                                             << f.verification.Lines()[0] << "\n"
                                             << f.verification.Lines()[1] << "\n"
                                             << f.verification.Lines()[2];
        EXPECT_GE(f.p.minCoeff(), 0.1 - 1e-9);
        EXPECT_GE(f.gamma, f.verification.output_bound - 1e-9);
        if (y2_zero) {
          EXPECT_GE(Eigen::MatrixXd(f.k).minCoeff(), 0.0);
        }
        EXPECT_TRUE(SimulateClosedLoop(rnd, s, f, omega_max, o.control_budget, 20, 60)) << "n " << n;
      }
    }
  }
}

TEST(Thm42, ReducedFormsAreFeasibleWithNoSmallerGamma) {
  for (unsigned seed : {21u, 22u, 23u}) {
    Random rnd(seed);
    const int n = 6;
    const PositiveSystem s = RandomSystem(rnd, n, 1.05);
    const Eigen::VectorXd omega_max = Eigen::VectorXd::Constant(2, 0.3);
    FeedbackOptions o;
    o.control_budget = Eigen::VectorXd::Constant(s.num_inputs(), 2.0);
    o.min_box = Eigen::VectorXd::Constant(n, 0.2);
    o.control = ControlConstraint::kVertex;
    const FeedbackResult vertex = SynthesizeFeedback(s, omega_max, o);
    ASSERT_TRUE(vertex.feasible()) << vertex.lp.message;
    EXPECT_TRUE(vertex.verification.passed());
    EXPECT_EQ(vertex.lp.rows - SynthesizeFeedback(s, omega_max,
                                                  [&] {
                                                    FeedbackOptions r = o;
                                                    r.control = ControlConstraint::kRowSum;
                                                    return r;
                                                  }())
                                   .lp.rows,
              s.num_inputs() * ((1 << n) - 1));  // 2ⁿ n_u vertex rows instead of n_u
    for (ControlConstraint form : {ControlConstraint::kRowSum, ControlConstraint::kColumnNorm}) {
      o.control = form;
      const FeedbackResult reduced = SynthesizeFeedback(s, omega_max, o);
      ASSERT_TRUE(reduced.feasible()) << ToString(form) << ": " << reduced.lp.message;
      EXPECT_TRUE(reduced.verification.passed()) << ToString(form);
      EXPECT_GE(reduced.gamma, vertex.gamma - 1e-7) << ToString(form);
      EXPECT_TRUE(SimulateClosedLoop(rnd, s, reduced, omega_max, o.control_budget, 10, 50));
    }
    // Y₂ = 0 restricts Y ≥ 0: no smaller γ either.
    o.control = ControlConstraint::kRowSum;
    o.y2_zero = true;
    const FeedbackResult nonnegative = SynthesizeFeedback(s, omega_max, o);
    ASSERT_TRUE(nonnegative.feasible());
    EXPECT_GE(nonnegative.gamma, vertex.gamma - 1e-7);
  }
}

TEST(Thm42, SoftFormsTradeGammaAgainstEffort) {
  Random rnd(31);
  const int n = 5;
  const PositiveSystem s = RandomSystem(rnd, n, 1.05);
  const Eigen::VectorXd omega_max = Eigen::VectorXd::Constant(2, 0.3);
  for (ControlConstraint form : {ControlConstraint::kSoftVertex, ControlConstraint::kSoftColumn}) {
    FeedbackOptions o;
    o.control = form;
    o.min_box = Eigen::VectorXd::Constant(n, 0.2);
    o.soft_weight = 0.01;
    const FeedbackResult cheap = SynthesizeFeedback(s, omega_max, o);
    o.soft_weight = 100.0;
    const FeedbackResult dear = SynthesizeFeedback(s, omega_max, o);
    ASSERT_TRUE(cheap.feasible() && dear.feasible()) << ToString(form);
    EXPECT_TRUE(cheap.verification.passed() && dear.verification.passed()) << ToString(form);
    EXPECT_LE(cheap.gamma, dear.gamma + 1e-9) << ToString(form);
    EXPECT_GE(cheap.soft_r, dear.soft_r - 1e-9) << ToString(form);
    // r bounds ‖Kx‖∞ on the box (§4.3.4).
    const Eigen::VectorXd effort = SparseMatrix(dear.k.cwiseAbs()) * dear.p;
    EXPECT_LE(effort.maxCoeff(), dear.soft_r + 1e-7) << ToString(form);
  }
}

TEST(Thm42, InfeasibleBudgetIsAValue) {
  Random rnd(41);
  const PositiveSystem s = RandomSystem(rnd, 8, 1.2);
  FeedbackOptions o;
  o.control_budget = Eigen::VectorXd::Constant(s.num_inputs(), 1e-4);
  o.min_box = Eigen::VectorXd::Constant(8, 1.0);
  const FeedbackResult f = SynthesizeFeedback(s, Eigen::VectorXd::Constant(2, 0.5), o);
  EXPECT_FALSE(f.feasible());
  EXPECT_EQ(f.lp.status, solvers::ModelStatus::kInfeasible);
  EXPECT_GT(f.lp.rows, 0);
  EXPECT_EQ(f.p.size(), 0);
}

TEST(FeedbackOptions, DefaultsValidateAndBadOnesAreRejected) {
  EXPECT_EQ(FeedbackOptions{}.Validate(), "");
  FeedbackOptions o;
  o.strict_margin = 0.0;
  EXPECT_EQ(o.Validate(), "strict_margin 0 must be > 0");
  o = {};
  o.control_budget = Eigen::VectorXd::Constant(2, -1.0);
  EXPECT_EQ(o.Validate(), "control_budget must be > 0, has entry -1");
  Random rnd(51);
  const PositiveSystem s = RandomSystem(rnd, 16, 1.0);
  o = {};
  o.control_budget = Eigen::VectorXd::Constant(3, 1.0);  // wrong size
  try {
    SynthesizeFeedback(s, Eigen::VectorXd::Constant(2, 0.1), o);
    FAIL() << "wrong budget size accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "positive::SynthesizeFeedback: control_budget has 3 entries, expected 16");
  }
  o.control_budget = Eigen::VectorXd::Constant(16, 1.0);
  o.control = ControlConstraint::kVertex;
  EXPECT_THROW(SynthesizeFeedback(s, Eigen::VectorXd::Constant(2, 0.1), o), core::InputError);
  PositiveSystem bad = s;
  bad.b1 = -bad.b1;
  EXPECT_NE(bad.Validate().find("B1 must be >= 0"), std::string::npos);
}

TEST(GainPattern, PresolveKeepsOnlyEntriesPositivityAllows) {
  // x₁⁺ = x₁ − u (B₂ ≤ 0 on row 1, A₁₂ = 0): Y₁₂ must be 0; row 2 has A₂₁ > 0 but no input.
  PositiveSystem s;
  s.a = Eigen::Matrix2d{{1.0, 0.0}, {0.5, 0.5}}.sparseView();
  s.b2 = Eigen::Vector2d{-1.0, 0.0}.sparseView();
  s.b1 = Eigen::Vector2d{1.0, 0.0}.sparseView();
  s.c = Eigen::RowVector2d{1.0, 1.0}.sparseView();
  s.FillZeroFeedthrough();
  const Eigen::MatrixXd pattern = internal::GainPattern(s, true);
  EXPECT_EQ(pattern, (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished());
  EXPECT_EQ(Eigen::MatrixXd(internal::GainPattern(s, false)).sum(), 2.0);
}

// ch4-robust's augmented link model (4.52), the loaded part (empty-cart queues dropped, as the CLI does), in
// the thesis' units: one synthesis with U = 10 carts/min, M = I, Y₂ = 0 returns a verified result.
TEST(Thm42, Ch4RobustLinkModelIsVerified) {
  const network::Scenario scenario =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch4-robust.yaml");
  const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  const model::LinkModel m = model::LinkModel::Build(scenario, graph);
  const mpc::LinkPositiveSystem glue = mpc::BuildLinkPositiveSystem(m, /*loaded_only=*/true);
  const PositiveSystem& s = glue.system;
  const Eigen::VectorXd& omega_max = glue.omega_max_per_min;
  FeedbackOptions o;
  o.control_budget = Eigen::VectorXd::Constant(s.num_inputs(), 10.0);
  o.min_box = MinimumBoxFromVertices(Eigen::MatrixXd::Identity(s.n(), s.n()));
  o.y2_zero = true;
  const FeedbackResult f = SynthesizeFeedback(s, omega_max, o);
  ASSERT_TRUE(f.feasible()) << f.lp.message;
  EXPECT_TRUE(f.verification.passed());
  EXPECT_GE(f.p.minCoeff(), 1.0 - 1e-9);
  EXPECT_GT(f.gamma, 1.0 / 64.0);  // p ≥ 1 cart on 64 m links
  EXPECT_LT(f.gamma, 1.0);
}

}  // namespace
}  // namespace bagflow::positive
