#pragma once
/// \file
/// The event-driven co-simulation engine: couples any Plant with any Controller, feeds demand
/// (nominal + disturbance; the controller sees only the nominal forecast), applies faults, falls back when
/// the controller fails (PlanSupervisor), detects gridlock, and accounts the KPIs into a RunResult
/// (docs/engine.md, docs/outputs.md).

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "co_sim/predictions.h"
#include "co_sim/run_result.h"
#include "model/controller.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "model/plant.h"
#include "network/network_graph.h"
#include "network/scenario.h"

namespace bagflow::co_sim {

/// The stage cost of a view on the realised trajectory: cost of step k given the state after it and the
/// realised inputs during it.
class StageCost {
 public:
  virtual ~StageCost() = default;
  virtual double Cost(int step, const model::Observation& after,
                      const Eigen::VectorXd& realised_inputs) const = 0;
};

struct EngineOptions {
  int seed = 1;
  int horizon_steps = 1;  ///< forecast length given to the controller
  model::DisturbanceSequence disturbance;
  /// Progress on stderr (only when it is a terminal).
  bool progress = false;
  /// Asked after every recorded step; true ends the run there with status interrupted (e.g. on SIGINT).
  /// Empty: never.
  std::function<bool()> interrupted;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// Everything the engine couples. The scenario, graph and demand index must outlive the call.
struct EngineParts {
  const network::Scenario* scenario = nullptr;
  const network::NetworkGraph* graph = nullptr;
  const model::DemandIndex* demand = nullptr;
  model::Plant* plant = nullptr;
  model::Controller* controller = nullptr;
  model::Controller* fallback = nullptr;  ///< the view's baseline (SOA; vertical: zero flows)
  const StageCost* cost = nullptr;        ///< null: closed_loop_cost is null
  /// Null: no predictions are recorded (a controller without a plan, docs/diagnostics.md).
  const PredictionModel* predictions = nullptr;
};

/// Runs the scenario's duration (or until gridlock, or until `options.interrupted`) and returns the result;
/// `result.options` and the names are filled by the caller. Throws core::InputError when
/// `options.Validate()` fails. A bug — an assertion, or anything the controller throws other than
/// core::RuntimeError — ends the run with core::InternalError; `*partial` (when given) then holds the run so
/// far, with status kFailed.
RunResult RunEngine(const EngineParts& parts, const EngineOptions& options, RunResult* partial = nullptr);

/// One control step as the engine takes it.
struct ControlStep {
  model::ControlPlan plan;  ///< the plan applied from this step on (the controller's or the fallback)
  double solve_ms = 0.0;    ///< wall time of the controller's Plan
  std::string failure;      ///< why the controller's plan was replaced ("" when it was not)
};

/// The engine's control step with its one fallback (docs/engine.md, "Fallbacks"): the controller plans; a
/// plan it cannot apply (a status other than ok or optimal, no inputs, a core::RuntimeError, a budget
/// exceeded) is replaced by the plan in force shifted to this step, when that still covers this step and
/// the next, else by the baseline's; the controller then sees the replacement (Controller::OnFallback). It
/// keeps the plan in force. The engine runs one; so can closed loops run by hand (tests, benches, studies).
class PlanSupervisor {
 public:
  /// Both must outlive the supervisor.
  PlanSupervisor(model::Controller& controller, model::Controller& baseline);

  /// The control step at `observation.step`; a plan whose solve took longer than `budget_s` is replaced
  /// too. Throws core::InternalError, naming the controller and the step, for anything the controller
  /// throws other than core::RuntimeError.
  /// The result stays valid until the next Step.
  const ControlStep& Step(const model::Observation& observation, const model::Forecast& forecast,
                          double budget_s = std::numeric_limits<double>::infinity());

  /// The plan applied since the last Step (no inputs before the first).
  const model::ControlPlan& in_force() const { return last_.plan; }

 private:
  model::ControlPlan Fallback(const model::Observation& observation, const model::Forecast& forecast);

  model::Controller& controller_;
  model::Controller& baseline_;
  ControlStep last_;  ///< the last step; its plan is the plan in force
};

}  // namespace bagflow::co_sim
