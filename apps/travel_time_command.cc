// `bagflow travel-time SCENARIO [--out DIR] [--seed N] [--bins N] [--controller C]` (
// docs/travel-time.md): runs the scenario on the SUMO plant under a stress ramp and compares the measured
// track traversal times with free flow and the thesis' queue-dependent travel time. The study lives in
// studies/travel_time.h; this file maps the command line onto it.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "studies/travel_time.h"

namespace bagflow::apps {

void RegisterTravelTimeCommand(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario;
    studies::TravelTimeRequest request;
    bool no_plots = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "travel-time",
      "validate travel-time models against SUMO: run a stress ramp on the SUMO plant and compare measured "
      "track traversal times with free flow and the thesis' k_l by occupancy; prints the error table");
  cmd->add_option("SCENARIO", args->scenario, "scenario YAML file (a view the SUMO plant has)")->required();
  cmd->add_option("--out", args->request.out_dir,
                  "output directory: travel_time.csv, plots, and the SUMO run in DIR/run "
                  "(default: runs/<scenario>-travel-time)");
  AddIntOption(cmd, "--seed", &args->request.seed, kSeedRange, "seed of the SUMO run");
  AddIntOption(cmd, "--bins", &args->request.bins, {1, 100}, "occupancy bins on [0, 1]");
  cmd->add_option("--controller", args->request.controller, "controller on the SUMO plant")
      ->capture_default_str();
  AddNumberOption(cmd, "--ramp-s", &args->request.ramp.ramp_s, {0, 1e6},
                  "length of the demand ramp in s (0: the scenario's duration)");
  AddNumberOption(cmd, "--hold-s", &args->request.ramp.hold_s, {0, 1e6},
                  "time at the peak demand after the ramp, in s");
  AddNumberOption(cmd, "--peak-factor", &args->request.ramp.peak_factor, {1e-6, 1000},
                  "peak demand per pair as a multiple of its highest rate in the scenario");
  cmd->add_flag("--no-plots", args->no_plots, "do not draw the plots");
  cmd->callback([args, &result] {
    studies::TravelTimeRequest request = args->request;
    request.plots = !args->no_plots;
    request.progress = isatty(fileno(stderr)) != 0;
    if (const std::string error = request.Validate(); !error.empty()) {
      throw core::InputError("bagflow travel-time", error);
    }
    const network::Scenario scenario = network::LoadScenario(args->scenario);
    const studies::TravelTimeResult study = studies::RunTravelTimeStudy(scenario, request);
    fmt::print("{}\n", study.table);
    for (const std::string& file : study.files) fmt::print("{}\n", file);
    fmt::print("run directory: {}\n", study.run_dir);
    std::fflush(stdout);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
