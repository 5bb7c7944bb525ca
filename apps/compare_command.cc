// `bagflow compare SCENARIO --plant flow --controllers soa,lp,ilp --horizons 2,4,6,8 [--ilp-iterations 2,4,6]
// [--disturbance d1,d2] [--seed N] --out DIR`: a thin layer over studies::RunCompare. The link
// view with several disturbances prints Table 4.61's layout instead of Table 2.2's.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "apps/interrupt.h"
#include "network/scenario_loader.h"
#include "studies/compare.h"

namespace bagflow::apps {

void RegisterCompareCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand(
      "compare",
      "run several controllers on the same plant and demand; print a Table 2.2 (link view with several "
      "disturbances: a Table 4.61) and write compare.csv");
  struct Args {
    std::optional<std::string> calibration;
    std::string scenario;
    studies::CompareRequest request;
    std::optional<double> warmup_s;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SCENARIO", args->scenario, "scenario YAML file")->required();
  cmd->add_option("--plant", args->request.plant, "flow or sumo (default: flow)");
  AddNameListOption(cmd, "--controllers", &args->request.controllers,
                    "comma-separated controllers, e.g. soa,lp,ilp,nlp (vertical view: vlp; link view: "
                    "mpc,tb-mpc,tb-mpc-opt)")
      ->required();
  AddIntListOption(cmd, "--horizons", &args->request.horizons, IntRangeOf("controller.horizon_steps"),
                   "comma-separated N_p of the MPCs (default: scenario's)");
  AddIntListOption(cmd, "--ilp-iterations", &args->request.ilp_iterations,
                   IntRangeOf("controller.ilp_iterations"),
                   "comma-separated LP solves per step of ILP-MPC (default: scenario's)");
  AddNameListOption(cmd, "--disturbance", &args->request.disturbances,
                    "comma-separated disturbances (default: nominal)");
  AddIntOption(cmd, "--seed", &args->request.seed, kSeedRange, "seed of every run");
  AddTextOption(cmd, "--out", &args->request.out_dir, "output directory: compare.csv and one run per row")
      ->required();
  AddNumberOption(cmd, "--warmup-s", &args->warmup_s, NumberRangeOf("kpi.warmup_s"),
                  "KPI warm-up of every run (sets kpi.warmup_s; docs/outputs.md)");
  AddCalibrationOption(cmd, &args->calibration);
  cmd->add_flag("--plots", args->request.plots, "draw each run's plots");
  cmd->callback([args, &result] {
    std::vector<network::ScenarioSetting> settings;
    if (args->warmup_s) settings.push_back({"kpi.warmup_s", fmt::format("{}", *args->warmup_s)});
    const network::Scenario scenario = network::LoadScenario(args->scenario, args->calibration, settings);
    studies::CompareRequest request = args->request;
    const InterruptGuard guard;
    request.interrupted = &InterruptGuard::Interrupted;
    const std::vector<studies::CompareRow> rows = studies::RunCompare(scenario, request);
    const bool robust = studies::UsesRobustnessTable(scenario, request);
    const bool interrupted = studies::Interrupted(rows);
    fmt::print("{}\n{}compare.csv: {}/compare.csv\n",
               robust ? studies::RobustnessTable(rows) : studies::CompareTable(rows),
               interrupted ? "interrupted: the rows run so far\n" : "", request.out_dir);
    std::fflush(stdout);
    result.exit_code = interrupted ? kInterruptedExitCode : 0;
  });
}

}  // namespace bagflow::apps
