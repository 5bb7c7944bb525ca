#pragma once
/// \file
/// One closed-loop run from a scenario file: builds the view's model, plant and controller, runs the engine
/// and writes the run directory (docs/outputs.md). `bagflow run` is a thin layer over RunScenario.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "co_sim/run_result.h"
#include "model/controller.h"
#include "model/plant.h"
#include "network/scenario.h"
#include "network/scenario_overrides.h"

namespace bagflow::co_sim {

struct RunRequest {
  std::string plant;       ///< "flow" or "sumo"; "" = the scenario's plant section
  std::string controller;  ///< "" = the scenario's controller section
  std::string out_dir;     ///< "" = runs/<scenario>-<plant>-<controller>
  int seed = 1;
  std::string disturbance = "nominal";
  std::optional<int> horizon_steps;   ///< overrides the scenario's N_p
  std::optional<int> ilp_iterations;  ///< overrides the scenario's LP solves per step
  /// Demand, fleet and capacities scaled (network/scenario_overrides.h); applied to the scenario before
  /// anything else, echoed in summary.json's options when any differs from 1.
  network::ScenarioOverrides overrides;
  /// SUMO's own outputs for a SUMO run, besides the scenario's `sumo.outputs` (docs/sumo-export.md,
  /// "SUMO's own outputs"); ignored, with a warning, on the flow plant.
  std::vector<std::string> sumo_outputs;
  bool plots = true;
  bool progress = false;
  /// Asked after every step; true ends the run there, its outputs written with status interrupted.
  std::function<bool()> interrupted;
  /// Wrap the assembled plant and controller before the run (empty: none): how tests inject faults — a
  /// plant whose SUMO refuses a command, a controller whose solver fails — into a whole run.
  std::function<std::unique_ptr<model::Plant>(std::unique_ptr<model::Plant>)> wrap_plant;
  std::function<std::unique_ptr<model::Controller>(std::unique_ptr<model::Controller>)> wrap_controller;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// Controllers available in a view (for messages and `bagflow run --help`).
std::vector<std::string> ControllersForView(network::View view);

/// Runs `scenario` as requested and writes the run directory (when `out_dir` is not empty after defaults).
/// Throws core::InputError for a controller or plant the scenario's view does not have (naming what it has),
/// core::RuntimeError when the outputs cannot be written. An internal error (core::InternalError) propagates
/// after the run so far is written with status failed.
RunResult RunScenario(const network::Scenario& scenario, const RunRequest& request, std::string* run_dir);

/// The KPI table printed by `bagflow run`.
std::string KpiTable(const RunResult& result);

}  // namespace bagflow::co_sim
