#include "co_sim/run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "co_sim/assemble.h"
#include "co_sim/engine.h"
#include "co_sim/outputs.h"
#include "co_sim/plots.h"
#include "co_sim/provenance.h"
#include "core/error.h"
#include "core/log.h"
#include "core/steps.h"
#include "model/disturbance.h"
#include "model/link_model.h"
#include "model/link_plant.h"
#include "model/node_model.h"
#include "model/node_plant.h"
#include "model/vertical_model.h"
#include "model/vertical_plant.h"
#include "mpc/sumo_reroute.h"
#include "network/scenario_bounds.h"
#include "sumo_plant/sumo_link_plant.h"
#include "sumo_plant/sumo_node_plant.h"

namespace bagflow::co_sim {
namespace {

using network::View;

// The pieces of one run, kept alive together.
struct Assembly {
  std::unique_ptr<model::NodeModel> node_model;
  std::unique_ptr<model::LinkModel> link_model;
  std::unique_ptr<model::VerticalModel> vertical_model;
  std::unique_ptr<model::Plant> plant;
  ControllerAssembly control;
};

constexpr const char* kSumoReroute = "sumo-reroute";

sumo_plant::SumoPlantOptions PlantOptions(const network::Scenario& s, const std::string& sumo_dir,
                                          const RunRequest& request, bool reroute) {
  sumo_plant::SumoPlantOptions o;
  o.work_dir = sumo_dir;
  o.seed = request.seed;
  o.sumo_reroute = reroute;
  // The scenario's outputs, then the request's that the scenario does not already ask for.
  o.sumo_outputs = s.sumo.outputs;
  for (const std::string& name : request.sumo_outputs) {
    if (std::find(o.sumo_outputs.begin(), o.sumo_outputs.end(), name) == o.sumo_outputs.end())
      o.sumo_outputs.push_back(name);
  }
  return o;
}

// `sumo_dir` empty: the flow plant; else the SUMO plant exporting there (`reroute`: in sumo-reroute mode).
void AssembleNode(const network::Scenario& s, const network::NetworkGraph& g, const std::string& controller,
                  const RunRequest& request, const std::string& sumo_dir, bool reroute, Assembly* a) {
  a->node_model = std::make_unique<model::NodeModel>(model::NodeModel::Build(s, g));
  if (sumo_dir.empty()) {
    a->plant = std::make_unique<model::NodePlant>(*a->node_model);
  } else {
    a->plant = std::make_unique<sumo_plant::SumoNodePlant>(*a->node_model,
                                                           PlantOptions(s, sumo_dir, request, reroute));
  }
  a->control = AssembleNodeControllers(s, *a->node_model, controller, request);
  if (reroute) a->control.controller = std::make_unique<mpc::SumoRerouteController>(*a->node_model);
}

void AssembleLink(const network::Scenario& s, const network::NetworkGraph& g, const std::string& controller,
                  const RunRequest& request, const std::string& sumo_dir, bool reroute, Assembly* a) {
  a->link_model = std::make_unique<model::LinkModel>(model::LinkModel::Build(s, g));
  if (sumo_dir.empty()) {
    a->plant = std::make_unique<model::LinkPlant>(*a->link_model);
  } else {
    a->plant = std::make_unique<sumo_plant::SumoLinkPlant>(*a->link_model,
                                                           PlantOptions(s, sumo_dir, request, reroute));
  }
  a->control = AssembleLinkControllers(s, *a->link_model, controller, request);
  if (reroute) a->control.controller = std::make_unique<mpc::SumoRerouteController>(*a->link_model);
}

void AssembleVertical(const network::Scenario& s, const network::NetworkGraph& g,
                      const std::string& controller, const RunRequest& request, Assembly* a) {
  a->vertical_model = std::make_unique<model::VerticalModel>(model::VerticalModel::Build(s, g));
  a->plant = std::make_unique<model::VerticalPlant>(*a->vertical_model);
  a->control = AssembleVerticalControllers(s, *a->vertical_model, controller, request);
}

// The run directory: the plant's own files first, then timeseries.csv, controller.csv and, last,
// summary.json (docs/outputs.md), each written atomically.
void WriteRun(const RunResult& result, const model::Plant& plant, const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw core::RuntimeError(fmt::format("cannot create directory '{}': {}", dir, error.message()));
  plant.WriteOutputs(dir);
  WriteRunDirectory(result, dir);
}

// After a failure: the run so far, with status failed, so that nothing recorded is lost. The plant's files
// may be what failed (a SUMO error mid-run); the engine's are written even then.
void WriteFailedRun(const RunResult& partial, const model::Plant& plant, const std::string& dir) {
  try {
    WriteRun(partial, plant, dir);
    core::Log(core::LogLevel::kWarning, "the run failed; its outputs so far are in {}", dir);
  } catch (const std::exception& e) {
    core::Log(core::LogLevel::kWarning, "the failed run's plant outputs are incomplete: {}", e.what());
    try {
      WriteRunDirectory(partial, dir);
    } catch (const std::exception& again) {
      core::Log(core::LogLevel::kWarning, "the failed run's outputs could not be written: {}", again.what());
    }
  }
}

// A summary.json left by an earlier run in the same directory would mark the new, unfinished run as
// complete; it goes before the run starts.
void RemoveStaleSummary(const std::string& dir) {
  std::error_code ignored;
  std::filesystem::remove(std::filesystem::path(dir) / kSummaryFile, ignored);
  std::filesystem::remove(std::filesystem::path(dir) / kPredictionsFile, ignored);  // a run without a plan
}

std::string DefaultRunDir(const network::Scenario& s, const std::string& plant, const std::string& controller,
                          const std::string& disturbance) {
  std::string dir = fmt::format("runs/{}-{}-{}", s.name, plant, controller);
  if (disturbance != "nominal") dir += "-" + disturbance;
  return dir;
}

}  // namespace

std::string RunRequest::Validate() const {
  if (!plant.empty() && plant != "flow" && plant != "sumo") {
    return fmt::format("--plant '{}' must be flow or sumo", plant);
  }
  const network::Bound& horizon = network::BoundOf("controller.horizon_steps");
  if (horizon_steps && (*horizon_steps < horizon.min || *horizon_steps > horizon.max)) {
    return fmt::format("--horizon {} must be in [{}, {}]", *horizon_steps, int(horizon.min),
                       int(horizon.max));
  }
  const network::Bound& iterations = network::BoundOf("controller.ilp_iterations");
  if (ilp_iterations && (*ilp_iterations < iterations.min || *ilp_iterations > iterations.max)) {
    return fmt::format("--ilp-iterations {} must be in [{}, {}]", *ilp_iterations, int(iterations.min),
                       int(iterations.max));
  }
  if (seed < 0) return fmt::format("--seed {} must be >= 0", seed);
  if (const std::string error = overrides.Validate(); !error.empty()) return error;
  return "";
}

std::vector<std::string> ControllersForView(View view) {
  switch (view) {
    case View::kNode: {
      std::vector<std::string> names = NodeControllerNames();
      names.push_back(kSumoReroute);
      return names;
    }
    case View::kLink: {
      std::vector<std::string> names = LinkControllerNames();
      names.push_back(kSumoReroute);
      return names;
    }
    case View::kVertical:
      return VerticalControllerNames();
  }
  return {};
}

RunResult RunScenario(const network::Scenario& file_scenario, const RunRequest& request,
                      std::string* run_dir) {
  if (const std::string error = request.Validate(); !error.empty())
    throw core::InputError("bagflow run", error);
  // Everything below, the plants and controllers included, sees the scenario with the overrides applied.
  const network::Scenario scenario = network::ApplyOverrides(file_scenario, request.overrides);
  const std::string plant = request.plant.empty() ? scenario.plant.kind : request.plant;
  const std::string controller = request.controller.empty() ? scenario.controller.name : request.controller;
  const std::vector<std::string> available = ControllersForView(scenario.view);
  if (std::find(available.begin(), available.end(), controller) == available.end()) {
    throw core::InputError(
        scenario.source_path,
        fmt::format("controller '{}' is not available for the {} view of scenario '{}' "
                    "(available: {})",
                    controller, ToString(scenario.view), scenario.name,
                    available.empty() ? "none yet" : fmt::format("{}", fmt::join(available, ", "))));
  }
  if (plant == "sumo" && scenario.view == View::kVertical) {
    throw core::InputError(
        scenario.source_path,
        fmt::format("the SUMO plant needs the node or link view (scenario '{}' is in the vertical view, "
                    "a model of queues without a track layout); use --plant flow",
                    scenario.name));
  }
  if (plant == "flow" && (!request.sumo_outputs.empty() || !scenario.sumo.outputs.empty())) {
    core::Log(core::LogLevel::kWarning,
              "SUMO outputs apply to the SUMO plant only; the flow plant writes none");
  }
  if (plant == "flow" && scenario.demand.poisson) {
    core::Log(
        core::LogLevel::kWarning,
        "{}: demand: poisson: true applies to the SUMO plant only; the flow plant takes the rates as they "
        "are",
        scenario.source_path);
  }
  if (scenario.demand.poisson && !scenario.demand.manifest_path.empty()) {
    core::Log(core::LogLevel::kWarning,
              "{}: demand: poisson: true draws the rates and demand.flights only; the {} bags of the "
              "manifest '{}' arrive at their given times, whatever the seed",
              scenario.source_path, scenario.demand.manifest.size(), scenario.demand.manifest_path);
  }
  const bool reroute = controller == kSumoReroute;
  if (reroute && plant != "sumo") {
    throw core::InputError(
        scenario.source_path,
        fmt::format("controller '{}' is SUMO's own rerouting and needs --plant sumo (plant '{}')", controller,
                    plant));
  }
  const std::string dir = request.out_dir.empty()
                              ? DefaultRunDir(scenario, plant, controller, request.disturbance)
                              : request.out_dir;
  const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  const model::DemandIndex demand = model::DemandIndex::Build(scenario, graph);
  Assembly a;
  const std::string sumo_dir = plant == "sumo" ? dir + "/sumo" : "";
  // sumo-reroute: the static controller's stations, SUMO's routes (mpc/sumo_reroute.h).
  const std::string assembled = reroute ? "static" : controller;
  if (scenario.view == View::kNode) AssembleNode(scenario, graph, assembled, request, sumo_dir, reroute, &a);
  if (scenario.view == View::kLink) AssembleLink(scenario, graph, assembled, request, sumo_dir, reroute, &a);
  if (scenario.view == View::kVertical) AssembleVertical(scenario, graph, controller, request, &a);
  BAGFLOW_ASSERT(a.plant && a.control.controller, "controller '{}' was listed but not assembled", controller);
  if (request.wrap_plant) a.plant = request.wrap_plant(std::move(a.plant));
  if (request.wrap_controller)
    a.control.controller = request.wrap_controller(std::move(a.control.controller));

  EngineOptions options;
  options.seed = request.seed;
  options.horizon_steps = a.control.horizon.value_or(1);
  options.progress = request.progress;
  options.interrupted = request.interrupted;
  const int num_steps = core::CeilSteps(scenario.time.duration_s, scenario.time.dt_s, 0).steps;
  options.disturbance = model::MakeDisturbance(scenario, demand, request.disturbance, num_steps);
  // Predictions of the MPCs' plans (docs/diagnostics.md); the heuristics and sumo-reroute have none.
  std::unique_ptr<PredictionModel> predictions;
  if (a.control.horizon && !reroute && a.node_model) predictions = MakeNodePredictions(*a.node_model);
  if (a.control.horizon && !reroute && a.link_model) predictions = MakeLinkPredictions(*a.link_model);
  if (a.control.horizon && a.vertical_model) predictions = MakeVerticalPredictions(*a.vertical_model);
  EngineParts parts{&scenario,
                    &graph,
                    &demand,
                    a.plant.get(),
                    a.control.controller.get(),
                    a.control.fallback.get(),
                    a.control.cost.get(),
                    predictions.get()};
  // The run's names, options and provenance, which the engine leaves to its caller.
  auto describe = [&](RunResult* r) {
    r->scenario = scenario.name;
    r->plant = plant;
    r->controller = controller;
    r->options.view = ToString(scenario.view);
    r->options.dt_s = scenario.time.dt_s;
    r->options.horizon = a.control.horizon;
    r->options.ilp_iterations = a.control.ilp_iterations;
    r->options.controller_cost = a.control.controller_cost;
    r->options.disturbance = request.disturbance;
    r->options.duration_s = scenario.time.duration_s;
    r->options.control_every_steps = scenario.controller.control_every_steps;
    r->options.scenario_overrides = request.overrides.Changed();
    for (const network::ScenarioSetting& setting : scenario.settings)
      r->options.scenario_settings.push_back(setting.Text());
    r->provenance = MakeProvenance(scenario, sumo_plant::SumoVersion());
  };
  RemoveStaleSummary(dir);
  RunResult result, partial;
  try {
    result = RunEngine(parts, options, &partial);
  } catch (...) {
    if (partial.status == RunStatus::kFailed) {
      describe(&partial);
      WriteFailedRun(partial, *a.plant, dir);
    }
    throw;
  }
  describe(&result);
  WriteRun(result, *a.plant, dir);
  if (request.plots) {
    try {
      MakePlots(dir);
    } catch (const core::RuntimeError& e) {
      core::Log(core::LogLevel::kWarning, "plots not drawn: {}", e.what());  // the run itself is kept
    }
  }
  if (run_dir != nullptr) *run_dir = dir;
  return result;
}

std::string KpiTable(const RunResult& r) {
  const Kpi& k = r.kpi;
  std::string t = fmt::format("{} on the {} plant with {} (seed {}, disturbance {})\n", r.scenario, r.plant,
                              r.controller, r.seed, r.options.disturbance);
  auto line = [&](const char* name, const std::string& value) {
    t += fmt::format("  {:<24} {}\n", name, value);
  };
  // Counts are real numbers on the flow plants; rounding noise below 1e-9 is shown as 0.
  auto clean = [](double v) { return std::abs(v) < 1e-9 ? 0.0 : v; };
  auto num = [&](double v) { return fmt::format("{:.6g}", clean(v)); };
  auto opt = [&](const std::optional<double>& v) { return v ? num(*v) : std::string("null"); };
  line("bags_total", num(k.bags_total));
  line("bags_delivered", num(k.bags_delivered));
  line("bags_on_time", fmt::format("{} ({:.1f} %)", num(k.bags_on_time), 100.0 * k.on_time_share));
  line("bags_early", num(k.bags_early));
  line("bags_late", num(k.bags_late));
  line("bags_undelivered", num(k.bags_undelivered));
  line("loss_share", fmt::format("{:.4f}", k.loss_share));
  line("closed_loop_cost", opt(k.closed_loop_cost));
  line("cart_km loaded / empty", fmt::format("{} / {}", num(k.cart_km_loaded), num(k.cart_km_empty)));
  line("peak_ebs", num(k.peak_ebs));
  line("peak_link_queue", num(k.peak_link_queue));
  line("blocked_flow", num(k.blocked_flow));
  line("capacity_violations", std::to_string(k.capacity_violations));
  line("fleet_violations", std::to_string(k.fleet_violations));
  line("fallbacks", std::to_string(k.fallbacks));
  line("throughput_bags_per_h", num(k.throughput_bags_per_h));
  if (k.controller_ms) {
    line("controller_ms", fmt::format("min {:.3g} / median {:.3g} / mean {:.3g} / p95 {:.3g} / max {:.3g}",
                                      k.controller_ms->min, k.controller_ms->median, k.controller_ms->mean,
                                      k.controller_ms->p95, k.controller_ms->max));
  }
  if (k.teleports) {  // the SUMO plant's KPIs
    line("teleports / collisions", fmt::format("{} / {}", *k.teleports, k.collisions.value_or(0)));
    line("route_changes_refused", std::to_string(k.route_changes_refused.value_or(0)));
  }
  if (k.system_time_s) {
    line("system_time_s", fmt::format("min {:.3g} / median {:.3g} / mean {:.3g} / p95 {:.3g} / max {:.3g}",
                                      k.system_time_s->min, k.system_time_s->median, k.system_time_s->mean,
                                      k.system_time_s->p95, k.system_time_s->max));
  }
  line("gridlock", k.gridlock ? fmt::format("yes, at {} s: {}", *k.gridlock_t_s, *k.gridlock_where) : "no");
  const WarmupKpi& w = k.by_time;
  if (k.by_time_written && (w.warmup_s > 0.0 || w.throughput_by_period.size() > 1)) {
    line("after warm-up", fmt::format("from {} s: total {}, on time {} ({:.1f} %), early {}, late {}, "
                                      "undelivered {}",
                                      num(w.warmup_s), num(w.after.bags_total), num(w.after.bags_on_time),
                                      100.0 * w.after.on_time_share, num(w.after.bags_early),
                                      num(w.after.bags_late), num(w.after.bags_undelivered)));
    for (const PeriodThroughput& p : w.throughput_by_period) {
      line(fmt::format("throughput [{}, {}) s", num(p.start_s), num(p.end_s)).c_str(),
           fmt::format("{} bags, {} bags/h", num(p.bags_delivered), num(p.bags_per_h)));
    }
  }
  t += "  per destination            total   on time   early    late  undelivered  on-time share\n";
  for (const DestinationKpi& d : r.per_destination) {
    t += fmt::format("    {:<22} {:>7.4g} {:>9.4g} {:>7.4g} {:>7.4g} {:>12.4g} {:>10.1f} %\n", d.id,
                     clean(d.bags_total), clean(d.bags_on_time), clean(d.bags_early), clean(d.bags_late),
                     clean(d.bags_undelivered), 100.0 * d.on_time_share);
  }
  return t;
}

}  // namespace bagflow::co_sim
