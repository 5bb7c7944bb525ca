// SdpBackend (SDPA) on small SDPs whose optimum is known in closed form, an infeasible and an unbounded one,
// and the input checks.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "solvers/sdp_backend.h"

namespace bagflow::solvers {
namespace {

double MinEigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff();
}

// min x s.t. [[x, 1], [1, 1]] ⪰ 0: x ≥ 1, optimum 1 at a singular slack (the degenerate case every tight
// LMI has).
TEST(SdpBackend, ScalarLmiWithSingularOptimum) {
  SdpProblem p;
  p.num_variables = 1;
  p.cost = Eigen::VectorXd::Ones(1);
  SdpBlock b;
  b.size = 2;
  b.Add(0, 0, 0, 1.0);
  b.Add(-1, 0, 1, 1.0);
  b.Add(-1, 1, 1, 1.0);
  p.blocks.push_back(b);
  const SdpSolveResult r = SolveSdp(p);
  ASSERT_TRUE(r.optimal()) << r.raw_message;
  EXPECT_NEAR(r.primal[0], 1.0, 1e-5);
  EXPECT_NEAR(r.objective, 1.0, 1e-5);
  EXPECT_NEAR(r.dual_objective, 1.0, 1e-5);
  ASSERT_EQ(r.slacks.size(), 1u);
  EXPECT_GT(MinEigenvalue(r.slacks[0]), -1e-7);
}

// λ_max of a symmetric matrix M: min t s.t. t I − M ⪰ 0.
TEST(SdpBackend, LargestEigenvalue) {
  Eigen::Matrix3d m;
  m << 2, -1, 0.5, -1, 3, 0.2, 0.5, 0.2, 1;
  SdpProblem p;
  p.num_variables = 1;
  p.cost = Eigen::VectorXd::Ones(1);
  SdpBlock b;
  b.size = 3;
  for (int i = 0; i < 3; ++i) {
    b.Add(0, i, i, 1.0);
    for (int j = i; j < 3; ++j) b.Add(-1, i, j, -m(i, j));
  }
  p.blocks.push_back(b);
  const SdpSolveResult r = SolveSdp(p);
  ASSERT_TRUE(r.optimal()) << r.raw_message;
  const double expected = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().maxCoeff();
  EXPECT_NEAR(r.objective, expected, 1e-6);
}

// A mixed problem: an LP block and an SDP block. min x0 + x1 s.t. x0 ≥ 0.5, x1 ≥ 0 (LP block) and
// [[x0, 1], [1, x1]] ⪰ 0 (x0 x1 ≥ 1): optimum x0 = x1 = 1, objective 2, plus an offset.
TEST(SdpBackend, LpAndSdpBlocksWithOffset) {
  SdpProblem p;
  p.num_variables = 2;
  p.cost = Eigen::VectorXd::Ones(2);
  p.objective_offset = 3.0;
  SdpBlock lp;
  lp.size = 2;
  lp.kind = SdpBlockKind::kDiagonal;
  lp.Add(0, 0, 0, 1.0);
  lp.Add(-1, 0, 0, -0.5);
  lp.Add(1, 1, 1, 1.0);
  SdpBlock sdp;
  sdp.size = 2;
  sdp.Add(0, 0, 0, 1.0);
  sdp.Add(1, 1, 1, 1.0);
  sdp.Add(-1, 1, 0, 1.0);  // lower triangle given: sets both
  p.blocks = {lp, sdp};
  const SdpSolveResult r = SolveSdp(p);
  ASSERT_TRUE(r.optimal()) << r.raw_message;
  EXPECT_NEAR(r.primal[0], 1.0, 1e-4);
  EXPECT_NEAR(r.primal[1], 1.0, 1e-4);
  EXPECT_NEAR(r.objective, 5.0, 1e-5);
  ASSERT_EQ(r.duals.size(), 2u);
  EXPECT_GT(MinEigenvalue(r.duals[1]), -1e-7);  // Z ⪰ 0
  EXPECT_NEAR(r.slacks[0](0, 0), r.primal[0] - 0.5, 1e-12);
}

// x ≥ 1 and x ≤ 0: infeasible, reported as a status with no point.
TEST(SdpBackend, InfeasibleIsAStatus) {
  SdpProblem p;
  p.num_variables = 1;
  p.cost = Eigen::VectorXd::Ones(1);
  SdpBlock b;
  b.size = 2;
  b.kind = SdpBlockKind::kDiagonal;
  b.Add(0, 0, 0, 1.0);
  b.Add(-1, 0, 0, -1.0);
  b.Add(0, 1, 1, -1.0);
  p.blocks.push_back(b);
  const SdpSolveResult r = SolveSdp(p);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.model_status, ModelStatus::kInfeasible) << r.raw_message;
  EXPECT_EQ(r.primal.size(), 0);
}

// An infeasible LMI: [[x, 1], [1, −x]] ⪰ 0 needs x ≥ 0 and −x ≥ 0 and −x² ≥ 1.
TEST(SdpBackend, InfeasibleLmi) {
  SdpProblem p;
  p.num_variables = 1;
  p.cost = Eigen::VectorXd::Zero(1);
  SdpBlock b;
  b.size = 2;
  b.Add(0, 0, 0, 1.0);
  b.Add(0, 1, 1, -1.0);
  b.Add(-1, 0, 1, 1.0);
  p.blocks.push_back(b);
  const SdpSolveResult r = SolveSdp(p);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.model_status, ModelStatus::kInfeasible) << r.raw_message;
}

TEST(SdpBackend, UnboundedIsAStatus) {
  SdpProblem p;
  p.num_variables = 1;
  p.cost = -Eigen::VectorXd::Ones(1);  // min −x s.t. x ≥ 0
  SdpBlock b;
  b.size = 1;
  b.kind = SdpBlockKind::kDiagonal;
  b.Add(0, 0, 0, 1.0);
  p.blocks.push_back(b);
  const SdpSolveResult r = SolveSdp(p);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.model_status, ModelStatus::kUnbounded) << r.raw_message;
}

TEST(SdpBackend, BadInputThrowsNamingTheRule) {
  SdpProblem p;
  p.num_variables = 2;
  p.cost = Eigen::VectorXd::Ones(2);
  SdpBlock b;
  b.size = 2;
  b.Add(0, 0, 0, 1.0);
  p.blocks.push_back(b);
  EXPECT_THAT(p.Validate(), testing::HasSubstr("variable 1: has no nonzero coefficient"));
  p.blocks[0].Add(1, 2, 0, 1.0);
  EXPECT_THAT(p.Validate(), testing::HasSubstr("outside the block of size 2"));
  EXPECT_THROW(SolveSdp(p), core::InputError);
  SdpProblem d;
  d.num_variables = 1;
  d.cost = Eigen::VectorXd::Ones(1);
  SdpBlock diag;
  diag.size = 2;
  diag.kind = SdpBlockKind::kDiagonal;
  diag.Add(0, 0, 1, 1.0);
  d.blocks.push_back(diag);
  EXPECT_THAT(d.Validate(), testing::HasSubstr("off-diagonal"));
  SdpSolveOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.tolerance = 0.0;
  EXPECT_THAT(o.Validate(), testing::HasSubstr("tolerance 0"));
}

}  // namespace
}  // namespace bagflow::solvers
