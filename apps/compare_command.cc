// `bagflow compare SCENARIO --plant flow --controllers soa,lp,ilp --horizons 2,4,6,8 [--ilp-iterations 2,4,6]
// [--disturbance d1,d2] [--seed N] --out DIR`: a thin layer over studies::RunCompare. The link
// view with several disturbances prints Table 4.61's layout instead of Table 2.2's.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "network/scenario_loader.h"
#include "studies/compare.h"

namespace bagflow::apps {

void RegisterCompareCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand(
      "compare",
      "run several controllers on the same plant and demand; print a Table 2.2 (link view with several "
      "disturbances: a Table 4.61) and write compare.csv");
  struct Args {
    std::string scenario;
    studies::CompareRequest request;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SCENARIO", args->scenario, "scenario YAML file")->required();
  cmd->add_option("--plant", args->request.plant, "flow or sumo (default: flow)");
  cmd->add_option("--controllers", args->request.controllers,
                  "comma-separated controllers, e.g. soa,lp,ilp,nlp (vertical view: vlp; link view: "
                  "mpc,tb-mpc,tb-mpc-opt)")
      ->delimiter(',')
      ->required();
  cmd->add_option("--horizons", args->request.horizons,
                  "comma-separated N_p of the MPCs (default: scenario's)")
      ->delimiter(',');
  cmd->add_option("--ilp-iterations", args->request.ilp_iterations,
                  "comma-separated LP solves per step of ILP-MPC (default: scenario's)")
      ->delimiter(',');
  cmd->add_option("--disturbance", args->request.disturbances,
                  "comma-separated disturbances (default: nominal)")
      ->delimiter(',');
  cmd->add_option("--seed", args->request.seed, "seed of every run")->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->request.out_dir, "output directory: compare.csv and one run per row")
      ->required();
  cmd->add_flag("--plots", args->request.plots, "draw each run's plots");
  cmd->callback([args, &result] {
    const network::Scenario scenario = network::LoadScenario(args->scenario);
    const std::vector<studies::CompareRow> rows = studies::RunCompare(scenario, args->request);
    const bool robust = studies::UsesRobustnessTable(scenario, args->request);
    fmt::print("{}\ncompare.csv: {}/compare.csv\n",
               robust ? studies::RobustnessTable(rows) : studies::CompareTable(rows), args->request.out_dir);
    std::fflush(stdout);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
