// `bagflow travel-time SCENARIO [--experiment jam|ramp] [--out DIR] [--seed N] [--bins N] [--controller C]`
// (docs/travel-time.md): runs the scenario on the SUMO plant from free flow to jam and compares the
// measured track traversal times with free flow, the thesis' queue-dependent travel time and fitted
// density models. The study lives in
// studies/travel_time.h; this file maps the command line onto it.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "network/scenario_loader.h"
#include "studies/travel_time.h"

namespace bagflow::apps {

namespace {

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void RegisterTravelTimeCommand(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario;
    studies::TravelTimeRequest request;
    double ramp_s = kUnset, hold_s = kUnset, peak_factor = kUnset;
    bool no_plots = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "travel-time",
      "validate travel-time models against SUMO: drive the network from free flow to jam on the SUMO plant "
      "and compare measured track traversal times with free flow, the thesis' k_l and fitted density models "
      "by occupancy; prints the error table");
  cmd->add_option("SCENARIO", args->scenario, "scenario YAML file (a view the SUMO plant has)")->required();
  cmd->add_option("--out", args->request.out_dir,
                  "output directory: travel_time.csv, plots, and the SUMO run in DIR/run "
                  "(default: runs/<scenario>-travel-time)");
  cmd->add_option("--experiment", args->request.experiment,
                  "jam: the ramp held at its peak behind slowed bottleneck tracks, fits on half the tracks "
                  "evaluated on the other half; ramp: the plain demand ramp, fits in sample")
      ->capture_default_str();
  AddNumberOption(cmd, "--bottleneck-speed", &args->request.jam.bottleneck_speed_mps, {1e-3, 100},
                  "jam: speed of the tracks into the unloading stations, in m/s (default 0.3)");
  AddIntOption(cmd, "--seed", &args->request.seed, kSeedRange, "seed of the SUMO run");
  AddIntOption(cmd, "--bins", &args->request.bins, {1, 100}, "occupancy bins on [0, 1]");
  cmd->add_option("--controller", args->request.controller, "controller on the SUMO plant")
      ->capture_default_str();
  // Unset (NaN) unless given: the experiment's own defaults apply.
  AddNumberOption(cmd, "--ramp-s", &args->ramp_s, {0, 1e6},
                  "length of the demand ramp in s (default 0: the scenario's duration)");
  AddNumberOption(cmd, "--hold-s", &args->hold_s, {0, 1e6},
                  "time at the peak demand after the ramp, in s (default: jam 3600, ramp 0)");
  AddNumberOption(cmd, "--peak-factor", &args->peak_factor, {1e-6, 1000},
                  "peak demand per pair as a multiple of its highest rate in the scenario (default: jam 3, "
                  "ramp 2)");
  cmd->add_flag("--no-plots", args->no_plots, "do not draw the plots");
  cmd->callback([args, &result] {
    studies::TravelTimeRequest request = args->request;
    request.plots = !args->no_plots;
    studies::StressRamp& ramp = request.experiment == "jam" ? request.jam.ramp : request.ramp;
    if (!std::isnan(args->ramp_s)) ramp.ramp_s = args->ramp_s;
    if (!std::isnan(args->hold_s)) ramp.hold_s = args->hold_s;
    if (!std::isnan(args->peak_factor)) ramp.peak_factor = args->peak_factor;
    request.progress = isatty(fileno(stderr)) != 0;
    if (const std::string error = request.Validate(); !error.empty()) {
      throw core::InputError("bagflow travel-time", error);
    }
    const network::Scenario scenario = network::LoadScenario(args->scenario);
    const studies::TravelTimeResult study = studies::RunTravelTimeStudy(scenario, request);
    fmt::print("{}\n", study.table);
    for (const std::string& file : study.files) fmt::print("{}\n", file);
    for (const std::string& dir : study.run_dirs) fmt::print("run directory: {}\n", dir);
    std::fflush(stdout);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
