// The node view's controllers (thesis ch. 2): SOA, static, LP-MPC, ILP-MPC, NLP-MPC.
#include "co_sim/assemble.h"
#include "mpc/node_heuristics.h"
#include "mpc/node_lp_mpc.h"
#include "mpc/node_nlp_mpc.h"

namespace bagflow::co_sim {
namespace {

bool IsNodeMpc(const std::string& name) { return name == "lp" || name == "ilp" || name == "nlp"; }

// LP-MPC / ILP-MPC options (for `nlp`: of its starting LP-MPC): the scenario's controller section, then the
// request's overrides; `lp` is always one LP solve per step.
mpc::NodeLpMpcOptions NodeMpcOptions(const network::Scenario& s, const std::string& name,
                                     const RunRequest& request) {
  mpc::NodeLpMpcOptions o = mpc::NodeLpMpcOptions::FromSpec(s.controller);
  if (request.horizon_steps) o.horizon_steps = *request.horizon_steps;
  if (request.ilp_iterations) o.ilp_iterations = *request.ilp_iterations;
  if (name == "lp") o.ilp_iterations = 1;
  return o;
}

std::unique_ptr<model::Controller> NodeHeuristic(const std::string& name, const model::NodeModel& m) {
  if (name == "soa") return std::make_unique<mpc::NodeSoaController>(m);
  if (name == "static") return std::make_unique<mpc::NodeStaticController>(m);
  return nullptr;
}

}  // namespace

std::vector<std::string> NodeControllerNames() { return {"soa", "static", "lp", "ilp", "nlp"}; }

ControllerAssembly AssembleNodeControllers(const network::Scenario& s, const model::NodeModel& m,
                                           const std::string& controller, const RunRequest& request) {
  ControllerAssembly a;
  if (IsNodeMpc(controller)) {
    const mpc::NodeLpMpcOptions o = NodeMpcOptions(s, controller, request);
    if (controller == "nlp") {
      mpc::NodeNlpMpcOptions nlp;
      nlp.lp = o;
      a.controller = std::make_unique<mpc::NodeNlpMpc>(m, nlp);
    } else {
      a.controller = std::make_unique<mpc::NodeLpMpc>(m, o);
    }
    a.horizon = o.horizon_steps;
    a.ilp_iterations = o.ilp_iterations;
    a.controller_cost = network::ToString(s.controller.node_cost);
  } else {
    a.controller = NodeHeuristic(controller, m);
  }
  a.fallback = NodeHeuristic("soa", m);
  a.cost = std::make_unique<NodeStageCost>(m);
  return a;
}

}  // namespace bagflow::co_sim
