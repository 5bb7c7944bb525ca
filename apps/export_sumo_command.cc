// `bagflow export-sumo SCENARIO --out DIR`: writes the SUMO network of a node- or link-view scenario, builds
// it with netconvert and prints the physics report (docs/sumo-export.md): per track the model's
// length, capacity and u_max next to the SUMO lane's capacity, the junction length SUMO adds and the flow a
// SUMO lane carries (measured by a short SUMO run in DIR/physics/ unless --no-physics).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "core/steps.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/export.h"
#include "sumo_bridge/physics.h"

namespace bagflow::apps {
namespace {

using network::Scenario;
using sumo_bridge::EdgeKind;
using sumo_bridge::ExportResult;
using sumo_bridge::LaneFlow;
using sumo_bridge::PhysicsReport;

struct ExportSumoArgs {
  std::string scenario_path;
  std::string dir;  // positional DIR
  std::string out;  // --out DIR
  sumo_bridge::ExportOptions options;
  bool no_internal = false;
  bool no_physics = false;
  bool json = false;
};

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

std::string Flow(double carts_per_s) { return fmt::format("{:.2f}", carts_per_s); }

// One row per track: the model's values (length, x_max, u_max) next to SUMO's (lane capacity, junction
// length after the track, saturation flow from standing, free-flow platoon).
void PrintTrackTable(const Scenario& s, const PhysicsReport& p) {
  fmt::print(
      "\nper track: model vs SUMO\n"
      "  capacity [carts]: model x_max vs SUMO lane floor(length / ({} m cart + {} m minGap))\n"
      "  junction_m: internal-lane length SUMO adds after the track, mean/max over its connections\n"
      "  flows [carts/s]: the model's u_max; SUMO at the track's speed: sat = saturation flow from "
      "standing,\n"
      "  free = a platoon inserted at the lane's speed at SUMO's minimum insertion headway\n",
      core::FormatNumber(s.carts.length_m), core::FormatNumber(s.carts.gap_m));
  fmt::print("  {:<8} {:>8} {:>6} {:>5} {:>5} {:>5} {:>11} {:>6} {:>6} {:>6} {:>6} {:>7}\n", "track",
             "length_m", "v_m/s", "model", "sumo", "diff", "junction_m", "u_max", "sat", "free", "sat/u",
             "free/u");
  for (const auto& t : p.tracks) {
    const std::string junction =
        t.exported ? fmt::format("{:.2f}/{:.2f}", t.junction_mean_m, t.junction_max_m) : std::string("-");
    std::string sat = "-", free = "-", sat_u = "-", free_u = "-";
    if (t.flow >= 0 && t.exported) {
      const LaneFlow& f = p.flows[t.flow];
      sat = Flow(f.saturation_from_standing_carts_per_s);
      free = Flow(f.free_flow_carts_per_s);
      sat_u = fmt::format("{:.2f}", f.saturation_from_standing_carts_per_s / t.model_u_max_carts_per_s);
      free_u = fmt::format("{:.2f}", f.free_flow_carts_per_s / t.model_u_max_carts_per_s);
    }
    fmt::print("  {:<8} {:>8} {:>6} {:>5} {:>5} {:>5} {:>11} {:>6} {:>6} {:>6} {:>6} {:>7}{}\n", t.track_id,
               core::FormatNumber(t.length_m), core::FormatNumber(t.speed_mps), t.model_capacity_carts,
               t.exported ? std::to_string(t.sumo_capacity_carts) : "-",
               t.exported ? fmt::format("{:+d}", t.sumo_capacity_carts - t.model_capacity_carts) : "-",
               junction, Flow(t.model_u_max_carts_per_s), sat, free, sat_u, free_u,
               t.exported ? "" : "  origin link: a bag conveyor, no SUMO edge");
  }
}

void PrintLaneFlows(const Scenario& s, const PhysicsReport& p, const std::string& physics_dir) {
  if (p.flows.empty()) {
    fmt::print("\nsaturation flow: not measured (--no-physics)\n");
    return;
  }
  fmt::print(
      "\nSUMO lane flow (measured in {}: {} carts, tau {} s, step {} s, {};\n  a standing queue released, "
      "and a platoon inserted at SUMO's minimum insertion headway,\n  counted by a loop {} past the end of "
      "the "
      "first edge)\n",
      physics_dir, s.sumo.car_following, core::FormatNumber(s.sumo.tau_s), core::FormatNumber(s.sumo.step_s),
      fmt::format("accel {} / decel {} m/s^2", core::FormatNumber(s.carts.accel_mps2),
                  core::FormatNumber(s.carts.decel_mps2)),
      "1 m");
  for (const LaneFlow& f : p.flows) {
    fmt::print(
        "  at {} m/s: from standing {:.2f} carts/s (over {} discharges, passing the loop at {:.2f} m/s), "
        "inserted platoon {:.2f} carts/s (over {})\n"
        "           bounds: v/(length+gap) {:.2f}, Krauss v/(length+gap+v*tau) {:.2f}; model u_max {:.2f}: "
        "SUMO carries {:.0f} % of it from standing\n",
        core::FormatNumber(f.speed_mps), f.saturation_from_standing_carts_per_s, f.queue_counted,
        f.queue_exit_speed_mps, f.free_flow_carts_per_s, f.platoon_counted, f.jam_spacing_bound_carts_per_s,
        f.krauss_bound_carts_per_s, s.controller.u_max_carts_per_s,
        100.0 * f.saturation_from_standing_carts_per_s / s.controller.u_max_carts_per_s);
  }
}

nlohmann::json ReportJson(const Scenario& s, const ExportResult& r, const PhysicsReport& p) {
  nlohmann::json flows = nlohmann::json::array(), tracks = nlohmann::json::array();
  for (const LaneFlow& f : p.flows) {
    flows.push_back({{"speed_mps", f.speed_mps},
                     {"saturation_from_standing_carts_per_s", f.saturation_from_standing_carts_per_s},
                     {"free_flow_carts_per_s", f.free_flow_carts_per_s},
                     {"queue_counted", f.queue_counted},
                     {"platoon_counted", f.platoon_counted},
                     {"queue_exit_speed_mps", f.queue_exit_speed_mps},
                     {"jam_spacing_bound_carts_per_s", f.jam_spacing_bound_carts_per_s},
                     {"krauss_bound_carts_per_s", f.krauss_bound_carts_per_s}});
  }
  for (const auto& t : p.tracks) {
    nlohmann::json row = {
        {"track", t.track_id},
        {"length_m", t.length_m},
        {"speed_mps", t.speed_mps},
        {"model_capacity_carts", t.model_capacity_carts},
        {"sumo_capacity_carts", t.exported ? nlohmann::json(t.sumo_capacity_carts) : nullptr},
        {"exported", t.exported},
        {"junction_mean_m", t.exported ? nlohmann::json(t.junction_mean_m) : nullptr},
        {"junction_max_m", t.exported ? nlohmann::json(t.junction_max_m) : nullptr},
        {"model_u_max_carts_per_s", t.model_u_max_carts_per_s},
        {"saturation_from_standing_carts_per_s", nullptr},
        {"free_flow_carts_per_s", nullptr}};
    if (t.flow >= 0 && t.exported) {
      row["saturation_from_standing_carts_per_s"] = p.flows[t.flow].saturation_from_standing_carts_per_s;
      row["free_flow_carts_per_s"] = p.flows[t.flow].free_flow_carts_per_s;
    }
    tracks.push_back(row);
  }
  return {{"scenario", s.name},
          {"view", network::ToString(s.view)},
          {"config", r.config_path},
          {"files", r.files_written},
          {"internal_lanes", r.internal_lane_count},
          {"measured", !p.flows.empty()},
          {"flows", flows},
          {"tracks", tracks}};
}

void Run(ExportSumoArgs& a) {
  if (!a.dir.empty() && !a.out.empty() && a.dir != a.out) {
    throw core::InputError(
        "export-sumo", fmt::format("two output directories given: DIR '{}' and --out '{}'", a.dir, a.out));
  }
  a.options.output_dir = a.out.empty() ? a.dir : a.out;
  if (a.options.output_dir.empty())
    throw core::InputError("export-sumo", "an output directory is required: --out DIR");
  const Scenario scenario = network::LoadScenario(a.scenario_path);
  if (scenario.view == network::View::kVertical) {
    throw core::InputError(a.scenario_path,
                           fmt::format("export-sumo needs the node or link view; scenario '{}' is the "
                                       "vertical view",
                                       scenario.name));
  }
  a.options.internal_links = !a.no_internal;
  const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  const ExportResult exported = sumo_bridge::ExportSumo(scenario, graph, a.options);
  const std::string physics_dir = (std::filesystem::path(a.options.output_dir) / "physics").string();
  std::vector<LaneFlow> flows;
  if (!a.no_physics) {
    sumo_bridge::PhysicsOptions po;
    po.work_dir = physics_dir;
    po.netconvert_path = a.options.netconvert_path;
    po.sumo_home = a.options.sumo_home;
    po.lane_width_m = a.options.lane_width_m;
    flows = sumo_bridge::MeasureLaneFlows(scenario, exported, po);
  }
  const PhysicsReport report = sumo_bridge::MakePhysicsReport(scenario, exported, flows);
  if (a.json) {
    fmt::print("{}\n", ReportJson(scenario, exported, report).dump(2));
  } else {
    PrintFilesAndNetwork(scenario, exported);
    PrintTrackTable(scenario, report);
    PrintLaneFlows(scenario, report, physics_dir);
    fmt::print("\nopen with: sumo-gui -c {}\n", exported.config_path);
  }
  std::fflush(stdout);
}

}  // namespace

void RegisterExportSumoCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand(
      "export-sumo", "write the SUMO network of a node- or link-view scenario and report its physics");
  auto a = std::make_shared<ExportSumoArgs>();
  cmd->add_option("SCENARIO", a->scenario_path, "scenario YAML file")->required();
  cmd->add_option("DIR", a->dir, "output directory (created when missing); or --out");
  cmd->add_option("--out", a->out, "output directory (created when missing)");
  cmd->add_option("--name", a->options.name, "base name of the files (default: the scenario's name)");
  AddNumberOption(cmd, "--spur-length-m", &a->options.spur_length_m, {0.1, 1000},
                  "node view: length of a station's spur edges, m");
  AddNumberOption(cmd, "--lane-width-m", &a->options.lane_width_m, {0.1, 100},
                  "lane width, m (junction size grows with it)");
  cmd->add_flag("--no-internal-links", a->no_internal,
                "carts jump across junctions (netconvert --no-internal-links)");
  cmd->add_flag("--no-physics", a->no_physics,
                "skip the SUMO run that measures the lane's saturation flow (capacities only)");
  cmd->add_flag("--json", a->json, "print the report as one JSON document instead of tables");
  cmd->callback([a, &result] {
    Run(*a);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
