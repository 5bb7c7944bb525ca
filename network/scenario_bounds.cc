#include "network/scenario_bounds.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"

namespace bagflow::network {

// Each range keeps the physics sensible and the numbers far from where the solvers, SUMO and the step
// arithmetic break (docs/scenario-format.md, "Bounds", says why for each).
const std::vector<Bound>& ScenarioBounds() {
  static const std::vector<Bound> kBounds = {
      {"time.dt_s", 1e-3, 3600, "s"},
      {"time.duration_s", 1e-3, 1e6, "s"},
      {"carts.fleet", 0, 1e6, "carts"},
      {"carts.length_m", 0.01, 100, "m"},
      {"carts.gap_m", 0, 100, "m"},
      {"carts.max_speed_mps", 0.01, 100, "m/s"},
      {"carts.accel_mps2", 0.01, 100, "m/s²"},
      {"carts.decel_mps2", 0.01, 100, "m/s²"},
      {"carts.emergency_decel_mps2", 0.01, 100, "m/s²"},
      {"sumo.step_s", 1e-3, 10, "s"},
      {"sumo.tau_s", 1e-3, 10, "s"},
      {"sumo.sigma", 0, 1, ""},
      {"junctions.x_m", -1e7, 1e7, "m"},
      {"junctions.y_m", -1e7, 1e7, "m"},
      {"tracks.length_m", 0.1, 1e5, "m"},
      {"tracks.speed_limit_mps", 0.01, 100, "m/s"},
      {"tracks.capacity_carts", 1, 1e6, "carts"},
      {"stations.capacity_carts", 1, 1e6, "carts"},
      {"stations.time_s", 0, 86400, "s"},
      {"stations.servers", 1, 1000, "carts"},
      {"stations.window_s", 0, 1e6, "s"},
      {"demand.time_s", 0, 1e6, "s"},
      {"demand.bags_per_s", 0, 1000, "bags/s"},
      {"demand.initial_bags", 0, 1e7, "bags"},
      {"demand.flights.before_s", 0, 86400, "s"},
      {"demand.flights.departure_s", 0, 1e6, "s"},
      {"demand.flights.bags", 0, 1e6, "bags"},
      {"demand.flights.share", 0, 1e6, ""},
      {"demand.disturbance.bound", 0, 1000, "bags/s"},
      {"demand.disturbance.normalised_demand", 0, 100, ""},
      {"demand.disturbance.perturbation.energy", 0, 1e6, "(bags/s)²"},
      {"demand.disturbance.perturbation.steps", 0, kMaxRunSteps, "steps"},
      {"demand.disturbance.perturbation.seed", 0, 2147483647, ""},
      {"controller.horizon_steps", 1, 1000, "steps"},
      {"controller.ilp_iterations", 1, 100, ""},
      {"controller.time_limit_s", 1e-3, 86400, "s"},
      {"controller.control_every_steps", 1, kMaxRunSteps, "steps"},
      {"controller.mpc_every_steps", 1, kMaxRunSteps, "steps"},
      {"controller.u_max_carts_per_s", 1e-3, 1000, "carts/s"},
      {"controller.weights", 0, 1e6, ""},
      {"controller.weights.c_gamma", 1e-6, 1e6, ""},
      {"plant.gridlock_s", 1e-3, 1e6, "s"},
      {"kpi.warmup_s", 0, 1e6, "s"},
      {"kpi.period_s", 1e-3, 1e6, "s"},
      {"faults.time_s", 0, 1e6, "s"},
      {"faults.factor.capacity_drop", 0, 1, ""},
      {"faults.factor.demand_surge", 0, 1000, ""},
      {"faults.factor.controller_budget", 0, 86400, "s"},
      {"faults.factor", 0, 1e6, ""},
      {"calibration.seed", 0, 2147483647, ""},
      {"calibration.rate_carts_per_s", 1e-3, 1000, "carts/s"},
      {"calibration.capacity_carts", 1, 1e6, "carts"},
      {"calibration.jam_spacing_m", 0.01, 200, "m"},
      {"calibration.block_s", 0, 1000, "s"},
      {"calibration.travel_time.traversals", 0, 1e9, ""},
      {"calibration.travel_time.density_per_m", 0, 100, "carts/m"},
      {"calibration.travel_time.discharge_carts_per_s", 0, 1000, "carts/s"},
      {"calibration.travel_time.wave_speed_mps", 0, 1000, "m/s"},
      {"calibration.travel_time.bpr_alpha", 0, 1e6, ""},
      {"calibration.travel_time.bpr_beta", 0.5, 20, ""},
  };
  return kBounds;
}

const Bound& BoundOf(std::string_view entry) {
  for (const Bound& b : ScenarioBounds()) {
    if (entry == b.entry) return b;
  }
  BAGFLOW_ASSERT(false, "no bound for '{}'", entry);
  return ScenarioBounds().front();
}

namespace {

// Bounds read as the table writes them: whole numbers in full (1000000, 2147483647), others as %g.
std::string FormatLimit(double value) {
  if (std::abs(value) < 1e15 && value == std::floor(value)) return fmt::format("{:.0f}", value);
  return core::FormatNumber(value);
}

}  // namespace

std::string CheckBound(double value, const Bound& bound) {
  if (!std::isfinite(value)) return "must be finite";
  if (value >= bound.min && value <= bound.max) return "";
  const std::string unit = *bound.unit != '\0' ? std::string(" ") + bound.unit : "";
  return fmt::format("must be in [{}, {}]{}", FormatLimit(bound.min), FormatLimit(bound.max), unit);
}

}  // namespace bagflow::network
