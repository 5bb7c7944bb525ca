// The link view's controllers (thesis ch. 4): SOA and static.
#include "co_sim/assemble.h"
#include "mpc/link_heuristics.h"

namespace bagflow::co_sim {
namespace {

std::unique_ptr<model::Controller> LinkHeuristic(const std::string& name, const model::LinkModel& m) {
  if (name == "soa") return std::make_unique<mpc::LinkSoaController>(m);
  if (name == "static") return std::make_unique<mpc::LinkStaticController>(m);
  return nullptr;
}

}  // namespace

std::vector<std::string> LinkControllerNames() { return {"soa", "static"}; }

ControllerAssembly AssembleLinkControllers(const network::Scenario& /*s*/, const model::LinkModel& m,
                                           const std::string& controller, const RunRequest& /*request*/) {
  ControllerAssembly a;
  a.controller = LinkHeuristic(controller, m);
  a.fallback = LinkHeuristic("soa", m);
  a.cost = std::make_unique<LinkStageCost>(m);
  return a;
}

}  // namespace bagflow::co_sim
