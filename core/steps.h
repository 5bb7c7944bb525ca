#pragma once
/// \file
/// Conversion of times to whole model steps (docs/scenario-format.md): a value within 1e-6 (relative) of an
/// integer snaps to it, otherwise it is rounded up; the result is at least `min_steps`. Whether rounding
/// happened is reported so that callers can tell the user (rounding is reported, never refused).

#include <string>

namespace bagflow::core {

/// Relative tolerance under which a step count snaps to the nearest integer.
inline constexpr double kStepSnapTolerance = 1e-6;

struct StepCount {
  int steps = 0;       ///< the whole number of steps used
  double exact = 0.0;  ///< time / dt before rounding
  bool rounded =
      false;  ///< true when `exact` was not (within tolerance) an integer, or was raised to the floor
};

/// ⌈time_s / dt_s⌉ after snapping, at least `min_steps`. Preconditions: dt_s > 0, time_s ≥ 0.
StepCount CeilSteps(double time_s, double dt_s, int min_steps = 1);

/// Formats a double compactly for messages and tables ("15", "0.5", "1.41421").
std::string FormatNumber(double value);

}  // namespace bagflow::core
