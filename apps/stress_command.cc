// `bagflow stress SCENARIO --controllers a,b --demand-factors 0.5:2.0:0.1 [--fleet-factors …] --plant
// flow|sumo --out DIR [--jobs N]` (docs/stress.md): capacity curves, each point a `bagflow run` child of
// this same executable. SIGINT or SIGTERM stops the children cleanly; the files are written for the runs
// that finished (exit 130). The study lives in studies/stress.h; this file maps the command line onto it.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "apps/interrupt.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "studies/stress.h"

namespace bagflow::apps {

void RegisterStressCommand(CLI::App& app, CommandResult& result) {
  struct Args {
    studies::StressRequest request;
    std::string controllers, demand_factors = "0.5:2.0:0.1", fleet_factors;
    bool no_resume = false, no_plots = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "stress",
      "capacity curves: each controller under scaled demand (and fleet), one bagflow run per point, "
      "N at a time; prints each controller's capacity, saturation throughput and fleet");
  cmd->add_option("SCENARIO", args->request.scenario_path, "scenario YAML file")->required();
  cmd->add_option("--controllers", args->controllers, "controllers, comma-separated")->required();
  cmd->add_option("--demand-factors", args->demand_factors, "a:b:step or a list: the demand curve")
      ->capture_default_str();
  cmd->add_option("--fleet-factors", args->fleet_factors,
                  "a:b:step or a list: the fleet curve (default none)");
  cmd->add_option("--fleet-demand-factor", args->request.fleet_demand_factor,
                  "the demand factor of the fleet curve")
      ->capture_default_str();
  cmd->add_option("--plant", args->request.plant, "flow or sumo")->capture_default_str();
  cmd->add_option("--disturbance", args->request.disturbance, "nominal, I … VII")->capture_default_str();
  cmd->add_option("--seed", args->request.seed, "seed of every run")->capture_default_str();
  cmd->add_option("--out", args->request.out_dir, "output directory (runs in DIR/runs/)")->required();
  cmd->add_option("--jobs", args->request.jobs, "runs at a time")->capture_default_str();
  cmd->add_flag("--no-resume", args->no_resume, "run again what DIR/runs already holds");
  cmd->add_flag("--no-plots", args->no_plots, "do not draw the plots");
  cmd->callback([args, &result] {
    studies::StressRequest request = args->request;
    for (std::size_t start = 0; start <= args->controllers.size();) {
      const std::size_t comma = std::min(args->controllers.find(',', start), args->controllers.size());
      if (comma > start) request.controllers.push_back(args->controllers.substr(start, comma - start));
      start = comma + 1;
    }
    request.demand_factors = studies::ParseFactors(args->demand_factors, "--demand-factors");
    if (!args->fleet_factors.empty())
      request.fleet_factors = studies::ParseFactors(args->fleet_factors, "--fleet-factors");
    request.resume = !args->no_resume;
    request.plots = !args->no_plots;
    request.bagflow_program = std::filesystem::read_symlink("/proc/self/exe").string();
    if (const std::string error = request.Validate(); !error.empty())
      throw core::InputError("bagflow stress", error);
    const network::Scenario scenario = network::LoadScenario(request.scenario_path);
    const InterruptGuard guard;
    request.stop_requested = &InterruptGuard::Interrupted;
    const studies::StressResult study = studies::RunStress(scenario, request);
    fmt::print("{}", studies::CapacityTable(scenario, request.plant, study.capacities));
    if (study.failed > 0) fmt::print("{} runs failed (see {}/runs.csv)\n", study.failed, request.out_dir);
    for (const std::string& file : study.files) fmt::print("{}\n", file);
    std::fflush(stdout);
    result.exit_code = study.interrupted ? kInterruptedExitCode : 0;
  });
}

}  // namespace bagflow::apps
