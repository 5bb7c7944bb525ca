#pragma once
/// \file
/// The event-driven co-simulation engine (SPEC §8, C16): couples any Plant with any Controller, feeds demand
/// (nominal + disturbance; the controller sees only the nominal forecast), applies faults, falls back when
/// the controller fails, detects gridlock, and accounts the KPIs of SPEC §9 into a RunResult.

#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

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
};

/// Everything the engine couples. The scenario, graph and demand index must outlive the call.
struct EngineParts {
  const network::Scenario* scenario = nullptr;
  const network::NetworkGraph* graph = nullptr;
  const model::DemandIndex* demand = nullptr;
  model::Plant* plant = nullptr;
  model::Controller* controller = nullptr;
  model::Controller* fallback = nullptr;  ///< SOA of the same view, used when the controller fails
  const StageCost* cost = nullptr;        ///< null: closed_loop_cost is null
};

/// Runs the scenario's duration (or until gridlock) and returns the result; `result.options` and the names
/// are filled by the caller.
RunResult RunEngine(const EngineParts& parts, const EngineOptions& options);

}  // namespace bagflow::co_sim
