// Warm starts, limits and larger LPs. Each check compares a warm re-solve with an independent cold solve of
// the same LP; timing is never asserted.

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "solvers/lp_backend.h"
#include "tests/solvers/lp_test_problems.h"

namespace bagflow::solvers {
namespace {

using test_lps::MaxViolation;
using test_lps::RandomFeasibleLp;

constexpr int kRows = 300;
constexpr int kCols = 400;

void ExpectSameOptimum(const SolveResult& actual, const SolveResult& expected) {
  ASSERT_TRUE(actual.optimal()) << actual.raw_message;
  ASSERT_TRUE(expected.optimal()) << expected.raw_message;
  EXPECT_NEAR(actual.objective, expected.objective, 1e-6 * (1.0 + std::abs(expected.objective)));
}

SolveResult SolveCold(const LpProblem& problem, LpAlgorithm algorithm = LpAlgorithm::kDualSimplex) {
  LpSolveOptions options;
  options.algorithm = algorithm;
  return SolveLp(problem, options);
}

TEST(WarmStart, RandomLpColdEqualsWarmAfterRhsPerturbations) {
  RandomFeasibleLp lp(/*seed=*/20240611, kRows, kCols);
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(lp.problem());
  const SolveResult first = backend->Solve();
  ASSERT_TRUE(first.optimal()) << first.raw_message;
  EXPECT_FALSE(first.warm_started);
  EXPECT_LT(MaxViolation(lp.problem(), first.primal), 1e-6);

  int warm_iterations = 0, cold_iterations = 0;
  for (int round = 0; round < 5; ++round) {
    SCOPED_TRACE(round);
    lp.Perturb(/*step=*/0.5);
    backend->SetRowBounds(lp.problem().row_lower, lp.problem().row_upper);
    const SolveResult warm = backend->Solve();
    const SolveResult cold = SolveCold(lp.problem());
    ExpectSameOptimum(warm, cold);
    EXPECT_TRUE(warm.warm_started);
    EXPECT_FALSE(cold.warm_started);
    EXPECT_LT(MaxViolation(lp.problem(), warm.primal), 1e-6);
    warm_iterations += warm.iterations;
    cold_iterations += cold.iterations;
  }
  // Small rhs moves keep the dual simplex near the old basis: far fewer pivots than from the slack basis.
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(WarmStart, WarmAndColdResolveAfterABoundChangeAgree) {
  RandomFeasibleLp lp(/*seed=*/7, kRows, kCols);
  LpProblem problem = lp.problem();
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(problem);
  ASSERT_TRUE(backend->Solve().optimal());

  // Shrink every 37th column box to ±1 around the reference point, which keeps the LP feasible.
  for (int col = 0; col < kCols; col += 37) {
    const double x = lp.reference_point()[col];
    problem.col_lower[col] = std::max(0.0, x - 1.0);
    problem.col_upper[col] = std::min(10.0, x + 1.0);
    backend->SetColumnBounds(col, problem.col_lower[col], problem.col_upper[col]);
  }
  const SolveResult warm = backend->Solve();
  backend->ResetBasis();
  const SolveResult reset = backend->Solve();
  LpSolveOptions no_warm_start;
  no_warm_start.warm_start = false;
  const SolveResult unwarmed = backend->Solve(no_warm_start);
  const SolveResult fresh = SolveCold(problem);

  ExpectSameOptimum(warm, fresh);
  ExpectSameOptimum(reset, fresh);
  ExpectSameOptimum(unwarmed, fresh);
  EXPECT_TRUE(warm.warm_started);
  EXPECT_FALSE(reset.warm_started);
  EXPECT_FALSE(unwarmed.warm_started);
  EXPECT_LE(warm.iterations, reset.iterations);
}

TEST(WarmStart, SetCoefficientThenWarmSolveEqualsAFreshBuild) {
  RandomFeasibleLp lp(/*seed=*/99, kRows, kCols);
  LpProblem problem = lp.problem();
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(problem);
  ASSERT_TRUE(backend->Solve().optimal());

  // Scale a handful of stored coefficients by 0.9 and zero one of them, leaving the entry that keeps each row
  // non-empty; then widen the row bounds just enough that the reference point stays feasible.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pick_col(0, kCols - 1);
  for (int k = 0; k < 20; ++k) {
    const int col = pick_col(rng);
    for (Eigen::SparseMatrix<double>::InnerIterator it(problem.constraints, col); it; ++it) {
      if (it.row() % kCols == col) continue;
      const double value = k == 0 ? 0.0 : 0.9 * it.value();
      it.valueRef() = value;
      backend->SetCoefficient(static_cast<int>(it.row()), col, value);
      break;
    }
  }
  const Eigen::VectorXd activity = problem.constraints * lp.reference_point();
  problem.row_lower = problem.row_lower.cwiseMin(activity);
  problem.row_upper = problem.row_upper.cwiseMax(activity);
  backend->SetRowBounds(problem.row_lower, problem.row_upper);

  const SolveResult warm = backend->Solve();
  ExpectSameOptimum(warm, SolveCold(problem));
  EXPECT_TRUE(warm.warm_started);
  EXPECT_LT(MaxViolation(problem, warm.primal), 1e-6);
}

TEST(Limits, IterationLimitOfOneStopsEarlyWithAnIterate) {
  RandomFeasibleLp lp(/*seed=*/5, kRows, kCols);
  for (LpAlgorithm algorithm : {LpAlgorithm::kDualSimplex, LpAlgorithm::kPrimalSimplex}) {
    SCOPED_TRACE(static_cast<int>(algorithm));
    std::unique_ptr<LpBackend> backend = MakeClpBackend();
    backend->Build(lp.problem());
    LpSolveOptions options;
    options.algorithm = algorithm;
    options.iteration_limit = 1;
    const SolveResult limited = backend->Solve(options);
    EXPECT_TRUE(limited.ok());
    EXPECT_EQ(limited.model_status, ModelStatus::kIterationLimit) << limited.raw_message;
    EXPECT_EQ(limited.raw_status, 3);
    EXPECT_LE(limited.iterations, 1);
    EXPECT_EQ(limited.primal.size(), kCols);
    EXPECT_EQ(limited.row_duals.size(), kRows);

    // Continuing from where the limit stopped reaches the cold optimum.
    options.iteration_limit = LpSolveOptions{}.iteration_limit;
    const SolveResult resumed = backend->Solve(options);
    EXPECT_TRUE(resumed.warm_started);
    ExpectSameOptimum(resumed, SolveCold(lp.problem()));
  }
}

TEST(Limits, TinyTimeLimitIsReportedAsTimeLimit) {
  RandomFeasibleLp lp(/*seed=*/5, kRows, kCols);
  LpSolveOptions options;
  options.time_limit_s = 1e-9;  // passes before the first pivot; nothing about the duration is asserted
  const SolveResult result = SolveLp(lp.problem(), options);
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.model_status, ModelStatus::kTimeLimit) << result.raw_message;
  EXPECT_EQ(result.raw_status, 3);
}

TEST(Algorithms, AllReachTheSameOptimumOnARandomLp) {
  RandomFeasibleLp lp(/*seed=*/11, kRows, kCols);
  const SolveResult dual = SolveCold(lp.problem(), LpAlgorithm::kDualSimplex);
  ExpectSameOptimum(SolveCold(lp.problem(), LpAlgorithm::kPrimalSimplex), dual);
  ExpectSameOptimum(SolveCold(lp.problem(), LpAlgorithm::kAutomatic), dual);
}

TEST(Algorithms, WarmAutomaticAndPrimalResolvesMatchCold) {
  RandomFeasibleLp lp(/*seed=*/13, kRows, kCols);
  for (LpAlgorithm algorithm : {LpAlgorithm::kPrimalSimplex, LpAlgorithm::kAutomatic}) {
    SCOPED_TRACE(static_cast<int>(algorithm));
    LpSolveOptions options;
    options.algorithm = algorithm;
    std::unique_ptr<LpBackend> backend = MakeClpBackend();
    backend->Build(lp.problem());
    ASSERT_TRUE(backend->Solve(options).optimal());
    // A cost change keeps the basis primal feasible, which is what the primal simplex wants.
    Eigen::VectorXd cost = lp.problem().cost;
    cost.head(50) *= -1.0;
    backend->SetCosts(cost);
    LpProblem changed = lp.problem();
    changed.cost = cost;
    const SolveResult warm = backend->Solve(options);
    EXPECT_TRUE(warm.warm_started);
    ExpectSameOptimum(warm, SolveCold(changed, algorithm));
  }
}

}  // namespace
}  // namespace bagflow::solvers
