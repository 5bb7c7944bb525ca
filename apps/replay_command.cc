// `bagflow replay RUN_DIR [--out DIR] [--check]`: a SUMO run's carts, routes and stops as a plain SUMO
// configuration that `sumo-gui -c` opens (sumo_bridge/replay.h; docs/sumo-bridge.md, "Replay"); --check plays
// it headless with `sumo` and compares SUMO's stop-output with the run.
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "core/files.h"
#include "core/process.h"
#include "core/steps.h"
#include "sumo_bridge/replay.h"

namespace bagflow::apps {
namespace {

struct ReplayArgs {
  std::string run_dir;
  std::string out_dir;  ///< "" = RUN_DIR/replay
  bool check = false;
  double tolerance_s = 1.0;
  std::string sumo = BAGFLOW_SUMO_PATH;
};

int CountStops(const sumo_bridge::ReplayPlan& plan) {
  int stops = 0;
  for (const auto& v : plan.vehicles) stops += static_cast<int>(v.stops.size());
  return stops;
}

int RunReplay(const ReplayArgs& args) {
  const std::string out = args.out_dir.empty() ? args.run_dir + "/replay" : args.out_dir;
  const sumo_bridge::ReplayFiles files = sumo_bridge::WriteReplay(args.run_dir, out);
  fmt::print("{}: {} carts, {} stops, SUMO time 0 to {} s in steps of {} s\nwatch it: sumo-gui -c {}\n",
             files.config_path, files.plan.vehicles.size(), CountStops(files.plan),
             core::FormatNumber(files.plan.end_s + files.plan.step_s), core::FormatNumber(files.plan.step_s),
             files.config_path);
  if (!args.check) return 0;

  const std::string log = out + "/replay.log";
  const core::ProcessResult ran =
      core::RunProcess({{args.sumo, "-c", files.config_path, "--no-step-log"}, {}, log, ""});
  if (!ran.ok()) {
    throw core::RuntimeError(fmt::format("sumo -c {} failed (exit code {}): {}", files.config_path,
                                         ran.exit_code, core::FileTail(log)));
  }
  const auto read = [](const std::string& path, const char* what) {
    return core::ReadRegularFile(path, what, core::kAnySize);
  };
  const sumo_bridge::ReplayCheck check = sumo_bridge::CheckReplay(
      files.plan,
      sumo_bridge::ParseStopOutput(read(files.stop_output_path, "stop-output"), files.stop_output_path),
      sumo_bridge::CountCollisions(read(files.collision_output_path, "collision-output")), args.tolerance_s);
  fmt::print(
      "check (sumo -c, headless): {} carts; timed stops ended {} / {}; arrivals seen {} / {}, within {} s: "
      "{}, "
      "max error {:.3g} s, mean {:.3g} s; departures max error {:.3g} s; collisions {}\n",
      check.vehicles, check.stops_ended, check.stops_timed, check.arrivals_seen, check.arrivals,
      check.tolerance_s, check.arrivals_within_tolerance, check.max_arrival_error_s,
      check.mean_arrival_error_s, check.max_departure_error_s, check.collisions);
  for (const std::string& w : check.worst) fmt::print("  {}\n", w);
  if (check.passed()) {
    fmt::print("replay matches the run\n");
    return 0;
  }
  fmt::print("replay does not match the run\n");
  return 1;
}

}  // namespace

void RegisterReplayCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "write a SUMO configuration that plays a SUMO run's carts again without bagflow (sumo-gui -c)");
  cmd->add_option("RUN_DIR", args->run_dir, "the run directory of a `bagflow run --plant sumo`")->required();
  AddTextOption(cmd, "--out", &args->out_dir, "where the replay's files go (default: RUN_DIR/replay)");
  cmd->add_flag(
      "--check", args->check,
      "play the replay headless with sumo and compare its stops with the run (exit 1 when they differ)");
  AddNumberOption(cmd, "--tolerance-s", &args->tolerance_s, {0.0, 3600.0},
                  "--check: largest arrival difference accepted, in s");
  AddTextOption(cmd, "--sumo", &args->sumo, "--check: the sumo program (a path or a name in PATH)");
  cmd->callback([args, &result] { result.exit_code = RunReplay(*args); });
}

}  // namespace bagflow::apps
