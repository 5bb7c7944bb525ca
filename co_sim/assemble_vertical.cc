// The vertical view's controllers (thesis ch. 3): the vertical-queue LP-MPC `vlp` and the two-level MPC +
// L2 feedback `two-level` (§3.5).
#include "co_sim/assemble.h"
#include "mpc/two_level.h"
#include "mpc/vertical_lp_mpc.h"

namespace bagflow::co_sim {

std::vector<std::string> VerticalControllerNames() { return {"vlp", "two-level"}; }

// The vertical view has no SOA: the engine's last-resort fallback (after the previous plan shifted) is
// VerticalHoldController, zero flows, always feasible there.
ControllerAssembly AssembleVerticalControllers(const network::Scenario& s, const model::VerticalModel& m,
                                               const std::string& controller, const RunRequest& request) {
  ControllerAssembly a;
  mpc::VerticalLpMpcOptions o = mpc::VerticalLpMpcOptions::FromSpec(s.controller);
  if (request.horizon_steps) o.horizon_steps = *request.horizon_steps;
  if (controller == "two-level") {
    mpc::TwoLevelOptions t;
    t.mpc = o;
    t.synthesis.c_gamma = o.weights.c_gamma;  // the scenario's c_γ (Table 3.1: 40)
    t.mpc_every_steps = s.controller.mpc_every_steps;
    a.controller = std::make_unique<mpc::TwoLevelController>(m, t);
  } else {
    a.controller = std::make_unique<mpc::VerticalLpMpc>(m, o);
  }
  a.horizon = o.horizon_steps;
  a.fallback = std::make_unique<mpc::VerticalHoldController>(m);
  a.cost = std::make_unique<VerticalStageCost>(m, o.weights);
  return a;
}

}  // namespace bagflow::co_sim
