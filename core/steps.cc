#include "core/steps.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::core {
namespace {

// Returns the integer `exact` is within tolerance of, or NaN.
double Snapped(double exact) {
  const double nearest = std::round(exact);
  const double scale = std::max(1.0, std::abs(exact));
  return std::abs(exact - nearest) <= kStepSnapTolerance * scale ? nearest : std::nan("");
}

}  // namespace

StepCount CeilSteps(double time_s, double dt_s, int min_steps) {
  BAGFLOW_ASSERT(dt_s > 0.0, "dt {} must be > 0", dt_s);
  BAGFLOW_ASSERT(time_s >= 0.0, "time {} must be >= 0", time_s);
  StepCount result;
  result.exact = time_s / dt_s;
  const double snapped = Snapped(result.exact);
  double steps = std::isnan(snapped) ? std::ceil(result.exact) : snapped;
  result.rounded = std::isnan(snapped);
  if (steps < min_steps) {
    steps = min_steps;
    result.rounded = true;
  }
  result.steps = static_cast<int>(steps);
  return result;
}

std::string FormatNumber(double value) { return fmt::format("{:g}", value); }

}  // namespace bagflow::core
