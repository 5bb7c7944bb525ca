#include "solvers/lp_backend.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/solvers/lp_test_problems.h"

namespace bagflow::solvers {
namespace {

using test_lps::MakeProblem;
using ::testing::HasSubstr;

constexpr double kTol = 1e-7;

/// Runs `call` and returns the message of the core::InputError it throws ("" and a test failure otherwise).
std::string InputErrorMessage(const std::function<void()>& call) {
  try {
    call();
  } catch (const core::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no core::InputError thrown";
  return {};
}

void ExpectVectorNear(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (int i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual[i], expected[i], kTol) << "entry " << i;
}

/// A small LP with its optimum derived by hand.
struct HandSolvedLp {
  std::string name;
  LpProblem problem;
  Eigen::VectorXd primal, row_duals, reduced_costs;
  double objective;
};

// Wyndor Glass: max 3x + 5y + 10 s.t. x ≤ 4, 2y ≤ 12, 3x + 2y ≤ 18, x, y ≥ 0. The vertices (0,0), (4,0),
// (4,3), (2,6), (0,6) give 0, 12, 27, 36, 30, so x = (2, 6) and the objective is 36 + 10 = 46. Rows 2 and 3
// are active: (3, 5) = y2·(0, 2) + y3·(3, 2) gives y3 = 1, y2 = 1.5 in the maximisation's sense, i.e. duals
// (0, −1.5, −1) in the minimisation convention (upper bounds active, duals ≤ 0). Both columns are basic.
HandSolvedLp Wyndor() {
  HandSolvedLp lp{
      "Wyndor", MakeProblem(3, 2, {{0, 0, 1.0}, {1, 1, 2.0}, {2, 0, 3.0}, {2, 1, 2.0}}), {}, {}, {}, 46.0};
  lp.problem.row_upper << 4.0, 12.0, 18.0;
  lp.problem.cost << 3.0, 5.0;
  lp.problem.objective_offset = 10.0;
  lp.problem.sense = Sense::kMaximise;
  lp.primal = Eigen::Vector2d(2.0, 6.0);
  lp.row_duals = Eigen::Vector3d(0.0, -1.5, -1.0);
  lp.reduced_costs = Eigen::Vector2d::Zero();
  return lp;
}

// min x + y − 0.5 s.t. x − y = 1, x + 2y ≥ 4, x and y free. x = 1 + y turns the second row into 1 + 3y ≥ 4,
// so y ≥ 1, and the objective 1 + 2y − 0.5 is least at y = 1: x = (2, 1), objective 2.5, rows (1, 4).
// Duals from (1, 1) = λ1·(1, −1) + λ2·(1, 2): λ2 = 2/3 (≥ 0 at a lower bound), λ1 = 1/3.
HandSolvedLp EqualityAndFreeColumns() {
  HandSolvedLp lp{"EqualityAndFreeColumns",
                  MakeProblem(2, 2, {{0, 0, 1.0}, {0, 1, -1.0}, {1, 0, 1.0}, {1, 1, 2.0}}),
                  {},
                  {},
                  {},
                  2.5};
  lp.problem.row_lower << 1.0, 4.0;
  lp.problem.row_upper << 1.0, kInfinity;
  lp.problem.col_lower.setConstant(-kInfinity);
  lp.problem.cost << 1.0, 1.0;
  lp.problem.objective_offset = -0.5;
  lp.primal = Eigen::Vector2d(2.0, 1.0);
  lp.row_duals = Eigen::Vector2d(1.0 / 3.0, 2.0 / 3.0);
  lp.reduced_costs = Eigen::Vector2d::Zero();
  return lp;
}

// min −x s.t. −2 ≤ x + y ≤ 3, x ∈ [−5, 10], y ∈ [1, 2]. x is largest when y is least: y = 1, x = 2, objective
// −2. x basic: −1 = λ·1, so the ranged row (at its upper bound) has dual −1; y at its lower bound has reduced
// cost 0 − λ·1 = 1.
HandSolvedLp RangedRow() {
  HandSolvedLp lp{"RangedRow", MakeProblem(1, 2, {{0, 0, 1.0}, {0, 1, 1.0}}), {}, {}, {}, -2.0};
  lp.problem.row_lower << -2.0;
  lp.problem.row_upper << 3.0;
  lp.problem.col_lower << -5.0, 1.0;
  lp.problem.col_upper << 10.0, 2.0;
  lp.problem.cost << -1.0, 0.0;
  lp.primal = Eigen::Vector2d(2.0, 1.0);
  lp.row_duals = Eigen::VectorXd::Constant(1, -1.0);
  lp.reduced_costs = Eigen::Vector2d(0.0, 1.0);
  return lp;
}

// No rows: min x − y with x ∈ [1, 3], y ∈ [−2, 5] puts each column at its cheaper bound: (1, 5), objective
// −4, reduced costs equal to the costs.
HandSolvedLp BoundsOnly() {
  HandSolvedLp lp{"BoundsOnly", MakeProblem(0, 2, {}), {}, {}, {}, -4.0};
  lp.problem.col_lower << 1.0, -2.0;
  lp.problem.col_upper << 3.0, 5.0;
  lp.problem.cost << 1.0, -1.0;
  lp.primal = Eigen::Vector2d(1.0, 5.0);
  lp.row_duals = Eigen::VectorXd(0);
  lp.reduced_costs = Eigen::Vector2d(1.0, -1.0);
  return lp;
}

std::vector<HandSolvedLp> HandSolvedLps() {
  return {Wyndor(), EqualityAndFreeColumns(), RangedRow(), BoundsOnly()};
}

// x, y ∈ [0, 1] cannot reach x + y ≥ 3.
LpProblem InfeasibleLp() {
  LpProblem problem = MakeProblem(1, 2, {{0, 0, 1.0}, {0, 1, 1.0}});
  problem.row_lower << 3.0;
  problem.col_upper.setConstant(1.0);
  problem.cost << 1.0, 2.0;
  return problem;
}

// min −x − y s.t. x − y ≤ 1, x, y ≥ 0: (t, t) is feasible for every t ≥ 0 with objective −2t.
LpProblem UnboundedLp() {
  LpProblem problem = MakeProblem(1, 2, {{0, 0, 1.0}, {0, 1, -1.0}});
  problem.row_upper << 1.0;
  problem.cost << -1.0, -1.0;
  return problem;
}

class ByAlgorithm : public ::testing::TestWithParam<LpAlgorithm> {
 protected:
  LpSolveOptions Options() const {
    LpSolveOptions options;
    options.algorithm = GetParam();
    return options;
  }
};

INSTANTIATE_TEST_SUITE_P(Clp, ByAlgorithm,
                         ::testing::Values(LpAlgorithm::kDualSimplex, LpAlgorithm::kPrimalSimplex,
                                           LpAlgorithm::kAutomatic),
                         [](const ::testing::TestParamInfo<LpAlgorithm>& info) -> std::string {
                           switch (info.param) {
                             case LpAlgorithm::kDualSimplex:
                               return "DualSimplex";
                             case LpAlgorithm::kPrimalSimplex:
                               return "PrimalSimplex";
                             case LpAlgorithm::kAutomatic:
                               return "Automatic";
                           }
                           return "Unknown";
                         });

TEST_P(ByAlgorithm, HandSolvedLpsReachTheirOptimum) {
  for (const HandSolvedLp& lp : HandSolvedLps()) {
    SCOPED_TRACE(lp.name);
    const SolveResult result = SolveLp(lp.problem, Options());
    ASSERT_TRUE(result.optimal()) << result.raw_message;
    EXPECT_NEAR(result.objective, lp.objective, kTol);
    ExpectVectorNear(result.primal, lp.primal);
    ExpectVectorNear(result.row_activity, lp.problem.constraints * lp.primal);
    ExpectVectorNear(result.row_duals, lp.row_duals);
    ExpectVectorNear(result.reduced_costs, lp.reduced_costs);
    EXPECT_FALSE(result.warm_started);
    EXPECT_GE(result.iterations, 0);
    EXPECT_GE(result.solve_time_ms, 0.0);
    EXPECT_EQ(result.raw_status, 0);
  }
}

// Clp aborts the process (its own assertions) on a cost of 1e25 or a finite bound of 1e100; the backend
// refuses such numbers with a backend error instead, and the next solve of a sane LP works.
TEST(ClpRange, NumbersBeyondTheSolversRangeAreABackendErrorNotAnAbort) {
  auto lp = MakeClpBackend();
  LpProblem problem = InfeasibleLp();
  problem.row_lower << 0.0;
  problem.cost << 1e30, 1.0;
  lp->Build(problem);
  SolveResult r = lp->Solve();
  EXPECT_EQ(r.call_status, CallStatus::kBackendError);
  EXPECT_THAT(r.raw_message, HasSubstr("LP column 0: cost 1e+30 is beyond the solver's range"));
  lp->SetCost(0, 1.0);
  lp->SetColumnBounds(1, -1e20, 1.0);
  r = lp->Solve();
  EXPECT_EQ(r.call_status, CallStatus::kBackendError);
  EXPECT_THAT(r.raw_message, HasSubstr("LP column 1: lower bound -1e+20"));
  lp->SetColumnBounds(1, 0.0, 1.0);
  r = lp->Solve();
  EXPECT_EQ(r.call_status, CallStatus::kOk);
  EXPECT_EQ(r.model_status, ModelStatus::kOptimal);
}

TEST_P(ByAlgorithm, InfeasibleLpIsReportedInfeasibleWithoutAPoint) {
  const SolveResult result = SolveLp(InfeasibleLp(), Options());
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.model_status, ModelStatus::kInfeasible) << result.raw_message;
  EXPECT_EQ(result.raw_status, 1);
  EXPECT_EQ(result.primal.size(), 0);
  EXPECT_EQ(result.row_duals.size(), 0);
  EXPECT_TRUE(std::isnan(result.objective));
}

TEST_P(ByAlgorithm, InconsistentEqualitiesAreInfeasible) {
  // x + y = 1 and x + y = 2 with free columns.
  LpProblem problem = MakeProblem(2, 2, {{0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, 1.0}});
  problem.row_lower << 1.0, 2.0;
  problem.row_upper << 1.0, 2.0;
  problem.col_lower.setConstant(-kInfinity);
  problem.cost << 1.0, 0.0;
  EXPECT_EQ(SolveLp(problem, Options()).model_status, ModelStatus::kInfeasible);
}

TEST_P(ByAlgorithm, UnboundedLpIsReportedUnbounded) {
  const SolveResult result = SolveLp(UnboundedLp(), Options());
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.model_status, ModelStatus::kUnbounded) << result.raw_message;
  EXPECT_EQ(result.primal.size(), 0);
}

TEST_P(ByAlgorithm, UnboundedMaximisationWithFreeColumnIsUnbounded) {
  // max x s.t. x − y ≤ 1, x free, y ∈ [0, +inf): x = 1 + y grows without bound.
  LpProblem problem = MakeProblem(1, 2, {{0, 0, 1.0}, {0, 1, -1.0}});
  problem.row_upper << 1.0;
  problem.col_lower[0] = -kInfinity;
  problem.cost << 1.0, 0.0;
  problem.sense = Sense::kMaximise;
  EXPECT_EQ(SolveLp(problem, Options()).model_status, ModelStatus::kUnbounded);
}

TEST_P(ByAlgorithm, InfeasibleLpWithAnUnboundedDirectionIsInfeasible) {
  // min −x s.t. x − z ≥ 0, y ≥ 1, y ≤ 0: the cost improves without bound along x, but no point is feasible,
  // so "unbounded" would be wrong. (Dual infeasibility alone does not prove unboundedness.)
  LpProblem problem = MakeProblem(3, 3, {{0, 0, 1.0}, {0, 1, -1.0}, {1, 2, 1.0}, {2, 2, 1.0}});
  problem.row_lower << 0.0, 1.0, -kInfinity;
  problem.row_upper << kInfinity, kInfinity, 0.0;
  problem.cost << -1.0, 0.0, 0.0;
  EXPECT_EQ(SolveLp(problem, Options()).model_status, ModelStatus::kInfeasible);
}

// Clp's dual simplex gives free columns fake bounds and, on the next two LPs, ends on them (found by fuzzing
// Clp 1.17.6): it calls the first "optimal" with x ≈ ±2e15, and the second "primal infeasible".
TEST_P(ByAlgorithm, UnboundedLpWithFreeColumnsIsNotReportedOptimal) {
  // min −x0 + x2 s.t. −x0 − 2x1 + x2 ≥ 1, all columns free: (t, −t, 0) gives row value t ≥ 1 and objective
  // −t.
  LpProblem problem = MakeProblem(1, 3, {{0, 0, -1.0}, {0, 1, -2.0}, {0, 2, 1.0}});
  problem.row_lower << 1.0;
  problem.col_lower.setConstant(-kInfinity);
  problem.cost << -1.0, 0.0, 1.0;
  const SolveResult result = SolveLp(problem, Options());
  EXPECT_EQ(result.model_status, ModelStatus::kUnbounded) << result.raw_message;
}

TEST_P(ByAlgorithm, FeasibleLpWithFreeColumnsIsNotReportedInfeasible) {
  // min x0 + x1 s.t. −2x0 − 2x1 ≤ −2, −x0 − 2x1 ≥ 0, x1 ≤ 1, an empty row ≤ 0, x free. The first row is
  // x0 + x1 ≥ 1, so the objective is ≥ 1; (2, −1) attains it (second row −2 + 2 = 0, third −1 ≤ 1).
  LpProblem problem =
      MakeProblem(4, 2, {{1, 0, -2.0}, {2, 0, -1.0}, {1, 1, -2.0}, {2, 1, -2.0}, {3, 1, 1.0}});
  problem.row_lower << -kInfinity, -kInfinity, 0.0, -kInfinity;
  problem.row_upper << 0.0, -2.0, kInfinity, 1.0;
  problem.col_lower.setConstant(-kInfinity);
  problem.cost << 1.0, 1.0;
  const SolveResult result = SolveLp(problem, Options());
  ASSERT_TRUE(result.optimal()) << result.raw_message;
  EXPECT_NEAR(result.objective, 1.0, kTol);
  EXPECT_NEAR(result.primal[0] + result.primal[1], 1.0, kTol);
  EXPECT_LE(-result.primal[0] - 2.0 * result.primal[1], kTol);
}

TEST_P(ByAlgorithm, EmptyRowExcludingZeroIsInfeasible) {
  // With no nonzero at all, Clp's empty-problem shortcut would call this an error (status 4); the backend
  // finds the empty row itself.
  LpProblem problem = MakeProblem(1, 2, {});
  problem.row_lower << 3.0;
  problem.col_upper.setConstant(1.0);
  SolveResult result = SolveLp(problem, Options());
  EXPECT_EQ(result.model_status, ModelStatus::kInfeasible);
  EXPECT_EQ(result.raw_status, -1);
  EXPECT_THAT(result.raw_message,
              HasSubstr("LP row 0 has no nonzero coefficient and its bounds [3, inf] exclude 0"));

  // A row emptied by SetCoefficient counts too: 0·x + 0·y ∈ [1, 4] in the stored-zero LP below.
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  problem = MakeProblem(2, 2, {{0, 0, 1.0}, {0, 1, 0.0}, {1, 0, 1.0}, {1, 1, 1.0}});
  problem.row_lower << 1.0, -kInfinity;
  problem.row_upper << 4.0, 6.0;
  backend->Build(problem);
  ASSERT_TRUE(backend->Solve(Options()).optimal());
  backend->SetCoefficient(0, 0, 0.0);
  EXPECT_EQ(backend->Solve(Options()).model_status, ModelStatus::kInfeasible);
  backend->SetCoefficient(0, 1, 2.0);  // 2y ∈ [1, 4] is feasible again
  EXPECT_TRUE(backend->Solve(Options()).optimal());
}

TEST_P(ByAlgorithm, WarmRestartWorksAfterInfeasibleAndUnboundedResults) {
  const LpSolveOptions options = Options();
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(InfeasibleLp());
  ASSERT_EQ(backend->Solve(options).model_status, ModelStatus::kInfeasible);
  // x + y ≥ 1.5 with x, y ∈ [0, 1] and cost x + 2y: x = 1, y = 0.5, objective 2.
  backend->SetRowBounds(0, 1.5, kInfinity);
  SolveResult result = backend->Solve(options);
  ASSERT_TRUE(result.optimal()) << result.raw_message;
  EXPECT_TRUE(result.warm_started);
  EXPECT_NEAR(result.objective, 2.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(1.0, 0.5));

  backend->Build(UnboundedLp());
  ASSERT_EQ(backend->Solve(options).model_status, ModelStatus::kUnbounded);
  // Capping y at 3 leaves x − y ≤ 1 binding: (4, 3), objective −7.
  backend->SetColumnBounds(1, 0.0, 3.0);
  result = backend->Solve(options);
  ASSERT_TRUE(result.optimal()) << result.raw_message;
  EXPECT_TRUE(result.warm_started);
  EXPECT_NEAR(result.objective, -7.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(4.0, 3.0));
}

// max 2x + y s.t. x + 0·y ≤ 4 (a stored zero), x + y ≤ 6, x, y ≥ 0: (4, 2), objective 10.
LpProblem StoredZeroLp() {
  LpProblem problem = MakeProblem(2, 2, {{0, 0, 1.0}, {0, 1, 0.0}, {1, 0, 1.0}, {1, 1, 1.0}});
  problem.row_upper << 4.0, 6.0;
  problem.cost << 2.0, 1.0;
  problem.sense = Sense::kMaximise;
  return problem;
}

TEST_P(ByAlgorithm, SetCoefficientOnAStoredZeroChangesTheOptimum) {
  const LpSolveOptions options = Options();
  const LpProblem problem = StoredZeroLp();
  ASSERT_EQ(problem.constraints.nonZeros(), 4);  // the zero is stored
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(problem);
  SolveResult result = backend->Solve(options);
  ASSERT_TRUE(result.optimal());
  EXPECT_NEAR(result.objective, 10.0, kTol);

  // Row 0 becomes x + y ≤ 4, which dominates x + y ≤ 6: the best is (4, 0), objective 8.
  backend->SetCoefficient(0, 1, 1.0);
  result = backend->Solve(options);
  ASSERT_TRUE(result.optimal()) << result.raw_message;
  EXPECT_NEAR(result.objective, 8.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(4.0, 0.0));
  ExpectVectorNear(result.row_activity, Eigen::Vector2d(4.0, 4.0));

  // Back to zero, and the entry stays in the pattern.
  backend->SetCoefficient(0, 1, 0.0);
  result = backend->Solve(options);
  ASSERT_TRUE(result.optimal());
  EXPECT_NEAR(result.objective, 10.0, kTol);

  // Row 0 becomes x − y ≤ 4: the vertices (0, 0), (4, 0), (5, 1), (0, 6) give 0, 8, 11, 6, so (5, 1) and 11.
  backend->SetCoefficient(0, 1, -1.0);
  result = backend->Solve(options);
  ASSERT_TRUE(result.optimal());
  EXPECT_NEAR(result.objective, 11.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(5.0, 1.0));
}

TEST(ClpBackend, StoredZeroOfAnUncompressedMatrixIsInThePattern) {
  LpProblem problem = StoredZeroLp();
  problem.constraints = Eigen::SparseMatrix<double>(2, 2);
  problem.constraints.reserve(Eigen::VectorXi::Constant(2, 2));
  problem.constraints.insert(0, 0) = 1.0;
  problem.constraints.insert(0, 1) = 0.0;
  problem.constraints.insert(1, 0) = 1.0;
  problem.constraints.insert(1, 1) = 1.0;
  ASSERT_FALSE(problem.constraints.isCompressed());
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(problem);
  backend->SetCoefficient(0, 1, 1.0);
  EXPECT_NEAR(backend->Solve().objective, 8.0, kTol);
}

TEST(ClpBackend, SetCoefficientOutsideThePatternThrows) {
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(UnboundedLp());  // pattern: (0, 0) and (0, 1) only
  backend->Build(Wyndor().problem);
  EXPECT_EQ(
      InputErrorMessage([&] { backend->SetCoefficient(1, 0, 2.0); }),
      "LpBackend::SetCoefficient: LP entry (row 1, column 0) is not in the nonzero pattern given to Build "
      "(stored zeros count); Build again to change the pattern");
  EXPECT_THAT(InputErrorMessage([&] { backend->SetCoefficient(0, 1, 2.0); }),  // only in the first pattern
              HasSubstr("LP entry (row 0, column 1) is not in the nonzero pattern"));
  EXPECT_EQ(InputErrorMessage([&] { backend->SetCoefficient(3, 0, 2.0); }),
            "LpBackend::SetCoefficient: LP row 3 is out of range (the LP has 3 rows)");
  EXPECT_THAT(InputErrorMessage([&] { backend->SetCoefficient(2, 1, std::nan("")); }),
              HasSubstr("LP entry (row 2, column 1): coefficient nan must be finite"));
  // The rejected calls changed nothing.
  EXPECT_NEAR(backend->Solve().objective, 46.0, kTol);
}

TEST(ClpBackend, UpdatesChangeOnlyWhatIsAsked) {
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(Wyndor().problem);
  ASSERT_NEAR(backend->Solve().objective, 46.0, kTol);
  EXPECT_EQ(backend->num_rows(), 3);
  EXPECT_EQ(backend->num_cols(), 2);
  EXPECT_EQ(backend->name(), "clp");

  // Cost (6, 1): the vertices (4,0), (4,3), (2,6), (0,6) give 24, 27, 18, 6 → (4, 3), objective 27 + 10.
  backend->SetCost(0, 6.0);
  backend->SetCost(1, 1.0);
  SolveResult result = backend->Solve();
  ASSERT_TRUE(result.optimal());
  EXPECT_TRUE(result.warm_started);
  EXPECT_NEAR(result.objective, 37.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(4.0, 3.0));

  // Back to (3, 5) and x ≤ 1 as a column bound: the best is y = 6 (2y ≤ 12; 3 + 2y ≤ 18 allows 7.5), x = 1:
  // 3 + 30 + 10 = 43.
  backend->SetCosts(Eigen::Vector2d(3.0, 5.0));
  backend->SetColumnBounds(0, 0.0, 1.0);
  result = backend->Solve();
  ASSERT_TRUE(result.optimal());
  EXPECT_NEAR(result.objective, 43.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(1.0, 6.0));

  // All column bounds back, row 2 loosened to 2y ≤ 20: 3x + 2y ≤ 18 with x ≤ 4 and x ≥ 0 → (0, 9) gives 45,
  // (4, 3) gives 27, so (0, 9) and 45 + 10 = 55.
  backend->SetColumnBounds(Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(kInfinity));
  backend->SetRowBounds(Eigen::Vector3d::Constant(-kInfinity), Eigen::Vector3d(4.0, 20.0, 18.0));
  result = backend->Solve();
  ASSERT_TRUE(result.optimal());
  EXPECT_NEAR(result.objective, 55.0, kTol);
  ExpectVectorNear(result.primal, Eigen::Vector2d(0.0, 9.0));

  // Rebuilding forgets the basis.
  backend->Build(Wyndor().problem);
  result = backend->Solve();
  EXPECT_FALSE(result.warm_started);
  EXPECT_NEAR(result.objective, 46.0, kTol);
}

TEST(ClpBackend, BadUpdatesThrowAndChangeNothing) {
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(Wyndor().problem);
  EXPECT_EQ(InputErrorMessage([&] { backend->SetColumnBounds(1, 2.0, 1.0); }),
            "LpBackend::SetColumnBounds: LP column 1: lower bound 2 > upper bound 1");
  EXPECT_EQ(InputErrorMessage([&] { backend->SetColumnBounds(2, 0.0, 1.0); }),
            "LpBackend::SetColumnBounds: LP column 2 is out of range (the LP has 2 columns)");
  EXPECT_EQ(InputErrorMessage([&] { backend->SetRowBounds(-1, 0.0, 1.0); }),
            "LpBackend::SetRowBounds: LP row -1 is out of range (the LP has 3 rows)");
  EXPECT_EQ(InputErrorMessage([&] { backend->SetRowBounds(0, kInfinity, kInfinity); }),
            "LpBackend::SetRowBounds: LP row 0: lower bound inf must be < +inf");
  EXPECT_EQ(
      InputErrorMessage([&] { backend->SetRowBounds(Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero()); }),
      "LpBackend::SetRowBounds: 2 lower and 3 upper bounds for the LP's 3 rows");
  EXPECT_EQ(InputErrorMessage([&] {
              backend->SetColumnBounds(Eigen::Vector2d(0.0, std::nan("")), Eigen::Vector2d::Ones());
            }),
            "LpBackend::SetColumnBounds: LP column 1: lower bound is NaN");
  EXPECT_EQ(InputErrorMessage([&] { backend->SetCost(0, kInfinity); }),
            "LpBackend::SetCost: LP column 0: cost inf must be finite");
  EXPECT_EQ(InputErrorMessage([&] { backend->SetCosts(Eigen::Vector3d::Zero()); }),
            "LpBackend::SetCosts: 3 costs for the LP's 2 columns");
  EXPECT_NEAR(backend->Solve().objective, 46.0, kTol);
}

TEST(LpProblemValidate, AcceptsTheExamples) {
  for (const HandSolvedLp& lp : HandSolvedLps()) EXPECT_EQ(lp.problem.Validate(), "") << lp.name;
  EXPECT_EQ(MakeProblem(0, 0, {}).Validate(), "");
}

TEST(LpProblemValidate, BuildRejectsBadInputNamingEntryValueAndRule) {
  const auto build_message = [](const LpProblem& problem) {
    return InputErrorMessage([&] { MakeClpBackend()->Build(problem); });
  };
  LpProblem problem = Wyndor().problem;
  problem.cost = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(build_message(problem), "LpBackend::Build: LP: cost has 1 entries, expected 2 (one per column)");

  problem = Wyndor().problem;
  problem.row_lower = Eigen::VectorXd::Zero(4);
  EXPECT_EQ(build_message(problem),
            "LpBackend::Build: LP: row_lower has 4 entries, expected 3 (one per row)");

  problem = Wyndor().problem;
  problem.col_lower[1] = 2.0;
  problem.col_upper[1] = 1.0;
  EXPECT_EQ(build_message(problem), "LpBackend::Build: LP column 1: lower bound 2 > upper bound 1");

  problem = Wyndor().problem;
  problem.row_upper[2] = std::nan("");
  EXPECT_EQ(build_message(problem), "LpBackend::Build: LP row 2: upper bound is NaN");

  problem = Wyndor().problem;
  problem.col_upper[0] = -kInfinity;
  EXPECT_EQ(build_message(problem), "LpBackend::Build: LP column 0: upper bound -inf must be > -inf");

  problem = Wyndor().problem;
  problem.constraints.coeffRef(2, 1) = std::nan("");
  EXPECT_EQ(build_message(problem),
            "LpBackend::Build: LP entry (row 2, column 1): coefficient nan must be finite");

  problem = Wyndor().problem;
  problem.cost[0] = std::nan("");
  EXPECT_EQ(build_message(problem), "LpBackend::Build: LP column 0: cost nan must be finite");

  problem = Wyndor().problem;
  problem.objective_offset = kInfinity;
  EXPECT_EQ(build_message(problem), "LpBackend::Build: LP: objective_offset inf must be finite");
}

TEST(LpSolveOptionsValidate, DefaultsAreValidAndBadValuesRejected) {
  EXPECT_EQ(LpSolveOptions{}.Validate(), "");
  LpSolveOptions options;
  options.iteration_limit = 0;
  options.time_limit_s = 0.5;
  EXPECT_EQ(options.Validate(), "");

  options = {};
  options.iteration_limit = -1;
  EXPECT_EQ(options.Validate(), "LP options: iteration_limit -1 must be >= 0");
  options = {};
  options.time_limit_s = 0.0;
  EXPECT_EQ(options.Validate(), "LP options: time_limit_s 0 must be > 0 (kInfinity for no limit)");
  options.time_limit_s = -2.5;
  EXPECT_EQ(options.Validate(), "LP options: time_limit_s -2.5 must be > 0 (kInfinity for no limit)");
  options.time_limit_s = std::nan("");
  EXPECT_THAT(options.Validate(), HasSubstr("time_limit_s nan must be > 0"));
  options = {};
  options.primal_tolerance = 0.0;
  EXPECT_EQ(options.Validate(), "LP options: primal_tolerance 0 must be > 0 and < 1");
  options = {};
  options.dual_tolerance = 2.0;
  EXPECT_EQ(options.Validate(), "LP options: dual_tolerance 2 must be > 0 and < 1");
  options = {};
  options.algorithm = static_cast<LpAlgorithm>(7);
  EXPECT_EQ(options.Validate(), "LP options: algorithm 7 is not an LpAlgorithm");
}

TEST(LpSolveOptionsValidate, SolveRejectsInvalidOptions) {
  std::unique_ptr<LpBackend> backend = MakeClpBackend();
  backend->Build(Wyndor().problem);
  LpSolveOptions options;
  options.iteration_limit = -5;
  EXPECT_EQ(InputErrorMessage([&] { backend->Solve(options); }),
            "LpBackend::Solve: LP options: iteration_limit -5 must be >= 0");
}

TEST(ClpBackend, EmptyLpIsOptimalAtTheOffset) {
  LpProblem problem = MakeProblem(0, 0, {});
  problem.objective_offset = 1.25;
  const SolveResult result = SolveLp(problem);
  ASSERT_TRUE(result.optimal()) << result.raw_message;
  EXPECT_DOUBLE_EQ(result.objective, 1.25);
}

TEST(ToString, NamesEveryStatus) {
  EXPECT_EQ(ToString(CallStatus::kOk), "ok");
  EXPECT_EQ(ToString(CallStatus::kBackendError), "backend error");
  EXPECT_EQ(ToString(ModelStatus::kNotSolved), "not solved");
  EXPECT_EQ(ToString(ModelStatus::kOptimal), "optimal");
  EXPECT_EQ(ToString(ModelStatus::kInfeasible), "infeasible");
  EXPECT_EQ(ToString(ModelStatus::kUnbounded), "unbounded");
  EXPECT_EQ(ToString(ModelStatus::kIterationLimit), "iteration limit");
  EXPECT_EQ(ToString(ModelStatus::kTimeLimit), "time limit");
  EXPECT_EQ(ToString(ModelStatus::kNumericalFailure), "numerical failure");
}

TEST(ValidateBounds, StatesTheRule) {
  EXPECT_EQ(ValidateBounds("LP row 4", -kInfinity, kInfinity), "");
  EXPECT_EQ(ValidateBounds("LP row 4", 1.0, 1.0), "");
  EXPECT_EQ(ValidateBounds("LP row 4", 1.5, -0.5), "LP row 4: lower bound 1.5 > upper bound -0.5");
  EXPECT_EQ(ValidateBounds("x", std::nan(""), 0.0), "x: lower bound is NaN");
}

}  // namespace
}  // namespace bagflow::solvers
