// Benches of the flow plants with the heuristic baselines: wall time per closed-loop step.
#include <chrono>

#include "bench/bench.h"
#include "bench/benches.h"
#include "co_sim/run.h"
#include "network/scenario_loader.h"

namespace bagflow::bench {
namespace {

// One whole flow-plant run; the figure is its wall time per simulated step.
BenchResult FlowRun(const std::string& name, const std::string& scenario_file,
                    const std::string& controller) {
  const network::Scenario s =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/" + scenario_file);
  co_sim::RunRequest request;
  request.plant = "flow";
  request.controller = controller;
  request.out_dir = std::string(BAGFLOW_BINARY_DIR) + "/bench-out/" + name;
  request.plots = false;
  const auto start = std::chrono::steady_clock::now();
  const co_sim::RunResult r = co_sim::RunScenario(s, request, nullptr);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double steps = r.timeseries.rows.empty() ? 1.0 : double(r.timeseries.rows.size() - 1);
  return {name, ms / steps, "ms", {{"steps", steps}, {"run_ms", ms}, {"controller", controller}}, ""};
}

}  // namespace

void RegisterPlantBenches(BenchList& benches) {
  benches.push_back({"ch2.flow", [] {
                       return std::vector<BenchResult>{
                           FlowRun("ch2.flow.soa.step_ms", "ch2-integrated.yaml", "soa"),
                           FlowRun("ch2.flow.static.step_ms", "ch2-integrated.yaml", "static")};
                     }});
  benches.push_back(
      {"ch4.flow",
       [] { return std::vector<BenchResult>{FlowRun("ch4.flow.soa.step_ms", "ch4-robust.yaml", "soa")}; }});
}

}  // namespace bagflow::bench
