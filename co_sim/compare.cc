#include "co_sim/compare.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "core/error.h"

namespace bagflow::co_sim {
namespace {

// The MPCs: node-view lp, ilp and nlp, and the vertical-view vlp (one LP solve per step, like lp).
bool HasHorizon(const std::string& controller) {
  return controller == "lp" || controller == "ilp" || controller == "nlp" || controller == "vlp";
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

std::vector<std::string> CsvRecord(const CompareRow& row) {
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
  for (const DestinationKpi& d : r.per_destination) f.push_back(CsvNumber(d.on_time_share));
  return f;
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + CsvField(fields[i]);
  return line + "\n";
}

}  // namespace

std::string CompareRequest::Validate() const {
  if (plant != "flow" && plant != "sumo") return fmt::format("--plant '{}' must be flow or sumo", plant);
  if (controllers.empty()) return "--controllers must name at least one controller";
  for (int h : horizons) {
    if (h < 1) return fmt::format("--horizons: {} must be >= 1", h);
  }
  for (int i : ilp_iterations) {
    if (i < 1) return fmt::format("--ilp-iterations: {} must be >= 1", i);
  }
  if (disturbances.empty()) return "--disturbance must name at least one disturbance";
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
  std::vector<CompareRow> rows = CompareRows(scenario, request);
  for (CompareRow& row : rows) {
    RunRequest run;
    run.plant = request.plant;
    run.controller = row.controller;
    run.out_dir = row.run_dir;
    run.seed = request.seed;
    run.disturbance = row.disturbance;
    run.horizon_steps = row.horizon;
    run.ilp_iterations = row.iterations;
    run.plots = request.plots;
    row.result = RunScenario(scenario, run, nullptr);
  }
  const std::string path = (std::filesystem::path(request.out_dir) / "compare.csv").string();
  std::filesystem::create_directories(request.out_dir);
  std::ofstream out(path, std::ios::binary);
  out << CompareCsv(rows);
  if (!out) throw core::RuntimeError(fmt::format("{}: cannot write compare.csv", path));
  return rows;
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
  return h;
}

std::string CompareCsv(const std::vector<CompareRow>& rows) {
  std::vector<std::string> destinations;
  if (!rows.empty()) {
    for (const DestinationKpi& d : rows.front().result.per_destination) destinations.push_back(d.id);
  }
  std::string text = CsvLine(CompareCsvHeader(destinations));
  for (const CompareRow& row : rows) text += CsvLine(CsvRecord(row));
  return text;
}

std::string CompareTable(const std::vector<CompareRow>& rows) {
  std::string t = fmt::format("{:>4}  {:<8} {:>5}  {:>9} {:>9} {:>9}  {:>12}", "N_p", "scheme", "iter",
                              "min ms", "mean ms", "max ms", "cost");
  if (!rows.empty()) {
    for (const DestinationKpi& d : rows.front().result.per_destination) t += fmt::format("  {:>8}", d.id);
  }
  t += fmt::format("  {:>9}  {}\n", "fallbacks", "disturbance");
  for (const CompareRow& row : rows) {
    const Kpi& k = row.result.kpi;
    auto ms = [&](double Stats::*f) {
      return k.controller_ms ? fmt::format("{:.4f}", (*k.controller_ms).*f) : std::string("-");
    };
    t += fmt::format("{:>4}  {:<8} {:>5}  {:>9} {:>9} {:>9}  {:>12}",
                     row.horizon ? std::to_string(*row.horizon) : "N/A", row.controller,
                     row.controller == "ilp" && row.iterations ? std::to_string(*row.iterations) : "N/A",
                     ms(&Stats::min), ms(&Stats::mean), ms(&Stats::max),
                     k.closed_loop_cost ? fmt::format("{:.1f}", *k.closed_loop_cost) : "-");
    for (const DestinationKpi& d : row.result.per_destination)
      t += fmt::format("  {:>7.1f}%", 100.0 * d.on_time_share);
    t += fmt::format("  {:>9}  {}\n", k.fallbacks, row.disturbance);
  }
  return t;
}

}  // namespace bagflow::co_sim
