// Prop 4.6's terminal box and cost on seeded random positive systems: the box is invariant under the
// terminal law u = ū + Kx (ū = 0) for random ω ∈ W over many steps, the input stays in [0, u_max], V_f
// decreases by at least the stage cost without disturbance (Prop 4.4), and infeasibility is a value.
#include "positive/terminal.h"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/error.h"

namespace bagflow::positive {
namespace {

// x⁺ = A x + B₁ω + B₂u with ρ(A) = rho; input k drains state k and passes `pass` of it to state k + 1.
PositiveSystem FlowSystem(std::mt19937& gen, int n, double rho, double pass) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = unit(gen) < 0.6 ? 0.0 : 0.3 * unit(gen);
    a(i, i) += 0.6;
  }
  a *= rho / a.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::MatrixXd b2 = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    b2(k, k) = -1.0;
    if (k + 1 < n) b2(k + 1, k) = pass;
  }
  Eigen::MatrixXd b1 = Eigen::MatrixXd::Zero(n, 2);
  b1(0, 0) = 1.0;
  b1(n / 2, 1) = 1.0;
  PositiveSystem s;
  s.a = a.sparseView();
  s.b1 = b1.sparseView();
  s.b2 = b2.sparseView();
  s.c = Eigen::MatrixXd::Identity(n, n).sparseView();
  s.FillZeroFeedthrough();
  return s;
}

TEST(TerminalSet, BoxIsInvariantUnderTheTerminalLaw) {
  for (int n : {4, 10, 30}) {
    for (unsigned seed : {1u, 2u}) {
      std::mt19937 gen(seed + 10 * n);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const PositiveSystem s = FlowSystem(gen, n, 1.02, 0.8);
      const Eigen::VectorXd omega_max = Eigen::VectorXd::Constant(2, 0.5);
      TerminalOptions o;  // λ = 0.99
      o.control_upper = Eigen::VectorXd::Constant(n, 5.0);
      o.box_upper = Eigen::VectorXd::Constant(n, 50.0);
      o.output_weight_max = 1.0;
      o.input_weight_max = 0.5;
      const TerminalResult r = ComputeTerminalSet(s, omega_max, o);
      ASSERT_TRUE(r.feasible()) << "n " << n << ": " << r.lp.message;
      EXPECT_TRUE(r.passed()) << r.verification.Lines()[1] << " r " << r.r << " required " << r.r_required;
      EXPECT_LE(r.p.maxCoeff(), 50.0 + 1e-9);
      EXPECT_GE(r.p.minCoeff(), r.box_scale * (1 - 1e-5));
      EXPECT_GE(Eigen::MatrixXd(r.k).minCoeff(), 0.0);
      const Eigen::MatrixXd closed = Eigen::MatrixXd(s.a) + Eigen::MatrixXd(s.b2) * Eigen::MatrixXd(r.k);
      const Eigen::MatrixXd k = r.k;
      for (int run = 0; run < 20; ++run) {
        Eigen::VectorXd x(n);
        for (int i = 0; i < n; ++i) x[i] = run == 0 ? r.p[i] : r.p[i] * unit(gen);
        for (int t = 0; t < 500; ++t) {
          const Eigen::VectorXd u = r.u_bar + k * x;
          ASSERT_GE(u.minCoeff(), -1e-9);
          ASSERT_LE((u - o.control_upper).maxCoeff(), 1e-9);
          Eigen::VectorXd w(2);
          for (int j = 0; j < 2; ++j) w[j] = omega_max[j] * unit(gen);
          x = closed * x + s.b1 * w;
          ASSERT_GE(x.minCoeff(), -1e-9) << "n " << n << " t " << t;
          ASSERT_LE((x - r.p).maxCoeff(), 1e-9) << "n " << n << " left X_f at t " << t;
        }
      }
      // Prop 4.4 without disturbance: V_f(x⁺) − V_f(x) ≤ −(q_z z + q_u u) with the weights' bounds.
      for (int run = 0; run < 20; ++run) {
        Eigen::VectorXd x(n);
        for (int i = 0; i < n; ++i) x[i] = r.p[i] * unit(gen);
        const Eigen::VectorXd next = closed * x;
        const double v = r.r * x.cwiseQuotient(r.p).maxCoeff();
        const double v_next = r.r * next.cwiseQuotient(r.p).maxCoeff();
        const double stage = o.output_weight_max * (s.c * x).sum() + o.input_weight_max * (k * x).sum();
        EXPECT_LE(v_next - v, -stage + 1e-9);
      }
    }
  }
}

TEST(TerminalSet, InfeasibleIsAValue) {
  std::mt19937 gen(7);
  const PositiveSystem s = FlowSystem(gen, 6, 1.02, 0.8);
  TerminalOptions o;
  o.control_upper = Eigen::VectorXd::Constant(6, 0.01);  // cannot outrun ω_M
  const TerminalResult r = ComputeTerminalSet(s, Eigen::VectorXd::Constant(2, 1.0), o);
  EXPECT_FALSE(r.feasible());
  EXPECT_EQ(r.lp.status, solvers::ModelStatus::kInfeasible);
}

TEST(TerminalOptions, DefaultsNeedTheInputBoundAndBadOnesAreRejected) {
  TerminalOptions o;
  EXPECT_EQ(o.Validate(), "control_upper (u_max - G u_bar) is required");
  o.control_upper = Eigen::VectorXd::Ones(3);
  EXPECT_EQ(o.Validate(), "");
  o.lambda = 1.0;
  EXPECT_EQ(o.Validate(), "lambda 1 must be in [0, 1)");
  o.lambda = 0.99;
  std::mt19937 gen(3);
  const PositiveSystem s = FlowSystem(gen, 4, 1.0, 0.5);
  EXPECT_THROW(ComputeTerminalSet(s, Eigen::VectorXd::Ones(2), o), core::InputError);  // 3 ≠ n_u = 4
}

}  // namespace
}  // namespace bagflow::positive
