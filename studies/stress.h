#pragma once
/// \file
/// Capacity curves (`bagflow stress`, docs/stress.md): one scenario under several controllers, its demand
/// scaled by a range of factors (and, for the fleet curve, its fleet by another), each combination one
/// `bagflow run` child of the run pool (studies/run_pool.h) with `--demand-factor` / `--fleet-factor`. Per
/// run the on-time share, loss, throughput and delay; per controller its capacity — the demand factor at
/// which the on-time share first drops below 95 % of its value at the smallest factor — its saturation
/// throughput and the smallest fleet reaching 95 % of its best on-time share. Files: stress.csv,
/// capacity.csv, runs.csv and the plots (docs/outputs.md, "bagflow stress").

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "network/scenario.h"
#include "studies/run_pool.h"

namespace bagflow::studies {

/// The factors of "a:b:step" (a, a + step, … up to b within 1e-9, each rounded to 1e-9) or of a
/// comma-separated list. Throws core::InputError naming `flag` and the text for anything else, a step ≤ 0,
/// b < a, a factor ≤ 0 or more than 1000 factors.
std::vector<double> ParseFactors(const std::string& text, const std::string& flag);

struct StressRequest {
  std::string scenario_path;  ///< the scenario file; every child loads it
  std::string plant = "flow";
  std::vector<std::string> controllers;
  std::vector<double> demand_factors;  ///< the demand curve; ascending
  std::vector<double> fleet_factors;   ///< the fleet curve (empty: none), at `fleet_demand_factor`
  double fleet_demand_factor = 1.0;
  std::string disturbance = "nominal";
  int seed = 1;
  std::string out_dir;
  std::string bagflow_program;  ///< the `bagflow` executable the children run
  int jobs = 2;
  bool resume = true;
  bool plots = true;
  std::function<bool()> stop_requested;  ///< SIGINT/SIGTERM: no new runs, children stopped
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// One run of the study, as stress.csv has it.
struct StressPoint {
  std::string controller;
  std::string curve;  ///< "demand" or "fleet"
  double demand_factor = 1.0;
  double fleet_factor = 1.0;
  int fleet = 0;  ///< carts
  PoolRunRecord record;
  /// From the run's summary and timeseries (empty when the run left none):
  std::optional<double> on_time_share, loss_share, throughput_bags_per_h;
  /// Mean wait of a bag at its loading station before a cart takes it, by Little's law: ∫ Σ_o bag[o] dt over
  /// the run / bags_total (docs/stress.md, "Delay"); the same on both plants.
  std::optional<double> delay_s;
  std::optional<double> system_time_mean_s;  ///< mean arrival → delivery of the delivered bags
};

/// Per controller, from its points.
struct StressCapacity {
  std::string controller;
  double reference_demand_factor = 0.0;  ///< the smallest demand factor
  std::optional<double> reference_on_time_share = std::nullopt;
  /// The first demand factor whose on-time share is below 95 % of the reference; nullopt: none in the range.
  std::optional<double> capacity_demand_factor = std::nullopt;
  /// The same by linear interpolation between that factor and the one before.
  std::optional<double> capacity_interpolated = std::nullopt;
  std::optional<double> saturation_throughput_bags_per_h =
      std::nullopt;  ///< the highest throughput on the demand curve
  std::optional<double> saturation_demand_factor = std::nullopt;  ///< where it is reached
  /// The fleet curve: the smallest fleet (carts) whose on-time share reaches 95 % of the curve's best.
  std::optional<int> fleet_95 = std::nullopt;
  std::optional<double> fleet_best_on_time_share = std::nullopt;
};

struct StressResult {
  std::vector<StressPoint> points;  ///< controllers × demand factors, then controllers × fleet factors
  std::vector<StressCapacity> capacities;
  std::vector<std::string> files;  ///< stress.csv, capacity.csv, runs.csv, the plots
  bool interrupted = false;        ///< the pool was stopped before every run finished
  int failed = 0;                  ///< runs failed
};

/// The points of `request` (one per run, with its name and argument vector in `record` / `Runs`).
std::vector<StressPoint> StressPoints(const network::Scenario& scenario, const StressRequest& request);
/// The capacities of `points` (pure: for tests).
std::vector<StressCapacity> StressCapacities(const std::vector<StressPoint>& points);
/// stress.csv and capacity.csv (docs/outputs.md).
std::string StressCsv(const network::Scenario& scenario, const std::string& plant,
                      const std::vector<StressPoint>& points);
std::string CapacityCsv(const network::Scenario& scenario, const std::string& plant,
                        const std::vector<StressCapacity>& capacities);
/// The table `bagflow stress` prints: per controller its capacity, saturation throughput and fleet.
std::string CapacityTable(const network::Scenario& scenario, const std::string& plant,
                          const std::vector<StressCapacity>& capacities);

/// Runs the study: validates, builds the runs, runs them in the pool, reads them, writes the files.
/// Throws core::InputError for an invalid request, a factor the scenario cannot take (a fleet that does
/// not fit its stacks, a manifest to scale) or a controller the view lacks; failed runs are recorded.
StressResult RunStress(const network::Scenario& scenario, const StressRequest& request);

}  // namespace bagflow::studies
