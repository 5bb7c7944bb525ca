// `bagflow export-sumo SCENARIO DIR`: writes the SUMO network of a node- or link-view scenario, builds it
// with netconvert and prints each track's SUMO capacity next to the model's (SPEC §7.1, docs/sumo-export.md).
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "core/error.h"
#include "core/steps.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/export.h"

namespace bagflow::apps {
namespace {

using network::Scenario;
using sumo_bridge::EdgeKind;
using sumo_bridge::ExportResult;

void PrintFilesAndNetwork(const Scenario& s, const ExportResult& r) {
  int spurs = 0;
  for (const auto& e : r.edges) spurs += e.kind != EdgeKind::kTrack ? 1 : 0;
  fmt::print("exported {} ({} view)\n", s.name, network::ToString(s.view));
  fmt::print("files:\n");
  for (const std::string& f : r.files_written) fmt::print("  {}\n", f);
  fmt::print("  {} (netconvert's log)\n", r.netconvert_log_path);
  fmt::print("edges        {} ({} tracks + {} station spurs); netconvert built {} edges, {} connections\n",
             r.edges.size(), r.edges.size() - spurs, spurs, r.net_edge_count, r.net_connection_count);
  fmt::print(
      "junctions    {} internal lanes, mean {:.2f} m, max {:.2f} m (distance the flow model does not have)\n",
      r.internal_lane_count, r.internal_length_mean_m, r.internal_length_max_m);
  fmt::print("parking areas (stacks, off the lane):\n");
  for (const auto& a : r.parking_areas) {
    const auto& st = s.stations[a.station];
    fmt::print("  {:<10} {:<10} on edge {:<8} {:>4} carts\n", a.id, network::ToString(st.kind), a.edge_id,
               a.capacity_carts);
  }
}

void PrintCapacities(const Scenario& s, const ExportResult& r) {
  fmt::print(
      "\ntrack capacity [carts]: model x_max vs SUMO lane, floor(length / ({} m cart + {} m minGap))\n",
      core::FormatNumber(s.carts.length_m), core::FormatNumber(s.carts.gap_m));
  fmt::print("  {:<10} {:>9} {:>6} {:>6} {:>6}\n", "track", "length_m", "model", "sumo", "diff");
  for (const auto& c : r.capacities) {
    if (!c.exported) {
      fmt::print("  {:<10} {:>9} {:>6} {:>6} {:>6}  origin link: a bag conveyor, no SUMO edge\n", c.track_id,
                 core::FormatNumber(c.length_m), c.model_capacity_carts, "-", "-");
      continue;
    }
    fmt::print("  {:<10} {:>9} {:>6} {:>6} {:>+6}\n", c.track_id, core::FormatNumber(c.length_m),
               c.model_capacity_carts, c.sumo_capacity_carts, c.sumo_capacity_carts - c.model_capacity_carts);
  }
  fmt::print("\nopen with: sumo-gui -c {}\n", r.config_path);
  std::fflush(stdout);
}

}  // namespace

void RegisterExportSumoCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("export-sumo", "write the SUMO network of a node- or link-view scenario");
  auto path = std::make_shared<std::string>();
  auto options = std::make_shared<sumo_bridge::ExportOptions>();
  auto no_internal = std::make_shared<bool>(false);
  cmd->add_option("SCENARIO", *path, "scenario YAML file")->required();
  cmd->add_option("DIR", options->output_dir, "output directory (created when missing)")->required();
  cmd->add_option("--name", options->name, "base name of the files (default: the scenario's name)");
  cmd->add_option("--spur-length-m", options->spur_length_m, "node view: length of a station's spur edges")
      ->capture_default_str();
  cmd->add_option("--lane-width-m", options->lane_width_m, "lane width (junction size grows with it)")
      ->capture_default_str();
  cmd->add_flag("--no-internal-links", *no_internal,
                "carts jump across junctions (netconvert --no-internal-links)");
  cmd->callback([path, options, no_internal, &result] {
    const Scenario scenario = network::LoadScenario(*path);
    if (scenario.view == network::View::kVertical) {
      throw core::InputError(*path,
                             fmt::format("export-sumo needs the node or link view; scenario '{}' is the "
                                         "vertical view",
                                         scenario.name));
    }
    options->internal_links = !*no_internal;
    const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
    const ExportResult exported = sumo_bridge::ExportSumo(scenario, graph, *options);
    PrintFilesAndNetwork(scenario, exported);
    PrintCapacities(scenario, exported);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
