#include "studies/sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>

#include <fmt/format.h>

#include "co_sim/run.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/gnuplot.h"
#include "core/log.h"
#include "core/steps.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::studies {
namespace {

namespace fs = std::filesystem;

constexpr char kSweepCsv[] = "sweep.csv";
constexpr char kAggregateCsv[] = "aggregate.csv";
constexpr char kRunsCsv[] = "runs.csv";

// The value of `point` on the axis `key`, or nullptr when the sweep has no such axis.
const std::string* ValueOf(const Sweep& sweep, const SweepPoint& point, const std::string& key) {
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    if (sweep.axes[a].key == key) return &point.values[a];
  }
  return nullptr;
}

std::string ValueOr(const Sweep& sweep, const SweepPoint& point, const std::string& key,
                    const std::string& fallback) {
  const std::string* v = ValueOf(sweep, point, key);
  return v ? *v : fallback;
}

double FactorOf(const Sweep& sweep, const SweepPoint& point, const std::string& key) {
  const std::string* v = ValueOf(sweep, point, key);
  return v ? std::stod(*v) : 1.0;
}

std::vector<network::ScenarioSetting> SettingsOf(const Sweep& sweep, const SweepPoint& point) {
  std::vector<network::ScenarioSetting> settings;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    if (sweep.axes[a].key.starts_with(kSweepSetPrefix))
      settings.push_back({sweep.axes[a].key.substr(std::string(kSweepSetPrefix).size()), point.values[a]});
  }
  return settings;
}

// The axes that tell a run's group in aggregate.csv: every axis but the seed.
bool GroupAxis(const SweepAxis& axis) { return axis.key != "seed"; }

std::string GroupKey(const Sweep& sweep, const SweepPoint& point) {
  std::string key;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    if (GroupAxis(sweep.axes[a])) key += point.values[a] + '\x1f';
  }
  return key;
}

// The scenario as a run of `point` loads it (file and settings, no factors): for normalised demand.
struct LoadedScenarios {
  std::map<std::string, network::Scenario> by_key;
  const network::Scenario& Get(const Sweep& sweep, const SweepPoint& point) {
    const std::string file = ValueOr(sweep, point, "scenario", "");
    const std::vector<network::ScenarioSetting> settings = SettingsOf(sweep, point);
    std::string key = file;
    for (const network::ScenarioSetting& s : settings) key += '\x1f' + s.Text();
    auto it = by_key.find(key);
    if (it == by_key.end())
      it = by_key.emplace(key, network::LoadScenario(file, std::nullopt, settings)).first;
    return it->second;
  }
};

// ---- checks before any run ------------------------------------------------------------------------------

void CheckScenarios(const Sweep& sweep, const std::vector<SweepPoint>& points) {
  LoadedScenarios loaded;
  std::set<std::string> checked;
  for (const SweepPoint& p : points) {
    const std::string file = ValueOr(sweep, p, "scenario", "");
    const std::string controller = ValueOr(sweep, p, "controller", "");
    const std::string disturbance = ValueOr(sweep, p, "disturbance", "nominal");
    const std::string plant = ValueOr(sweep, p, "plant", "flow");
    network::ScenarioOverrides o;
    o.demand_factor = FactorOf(sweep, p, "demand_factor");
    o.fleet_factor = FactorOf(sweep, p, "fleet_factor");
    o.capacity_factor = FactorOf(sweep, p, "capacity_factor");
    std::string key = GroupKey(sweep, p);
    if (!checked.insert(key).second) continue;
    const network::Scenario& file_scenario = loaded.Get(sweep, p);
    const network::Scenario scenario = network::ApplyOverrides(file_scenario, o);
    const std::vector<std::string> available = co_sim::ControllersForView(scenario.view);
    if (std::find(available.begin(), available.end(), controller) == available.end()) {
      throw core::InputError(
          sweep.source_path,
          fmt::format("controllers: '{}' is not available for the {} view of '{}' "
                      "(available: {})",
                      controller, network::ToString(scenario.view), file, fmt::join(available, ", ")));
    }
    if (plant == "sumo" && scenario.view == network::View::kVertical) {
      throw core::InputError(
          sweep.source_path,
          fmt::format("plants: sumo needs the node or link view ('{}' is vertical)", file));
    }
    const network::NetworkGraph graph = network::NetworkGraph::Build(scenario);
    const model::DemandIndex demand = model::DemandIndex::Build(scenario, graph);
    try {
      model::MakeDisturbance(scenario, demand, disturbance, 1);
    } catch (const core::InputError& e) {
      throw core::InputError(sweep.source_path, fmt::format("disturbances: '{}': {}", disturbance, e.what()));
    }
  }
}

// ---- reading the runs back ------------------------------------------------------------------------------

CompareRow RowOf(const Sweep& sweep, const SweepPoint& point, const PoolRunRecord& record) {
  CompareRow row;
  row.name = point.name;
  row.controller = ValueOr(sweep, point, "controller", "");
  row.disturbance = ValueOr(sweep, point, "disturbance", "nominal");
  row.run_dir = (fs::path("runs") / point.name).string();
  if (record.usable()) {
    row.result = *record.summary;
    row.horizon = row.result.options.horizon;
    row.iterations = row.result.options.ilp_iterations;
  } else {  // what the run was to be, without results
    row.result.scenario = fs::path(ValueOr(sweep, point, "scenario", "")).stem().string();
    row.result.plant = ValueOr(sweep, point, "plant", "");
    row.result.controller = row.controller;
    row.result.options.disturbance = row.disturbance;
    row.result.seed = std::stoi(ValueOr(sweep, point, "seed", "1"));
    if (const std::string* h = ValueOf(sweep, point, "horizon")) row.result.options.horizon = std::stoi(*h);
  }
  return row;
}

// Table 4.61's normalised columns within each set of runs that differ only in the controller (and horizon).
void FillNormalised(const Sweep& sweep, std::vector<SweepRow>* rows) {
  std::map<std::string, std::vector<std::size_t>> sets;
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const SweepRow& r = (*rows)[i];
    if (!r.record.usable()) continue;
    std::string key;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      const std::string& k = sweep.axes[a].key;
      if (k != "controller" && k != "horizon" && k != "ilp_iterations") key += r.point.values[a] + '\x1f';
    }
    sets[key].push_back(i);
  }
  LoadedScenarios loaded;
  for (const auto& [key, members] : sets) {
    std::vector<CompareRow> compare;
    for (const std::size_t i : members) compare.push_back((*rows)[i].compare);
    FillNormalisedColumns(loaded.Get(sweep, (*rows)[members.front()].point), &compare);
    for (std::size_t k = 0; k < members.size(); ++k) (*rows)[members[k]].compare = std::move(compare[k]);
  }
}

std::vector<std::string> Destinations(const std::vector<SweepRow>& rows) {
  std::vector<std::string> destinations;
  for (const SweepRow& r : rows) {
    for (const co_sim::DestinationKpi& d : r.compare.result.per_destination) {
      if (std::find(destinations.begin(), destinations.end(), d.id) == destinations.end())
        destinations.push_back(d.id);
    }
  }
  return destinations;
}

// The swept values sweep.csv adds after compare.csv's columns: those compare.csv has no column for.
bool ExtraColumn(const SweepAxis& axis) {
  return axis.key == "demand_factor" || axis.key == "fleet_factor" || axis.key == "capacity_factor" ||
         axis.key == "ilp_iterations" || axis.key.starts_with(kSweepSetPrefix);
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + core::CsvField(fields[i]);
  return line + "\n";
}

// ---- aggregation ----------------------------------------------------------------------------------------

struct Metric {
  const char* name;
  std::optional<double> (*get)(const SweepRow&);
};
const Metric kMetrics[] = {
    {"on_time_share",
     [](const SweepRow& r) -> std::optional<double> { return r.compare.result.kpi.on_time_share; }},
    {"loss_share",
     [](const SweepRow& r) -> std::optional<double> { return r.compare.result.kpi.loss_share; }},
    {"closed_loop_cost", [](const SweepRow& r) { return r.compare.result.kpi.closed_loop_cost; }},
    {"closed_loop_cost_normalised", [](const SweepRow& r) { return r.compare.cost_normalised; }},
    {"fallbacks", [](const SweepRow& r) -> std::optional<double> { return r.compare.result.kpi.fallbacks; }},
};

struct Group {
  std::vector<std::string> values;  // on the group axes
  std::vector<const SweepRow*> rows;
};

std::vector<Group> Groups(const Sweep& sweep, const std::vector<SweepRow>& rows) {
  std::vector<Group> groups;
  std::map<std::string, std::size_t> index;
  for (const SweepRow& r : rows) {
    const std::string key = GroupKey(sweep, r.point);
    auto [it, inserted] = index.emplace(key, groups.size());
    if (inserted) {
      Group g;
      for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
        if (GroupAxis(sweep.axes[a])) g.values.push_back(r.point.values[a]);
      }
      groups.push_back(std::move(g));
    }
    groups[it->second].rows.push_back(&r);
  }
  return groups;
}

std::optional<SampleStats> StatsOf(const Group& g, const Metric& m) {
  std::vector<double> values;
  for (const SweepRow* r : g.rows) {
    if (!r->record.usable()) continue;
    if (const std::optional<double> v = m.get(*r)) values.push_back(*v);
  }
  return ComputeSampleStats(values);
}

int Usable(const Group& g) {
  return static_cast<int>(
      std::count_if(g.rows.begin(), g.rows.end(), [](const SweepRow* r) { return r->record.usable(); }));
}

std::vector<std::string> GroupHeader(const Sweep& sweep) {
  std::vector<std::string> h;
  for (const SweepAxis& a : sweep.axes) {
    if (GroupAxis(a)) h.push_back(a.key);
  }
  return h;
}

// ---- plots ----------------------------------------------------------------------------------------------

// The swept variable on the x axis: the first group axis with more than one value, other than the
// scenario, plant and controller (those tell the lines apart); the controller when there is none.
std::size_t XAxis(const Sweep& sweep) {
  const std::vector<std::string> skip = {"scenario", "plant", "controller"};
  std::size_t g = 0, controller = 0;
  for (const SweepAxis& a : sweep.axes) {
    if (!GroupAxis(a)) continue;
    if (a.key == "controller") controller = g;
    if (a.values.size() > 1 && std::find(skip.begin(), skip.end(), a.key) == skip.end()) return g;
    ++g;
  }
  return controller;
}

// The plot's x positions (the x axis' values in sweep order) and lines (one per combination of the other
// group axes' values with more than one value), each with its groups.
struct PlotLayout {
  std::vector<std::string> xs;
  std::vector<std::string> labels;
  std::vector<std::vector<const Group*>> members;
};

PlotLayout Layout(const Sweep& sweep, const std::vector<Group>& groups, std::size_t x) {
  std::vector<const SweepAxis*> group_axes;
  for (const SweepAxis& a : sweep.axes) {
    if (GroupAxis(a)) group_axes.push_back(&a);
  }
  PlotLayout p;
  for (const Group& g : groups) {
    if (std::find(p.xs.begin(), p.xs.end(), g.values[x]) == p.xs.end()) p.xs.push_back(g.values[x]);
    std::string label;
    for (std::size_t k = 0; k < g.values.size(); ++k) {
      if (k != x && group_axes[k]->values.size() > 1) label += (label.empty() ? "" : " ") + g.values[k];
    }
    const auto it = std::find(p.labels.begin(), p.labels.end(), label);
    if (it == p.labels.end()) {
      p.labels.push_back(label);
      p.members.push_back({&g});
    } else {
      p.members[it - p.labels.begin()].push_back(&g);
    }
  }
  return p;
}

// One data block per line: x position, x label, then mean and CI half-width of on-time share and loss.
std::string PlotData(const PlotLayout& p, std::size_t x) {
  auto num = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.10g}", *v) : std::string("NaN");
  };
  std::string gp;
  for (std::size_t l = 0; l < p.labels.size(); ++l) {
    gp += fmt::format("$line{} << EOD\n", l);
    for (const Group* g : p.members[l]) {
      const std::size_t pos = std::find(p.xs.begin(), p.xs.end(), g->values[x]) - p.xs.begin();
      gp += fmt::format("{} {}", pos, core::GnuplotString(g->values[x]));
      for (const Metric* m : {&kMetrics[0], &kMetrics[1]}) {  // on_time_share, loss_share
        const std::optional<SampleStats> s = StatsOf(*g, *m);
        gp += fmt::format(" {} {}", s ? num(s->mean) : "NaN", s ? num(s->ci95_half.value_or(0.0)) : "NaN");
      }
      gp += "\n";
    }
    gp += "EOD\n";
  }
  return gp;
}

std::vector<std::string> DrawPlots(const Sweep& sweep, const std::vector<SweepRow>& rows,
                                   const fs::path& dir) {
  const std::size_t x = XAxis(sweep);
  const std::vector<Group> groups = Groups(sweep, rows);
  const PlotLayout p = Layout(sweep, groups, x);  // points into `groups`
  std::string gp = PlotData(p, x);
  // The lines side by side around each x position, so that their error bars do not hide each other.
  const double spread = p.labels.size() > 1 ? 0.3 / static_cast<double>(p.labels.size() - 1) : 0.0;
  gp += "set terminal pngcairo size 1200,500 noenhanced font 'sans,10'\nset grid\nset key outside right\n";
  gp += "set output 'sweep.png'\nset multiplot layout 1,2 title " +
        core::GnuplotString(fmt::format("{}: mean and 95 % confidence interval over the seeds", sweep.name)) +
        "\nset xlabel " + core::GnuplotString(GroupHeader(sweep)[x]) +
        fmt::format("\nset xrange [-0.5:{}]\nset xtics (", p.xs.size() - 0.5);
  for (std::size_t i = 0; i < p.xs.size(); ++i)
    gp += fmt::format("{}{} {}", i ? ", " : "", core::GnuplotString(p.xs[i]), i);
  gp += ")\n";
  const char* ylabels[] = {"on-time share", "loss share"};
  for (int panel = 0; panel < 2; ++panel) {
    gp += "set ylabel " + core::GnuplotString(ylabels[panel]) + "\nplot ";
    for (std::size_t l = 0; l < p.labels.size(); ++l) {
      const double shift = p.labels.size() > 1 ? -0.15 + spread * static_cast<double>(l) : 0.0;
      gp += fmt::format("{}$line{} using ($1+{:.4f}):{}:{} with yerrorlines lw 2 pt 7 title {}",
                        l ? ", " : "", l, shift, 3 + 2 * panel, 4 + 2 * panel,
                        core::GnuplotString(p.labels[l].empty() ? sweep.name : p.labels[l]));
    }
    gp += "\n";
  }
  gp += "unset multiplot\nset output\n";
  core::WriteFileAtomically((dir / "sweep.gp").string(), gp);
  fs::remove(dir / "sweep.png");
  const core::ProcessResult r = core::RunGnuplot(
      {"gnuplot", (dir / "sweep.gp").string(), dir.string(), (dir / "sweep_plots.log").string()});
  if (r.ok() && fs::is_regular_file(dir / "sweep.png")) return {(dir / "sweep.png").string()};
  core::Log(core::LogLevel::kWarning, "sweep plots not drawn; see {}", (dir / "sweep_plots.log").string());
  return {};
}

}  // namespace

std::vector<std::string> SweepRunArgv(const Sweep& sweep, const SweepPoint& point, const std::string& program,
                                      const std::string& run_dir) {
  std::vector<std::string> argv = {program,
                                   "run",
                                   ValueOr(sweep, point, "scenario", ""),
                                   "--plant",
                                   ValueOr(sweep, point, "plant", "flow"),
                                   "--controller",
                                   ValueOr(sweep, point, "controller", ""),
                                   "--seed",
                                   ValueOr(sweep, point, "seed", "1"),
                                   "--disturbance",
                                   ValueOr(sweep, point, "disturbance", "nominal"),
                                   "--out",
                                   run_dir,
                                   "--no-plots"};
  const std::pair<const char*, const char*> flags[] = {{"demand_factor", "--demand-factor"},
                                                       {"fleet_factor", "--fleet-factor"},
                                                       {"capacity_factor", "--capacity-factor"},
                                                       {"horizon", "--horizon"},
                                                       {"ilp_iterations", "--ilp-iterations"}};
  for (const auto& [key, flag] : flags) {
    if (const std::string* v = ValueOf(sweep, point, key)) argv.insert(argv.end(), {flag, *v});
  }
  for (const network::ScenarioSetting& s : SettingsOf(sweep, point))
    argv.insert(argv.end(), {"--set", s.Text()});
  return argv;
}

std::string SweepRequest::Validate() const {
  if (sweep_path.empty()) return "SWEEP is required";
  if (out_dir.empty()) return "--out DIR is required";
  if (bagflow_program.empty()) return "the bagflow program to run is not known";
  if (jobs < 1 || jobs > 256) return fmt::format("--jobs {} must be in [1, 256]", jobs);
  return "";
}

SweepPlan PlanSweep(const SweepRequest& request) {
  if (const std::string error = request.Validate(); !error.empty())
    throw core::InputError("bagflow sweep", error);
  SweepPlan plan;
  plan.sweep = LoadSweep(request.sweep_path);
  plan.points = RestrictSweep(plan.sweep, ExpandSweep(plan.sweep), request.only);
  if (plan.points.empty()) throw core::InputError("--only", "no run of the sweep is left");
  CheckScenarios(plan.sweep, plan.points);
  for (const SweepPoint& p : plan.points) {
    const std::string dir = (fs::path(request.out_dir) / "runs" / p.name).string();
    plan.runs.push_back({p.name, SweepRunArgv(plan.sweep, p, request.bagflow_program, dir), dir});
  }
  plan.pool.jobs = request.jobs;
  plan.pool.resume = request.resume;
  plan.pool.retry_failed = request.retry_failed;
  plan.pool.progress = request.progress;
  plan.pool.stop_requested = request.stop_requested;
  CheckPoolRuns(plan.runs, plan.pool);
  return plan;
}

std::optional<SampleStats> ComputeSampleStats(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  SampleStats s;
  s.n = static_cast<int>(values.size());
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n >= 2) {
    double squares = 0.0;
    for (const double v : values) squares += (v - s.mean) * (v - s.mean);
    s.std_dev = std::sqrt(squares / (s.n - 1));
    s.ci95_half = StudentT975(s.n - 1) * *s.std_dev / std::sqrt(static_cast<double>(s.n));
  }
  return s;
}

// P(|T| < t) for Student's t with integer dof, by the finite series of Abramowitz & Stegun 26.7.3 (odd)
// and 26.7.4 (even) in θ = atan(t / √ν); the quantile by bisection on it.
double StudentT975(int dof) {
  BAGFLOW_ASSERT(dof >= 1, "Student's t needs dof >= 1, not {}", dof);
  auto central = [dof](double t) {
    const double theta = std::atan(t / std::sqrt(static_cast<double>(dof)));
    const double c = std::cos(theta), s = std::sin(theta);
    if (dof % 2 == 1) {
      double term = c, sum = dof > 1 ? c : 0.0;
      for (int k = 3; k <= dof - 2; k += 2) {
        term *= c * c * (k - 1) / k;
        sum += term;
      }
      return 2.0 / std::numbers::pi * (theta + s * sum);
    }
    double term = 1.0, sum = 1.0;
    for (int k = 2; k <= dof - 2; k += 2) {
      term *= c * c * (k - 1) / k;
      sum += term;
    }
    return s * sum;
  };
  double lo = 0.0, hi = 1000.0;  // t(0.975, 1) = 12.7
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (central(mid) < 0.95 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string SweepCsv(const Sweep& sweep, const std::vector<SweepRow>& rows) {
  const std::vector<std::string> destinations = Destinations(rows);
  std::vector<std::string> header = CompareCsvHeader(destinations);
  header.insert(header.end(), {"run", "state", "status", "exit_code", "scenario_file"});
  for (const SweepAxis& a : sweep.axes) {
    if (ExtraColumn(a)) header.push_back(a.key);
  }
  std::string text = CsvLine(header);
  for (const SweepRow& r : rows) {
    std::vector<std::string> f = CompareCsvRecord(r.compare, destinations);
    if (!r.record.usable()) {  // no KPIs: empty fields, not the defaults of an empty summary
      const std::set<std::string> kept = {"scenario",   "plant",       "controller", "horizon",
                                          "iterations", "disturbance", "seed",       "run_dir"};
      for (std::size_t k = 0; k < f.size(); ++k) {
        if (!kept.contains(header[k])) f[k].clear();
      }
    }
    f.insert(f.end(), {r.point.name, ToString(r.record.state),
                       r.record.summary ? std::string(co_sim::ToString(r.record.summary->status)) : "",
                       std::to_string(r.record.exit_code), ValueOr(sweep, r.point, "scenario", "")});
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      if (ExtraColumn(sweep.axes[a])) f.push_back(r.point.values[a]);
    }
    text += CsvLine(f);
  }
  return text;
}

std::string AggregateCsv(const Sweep& sweep, const std::vector<SweepRow>& rows) {
  std::vector<std::string> header = GroupHeader(sweep);
  header.insert(header.end(), {"runs", "n", "failed"});
  for (const Metric& m : kMetrics) {
    for (const char* s : {"_mean", "_std", "_ci95_low", "_ci95_high"})
      header.push_back(m.name + std::string(s));
  }
  std::string text = CsvLine(header);
  auto number = [](const std::optional<double>& v) { return v ? core::CsvNumber(*v) : std::string(); };
  for (const Group& g : Groups(sweep, rows)) {
    std::vector<std::string> f = g.values;
    const int failed = static_cast<int>(std::count_if(g.rows.begin(), g.rows.end(), [](const SweepRow* r) {
      return r->record.state == PoolRunState::kFailed;
    }));
    f.insert(f.end(), {std::to_string(g.rows.size()), std::to_string(Usable(g)), std::to_string(failed)});
    for (const Metric& m : kMetrics) {
      const std::optional<SampleStats> s = StatsOf(g, m);
      std::optional<double> low, high;
      if (s && s->ci95_half) low = s->mean - *s->ci95_half, high = s->mean + *s->ci95_half;
      f.insert(f.end(), {s ? core::CsvNumber(s->mean) : "", number(s ? s->std_dev : std::nullopt),
                         number(low), number(high)});
    }
    text += CsvLine(f);
  }
  return text;
}

std::string AggregateTable(const Sweep& sweep, const std::vector<SweepRow>& rows) {
  const std::vector<std::string> header = GroupHeader(sweep);
  std::vector<std::size_t> shown;  // the group axes with more than one value
  std::size_t g = 0;
  for (const SweepAxis& a : sweep.axes) {
    if (!GroupAxis(a)) continue;
    if (a.values.size() > 1) shown.push_back(g);
    ++g;
  }
  auto cell = [](const std::optional<SampleStats>& s, double scale, const char* format) {
    if (!s) return std::string("-");
    std::string text = fmt::format(fmt::runtime(format), scale * s->mean);
    if (s->ci95_half) text += fmt::format(fmt::runtime(" ± " + std::string(format)), scale * *s->ci95_half);
    return text;
  };
  std::string t =
      fmt::format("{}: mean ± 95 % confidence interval (Student's t) over the seeds\n", sweep.name);
  std::string head;
  for (const std::size_t k : shown) head += fmt::format("{:<14} ", header[k]);
  t += head + fmt::format("{:>4} {:>6} {:>18} {:>16} {:>18}\n", "n", "failed", "on time [%]", "loss [%]",
                          "cost / reference");
  for (const Group& grp : Groups(sweep, rows)) {
    std::string line;
    for (const std::size_t k : shown) line += fmt::format("{:<14} ", grp.values[k]);
    const int failed =
        static_cast<int>(std::count_if(grp.rows.begin(), grp.rows.end(), [](const SweepRow* r) {
          return r->record.state == PoolRunState::kFailed;
        }));
    t += line + fmt::format("{:>4} {:>6} {:>18} {:>16} {:>18}\n", Usable(grp), failed,
                            cell(StatsOf(grp, kMetrics[0]), 100.0, "{:.1f}"),
                            cell(StatsOf(grp, kMetrics[1]), 100.0, "{:.2f}"),
                            cell(StatsOf(grp, kMetrics[3]), 1.0, "{:.3f}"));
  }
  return t;
}

SweepResult FinishSweep(const SweepPlan& plan, const SweepRequest& request,
                        std::vector<PoolRunRecord> records) {
  BAGFLOW_ASSERT(records.size() == plan.points.size(), "{} records for {} runs", records.size(),
                 plan.points.size());
  SweepResult result;
  for (std::size_t i = 0; i < records.size(); ++i) {
    SweepRow row{plan.points[i], std::move(records[i]), {}};
    row.compare = RowOf(plan.sweep, row.point, row.record);
    const PoolRunState state = row.record.state;
    result.failed += state == PoolRunState::kFailed;
    result.interrupted =
        result.interrupted || state == PoolRunState::kInterrupted || state == PoolRunState::kNotStarted;
    result.rows.push_back(std::move(row));
  }
  FillNormalised(plan.sweep, &result.rows);
  const fs::path dir(request.out_dir);
  fs::create_directories(dir);
  std::vector<PoolRunRecord> all;
  for (const SweepRow& r : result.rows) all.push_back(r.record);
  core::WriteFileAtomically((dir / kSweepCsv).string(), SweepCsv(plan.sweep, result.rows));
  core::WriteFileAtomically((dir / kAggregateCsv).string(), AggregateCsv(plan.sweep, result.rows));
  core::WriteFileAtomically((dir / kRunsCsv).string(), PoolRecordsCsv(all));
  result.files = {(dir / kSweepCsv).string(), (dir / kAggregateCsv).string(), (dir / kRunsCsv).string()};
  if (request.plots) {
    for (const std::string& png : DrawPlots(plan.sweep, result.rows, dir)) result.files.push_back(png);
  }
  return result;
}

SweepResult RunSweep(const SweepRequest& request) {
  const SweepPlan plan = PlanSweep(request);
  fs::create_directories(request.out_dir);
  return FinishSweep(plan, request, RunPool(plan.runs, plan.pool));
}

}  // namespace bagflow::studies
