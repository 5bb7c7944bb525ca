// `bagflow validate SCENARIO`: loads and checks a scenario and prints what it describes (docs/outputs.md).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/steps.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::apps {
namespace {

using network::NetworkGraph;
using network::Scenario;
using network::StationKind;

void PrintSummary(const Scenario& s, const NetworkGraph& g) {
  double total_length_m = 0.0;
  for (const auto& t : s.tracks) total_length_m += t.length_m;
  const int steps = core::CeilSteps(s.time.duration_s, s.time.dt_s, 0).steps;
  fmt::print("scenario    {} ({})\n", s.name, s.source_path);
  fmt::print("view        {}\n", network::ToString(s.view));
  fmt::print("junctions   {}\n", s.junctions.size());
  fmt::print("tracks      {} (total length {} m)\n", s.tracks.size(), core::FormatNumber(total_length_m));
  fmt::print("stations    loading {}, unloading {}, storage {}, depot {}\n",
             s.StationsOfKind(StationKind::kLoading).size(), s.StationsOfKind(StationKind::kUnloading).size(),
             s.StationsOfKind(StationKind::kStorage).size(), s.StationsOfKind(StationKind::kDepot).size());
  fmt::print("fleet       {} carts\n", s.carts.fleet);
  fmt::print("time        dt {} s, {} steps ({} s)\n", core::FormatNumber(s.time.dt_s), steps,
             core::FormatNumber(s.time.duration_s));
  double bags = 0.0;
  for (const auto& od : s.demand.nominal) bags += od.TotalBags();
  for (const auto& b : s.demand.initial_bags) bags += b.bags;
  bags += static_cast<double>(s.demand.manifest.size());
  fmt::print("demand      {} bags (nominal)\n", core::FormatNumber(bags));
  fmt::print("controller  {}\n", s.controller.name);
  if (s.calibration) {
    fmt::print("calibration {} (layout {}; {} stations, {} tracks, {} merges{})\n", s.calibration_path,
               s.calibration->layout_sha256.substr(0, 12), s.calibration->stations.size(),
               s.calibration->tracks.size(), s.calibration->merges.size(),
               s.calibration->travel_time ? ", travel-time fit" : "");
  } else {
    fmt::print("calibration none (layout {})\n", network::LayoutSha256(s).substr(0, 12));
  }

  fmt::print("\nnominal travel times, loading -> unloading station ({}):\n",
             s.view == network::View::kNode ? "virtual links included" : "on tracks");
  fmt::print("  {:<8} {:<8} {:>6} {:>8}  {}\n", "from", "to", "steps", "s", "window [open, close) steps");
  for (int o : s.StationsOfKind(StationKind::kLoading)) {
    for (int d : s.StationsOfKind(StationKind::kUnloading)) {
      const int z = g.DestinationIndex(s.stations[d].id);
      const int k = g.NominalStepsFromStation(o, z);
      const auto& dest = g.destinations()[z];
      const std::string window =
          dest.open_step >= 0 ? fmt::format("[{}, {})", dest.open_step, dest.close_step) : "-";
      if (k == network::kUnreachable) {
        fmt::print("  {:<8} {:<8} {:>6} {:>8}  {}\n", s.stations[o].id, s.stations[d].id, "-", "unreachable",
                   window);
      } else {
        fmt::print("  {:<8} {:<8} {:>6} {:>8}  {}\n", s.stations[o].id, s.stations[d].id, k,
                   core::FormatNumber(k * s.time.dt_s), window);
      }
    }
  }
  if (g.roundings().empty()) {
    fmt::print("\nroundings   none (every time is a whole number of steps)\n");
  } else {
    fmt::print("\nroundings   (ceil, at least 1 step):\n");
    for (const auto& r : g.roundings()) fmt::print("  {} -> {}\n", r.what, r.steps);
  }
  std::fflush(stdout);
}

}  // namespace

void RegisterValidateCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("validate", "check a scenario file and print a summary of it");
  auto path = std::make_shared<std::string>();
  auto calibration = std::make_shared<std::optional<std::string>>();
  cmd->add_option("SCENARIO", *path, "scenario YAML file")->required();
  AddCalibrationOption(cmd, calibration.get());
  cmd->callback([path, calibration, &result] {
    const Scenario scenario = network::LoadScenario(*path, *calibration);
    PrintSummary(scenario, NetworkGraph::Build(scenario));
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
