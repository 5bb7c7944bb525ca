#include "studies/stress.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "core/gnuplot.h"
#include "core/log.h"
#include "core/steps.h"
#include "network/scenario_overrides.h"

namespace bagflow::studies {
namespace {

namespace fs = std::filesystem;
using core::CsvField;
using core::CsvNumber;

constexpr double kCapacityShare = 0.95;  // docs/stress.md, "Capacity"
constexpr char kStressCsv[] = "stress.csv";
constexpr char kCapacityCsv[] = "capacity.csv";
constexpr char kRunsCsv[] = "runs.csv";

double ParseNumber(const std::string& text, const std::string& flag, const std::string& whole) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value))
    throw core::InputError(flag, fmt::format("'{}': '{}' is not a number", whole, text));
  return value;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

std::string FactorName(double f) { return core::FormatNumber(f); }

std::optional<double> Opt(const PoolRunRecord& r, double co_sim::Kpi::*field) {
  if (!r.summary) return std::nullopt;
  return (r.summary->kpi).*field;
}

// Little's law on the run's bag queues: the bag-seconds spent waiting at the loading stations over the bags.
std::optional<double> LoadingDelay(const std::string& run_dir, double bags_total) {
  const fs::path path = fs::path(run_dir) / co_sim::kTimeSeriesFile;
  std::ifstream in(path, std::ios::binary);
  if (!in || !(bags_total > 0)) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  const co_sim::TimeSeries series = co_sim::ParseTimeSeriesCsv(text.str(), path.string());
  const auto t = std::find(series.columns.begin(), series.columns.end(), "t_s");
  if (t == series.columns.end() || series.rows.size() < 2) return std::nullopt;
  const std::size_t tc = static_cast<std::size_t>(t - series.columns.begin());
  std::vector<std::size_t> bag_columns;
  for (std::size_t c = 0; c < series.columns.size(); ++c) {
    if (series.columns[c].starts_with("bag[")) bag_columns.push_back(c);
  }
  double bag_seconds = 0.0;
  for (std::size_t k = 0; k + 1 < series.rows.size(); ++k) {  // the queue at the start of a step, for Δt
    const double dt = series.rows[k + 1][tc] - series.rows[k][tc];
    for (const std::size_t c : bag_columns) bag_seconds += series.rows[k][c] * dt;
  }
  return bag_seconds / bags_total;
}

void Fill(StressPoint* p) {
  const PoolRunRecord& r = p->record;
  if (!r.summary) return;
  const co_sim::Kpi& k = r.summary->kpi;
  p->on_time_share = k.on_time_share;
  p->loss_share = k.loss_share;
  p->throughput_bags_per_h = k.throughput_bags_per_h;
  if (k.system_time_s) p->system_time_mean_s = k.system_time_s->mean;
  try {
    p->delay_s = LoadingDelay(r.run_dir, k.bags_total);
  } catch (const core::InputError& e) {
    core::Log(core::LogLevel::kWarning, "no delay for {}: {}", r.name, e.what());
  }
}

PoolRun RunOf(const StressPoint& p, const StressRequest& request) {
  PoolRun run{p.record.name,
              {request.bagflow_program, "run", request.scenario_path, "--plant", request.plant,
               "--controller", p.controller, "--seed", std::to_string(request.seed), "--disturbance",
               request.disturbance, "--out", p.record.run_dir, "--no-plots"},
              p.record.run_dir};
  if (p.demand_factor != 1.0)
    run.argv.insert(run.argv.end(), {"--demand-factor", FactorName(p.demand_factor)});
  if (p.fleet_factor != 1.0) run.argv.insert(run.argv.end(), {"--fleet-factor", FactorName(p.fleet_factor)});
  return run;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw core::RuntimeError(fmt::format("cannot write '{}'", path.string()));
}

std::string Field(const std::optional<double>& v) { return v ? CsvNumber(*v) : std::string(); }
std::string Field(const std::optional<int>& v) { return v ? std::to_string(*v) : std::string(); }

// ---- the plots ------------------------------------------------------------------------------------------

// One data block per controller: x, on-time share, loss, throughput, delay (NaN as "NaN": gnuplot skips it).
std::string DataBlocks(const std::vector<StressPoint>& points, const std::string& curve,
                       const std::vector<std::string>& controllers) {
  auto g = [](const std::optional<double>& v) { return v ? fmt::format("{:.10g}", *v) : std::string("NaN"); };
  std::string gp;
  for (std::size_t c = 0; c < controllers.size(); ++c) {
    gp += fmt::format("${}{} << EOD\n", curve, c);
    for (const StressPoint& p : points) {
      if (p.curve != curve || p.controller != controllers[c]) continue;
      const double x = curve == "demand" ? p.demand_factor : p.fleet;
      gp += fmt::format("{:.10g} {} {} {} {}\n", x, g(p.on_time_share), g(p.loss_share),
                        g(p.throughput_bags_per_h), g(p.delay_s));
    }
    gp += "EOD\n";
  }
  return gp;
}

std::string Panels(const std::string& curve, const std::vector<std::string>& controllers,
                   const std::string& xlabel) {
  const char* ylabels[] = {"on-time share", "loss share", "throughput [bags/h]", "delay at loading [s]"};
  std::string gp = "set multiplot layout 2,2\nset xlabel " + core::GnuplotString(xlabel) + "\n";
  for (int column = 2; column <= 5; ++column) {
    gp += "set ylabel " + core::GnuplotString(ylabels[column - 2]) + "\nplot ";
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      gp += fmt::format("{}${}{} using 1:{} with linespoints lw 2 pt 7 title {}", c ? ", " : "", curve, c,
                        column, core::GnuplotString(controllers[c]));
    }
    gp += "\n";
  }
  return gp + "unset multiplot\n";
}

std::vector<std::string> DrawPlots(const std::vector<StressPoint>& points, const std::string& title,
                                   const fs::path& dir) {
  std::vector<std::string> controllers;
  bool fleet = false;
  for (const StressPoint& p : points) {
    if (std::find(controllers.begin(), controllers.end(), p.controller) == controllers.end())
      controllers.push_back(p.controller);
    fleet = fleet || p.curve == "fleet";
  }
  std::string gp = DataBlocks(points, "demand", controllers) + DataBlocks(points, "fleet", controllers);
  gp += "set terminal pngcairo size 1200,850 noenhanced font 'sans,10'\nset grid\nset key top right\n";
  gp += "set output 'stress_demand.png'\nset title " + core::GnuplotString(title) + "\n";
  gp += Panels("demand", controllers, "demand factor");
  std::vector<std::string> pngs = {"stress_demand.png"};
  if (fleet) {
    gp += "set output 'stress_fleet.png'\n" + Panels("fleet", controllers, "fleet [carts]");
    pngs.push_back("stress_fleet.png");
  }
  gp += "set output\n";
  WriteText(dir / "stress.gp", gp);
  for (const std::string& png : pngs) fs::remove(dir / png);
  const core::ProcessResult r = core::RunGnuplot(
      {"gnuplot", (dir / "stress.gp").string(), dir.string(), (dir / "stress_plots.log").string()});
  std::vector<std::string> written;
  for (const std::string& png : pngs) {
    if (r.ok() && fs::is_regular_file(dir / png)) written.push_back((dir / png).string());
  }
  if (!r.ok())
    core::Log(core::LogLevel::kWarning, "stress plots not drawn; see {}",
              (dir / "stress_plots.log").string());
  return written;
}

}  // namespace

std::vector<double> ParseFactors(const std::string& text, const std::string& flag) {
  std::vector<double> factors;
  const std::vector<std::string> range = Split(text, ':');
  if (range.size() == 3) {
    const double a = ParseNumber(range[0], flag, text), b = ParseNumber(range[1], flag, text);
    const double step = ParseNumber(range[2], flag, text);
    if (!(step > 0)) throw core::InputError(flag, fmt::format("'{}': the step {} must be > 0", text, step));
    if (b < a)
      throw core::InputError(flag, fmt::format("'{}': the end {} is below the start {}", text, b, a));
    const double n = std::floor((b - a) / step + 1e-9);
    if (n > 999) throw core::InputError(flag, fmt::format("'{}': more than 1000 factors", text));
    for (int i = 0; i <= static_cast<int>(n); ++i) factors.push_back(std::round((a + i * step) * 1e9) / 1e9);
  } else if (range.size() == 1) {
    for (const std::string& part : Split(text, ',')) factors.push_back(ParseNumber(part, flag, text));
    if (factors.size() > 1000)
      throw core::InputError(flag, fmt::format("'{}': more than 1000 factors", text));
  } else {
    throw core::InputError(flag, fmt::format("'{}' must be a:b:step or a comma-separated list", text));
  }
  for (const double f : factors) {
    if (!(f > 0)) throw core::InputError(flag, fmt::format("'{}': factor {} must be > 0", text, f));
  }
  return factors;
}

std::string StressRequest::Validate() const {
  if (scenario_path.empty()) return "SCENARIO is required";
  if (plant != "flow" && plant != "sumo") return fmt::format("--plant '{}' must be flow or sumo", plant);
  if (controllers.empty()) return "--controllers must name at least one controller";
  if (demand_factors.empty()) return "--demand-factors must give at least one factor";
  if (!std::is_sorted(demand_factors.begin(), demand_factors.end()))
    return "--demand-factors must be in ascending order";
  if (!(fleet_demand_factor > 0))
    return fmt::format("--fleet-demand-factor {} must be > 0", fleet_demand_factor);
  if (out_dir.empty()) return "--out DIR is required";
  if (bagflow_program.empty()) return "the bagflow program to run is not known";
  if (seed < 0) return fmt::format("--seed {} must be >= 0", seed);
  if (jobs < 1 || jobs > 256) return fmt::format("--jobs {} must be in [1, 256]", jobs);
  return "";
}

std::vector<StressPoint> StressPoints(const network::Scenario& scenario, const StressRequest& request) {
  std::vector<StressPoint> points;
  auto add = [&](const std::string& controller, const std::string& curve, double demand, double fleet) {
    network::ScenarioOverrides o;
    o.demand_factor = demand;
    o.fleet_factor = fleet;
    StressPoint p;
    p.controller = controller;
    p.curve = curve;
    p.demand_factor = demand;
    p.fleet_factor = fleet;
    p.fleet = network::ApplyOverrides(scenario, o).carts.fleet;  // also refuses what the scenario cannot take
    p.record.name = curve == "demand" ? fmt::format("{}-d{}", controller, FactorName(demand))
                                      : fmt::format("{}-f{}", controller, FactorName(fleet));
    p.record.run_dir = (fs::path(request.out_dir) / "runs" / p.record.name).string();
    points.push_back(std::move(p));
  };
  for (const std::string& c : request.controllers) {
    for (const double f : request.demand_factors) add(c, "demand", f, 1.0);
  }
  for (const std::string& c : request.controllers) {
    for (const double f : request.fleet_factors) add(c, "fleet", request.fleet_demand_factor, f);
  }
  return points;
}

std::vector<StressCapacity> StressCapacities(const std::vector<StressPoint>& points) {
  std::vector<StressCapacity> caps;
  for (const StressPoint& p : points) {
    if (std::none_of(caps.begin(), caps.end(),
                     [&](const StressCapacity& c) { return c.controller == p.controller; }))
      caps.push_back({p.controller});
  }
  for (StressCapacity& cap : caps) {
    std::vector<const StressPoint*> demand, fleet;
    for (const StressPoint& p : points) {
      if (p.controller != cap.controller) continue;
      (p.curve == "demand" ? demand : fleet).push_back(&p);
    }
    if (!demand.empty()) {
      cap.reference_demand_factor = demand.front()->demand_factor;
      cap.reference_on_time_share = demand.front()->on_time_share;
    }
    const StressPoint* before = nullptr;
    for (const StressPoint* p : demand) {
      if (p->throughput_bags_per_h && (!cap.saturation_throughput_bags_per_h ||
                                       *p->throughput_bags_per_h > *cap.saturation_throughput_bags_per_h)) {
        cap.saturation_throughput_bags_per_h = p->throughput_bags_per_h;
        cap.saturation_demand_factor = p->demand_factor;
      }
      if (!cap.reference_on_time_share || !p->on_time_share || cap.capacity_demand_factor) continue;
      const double threshold = kCapacityShare * *cap.reference_on_time_share;
      if (*p->on_time_share < threshold) {
        cap.capacity_demand_factor = p->demand_factor;
        cap.capacity_interpolated = p->demand_factor;
        if (before != nullptr && before->on_time_share && *before->on_time_share > *p->on_time_share) {
          const double w =
              (*before->on_time_share - threshold) / (*before->on_time_share - *p->on_time_share);
          cap.capacity_interpolated = before->demand_factor + w * (p->demand_factor - before->demand_factor);
        }
      }
      before = p;
    }
    for (const StressPoint* p : fleet) {
      if (p->on_time_share &&
          (!cap.fleet_best_on_time_share || *p->on_time_share > *cap.fleet_best_on_time_share))
        cap.fleet_best_on_time_share = p->on_time_share;
    }
    for (const StressPoint* p : fleet) {  // ascending fleet factors: the first that reaches 95 % of the best
      if (cap.fleet_best_on_time_share && p->on_time_share && !cap.fleet_95 &&
          *p->on_time_share >= kCapacityShare * *cap.fleet_best_on_time_share)
        cap.fleet_95 = p->fleet;
    }
  }
  return caps;
}

std::string StressCsv(const network::Scenario& scenario, const std::string& plant,
                      const std::vector<StressPoint>& points) {
  std::string csv =
      "scenario,plant,controller,curve,demand_factor,fleet_factor,fleet,state,status,bags_total,bags_"
      "delivered,"
      "on_time_share,loss_share,throughput_bags_per_h,delay_s,system_time_mean_s,gridlock,run_dir\n";
  for (const StressPoint& p : points) {
    const auto& s = p.record.summary;
    csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(scenario.name), plant,
        CsvField(p.controller), p.curve, CsvNumber(p.demand_factor), CsvNumber(p.fleet_factor), p.fleet,
        CsvField(ToString(p.record.state)), s ? std::string(co_sim::ToString(s->status)) : std::string(),
        Field(Opt(p.record, &co_sim::Kpi::bags_total)), Field(Opt(p.record, &co_sim::Kpi::bags_delivered)),
        Field(p.on_time_share), Field(p.loss_share), Field(p.throughput_bags_per_h), Field(p.delay_s),
        Field(p.system_time_mean_s), s ? (s->kpi.gridlock ? "1" : "0") : "", CsvField(p.record.run_dir));
  }
  return csv;
}

std::string CapacityCsv(const network::Scenario& scenario, const std::string& plant,
                        const std::vector<StressCapacity>& capacities) {
  std::string csv =
      "scenario,plant,controller,reference_demand_factor,reference_on_time_share,capacity_demand_factor,"
      "capacity_interpolated,saturation_throughput_bags_per_h,saturation_demand_factor,fleet_95,"
      "fleet_best_on_time_share\n";
  for (const StressCapacity& c : capacities) {
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(scenario.name), plant,
                    CsvField(c.controller), CsvNumber(c.reference_demand_factor),
                    Field(c.reference_on_time_share), Field(c.capacity_demand_factor),
                    Field(c.capacity_interpolated), Field(c.saturation_throughput_bags_per_h),
                    Field(c.saturation_demand_factor), Field(c.fleet_95), Field(c.fleet_best_on_time_share));
  }
  return csv;
}

std::string CapacityTable(const network::Scenario& scenario, const std::string& plant,
                          const std::vector<StressCapacity>& capacities) {
  auto pct = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.1f} %", 100.0 * *v) : std::string("-");
  };
  auto num = [](const std::optional<double>& v, const char* f) {
    return v ? fmt::format(fmt::runtime(f), *v) : std::string("-");
  };
  std::string t = fmt::format(
      "{} on the {} plant: capacity = first demand factor with on-time share < 95 % of its value at the "
      "smallest factor\n{:<14} {:>12} {:>10} {:>12} {:>16} {:>10} {:>10} {:>12}\n",
      scenario.name, plant, "controller", "on time ref", "capacity", "(interp.)", "sat. bags/h", "at factor",
      "fleet 95 %", "fleet best");
  for (const StressCapacity& c : capacities) {
    t +=
        fmt::format("{:<14} {:>12} {:>10} {:>12} {:>16} {:>10} {:>10} {:>12}\n", c.controller,
                    pct(c.reference_on_time_share),
                    c.capacity_demand_factor ? FactorName(*c.capacity_demand_factor) : std::string("none"),
                    num(c.capacity_interpolated, "{:.2f}"), num(c.saturation_throughput_bags_per_h, "{:.0f}"),
                    num(c.saturation_demand_factor, "{:g}"), c.fleet_95 ? std::to_string(*c.fleet_95) : "-",
                    pct(c.fleet_best_on_time_share));
  }
  return t;
}

StressResult RunStress(const network::Scenario& scenario, const StressRequest& request) {
  if (const std::string error = request.Validate(); !error.empty())
    throw core::InputError("bagflow stress", error);
  const std::vector<std::string> available = co_sim::ControllersForView(scenario.view);
  for (const std::string& c : request.controllers) {
    if (std::find(available.begin(), available.end(), c) == available.end()) {
      throw core::InputError(scenario.source_path,
                             fmt::format("controller '{}' is not available for the {} view (available: {})",
                                         c, network::ToString(scenario.view), fmt::join(available, ", ")));
    }
  }
  StressResult result;
  result.points = StressPoints(scenario, request);
  std::vector<PoolRun> runs;
  for (const StressPoint& p : result.points) runs.push_back(RunOf(p, request));
  RunPoolOptions pool;
  pool.jobs = request.jobs;
  pool.resume = request.resume;
  pool.stop_requested = request.stop_requested;
  fs::create_directories(request.out_dir);
  std::vector<PoolRunRecord> records = RunPool(runs, pool);
  for (std::size_t i = 0; i < records.size(); ++i) {
    result.points[i].record = std::move(records[i]);
    Fill(&result.points[i]);
    const PoolRunState state = result.points[i].record.state;
    result.failed += state == PoolRunState::kFailed;
    result.interrupted =
        result.interrupted || state == PoolRunState::kInterrupted || state == PoolRunState::kNotStarted;
  }
  result.capacities = StressCapacities(result.points);
  const fs::path dir(request.out_dir);
  std::vector<PoolRunRecord> all;
  for (const StressPoint& p : result.points) all.push_back(p.record);
  WriteText(dir / kStressCsv, StressCsv(scenario, request.plant, result.points));
  WriteText(dir / kCapacityCsv, CapacityCsv(scenario, request.plant, result.capacities));
  WriteText(dir / kRunsCsv, PoolRecordsCsv(all));
  result.files = {(dir / kStressCsv).string(), (dir / kCapacityCsv).string(), (dir / kRunsCsv).string()};
  if (request.plots) {
    const std::string title =
        fmt::format("{} on the {} plant: capacity curves", scenario.name, request.plant);
    for (const std::string& png : DrawPlots(result.points, title, dir)) result.files.push_back(png);
  }
  return result;
}

}  // namespace bagflow::studies
