// `bagflow run [SCENARIO] [--plant sumo|flow] [--controller …] [--out DIR] [--seed N] [--demand-factor F]
// [--fleet-factor F] [--capacity-factor F] [--set PATH=VALUE …]`. SIGINT or SIGTERM during the run ends it
// after the current step, its outputs written with status interrupted (exit 130).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "apps/interrupt.h"
#include "co_sim/run.h"
#include "network/scenario_loader.h"

namespace bagflow::apps {

void RegisterRunCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("run", "run one closed-loop simulation and print its KPI table");
  struct Args {
    std::optional<std::string> calibration;
    std::string scenario = "scenarios/terminal.yaml";
    co_sim::RunRequest request;
    std::vector<std::string> settings;
    std::optional<double> warmup_s;
    bool no_plots = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SCENARIO", args->scenario, "scenario YAML file (default: the reference terminal)");
  cmd->add_option("--plant", args->request.plant, "sumo or flow (default: the scenario's plant)");
  cmd->add_option("--controller", args->request.controller, "controller name (default: the scenario's)");
  AddTextOption(cmd, "--out", &args->request.out_dir,
                "run directory (default: runs/<scenario>-<plant>-<controller>)");
  AddIntOption(cmd, "--seed", &args->request.seed, kSeedRange, "seed of every random draw of the run");
  cmd->add_option("--disturbance", args->request.disturbance,
                  "nominal, I … VII, perturbed (as the scenario has)");
  AddIntOption(cmd, "--horizon", &args->request.horizon_steps, IntRangeOf("controller.horizon_steps"),
               "prediction horizon N_p in steps (MPCs; default: the scenario's)");
  AddIntOption(cmd, "--ilp-iterations", &args->request.ilp_iterations,
               IntRangeOf("controller.ilp_iterations"),
               "LP solves per step (ILP-MPC; default: the scenario's)");
  AddNumberOption(cmd, "--demand-factor", &args->request.overrides.demand_factor, {1e-3, 1e3},
                  "every demand rate and initial bag count x this (docs/stress.md)");
  AddNumberOption(cmd, "--fleet-factor", &args->request.overrides.fleet_factor, {1e-3, 1e3},
                  "the fleet x this, shared over the stations' initial carts");
  AddNumberOption(cmd, "--capacity-factor", &args->request.overrides.capacity_factor, {1e-3, 1e3},
                  "every track's capacity and u_max x this");
  AddNameListOption(cmd, "--sumo-output", &args->request.sumo_outputs,
                    "SUMO's own outputs into the run's sumo/ directory: tripinfo, fcd, summary, stops, "
                    "detectors (comma-separated)");
  cmd->add_option("--set", args->settings,
                  "PATH=VALUE: set any scenario field before validation, e.g. demand.poisson=true "
                  "(repeatable; docs/scenario-format.md)")
      ->allow_extra_args(false);
  AddNumberOption(
      cmd, "--warmup-s", &args->warmup_s, NumberRangeOf("kpi.warmup_s"),
      "KPI warm-up: the after-warm-up KPIs count deliveries from this time on (sets kpi.warmup_s; "
      "docs/outputs.md)");
  AddCalibrationOption(cmd, &args->calibration);
  cmd->add_flag("--no-plots", args->no_plots, "do not draw the plots");
  cmd->callback([args, &result] {
    co_sim::RunRequest request = args->request;
    request.plots = !args->no_plots;
    request.progress = isatty(fileno(stderr)) != 0;
    std::vector<network::ScenarioSetting> settings;
    for (const std::string& text : args->settings) settings.push_back(network::ParseSetting(text, "--set"));
    if (args->warmup_s) settings.push_back({"kpi.warmup_s", fmt::format("{}", *args->warmup_s)});
    const network::Scenario scenario = network::LoadScenario(args->scenario, args->calibration, settings);
    std::string dir;
    const InterruptGuard guard;
    request.interrupted = &InterruptGuard::Interrupted;
    const co_sim::RunResult run = co_sim::RunScenario(scenario, request, &dir);
    const bool interrupted = run.status == co_sim::RunStatus::kInterrupted;
    fmt::print("{}{}run directory: {}\n", co_sim::KpiTable(run), interrupted ? "interrupted\n" : "", dir);
    std::fflush(stdout);
    result.exit_code = interrupted ? kInterruptedExitCode : 0;
  });
}

}  // namespace bagflow::apps
