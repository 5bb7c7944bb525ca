#include "co_sim/plots.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "co_sim/run_result.h"
#include "core/error.h"
#include "core/files.h"
#include "core/gnuplot.h"
#include "core/process.h"

namespace bagflow::co_sim {
namespace {

constexpr char kScriptFile[] = "plots.gp";
constexpr char kLogFile[] = "plots.log";
constexpr char kWindowColour[] = "#c8e6c9";  // light green, as the thesis' shaded windows
constexpr char kLineColour[] = "#1565c0";
constexpr int kKeyColumns = 5;  // legend entries per row below a plot

// One PNG and the gnuplot commands that draw it.
struct Figure {
  std::string png;
  std::string commands;
};

using core::GnuplotString;

// Coordinates in the script keep the CSV's precision; numbers in titles are for reading.
std::string GpNumber(double value) { return fmt::format("{:.10g}", value); }
std::string Readable(double value) {
  if (std::abs(value - std::round(value)) < 1e-9) value = std::round(value);  // rounding noise
  if (value == 0.0) value = 0.0;                                              // no "-0"
  if (value == std::round(value) && std::abs(value) < 1e15) return fmt::format("{:.0f}", value);
  return fmt::format("{:.4g}", value);
}

// A run's time-series columns "<prefix><id>]", as (id, 1-based gnuplot column).
struct Series {
  std::string id;
  int column = 0;
};

std::vector<Series> SeriesWithPrefix(const TimeSeries& ts, std::string_view prefix) {
  std::vector<Series> series;
  for (std::size_t c = 0; c < ts.columns.size(); ++c) {
    const std::string& name = ts.columns[c];
    if (name.size() > prefix.size() + 1 && name.starts_with(prefix) && name.back() == ']') {
      series.push_back(
          {name.substr(prefix.size(), name.size() - prefix.size() - 1), static_cast<int>(c) + 1});
    }
  }
  return series;
}

std::optional<int> ColumnOf(const TimeSeries& ts, std::string_view name) {
  const auto it = std::find(ts.columns.begin(), ts.columns.end(), name);
  if (it == ts.columns.end()) return std::nullopt;
  return static_cast<int>(it - ts.columns.begin()) + 1;
}

// Whether any of the (1-based) columns holds a number in some row: gnuplot fails on a plot without points.
bool HasData(const TimeSeries& ts, const std::vector<Series>& series) {
  for (const auto& row : ts.rows) {
    for (const Series& s : series) {
      if (std::isfinite(row[s.column - 1])) return true;
    }
  }
  return false;
}

std::string SafeFileStem(std::string_view id) {
  std::string stem(id);
  for (char& c : stem) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  return stem;
}

// What the figures share: the run's identity for the titles, the time column and the x range.
struct PlotContext {
  const RunResult& run;
  int time_column = 0;
  double t_first_s = 0.0;
  double t_last_s = 0.0;

  std::string RunLine() const {
    return fmt::format("{}: controller {}, {} plant, seed {}", run.scenario, run.controller, run.plant,
                       run.seed);
  }
  // The head of a figure: output file, titles, axes. The x range covers the recorded time.
  // `key_entries` sizes the bottom margin: gnuplot lets a key below the plot run into the x label.
  std::string Head(const std::string& png, const std::string& title, const std::string& ylabel,
                   int key_entries) const {
    std::string out = fmt::format("\n# ---- {}\nset output {}\n", png, GnuplotString(png));
    out += fmt::format("set title {}\n", GnuplotString(title + "\n" + RunLine()));
    out += fmt::format("set xlabel {}\nset ylabel {}\n", GnuplotString("time t (s)"), GnuplotString(ylabel));
    const double t_end = std::max(t_last_s, t_first_s + 1.0);
    out += fmt::format("set xrange [{}:{}]\nset yrange [0:*]\n", GpNumber(t_first_s), GpNumber(t_end));
    const int key_rows = (key_entries + kKeyColumns - 1) / kKeyColumns;
    out += fmt::format("set bmargin {}\n", 4 + key_rows);
    return out;
  }
  // "'timeseries.csv' skip 1 using <t>:<y>" for a plot element.
  std::string Data(const std::string& y) const {
    return fmt::format("{} skip 1 using {}:{}", GnuplotString(kTimeSeriesFile), time_column, y);
  }
};

std::optional<Figure> InflowFigure(const PlotContext& ctx, const DestinationKpi& d,
                                   std::set<std::string>& used) {
  const std::optional<int> column = ColumnOf(ctx.run.timeseries, "inflow[" + d.id + "]");
  if (!column || !HasData(ctx.run.timeseries, {{d.id, *column}})) return std::nullopt;
  std::string png = "inflow_" + SafeFileStem(d.id);
  while (used.contains(png + ".png")) png += "_";
  png += ".png";
  used.insert(png);
  const bool has_window = std::isfinite(d.window_open_s) && std::isfinite(d.window_close_s);
  const std::string window = has_window ? fmt::format(" (time window [{}, {}) s, shaded)",
                                                      Readable(d.window_open_s), Readable(d.window_close_s))
                                        : " (no time window)";
  const std::string title = fmt::format(
      "Inflow into unloading station {}{}\n{} bags: {} on time ({:.1f} %), {} early, {} late, {} undelivered",
      d.id, window, Readable(d.bags_total), Readable(d.bags_on_time), 100.0 * d.on_time_share,
      Readable(d.bags_early), Readable(d.bags_late), Readable(d.bags_undelivered));
  std::string out = ctx.Head(png, title, "inflow (bags/s)", has_window ? 2 : 1);
  std::string window_key;
  if (has_window) {
    out += fmt::format(
        "set object 1 rect from {}, graph 0 to {}, graph 1 behind clip fc rgb {} fs solid 1.0 noborder\n",
        GpNumber(d.window_open_s), GpNumber(d.window_close_s), GnuplotString(kWindowColour));
    window_key = fmt::format(", keyentry with boxes fs solid 1.0 noborder fc rgb {} title {}",
                             GnuplotString(kWindowColour), GnuplotString("time window [open, close)"));
  }
  out += fmt::format("plot {} with steps lw 2 lc rgb {} title {}{}\n", ctx.Data(std::to_string(*column)),
                     GnuplotString(kLineColour), GnuplotString("inflow " + d.id), window_key);
  out += "unset object 1\n";
  return Figure{png, out};
}

// One line per series (a step function: the value holds over the step), plus their sum when `total_title`
// is given and there are several.
std::string PlotSeries(const PlotContext& ctx, const std::vector<Series>& series,
                       const std::string& total_title) {
  std::vector<std::string> elements;
  for (std::size_t i = 0; i < series.size(); ++i) {
    // gnuplot cycles 8 colours; the dash pattern changes with each cycle so that every line stays distinct.
    elements.push_back(fmt::format("{} with steps lw 2 dt {} title {}",
                                   ctx.Data(std::to_string(series[i].column)), 1 + (i / 8) % 5,
                                   GnuplotString(series[i].id)));
  }
  if (!total_title.empty() && series.size() > 1) {
    std::string sum;
    for (const Series& s : series) sum += fmt::format("{}column({})", sum.empty() ? "" : "+", s.column);
    elements.push_back(fmt::format("{} with steps lw 2 dt 2 lc rgb 'black' title {}",
                                   ctx.Data("(" + sum + ")"), GnuplotString(total_title)));
  }
  std::string out = "plot ";
  for (std::size_t i = 0; i < elements.size(); ++i) out += (i > 0 ? ", \\\n     " : "") + elements[i];
  return out + "\n";
}

std::optional<Figure> SeriesFigure(const PlotContext& ctx, const std::string& png, std::string_view prefix,
                                   const std::string& title, const std::string& ylabel,
                                   const std::string& total_title) {
  const std::vector<Series> series = SeriesWithPrefix(ctx.run.timeseries, prefix);
  if (series.empty() || !HasData(ctx.run.timeseries, series)) return std::nullopt;
  return Figure{png, ctx.Head(png, title, ylabel,
                              static_cast<int>(series.size()) + (series.size() > 1 && !total_title.empty())) +
                         PlotSeries(ctx, series, total_title)};
}

std::optional<Figure> ControllerFigure(const PlotContext& ctx) {
  const std::vector<ControllerRecord>& log = ctx.run.controller_log;
  const bool any_time =
      std::any_of(log.begin(), log.end(), [](const auto& r) { return std::isfinite(r.solve_ms); });
  if (!any_time) return std::nullopt;
  const bool any_fallback = std::any_of(log.begin(), log.end(), [](const auto& r) { return r.fallback; });
  std::string title = fmt::format("Controller solve time per control step ({} steps, fallbacks: {}",
                                  log.size(), ctx.run.kpi.fallbacks);
  if (const auto& ms = ctx.run.kpi.controller_ms) {
    title += fmt::format("; median {} ms, p95 {} ms, max {} ms", Readable(ms->median), Readable(ms->p95),
                         Readable(ms->max));
  }
  title += ")";
  const std::string png = "controller_time.png";
  std::string out = ctx.Head(png, title, "solve time (ms)", any_fallback ? 2 : 1);
  // controller.csv: step,t_s,solve_ms,status,objective,iterations,fallback (gnuplot honours the quoting).
  const std::string data = fmt::format("{} skip 1 using 2:", GnuplotString(kControllerFile));
  out += fmt::format("plot {}3 with impulses lw 2 lc rgb {} title {}", data, GnuplotString(kLineColour),
                     GnuplotString("solve time"));
  if (any_fallback) {
    out += fmt::format(", \\\n     {}($7 == 1 ? $3 : NaN) with points pt 7 ps 1.2 lc rgb 'red' title {}",
                       data, GnuplotString("fallback"));
  }
  return Figure{png, out + "\n"};
}

std::vector<Figure> PlanFigures(const PlotContext& ctx) {
  std::vector<Figure> figures;
  std::set<std::string> used = {"ebs.png", "stacks.png", "bag_queues.png", "controller_time.png"};
  auto add = [&figures](std::optional<Figure> f) {
    if (f) figures.push_back(std::move(*f));
  };
  if (!ctx.run.timeseries.rows.empty()) {
    for (const DestinationKpi& d : ctx.run.per_destination) add(InflowFigure(ctx, d, used));
    add(SeriesFigure(
        ctx, "ebs.png", "ebs[",
        fmt::format("EBS occupancy (peak of all EBS together: {} carts)", Readable(ctx.run.kpi.peak_ebs)),
        "carts stored", "all EBS"));
    add(SeriesFigure(ctx, "stacks.png", "stack[", "Cart stacks at stations", "carts in stack", ""));
    add(SeriesFigure(ctx, "bag_queues.png", "bag[", "Bag queues at loading stations", "bags waiting", ""));
  }
  add(ControllerFigure(ctx));
  return figures;
}

std::string Script(const PlotContext& ctx, const std::vector<Figure>& figures, const PlotOptions& options) {
  std::string out = fmt::format(
      "# Plots of a bagflow run ({}), written by `bagflow report`; docs/outputs.md describes the files.\n"
      "# Re-draw by hand with: cd <this directory> && gnuplot plots.gp\n",
      ctx.RunLine());
  out += fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,11'\n", options.width_px,
                     options.height_px);
  out += fmt::format(
      "set datafile separator comma\nset grid\nset tics out\nset key below horizontal box maxcols {}\n",
      kKeyColumns);
  for (const Figure& f : figures) out += f.commands;
  return out + "set output\n";
}

PlotContext MakeContext(const RunResult& run, const std::string& where) {
  PlotContext ctx{run};
  const std::optional<int> t = ColumnOf(run.timeseries, "t_s");
  if (!t) throw core::InputError(where, "timeseries.csv has no column 't_s'");
  ctx.time_column = *t;
  bool first = true;
  for (const auto& row : run.timeseries.rows) {
    const double t_s = row[*t - 1];
    if (!std::isfinite(t_s)) continue;
    ctx.t_first_s = first ? t_s : std::min(ctx.t_first_s, t_s);
    ctx.t_last_s = first ? t_s : std::max(ctx.t_last_s, t_s);
    first = false;
  }
  for (const auto& r : run.controller_log) {
    if (!std::isfinite(r.t_s)) continue;
    ctx.t_first_s = first ? r.t_s : std::min(ctx.t_first_s, r.t_s);
    ctx.t_last_s = first ? r.t_s : std::max(ctx.t_last_s, r.t_s);
    first = false;
  }
  // Show the whole run even when recording stopped early (gridlock) or the last step is not recorded.
  ctx.t_last_s = std::max(ctx.t_last_s, run.options.duration_s);
  return ctx;
}

void DrawRunPlots(const std::filesystem::path& dir, const PlotOptions& options) {
  const std::string log = (dir / kLogFile).string();
  // The script names the run's files relative to its directory, so gnuplot first changes into it.
  core::ProcessResult result;
  try {
    result = core::RunGnuplot({options.gnuplot, (dir / kScriptFile).string(), dir.string(), log});
  } catch (const core::RuntimeError& e) {
    throw core::RuntimeError(
        fmt::format("{} (drawing the plots of '{}'; log: {})", e.what(), dir.string(), log));
  }
  if (!result.ok()) {
    const std::string tail = core::FileTail(log);
    throw core::RuntimeError(fmt::format("gnuplot failed (exit code {}) on {}; see {}{}", result.exit_code,
                                         (dir / kScriptFile).string(), log,
                                         tail.empty() ? "" : ":\n" + tail));
  }
}

// gnuplot's colours for the stations of a panel, and the lighter shades of their windows.
constexpr const char* kStationColours[] = {"#1565c0", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00"};
constexpr const char* kStationShades[] = {"#bbdefb", "#ffcdd2", "#c8e6c9", "#e1bee7", "#ffe0b2"};

std::string FlowPanelCommands(const FlowPanel& panel, const RunResult& run) {
  const std::filesystem::path data = std::filesystem::absolute(panel.run_dir) / kTimeSeriesFile;
  const std::optional<int> t = ColumnOf(run.timeseries, "t_s");
  if (!t) throw core::InputError(panel.run_dir, "timeseries.csv has no column 't_s'");
  std::string out = fmt::format("set title {}\n", GnuplotString(panel.title));
  std::vector<std::string> elements;
  int object = 0;
  for (std::size_t i = 0; i < run.per_destination.size(); ++i) {
    const DestinationKpi& d = run.per_destination[i];
    const std::optional<int> column = ColumnOf(run.timeseries, "inflow[" + d.id + "]");
    if (!column) continue;
    const std::size_t c = i % std::size(kStationColours);
    if (std::isfinite(d.window_open_s) && std::isfinite(d.window_close_s)) {
      // Each window a band in its station's shade, in its own vertical slice so that overlaps stay legible.
      const double n = static_cast<double>(run.per_destination.size());
      out += fmt::format(
          "set object {} rect from {}, graph {} to {}, graph {} behind fc rgb {} fs solid 0.6 noborder\n",
          ++object, GpNumber(d.window_open_s), GpNumber(i / n), GpNumber(d.window_close_s),
          GpNumber((i + 1) / n), GnuplotString(kStationShades[c]));
    }
    elements.push_back(
        fmt::format("{} skip 1 using {}:{} with steps lw 2 lc rgb {} title {}", GnuplotString(data.string()),
                    *t, *column, GnuplotString(kStationColours[c]),
                    GnuplotString(fmt::format("{} ({:.1f} % on time, {} late)", d.id, 100.0 * d.on_time_share,
                                              Readable(d.bags_late + d.bags_undelivered)))));
  }
  if (elements.empty()) throw core::InputError(panel.run_dir, "timeseries.csv has no inflow[...] column");
  out += "plot ";
  for (std::size_t i = 0; i < elements.size(); ++i) out += (i > 0 ? ", \\\n     " : "") + elements[i];
  out += "\n";
  for (int o = 1; o <= object; ++o) out += fmt::format("unset object {}\n", o);
  return out;
}

}  // namespace

void MakeUnloadingFlowFigure(const std::string& png_path, const std::vector<FlowPanel>& panels,
                             const PlotOptions& options) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("plot options", error);
  if (panels.empty()) throw core::InputError(png_path, "no runs to plot");
  const std::filesystem::path png = std::filesystem::absolute(png_path);
  std::filesystem::path script_path = png, log_path = png;
  script_path.replace_extension(".gp");
  log_path.replace_extension(".log");
  const int panel_px = std::max(200, options.height_px * 2 / 3);
  std::string script = fmt::format(
      "# Unloading flows per run, as the thesis' Fig. 4.65; written by `bagflow compare`.\n"
      "set terminal pngcairo noenhanced size {},{} font 'sans,10'\nset output {}\n"
      "set datafile separator comma\nset grid\nset tics out\nset key top right box\n"
      "set xlabel {}\nset ylabel {}\nset yrange [0:*]\nset multiplot layout {},1\n",
      options.width_px, panel_px * static_cast<int>(panels.size()), GnuplotString(png.string()),
      GnuplotString("time t (s)"), GnuplotString("inflow (bags/s)"), panels.size());
  for (const FlowPanel& panel : panels) script += FlowPanelCommands(panel, ReadRunDirectory(panel.run_dir));
  script += "unset multiplot\nset output\n";
  std::filesystem::remove(png);
  core::WriteFileAtomically(script_path.string(), script);
  core::ProcessResult result;
  try {
    result = core::RunGnuplot({options.gnuplot, script_path.string(), "", log_path.string()});
  } catch (const core::RuntimeError& e) {
    throw core::RuntimeError(
        fmt::format("{} (drawing {}; log: {})", e.what(), png.string(), log_path.string()));
  }
  std::error_code ec;
  if (!result.ok() || std::filesystem::file_size(png, ec) == 0 || ec) {
    throw core::RuntimeError(
        fmt::format("gnuplot failed on {}; see {}", script_path.string(), log_path.string()));
  }
}

std::string PlotOptions::Validate() const {
  if (gnuplot.empty()) return "gnuplot: the program must not be empty";
  if (width_px < 100 || width_px > 10000)
    return fmt::format("width_px: {} must be in [100, 10000]", width_px);
  if (height_px < 100 || height_px > 10000)
    return fmt::format("height_px: {} must be in [100, 10000]", height_px);
  return "";
}

std::vector<std::string> MakePlots(const std::string& run_dir, const PlotOptions& options) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("plot options", error);
  const RunResult run = ReadRunDirectory(run_dir);
  const std::filesystem::path dir = std::filesystem::absolute(run_dir);
  const PlotContext ctx = MakeContext(run, run_dir);
  const std::vector<Figure> figures = PlanFigures(ctx);
  std::vector<std::string> pngs;
  for (const Figure& f : figures) {
    std::filesystem::remove(dir / f.png);  // a stale file must not pass for a new one
    pngs.push_back((std::filesystem::path(run_dir) / f.png).string());
  }
  core::WriteFileAtomically((dir / kScriptFile).string(), Script(ctx, figures, options));
  if (figures.empty()) return pngs;
  DrawRunPlots(dir, options);
  for (const Figure& f : figures) {
    std::error_code ec;
    if (std::filesystem::file_size(dir / f.png, ec) == 0 || ec) {
      throw core::RuntimeError(
          fmt::format("gnuplot did not write {}; see {}", (dir / f.png).string(), (dir / kLogFile).string()));
    }
  }
  return pngs;
}

}  // namespace bagflow::co_sim
