// `bagflow report RUN_DIR`: re-draws the plots of a run directory from its files (docs/outputs.md)
// and prints the PNGs written. The drawing lives in co_sim/plots.h; this file maps the command line onto it.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "co_sim/outputs.h"
#include "co_sim/plots.h"
#include "core/error.h"

namespace bagflow::apps {
namespace {

struct ReportArgs {
  std::string run_dir;
  co_sim::PlotOptions plots;
};

int RunReport(const ReportArgs& args) {
  if (!std::filesystem::is_directory(args.run_dir)) {
    throw core::InputError(args.run_dir, "not a directory (give the --out DIR of a `bagflow run`)");
  }
  if (!std::filesystem::is_regular_file(std::filesystem::path(args.run_dir) / co_sim::kSummaryFile)) {
    throw core::InputError(args.run_dir, fmt::format("no {}: not a run directory", co_sim::kSummaryFile));
  }
  const std::vector<std::string> pngs = co_sim::MakePlots(args.run_dir, args.plots);
  if (pngs.empty()) fmt::print("no plots: the run recorded nothing to draw\n");
  for (const std::string& png : pngs) fmt::print("{}\n", png);
  return 0;
}

}  // namespace

void RegisterReportCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report", "re-draw the plots (PNG, gnuplot) of a run directory and print the files written");
  cmd->add_option("RUN_DIR", args->run_dir, "a run directory (summary.json, timeseries.csv, controller.csv)")
      ->required();
  cmd->add_option("--gnuplot", args->plots.gnuplot, "the gnuplot program (a path or a name in PATH)")
      ->capture_default_str();
  AddIntOption(cmd, "--width-px", &args->plots.width_px, {100, 20000}, "width of every PNG in pixels");
  AddIntOption(cmd, "--height-px", &args->plots.height_px, {100, 20000}, "height of every PNG in pixels");
  cmd->callback([args, &result] {
    if (const std::string error = args->plots.Validate(); !error.empty()) {
      throw core::InputError("bagflow report", error);
    }
    result.exit_code = RunReport(*args);
  });
}

}  // namespace bagflow::apps
