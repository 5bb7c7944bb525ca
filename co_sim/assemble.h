#pragma once
/// \file
/// The controller side of one run, per view: which controllers a view has, and how one is built with its
/// fallback and stage cost. RunScenario (run.cc) builds the model and the plant and calls these; each view's
/// controllers live in their own file (assemble_node.cc, assemble_link.cc, assemble_vertical.cc).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "co_sim/costs.h"
#include "co_sim/run.h"
#include "model/controller.h"
#include "model/link_model.h"
#include "model/node_model.h"
#include "model/vertical_model.h"
#include "network/scenario.h"

namespace bagflow::co_sim {

/// What the engine needs from the controller side; the models are owned by RunScenario.
struct ControllerAssembly {
  std::unique_ptr<model::Controller> controller;
  std::unique_ptr<model::Controller> fallback;  ///< the engine's last resort after the shifted plan
  std::unique_ptr<StageCost> cost;
  std::optional<int> horizon;         ///< N_p, for MPCs
  std::optional<int> ilp_iterations;  ///< LP solves per step, for the node view's MPCs
  /// What the node view's MPCs minimise: "thesis" or "operator" (docs/lp-mpc.md, "Operator cost").
  std::optional<std::string> controller_cost;
};

std::vector<std::string> NodeControllerNames();
std::vector<std::string> LinkControllerNames();
std::vector<std::string> VerticalControllerNames();

/// Each builds `controller` (one of the view's names, already checked), its fallback and its stage cost.
ControllerAssembly AssembleNodeControllers(const network::Scenario& s, const model::NodeModel& m,
                                           const std::string& controller, const RunRequest& request);
ControllerAssembly AssembleLinkControllers(const network::Scenario& s, const model::LinkModel& m,
                                           const std::string& controller, const RunRequest& request);
ControllerAssembly AssembleVerticalControllers(const network::Scenario& s, const model::VerticalModel& m,
                                               const std::string& controller, const RunRequest& request);

}  // namespace bagflow::co_sim
