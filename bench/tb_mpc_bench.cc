// Benches of the link-view MPCs on ch4-robust: median controller time per closed-loop step of
// TB-MPC (and, for comparison, MPC and TB-MPC with optimised base) on the flow plant under disturbance
// scenario V, N_h = 25, every LP warm-started.
#include <algorithm>
#include <memory>

#include "bench/bench.h"
#include "bench/benches.h"
#include "co_sim/engine.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "model/link_model.h"
#include "model/link_plant.h"
#include "mpc/link_heuristics.h"
#include "mpc/link_mpc.h"
#include "mpc/tube_mpc.h"
#include "network/scenario_loader.h"

namespace bagflow::bench {
namespace {

struct Ch4 {
  Ch4()
      : scenario(network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch4-robust.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::LinkModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)) {}
  int Steps() const { return static_cast<int>(scenario.time.duration_s / scenario.time.dt_s + 0.5); }
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::LinkModel model;
  model::DemandIndex demand;
};

BenchResult StepMedian(const Ch4& c, const std::string& name, model::Controller& mpc, int horizon,
                       int lp_rows, int lp_cols) {
  model::LinkPlant plant(c.model);
  const model::DisturbanceSequence disturbance = model::MakeDisturbance(c.scenario, c.demand, "V", c.Steps());
  std::vector<double> step_ms;
  int solves = 0, fallbacks = 0;
  mpc::LinkSoaController soa(c.model);
  co_sim::PlanSupervisor supervisor(mpc, soa);  // the engine's fallback
  for (int k = 0; k < c.Steps(); ++k) {
    const model::Forecast f = model::NominalForecast(c.scenario, c.demand, k, horizon);
    const co_sim::ControlStep& step = supervisor.Step(plant.Observe(), f);
    step_ms.push_back(step.solve_ms);
    solves += step.plan.info.iterations;
    fallbacks += step.plan.info.fallback ? 1 : 0;
    plant.Advance(f.demand[0] + disturbance.At(k, c.model.num_disturbances()), step.plan.inputs[0]);
  }
  return {name,
          Median(step_ms),
          "ms",
          {{"horizon", horizon},
           {"disturbance", "V"},
           {"steps", step_ms.size()},
           {"lp_solves", solves},
           {"fallbacks", fallbacks},
           {"lp_rows", lp_rows},
           {"lp_cols", lp_cols},
           {"p95_ms",
            [&] {
              std::vector<double> s = step_ms;
              std::sort(s.begin(), s.end());
              return s[std::min(s.size() - 1, static_cast<std::size_t>(0.95 * s.size()))];
            }()},
           {"max_ms", *std::max_element(step_ms.begin(), step_ms.end())}},
          ""};
}

}  // namespace

void RegisterTbMpcBenches(BenchList& benches) {
  benches.push_back(
      {"ch4.tb_mpc", [] {
         const Ch4 c;
         mpc::LinkTubeMpcOptions o = mpc::LinkTubeMpcOptions::FromSpec(c.scenario.controller, false);
         mpc::LinkTubeMpc tube(c.model, o);
         return std::vector<BenchResult>{StepMedian(c, "ch4.tb_mpc.step_ms_median", tube, o.mpc.horizon_steps,
                                                    tube.problem().num_rows(), tube.problem().num_cols())};
       }});
  benches.push_back({"ch4.tb_mpc_opt", [] {
                       const Ch4 c;
                       mpc::LinkTubeMpcOptions o =
                           mpc::LinkTubeMpcOptions::FromSpec(c.scenario.controller, true);
                       mpc::LinkTubeMpc tube(c.model, o);
                       return std::vector<BenchResult>{
                           StepMedian(c, "ch4.tb_mpc_opt.step_ms_median", tube, o.mpc.horizon_steps,
                                      tube.problem().num_rows(), tube.problem().num_cols())};
                     }});
  benches.push_back({"ch4.mpc", [] {
                       const Ch4 c;
                       const mpc::LinkMpcOptions o = mpc::LinkMpcOptions::FromSpec(c.scenario.controller);
                       mpc::LinkMpc mpc(c.model, o);
                       return std::vector<BenchResult>{StepMedian(c, "ch4.mpc.step_ms_median", mpc,
                                                                  o.horizon_steps, mpc.problem().num_rows(),
                                                                  mpc.problem().num_cols())};
                     }});
}

}  // namespace bagflow::bench
