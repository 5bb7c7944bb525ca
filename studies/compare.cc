#include "studies/compare.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "co_sim/plots.h"
#include "core/error.h"
#include "core/files.h"
#include "core/log.h"
#include "core/steps.h"
#include "model/demand.h"
#include "network/network_graph.h"
#include "network/scenario_bounds.h"

namespace bagflow::studies {

using co_sim::CsvField;
using co_sim::CsvNumber;
using co_sim::DestinationKpi;
using co_sim::Kpi;
using co_sim::RunResult;
using co_sim::Stats;

namespace {

// The MPCs: node-view lp, ilp and nlp, the vertical-view vlp and the link-view mpc, tb-mpc, tb-mpc-opt.
bool HasHorizon(const std::string& controller) {
  return controller == "lp" || controller == "ilp" || controller == "nlp" || controller == "vlp" ||
         controller == "two-level" || controller == "mpc" || controller == "tb-mpc" ||
         controller == "tb-mpc-opt";
}
bool HasIterations(const std::string& controller) { return controller == "ilp"; }

std::string RowName(const CompareRow& row) {
  std::string name = row.controller;
  if (row.horizon) name += fmt::format("-np{}", *row.horizon);
  if (row.controller == "ilp" && row.iterations) name += fmt::format("-it{}", *row.iterations);
  if (row.disturbance != "nominal") name += "-" + row.disturbance;
  return name;
}

std::string Optional(const std::optional<double>& v) { return v ? CsvNumber(*v) : std::string(); }
std::string Optional(const std::optional<int>& v) { return v ? std::to_string(*v) : std::string(); }

}  // namespace

std::vector<std::string> CompareCsvRecord(const CompareRow& row,
                                          const std::vector<std::string>& destinations) {
  const RunResult& r = row.result;
  const auto& ms = r.kpi.controller_ms;
  auto stat = [&](double Stats::*field) { return ms ? CsvNumber((*ms).*field) : std::string(); };
  std::vector<std::string> f = {r.scenario,
                                r.plant,
                                r.controller,
                                Optional(r.options.horizon),
                                Optional(r.options.ilp_iterations),
                                r.options.disturbance,
                                std::to_string(r.seed),
                                Optional(r.kpi.closed_loop_cost),
                                CsvNumber(r.kpi.on_time_share),
                                CsvNumber(r.kpi.loss_share),
                                stat(&Stats::min),
                                stat(&Stats::median),
                                stat(&Stats::mean),
                                stat(&Stats::p95),
                                stat(&Stats::max),
                                std::to_string(r.kpi.fallbacks),
                                row.run_dir};
  for (const std::string& id : destinations) {
    const auto d = std::find_if(r.per_destination.begin(), r.per_destination.end(),
                                [&](const DestinationKpi& k) { return k.id == id; });
    f.push_back(d == r.per_destination.end() ? std::string() : CsvNumber(d->on_time_share));
  }
  f.push_back(Optional(row.normalised_demand));
  f.push_back(Optional(row.cost_normalised));
  f.push_back(CsvNumber(r.kpi.by_time.warmup_s));
  f.push_back(CsvNumber(r.kpi.by_time.after.on_time_share));
  f.push_back(r.options.controller_cost.value_or(""));
  return f;
}

namespace {

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += CsvField(fields[i]);
  }
  return line + "\n";
}

// A controller's name as the thesis' Table 4.61 writes it.
std::string Display(const std::string& controller) {
  if (controller == "mpc") return "MPC";
  if (controller == "tb-mpc") return "TB-MPC";
  if (controller == "tb-mpc-opt") return "Optim. TB-MPC";
  return controller;
}

std::string DisturbanceTitle(const std::string& disturbance) {
  return disturbance == "nominal" ? "nominal demand" : "disturbed demand, scenario " + disturbance;
}

// Fig. 4.65: the reference controller under nominal demand, then every controller under scenario V (or the
// last disturbance given when V is not), one panel each, into DIR/unloading_flows_<disturbance>.png.
void DrawUnloadingFlows(const std::vector<CompareRow>& rows, const std::string& out_dir) {
  std::string disturbance;
  for (const CompareRow& row : rows) {
    if (row.disturbance != "nominal") disturbance = row.disturbance;
  }
  for (const CompareRow& row : rows) {
    if (row.disturbance == "V") disturbance = "V";
  }
  if (disturbance.empty()) return;
  const std::string reference = ReferenceController(rows);
  std::vector<co_sim::FlowPanel> panels;
  for (const CompareRow& row : rows) {
    if (row.disturbance == "nominal" && row.controller == reference && panels.empty())
      panels.push_back({row.run_dir, Display(row.controller) + ": " + DisturbanceTitle(row.disturbance)});
  }
  std::vector<std::string> seen;
  for (const CompareRow& row : rows) {
    if (row.disturbance != disturbance) continue;
    if (std::find(seen.begin(), seen.end(), row.controller) != seen.end()) continue;
    seen.push_back(row.controller);
    panels.push_back({row.run_dir, Display(row.controller) + ": " + DisturbanceTitle(disturbance)});
  }
  const std::string png =
      (std::filesystem::path(out_dir) / ("unloading_flows_" + disturbance + ".png")).string();
  try {
    co_sim::MakeUnloadingFlowFigure(png, panels);
  } catch (const std::runtime_error& e) {  // the figure is an extra: the runs and compare.csv stand
    core::Log(core::LogLevel::kWarning, "unloading-flow figure not drawn: {}", e.what());
  }
}

}  // namespace

std::string ReferenceController(const std::vector<CompareRow>& rows) {
  for (const CompareRow& row : rows) {
    if (row.controller == "mpc") return "mpc";
  }
  return rows.empty() ? std::string() : rows.front().controller;
}

void FillNormalisedColumns(const network::Scenario& scenario, std::vector<CompareRow>* rows) {
  const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
  const model::DemandIndex demand = model::DemandIndex::Build(scenario, graph);
  const int steps = core::CeilSteps(scenario.time.duration_s, scenario.time.dt_s, 0).steps;
  double nominal = model::InitialBags(scenario, demand).sum();
  for (int k = 0; k < steps; ++k)
    nominal += scenario.time.dt_s * model::NominalDemandAtStep(scenario, demand, k).sum();
  const std::string reference = ReferenceController(*rows);
  for (CompareRow& row : *rows) {
    if (nominal > 0.0) row.normalised_demand = row.result.kpi.bags_total / nominal;
    // The reference row of the same disturbance, with the same horizon when it has one.
    const CompareRow* ref = nullptr;
    for (const CompareRow& r : *rows) {
      if (r.controller != reference || r.disturbance != row.disturbance) continue;
      if (ref == nullptr || (r.horizon == row.horizon && ref->horizon != row.horizon)) ref = &r;
    }
    if (ref == nullptr) continue;
    const auto& mine = row.result.kpi.closed_loop_cost;
    const auto& theirs = ref->result.kpi.closed_loop_cost;
    if (mine && theirs && *theirs != 0.0) row.cost_normalised = *mine / *theirs;
  }
}

bool UsesRobustnessTable(const network::Scenario& scenario, const CompareRequest& request) {
  return scenario.view == network::View::kLink && request.disturbances.size() > 1;
}

std::string RobustnessTable(const std::vector<CompareRow>& rows) {
  std::vector<std::string> controllers, disturbances;
  auto add = [](std::vector<std::string>& list, const std::string& v) {
    if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
  };
  for (const CompareRow& row : rows) {
    add(controllers, row.controller);
    add(disturbances, row.disturbance);
  }
  auto find = [&](const std::string& controller, const std::string& disturbance) -> const CompareRow* {
    for (const CompareRow& row : rows) {
      if (row.controller == controller && row.disturbance == disturbance) return &row;
    }
    return nullptr;
  };
  std::string t = fmt::format("{:<13} {:>12}  {:<28}", "scenario", "norm. demand", "criterion");
  for (const std::string& c : controllers) t += fmt::format(" {:>14}", Display(c));
  t += "\n";
  for (const std::string& d : disturbances) {
    double demand = std::numeric_limits<double>::quiet_NaN();
    for (const std::string& c : controllers) {
      if (const CompareRow* r = find(c, d); r && r->normalised_demand) demand = *r->normalised_demand;
    }
    const std::string name = d == "nominal" ? "Nominal" : "Scenario " + d;
    auto line = [&](const std::string& first, const std::string& demand_text, const std::string& criterion,
                    auto value) {
      t += fmt::format("{:<13} {:>12}  {:<28}", first, demand_text, criterion);
      for (const std::string& c : controllers) {
        const CompareRow* r = find(c, d);
        t += fmt::format(" {:>14}", r ? value(*r) : std::string("-"));
      }
      t += "\n";
    };
    line(name, std::isnan(demand) ? "-" : fmt::format("{:.2f}", demand), "loss [%]",
         [](const CompareRow& r) { return fmt::format("{:.2f}", 100.0 * r.result.kpi.loss_share); });
    line("", "", "norm. closed-loop cost [-]", [](const CompareRow& r) {
      return r.cost_normalised ? fmt::format("{:.2f}", *r.cost_normalised) : std::string("-");
    });
    line("", "", "fallbacks", [](const CompareRow& r) { return std::to_string(r.result.kpi.fallbacks); });
  }
  return t;
}

std::string CompareRequest::Validate() const {
  if (plant != "flow" && plant != "sumo") return fmt::format("--plant '{}' must be flow or sumo", plant);
  if (controllers.empty()) return "--controllers must name at least one controller";
  for (const std::string& c : controllers) {
    if (c.empty()) return "--controllers: a controller's name is empty";
  }
  const network::Bound& horizon = network::BoundOf("controller.horizon_steps");
  for (int h : horizons) {
    if (h < horizon.min || h > horizon.max)
      return fmt::format("--horizons: {} must be in [{}, {}]", h, int(horizon.min), int(horizon.max));
  }
  const network::Bound& iterations = network::BoundOf("controller.ilp_iterations");
  for (int i : ilp_iterations) {
    if (i < iterations.min || i > iterations.max)
      return fmt::format("--ilp-iterations: {} must be in [{}, {}]", i, int(iterations.min),
                         int(iterations.max));
  }
  if (seed < 0) return fmt::format("--seed {} must be >= 0", seed);
  if (disturbances.empty()) return "--disturbance must name at least one disturbance";
  for (const std::string& d : disturbances) {
    if (d.empty()) return "--disturbance: a disturbance's name is empty";
  }
  if (out_dir.empty()) return "--out DIR is required";
  return "";
}

std::vector<CompareRow> CompareRows(const network::Scenario& scenario, const CompareRequest& request) {
  const std::vector<int> horizons =
      request.horizons.empty() ? std::vector<int>{scenario.controller.horizon_steps} : request.horizons;
  const std::vector<int> iterations = request.ilp_iterations.empty()
                                          ? std::vector<int>{scenario.controller.ilp_iterations}
                                          : request.ilp_iterations;
  std::vector<CompareRow> rows;
  for (const std::string& disturbance : request.disturbances) {
    for (const std::string& controller : request.controllers) {
      CompareRow row;
      row.controller = controller;
      row.disturbance = disturbance;
      if (!HasHorizon(controller)) {
        rows.push_back(row);
        continue;
      }
      for (int h : horizons) {
        row.horizon = h;
        for (int it : HasIterations(controller) ? iterations : std::vector<int>{1}) {
          row.iterations = it;
          rows.push_back(row);
        }
      }
    }
  }
  for (CompareRow& row : rows) {
    row.name = RowName(row);
    row.run_dir = (std::filesystem::path(request.out_dir) / row.name).string();
  }
  return rows;
}

std::vector<CompareRow> RunCompare(const network::Scenario& scenario, const CompareRequest& request) {
  if (const std::string error = request.Validate(); !error.empty())
    throw core::InputError("bagflow compare", error);
  const std::vector<std::string> available = co_sim::ControllersForView(scenario.view);
  for (const std::string& c : request.controllers) {
    if (std::find(available.begin(), available.end(), c) == available.end()) {
      throw core::InputError("bagflow compare",
                             fmt::format("--controllers: '{}' is not a controller of the {} view of scenario "
                                         "'{}' (it has: {})",
                                         core::Shortened(c), network::ToString(scenario.view), scenario.name,
                                         fmt::join(available, ", ")));
    }
  }
  std::vector<CompareRow> rows = CompareRows(scenario, request);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CompareRow& row = rows[r];
    if (request.interrupted && request.interrupted()) {  // between runs: the rest is not run
      rows.resize(r);
      break;
    }
    co_sim::RunRequest run;
    run.plant = request.plant;
    run.controller = row.controller;
    run.out_dir = row.run_dir;
    run.seed = request.seed;
    run.disturbance = row.disturbance;
    run.horizon_steps = row.horizon;
    run.ilp_iterations = row.iterations;
    run.plots = request.plots;
    run.interrupted = request.interrupted;
    row.result = co_sim::RunScenario(scenario, run, nullptr);
    if (row.result.status == co_sim::RunStatus::kInterrupted) {
      rows.resize(r + 1);
      break;
    }
  }
  FillNormalisedColumns(scenario, &rows);
  if (scenario.view == network::View::kLink && !Interrupted(rows)) DrawUnloadingFlows(rows, request.out_dir);
  const std::string path = (std::filesystem::path(request.out_dir) / "compare.csv").string();
  std::filesystem::create_directories(request.out_dir);
  core::WriteFileAtomically(path, CompareCsv(rows));
  return rows;
}

bool Interrupted(const std::vector<CompareRow>& rows) {
  return rows.empty() || rows.back().result.status == co_sim::RunStatus::kInterrupted;
}

std::vector<std::string> CompareCsvHeader(const std::vector<std::string>& destinations) {
  std::vector<std::string> h = {"scenario",
                                "plant",
                                "controller",
                                "horizon",
                                "iterations",
                                "disturbance",
                                "seed",
                                "closed_loop_cost",
                                "on_time_share",
                                "loss_share",
                                "controller_ms_min",
                                "controller_ms_median",
                                "controller_ms_mean",
                                "controller_ms_p95",
                                "controller_ms_max",
                                "fallbacks",
                                "run_dir"};
  for (const std::string& d : destinations) h.push_back("on_time_share_" + d);
  h.push_back("normalised_demand");  // extension (docs/outputs.md)
  h.push_back("closed_loop_cost_normalised");
  h.push_back("warmup_s");  // extension: docs/outputs.md, "KPIs after the warm-up"
  h.push_back("on_time_share_after_warmup");
  h.push_back("controller_cost");  // extension: docs/lp-mpc.md, "Operator cost"
  return h;
}

std::string CompareCsv(const std::vector<CompareRow>& rows) {
  std::vector<std::string> destinations;
  if (!rows.empty()) {
    for (const DestinationKpi& d : rows.front().result.per_destination) destinations.push_back(d.id);
  }
  std::string text = CsvLine(CompareCsvHeader(destinations));
  for (const CompareRow& row : rows) text += CsvLine(CompareCsvRecord(row, destinations));
  return text;
}

std::string CompareTable(const std::vector<CompareRow>& rows) {
  std::size_t width = 8;  // the scheme column fits the longest controller name
  for (const CompareRow& row : rows) width = std::max(width, row.controller.size());
  std::string t = fmt::format("{:>4}  {:<{}} {:>5}  {:>9} {:>9} {:>9}  {:>12}", "N_p", "scheme", width,
                              "iter", "min ms", "mean ms", "max ms", "cost");
  if (!rows.empty()) {
    for (const DestinationKpi& d : rows.front().result.per_destination) t += fmt::format("  {:>8}", d.id);
  }
  t += fmt::format("  {:>9}  {}\n", "fallbacks", "disturbance");
  for (const CompareRow& row : rows) {
    const Kpi& k = row.result.kpi;
    auto ms = [&](double Stats::*f) {
      return k.controller_ms ? fmt::format("{:.4f}", (*k.controller_ms).*f) : std::string("-");
    };
    t += fmt::format("{:>4}  {:<{}} {:>5}  {:>9} {:>9} {:>9}  {:>12}",
                     row.horizon ? std::to_string(*row.horizon) : "N/A", row.controller, width,
                     row.controller == "ilp" && row.iterations ? std::to_string(*row.iterations) : "N/A",
                     ms(&Stats::min), ms(&Stats::mean), ms(&Stats::max),
                     k.closed_loop_cost ? fmt::format("{:.1f}", *k.closed_loop_cost) : "-");
    for (const DestinationKpi& d : row.result.per_destination)
      t += fmt::format("  {:>7.1f}%", 100.0 * d.on_time_share);
    t += fmt::format("  {:>9}  {}\n", k.fallbacks, row.disturbance);
  }
  return t;
}

}  // namespace bagflow::studies
