// Benches of LP-MPC and ILP-MPC on ch2-integrated: median controller time per closed-loop step on
// the flow plant, its growth with N_p, and warm against cold re-solves.
#include <memory>

#include "bench/bench.h"
#include "bench/benches.h"
#include "co_sim/engine.h"
#include "model/demand.h"
#include "model/node_model.h"
#include "model/node_plant.h"
#include "mpc/node_heuristics.h"
#include "mpc/node_lp_mpc.h"
#include "mpc/node_nlp_mpc.h"
#include "network/scenario_loader.h"

namespace bagflow::bench {
namespace {

struct Ch2 {
  Ch2()
      : scenario(network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch2-integrated.yaml")),
        graph(network::NetworkGraph::Build(scenario)),
        model(model::NodeModel::Build(scenario, graph)),
        demand(model::DemandIndex::Build(scenario, graph)) {}
  network::Scenario scenario;
  network::NetworkGraph graph;
  model::NodeModel model;
  model::DemandIndex demand;
};

struct LoopTimes {
  std::vector<double> step_ms;
  int solves = 0, fallbacks = 0;
};

// The controller in closed loop on the flow plant for the scenario's duration; the wall time of each Plan.
LoopTimes ClosedLoop(const Ch2& c, model::Controller& mpc, int horizon_steps) {
  model::NodePlant plant(c.model);
  const int steps = static_cast<int>(c.scenario.time.duration_s / c.scenario.time.dt_s + 0.5);
  mpc::NodeSoaController soa(c.model);
  co_sim::PlanSupervisor supervisor(mpc, soa);  // the engine's fallback
  LoopTimes t;
  for (int k = 0; k < steps; ++k) {
    const model::Forecast f = model::NominalForecast(c.scenario, c.demand, k, horizon_steps);
    const co_sim::ControlStep& step = supervisor.Step(plant.Observe(), f);
    t.step_ms.push_back(step.solve_ms);
    t.solves += step.plan.info.iterations;
    t.fallbacks += step.plan.info.fallback ? 1 : 0;
    plant.Step(step.plan.inputs[0], f.demand[0]);
  }
  return t;
}

LoopTimes ClosedLoop(const Ch2& c, const mpc::NodeLpMpcOptions& options) {
  mpc::NodeLpMpc mpc(c.model, options);
  return ClosedLoop(c, mpc, options.horizon_steps);
}

mpc::NodeLpMpcOptions Options(int horizon, int iterations, bool warm = true) {
  mpc::NodeLpMpcOptions o;
  o.horizon_steps = horizon;
  o.ilp_iterations = iterations;
  o.lp_warm_start = warm;
  return o;
}

BenchResult StepMedian(const Ch2& c, const std::string& name, int horizon, int iterations) {
  const LoopTimes t = ClosedLoop(c, Options(horizon, iterations));
  const mpc::NodeLpMpc probe(c.model, Options(horizon, iterations));
  return {name,
          Median(t.step_ms),
          "ms",
          {{"horizon", horizon},
           {"ilp_iterations", iterations},
           {"steps", t.step_ms.size()},
           {"lp_solves", t.solves},
           {"fallbacks", t.fallbacks},
           {"lp_rows", probe.problem().num_rows()},
           {"lp_cols", probe.problem().num_cols()},
           {"max_ms", *std::max_element(t.step_ms.begin(), t.step_ms.end())}},
          ""};
}

BenchResult WarmOverCold(const Ch2& c) {
  const LoopTimes warm = ClosedLoop(c, Options(8, 1, true));
  const LoopTimes cold = ClosedLoop(c, Options(8, 1, false));
  const double w = Median(warm.step_ms), k = Median(cold.step_ms);
  return {"ch2.lp_mpc.np8.warm_over_cold",
          k > 0.0 ? w / k : 0.0,
          "ratio",
          {{"warm_median_ms", w}, {"cold_median_ms", k}},
          ""};
}

// NLP-MPC from the ILP-MPC plan (the default 3 LP solves); `solves` counts LP solves plus Ipopt
// iterations, `fallbacks` include the steps whose NLP solve failed (the LP plan was applied).
BenchResult NlpStepMedian(const Ch2& c, int horizon) {
  mpc::NodeNlpMpcOptions o;
  o.lp.horizon_steps = horizon;
  mpc::NodeNlpMpc mpc(c.model, o);
  const LoopTimes t = ClosedLoop(c, mpc, horizon);
  return {fmt::format("ch2.nlp_mpc.np{}.step_ms_median", horizon),
          Median(t.step_ms),
          "ms",
          {{"horizon", horizon},
           {"ilp_iterations", o.lp.ilp_iterations},
           {"nlp_iteration_limit", o.nlp_iteration_limit},
           {"steps", t.step_ms.size()},
           {"lp_solves_plus_nlp_iterations", t.solves},
           {"fallbacks", t.fallbacks},
           {"max_ms", *std::max_element(t.step_ms.begin(), t.step_ms.end())}},
          ""};
}

}  // namespace

void RegisterLpMpcBenches(BenchList& benches) {
  benches.push_back({"ch2.lp_mpc", [] {
                       const Ch2 c;
                       std::vector<BenchResult> r;
                       for (int n : {2, 4, 8, 16, 32})
                         r.push_back(StepMedian(c, fmt::format("ch2.lp_mpc.np{}.step_ms_median", n), n, 1));
                       r.push_back(WarmOverCold(c));
                       return r;
                     }});
  benches.push_back({"ch2.ilp6_mpc", [] {
                       const Ch2 c;
                       return std::vector<BenchResult>{
                           StepMedian(c, "ch2.ilp6_mpc.np8.step_ms_median", 8, 6)};
                     }});
  benches.push_back({"ch2.nlp_mpc", [] {
                       const Ch2 c;
                       return std::vector<BenchResult>{NlpStepMedian(c, 6)};
                     }});
}

}  // namespace bagflow::bench
