// System times of fluid bags read off the cumulative arrival and delivery curves, against hand computations.
#include "co_sim/cumulative_curves.h"

#include <numeric>

#include <gtest/gtest.h>

namespace bagflow::co_sim {
namespace {

double Mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

// Two bags arrive over [0, 1) s and are delivered over [2, 3) s: each quantile waits 2 s, and the area
// between the curves (1 + 2 + 1 bag·s) over the 2 bags is 2 s too.
TEST(CumulativeCurves, ConstantShiftGivesTheShiftForEveryQuantile) {
  CumulativeCurves c(1.0, 0.0);
  c.AddStep(2.0, 0.0);
  c.AddStep(0.0, 0.0);
  c.AddStep(0.0, 2.0);
  const std::vector<double> t = c.SystemTimesS(2);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0], 2.0);  // q = 0.5: arrives at 0.25 s, delivered at 2.25 s
  EXPECT_DOUBLE_EQ(t[1], 2.0);
  EXPECT_DOUBLE_EQ(Mean(c.SystemTimesS(1000)), 2.0);
}

// A bag waiting at t = 0 arrives at 0; delivered over [3, 4) s at Δt = 1 s, its median quantile at 3.5 s.
TEST(CumulativeCurves, InitialBagsArriveAtZero) {
  CumulativeCurves c(1.0, 1.0);
  for (int k = 0; k < 3; ++k) c.AddStep(0.0, 0.0);
  c.AddStep(0.0, 1.0);
  const std::vector<double> t = c.SystemTimesS(1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t[0], 3.5);
}

// Only delivered bags count, first in first out: 3 bags arrive over [0, 0.5) s (Δt = 0.5 s), 1 is
// delivered over [0.5, 1) s. Its middle quantile q = 0.5 arrives at 0.5/3 × 0.5 s and leaves at 0.75 s.
TEST(CumulativeCurves, UndeliveredBagsDoNotCount) {
  CumulativeCurves c(0.5, 0.0);
  c.AddStep(3.0, 0.0);
  c.AddStep(0.0, 1.0);
  EXPECT_DOUBLE_EQ(c.arrived(), 3.0);
  EXPECT_DOUBLE_EQ(c.delivered(), 1.0);
  const std::vector<double> t = c.SystemTimesS(1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0], 0.75 - 0.5 / 3.0 * 0.5, 1e-12);
}

TEST(CumulativeCurves, NothingDeliveredGivesNoTimes) {
  CumulativeCurves c(1.0, 2.0);
  c.AddStep(1.0, 0.0);
  EXPECT_TRUE(c.SystemTimesS(10).empty());
}

}  // namespace
}  // namespace bagflow::co_sim
