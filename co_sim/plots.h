#pragma once
/// \file
/// The plots of a run directory (docs/outputs.md), drawn by gnuplot from the files the run wrote:
/// per unloading station its inflow with the time window shaded (as the thesis' Fig. 2.14/2.15), EBS
/// occupancy, cart stacks, bag queues and the controller's solve time per step. The gnuplot script is kept in
/// the run directory (plots.gp), so a plot can be re-drawn or restyled by hand: `cd RUN_DIR && gnuplot
/// plots.gp`.

#include <string>
#include <vector>

namespace bagflow::co_sim {

/// How the plots are drawn.
struct PlotOptions {
  std::string gnuplot = "gnuplot";  ///< the program: a path, or a name looked up in PATH
  int width_px = 1100;              ///< size of every PNG
  int height_px = 550;

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// Reads summary.json, timeseries.csv and controller.csv of `run_dir`, writes the gnuplot script plots.gp
/// into it and runs gnuplot on it (gnuplot's output goes to plots.log there). Returns the paths of the PNGs
/// written
/// (`run_dir`/<name>), in this order: inflow_<station>.png per unloading station in scenario order, then
/// ebs.png, stacks.png, bag_queues.png, controller_time.png. A figure is left out when the run has nothing
/// for it (no "ebs[…]" column, no controller records, only empty fields, …). Station ids are made file-name
/// safe (characters other than letters, digits, '.', '-' and '_' become '_'). Throws core::InputError when
/// `run_dir` is not a readable run directory or `options` are invalid, and core::RuntimeError naming
/// plots.log when gnuplot cannot be started, fails, or leaves a PNG unwritten. The run directory's data files
/// are never touched.
std::vector<std::string> MakePlots(const std::string& run_dir, const PlotOptions& options = {});

/// One panel of MakeUnloadingFlowFigure: a run directory and the panel's title.
struct FlowPanel {
  std::string run_dir;
  std::string title;  ///< e.g. "MPC: nominal demand"
};

/// The thesis' Fig. 4.65 for several runs: one panel per run, stacked, each with the inflow (bags/s) into
/// every unloading station of the run over time and the stations' windows shaded. Writes `png_path` and,
/// next to it, the gnuplot script (<stem>.gp) and gnuplot's log (<stem>.log). Throws core::InputError when a
/// run directory is unreadable or `panels` is empty, core::RuntimeError when gnuplot fails (naming the log).
void MakeUnloadingFlowFigure(const std::string& png_path, const std::vector<FlowPanel>& panels,
                             const PlotOptions& options = {});

}  // namespace bagflow::co_sim
