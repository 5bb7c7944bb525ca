#include "core/steps.h"

#include <cmath>

#include <gtest/gtest.h>

namespace bagflow::core {
namespace {

TEST(CeilSteps, SnapsNearIntegersBeforeRounding) {
  // docs/design.md, "Time steps and rounding": 40 m / (√2 m/s · √2 s) is 20 steps, although
  // 40 / (1.41421356 · 1.41421356) is 20.0000001.
  const double v = 1.41421356, dt = 1.41421356;
  const StepCount c = CeilSteps(40.0 / v, dt);
  EXPECT_EQ(c.steps, 20);
  EXPECT_FALSE(c.rounded);
}

TEST(CeilSteps, RoundsUpAndReports) {
  const StepCount c = CeilSteps(1.6, 0.5);
  EXPECT_EQ(c.steps, 4);
  EXPECT_TRUE(c.rounded);
  EXPECT_DOUBLE_EQ(c.exact, 3.2);
}

TEST(CeilSteps, NeverBelowTheFloor) {
  EXPECT_EQ(CeilSteps(0.0, 0.5).steps, 1);
  EXPECT_TRUE(CeilSteps(0.0, 0.5).rounded);
  EXPECT_EQ(CeilSteps(0.5, 0.5).steps, 1);
  EXPECT_FALSE(CeilSteps(0.5, 0.5).rounded);
  EXPECT_EQ(CeilSteps(0.0, 0.5, 0).steps, 0);
}

TEST(CeilSteps, WindowEdgesAsStepIndices) {
  // ch3-single-od: window [56.5685, 98.9949) s at Δt = 1.41421356 s is steps 40–70 after snapping.
  EXPECT_EQ(CeilSteps(56.5685, 1.41421356, 0).steps, 40);
  EXPECT_EQ(CeilSteps(98.9949, 1.41421356, 0).steps, 70);
  EXPECT_EQ(CeilSteps(30.0, 0.5, 0).steps, 60);
  EXPECT_FALSE(CeilSteps(30.0, 0.5, 0).rounded);
}

}  // namespace
}  // namespace bagflow::core
