// The link view's controllers (thesis ch. 4): SOA and static baselines; MPC (4.10) with terminal
// ingredients, TB-MPC and TB-MPC with optimised tube base (4.21) (mpc/link_mpc.h, mpc/tube_mpc.h). The
// fallback stays SOA.
#include "co_sim/assemble.h"
#include "mpc/link_heuristics.h"
#include "mpc/link_mpc.h"
#include "mpc/tube_mpc.h"

namespace bagflow::co_sim {
namespace {

std::unique_ptr<model::Controller> LinkHeuristic(const std::string& name, const model::LinkModel& m) {
  if (name == "soa") return std::make_unique<mpc::LinkSoaController>(m);
  if (name == "static") return std::make_unique<mpc::LinkStaticController>(m);
  return nullptr;
}

// The MPCs, with N_h and the time limit from the scenario's controller section (`--horizons` overrides N_h).
std::unique_ptr<model::Controller> LinkMpcController(const std::string& name, const network::Scenario& s,
                                                     const model::LinkModel& m, const RunRequest& request,
                                                     std::optional<int>* horizon) {
  if (name == "mpc") {
    mpc::LinkMpcOptions o = mpc::LinkMpcOptions::FromSpec(s.controller);
    if (request.horizon_steps) o.horizon_steps = *request.horizon_steps;
    *horizon = o.horizon_steps;
    return std::make_unique<mpc::LinkMpc>(m, o);
  }
  if (name == "tb-mpc" || name == "tb-mpc-opt") {
    mpc::LinkTubeMpcOptions o = mpc::LinkTubeMpcOptions::FromSpec(s.controller, name == "tb-mpc-opt");
    if (request.horizon_steps) o.mpc.horizon_steps = *request.horizon_steps;
    *horizon = o.mpc.horizon_steps;
    return std::make_unique<mpc::LinkTubeMpc>(m, o);
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> LinkControllerNames() { return {"soa", "static", "mpc", "tb-mpc", "tb-mpc-opt"}; }

ControllerAssembly AssembleLinkControllers(const network::Scenario& s, const model::LinkModel& m,
                                           const std::string& controller, const RunRequest& request) {
  ControllerAssembly a;
  a.controller = LinkHeuristic(controller, m);
  if (!a.controller) a.controller = LinkMpcController(controller, s, m, request, &a.horizon);
  a.fallback = LinkHeuristic("soa", m);
  a.cost = std::make_unique<LinkStageCost>(m);
  return a;
}

}  // namespace bagflow::co_sim
