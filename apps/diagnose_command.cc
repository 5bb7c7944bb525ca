// `bagflow diagnose RUN_DIR [--out DIR]`: where a run's prediction error comes from (docs/diagnostics.md).
// The decomposition lives in studies/diagnose.h; this file maps the command line onto it.
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "studies/diagnose.h"

namespace bagflow::apps {
namespace {

struct DiagnoseArgs {
  std::string run_dir;
  std::string out_dir;
  std::string gnuplot = "gnuplot";
  int top = 10;
  studies::DiagnoseOptions options;
};

int RunDiagnose(const DiagnoseArgs& args) {
  const std::string out = args.out_dir.empty() ? args.run_dir : args.out_dir;
  const studies::Diagnosis d = studies::DiagnoseRunDirectory(args.run_dir, out, args.options, args.gnuplot);
  fmt::print("{}", studies::DiagnosisTable(d, args.top));
  fmt::print("written: {0}/diagnose.csv, {0}/diagnose_totals.csv, {0}/diagnose_time.csv{1}\n", out,
             args.gnuplot.empty() ? "" : fmt::format(", {}/diagnose.png", out));
  return 0;
}

}  // namespace

void RegisterDiagnoseCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<DiagnoseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "diagnose",
      "where a run's prediction error comes from: by station, merge and track, and by kind "
      "(rate, capacity, order, travel time); table, diagnose.csv and diagnose.png");
  cmd->add_option("RUN_DIR", args->run_dir, "a run directory of an MPC (summary.json, predictions.csv)")
      ->required();
  cmd->add_option("--out", args->out_dir, "where diagnose.csv and the plot go (default: RUN_DIR)");
  cmd->add_option("--gnuplot", args->gnuplot,
                  "the gnuplot program (a path or a name in PATH; '' for no plot)")
      ->capture_default_str();
  AddIntOption(cmd, "--top", &args->top, {1, 100000}, "contributions printed per k");
  AddIntOption(cmd, "--window-steps", &args->options.window_steps, {0, 1000000},
               "half-width of the rate window in steps (0: the horizon N)");
  cmd->callback([args, &result] { result.exit_code = RunDiagnose(*args); });
}

}  // namespace bagflow::apps
