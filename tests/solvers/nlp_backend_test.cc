// The Ipopt NLP backend: small NLPs with known optima (HS071 with the exact Hessian and with
// L-BFGS, Rosenbrock), the dual sign convention, statuses (infeasible, iteration limit) and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "solvers/nlp_backend.h"

namespace bagflow::solvers {
namespace {

using Eigen::VectorXd;

// Hock–Schittkowski 71 (the Ipopt tutorial problem): min x₁x₄(x₁ + x₂ + x₃) + x₃ s.t. x₁x₂x₃x₄ ≥ 25,
// Σ xᵢ² = 40, 1 ≤ x ≤ 5, from (1, 5, 5, 1). Optimum f* = 17.0140173 at (1, 4.7429996, 3.8211500, 1.3794083).
NlpProblem Hs071(bool with_hessian) {
  NlpProblem p;
  p.num_vars = 4;
  p.num_constraints = 2;
  p.x_lower = VectorXd::Constant(4, 1.0);
  p.x_upper = VectorXd::Constant(4, 5.0);
  p.g_lower = VectorXd(2);
  p.g_lower << 25.0, 40.0;
  p.g_upper = VectorXd(2);
  p.g_upper << kInfinity, 40.0;
  p.x_start = VectorXd(4);
  p.x_start << 1, 5, 5, 1;
  p.objective = [](const VectorXd& x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; };
  p.gradient = [](const VectorXd& x, VectorXd* g) {
    (*g) << x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1, x[0] * (x[0] + x[1] + x[2]);
  };
  p.constraints = [](const VectorXd& x, VectorXd* g) { (*g) << x.prod(), x.squaredNorm(); };
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 4; ++c) p.jacobian_rows.push_back(r), p.jacobian_cols.push_back(c);
  }
  p.jacobian = [](const VectorXd& x, VectorXd* v) {
    (*v) << x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2], 2 * x[0],
        2 * x[1], 2 * x[2], 2 * x[3];
  };
  if (!with_hessian) return p;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c <= r; ++c) p.hessian_rows.push_back(r), p.hessian_cols.push_back(c);
  }
  // Lower triangle, row-major: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
  p.hessian = [](const VectorXd& x, double s, const VectorXd& l, VectorXd* v) {
    (*v) << s * 2 * x[3] + 2 * l[1],                                  // (0,0)
        s * x[3] + l[0] * x[2] * x[3], 2 * l[1],                      // (1,0) (1,1)
        s * x[3] + l[0] * x[1] * x[3], l[0] * x[0] * x[3], 2 * l[1],  // (2,·)
        s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2], s * x[0] + l[0] * x[0] * x[2],
        s * x[0] + l[0] * x[0] * x[1], 2 * l[1];  // (3,·)
  };
  return p;
}

void ExpectHs071Optimum(const SolveResult& r) {
  ASSERT_TRUE(r.optimal()) << r.raw_message;
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
  ASSERT_EQ(r.primal.size(), 4);
  EXPECT_NEAR(r.primal[0], 1.0, 1e-6);
  EXPECT_NEAR(r.primal[1], 4.7429996, 1e-5);
  EXPECT_NEAR(r.primal[2], 3.8211500, 1e-5);
  EXPECT_NEAR(r.primal[3], 1.3794083, 1e-5);
  EXPECT_NEAR(r.row_activity[0], 25.0, 1e-6);  // the product constraint is active
  EXPECT_NEAR(r.row_activity[1], 40.0, 1e-6);
  EXPECT_GE(r.row_duals[0], -1e-8);  // active at its lower bound: dual ≥ 0 (minimisation convention)
  EXPECT_GT(r.iterations, 0);
}

TEST(IpoptNlp, Hs071WithExactHessian) { ExpectHs071Optimum(SolveNlpIpopt(Hs071(true))); }

TEST(IpoptNlp, Hs071WithLimitedMemory) {
  ExpectHs071Optimum(SolveNlpIpopt(Hs071(false)));
  NlpSolveOptions o;
  o.limited_memory = true;
  ExpectHs071Optimum(SolveNlpIpopt(Hs071(true), o));
}

// Rosenbrock: min (1 − x)² + 100 (y − x²)², no constraints, from (−1.2, 1): optimum 0 at (1, 1).
TEST(IpoptNlp, RosenbrockWithoutConstraints) {
  NlpProblem p;
  p.num_vars = 2;
  p.x_lower = VectorXd::Constant(2, -kInfinity);
  p.x_upper = VectorXd::Constant(2, kInfinity);
  p.g_lower = p.g_upper = VectorXd(0);
  p.x_start = VectorXd(2);
  p.x_start << -1.2, 1.0;
  p.objective = [](const VectorXd& x) {
    return std::pow(1 - x[0], 2) + 100 * std::pow(x[1] - x[0] * x[0], 2);
  };
  p.gradient = [](const VectorXd& x, VectorXd* g) {
    (*g) << -2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]), 200 * (x[1] - x[0] * x[0]);
  };
  p.hessian_rows = {0, 1, 1};
  p.hessian_cols = {0, 0, 1};
  p.hessian = [](const VectorXd& x, double s, const VectorXd&, VectorXd* v) {
    (*v) << s * (2 - 400 * x[1] + 1200 * x[0] * x[0]), s * (-400 * x[0]), s * 200;
  };
  const SolveResult r = SolveNlpIpopt(p);
  ASSERT_TRUE(r.optimal()) << r.raw_message;
  EXPECT_NEAR(r.primal[0], 1.0, 1e-6);
  EXPECT_NEAR(r.primal[1], 1.0, 1e-6);
  EXPECT_NEAR(r.objective, 0.0, 1e-10);
  EXPECT_EQ(r.row_activity.size(), 0);
}

// min (x − 2)² s.t. x ≤ 1: x* = 1; raising the bound by δ lowers the cost by 2δ, so the row's dual is −2
// (at its upper bound: ≤ 0), as the LP backend reports it.
NlpProblem BoundedParabola(double g_lower, double g_upper) {
  NlpProblem p;
  p.num_vars = 1;
  p.num_constraints = 1;
  p.x_lower = VectorXd::Constant(1, -10.0);
  p.x_upper = VectorXd::Constant(1, 10.0);
  p.g_lower = VectorXd::Constant(1, g_lower);
  p.g_upper = VectorXd::Constant(1, g_upper);
  p.x_start = VectorXd::Zero(1);
  p.objective = [](const VectorXd& x) { return std::pow(x[0] - 2, 2); };
  p.gradient = [](const VectorXd& x, VectorXd* g) { (*g)[0] = 2 * (x[0] - 2); };
  p.constraints = [](const VectorXd& x, VectorXd* g) { (*g)[0] = x[0]; };
  p.jacobian_rows = {0};
  p.jacobian_cols = {0};
  p.jacobian = [](const VectorXd&, VectorXd* v) { (*v)[0] = 1.0; };
  p.hessian_rows = {0};
  p.hessian_cols = {0};
  p.hessian = [](const VectorXd&, double s, const VectorXd&, VectorXd* v) { (*v)[0] = 2 * s; };
  return p;
}

TEST(IpoptNlp, DualsFollowTheLpBackendConvention) {
  const SolveResult r = SolveNlpIpopt(BoundedParabola(-kInfinity, 1.0));
  ASSERT_TRUE(r.optimal()) << r.raw_message;
  EXPECT_NEAR(r.primal[0], 1.0, 1e-7);
  EXPECT_NEAR(r.objective, 1.0, 1e-7);
  EXPECT_NEAR(r.row_duals[0], -2.0, 1e-6);
  EXPECT_NEAR(r.reduced_costs[0], 0.0, 1e-6);  // the variable's own bounds are inactive
}

TEST(IpoptNlp, ReportsInfeasibleWithoutAPoint) {
  NlpProblem p = BoundedParabola(20.0, kInfinity);  // x ≥ 20 but x ≤ 10
  const SolveResult r = SolveNlpIpopt(p);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.model_status, ModelStatus::kInfeasible) << r.raw_message;
  EXPECT_EQ(r.primal.size(), 0);
  EXPECT_TRUE(std::isnan(r.objective));
}

TEST(IpoptNlp, ReportsTheIterationLimitWithTheIterate) {
  NlpSolveOptions o;
  o.iteration_limit = 1;
  const SolveResult r = SolveNlpIpopt(Hs071(true), o);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.model_status, ModelStatus::kIterationLimit);
  EXPECT_EQ(r.primal.size(), 4);
  EXPECT_EQ(r.raw_status, -1);  // Ipopt's Maximum_Iterations_Exceeded
}

TEST(IpoptNlp, RejectsBadInputWithTheRule) {
  NlpProblem p = BoundedParabola(2.0, 1.0);
  try {
    SolveNlpIpopt(p);
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NLP constraint 0: lower bound 2 > upper bound 1"),
              std::string::npos)
        << e.what();
  }
  p = BoundedParabola(-kInfinity, 1.0);
  p.jacobian_cols = {3};
  EXPECT_NE(p.Validate().find("Jacobian entry 0 (0, 3) is out of range"), std::string::npos) << p.Validate();
  NlpSolveOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.tolerance = 0;
  EXPECT_EQ(o.Validate(), "tolerance 0 must be finite and > 0");
  EXPECT_THROW(SolveNlpIpopt(BoundedParabola(-kInfinity, 1.0), o), core::InputError);
}

}  // namespace
}  // namespace bagflow::solvers
