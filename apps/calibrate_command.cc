// `bagflow calibrate SCENARIO --out FILE [--seed N] [--work-dir DIR]`: identification experiments on SUMO
// (docs/calibration.md), the calibration file, and the model-vs-SUMO table before and after.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "core/files.h"
#include "network/calibration.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/export.h"
#include "sumo_bridge/identification.h"

namespace bagflow::apps {
namespace {

struct CalibrateArgs {
  std::string scenario;
  std::string out;
  std::string work_dir;
  int seed = 1;
};

void Run(const CalibrateArgs& a) {
  // The experiments measure the layout; the scenario's own parameters are the "before".
  const network::Scenario scenario = network::LoadScenario(a.scenario, std::string(network::kNoCalibration));
  if (scenario.view == network::View::kVertical) {
    throw core::InputError(a.scenario,
                           fmt::format("calibrate needs the node or link view; scenario '{}' is the "
                                       "vertical view (no track layout for SUMO)",
                                       scenario.name));
  }
  const std::string work = a.work_dir.empty()
                               ? (std::filesystem::path("runs") / ("calibrate-" + scenario.name)).string()
                               : a.work_dir;
  sumo_bridge::ExportOptions eo;
  eo.output_dir = (std::filesystem::path(work) / "sumo").string();
  const sumo_bridge::ExportResult exported =
      sumo_bridge::ExportSumo(scenario, network::NetworkGraph::Build(scenario), eo);
  sumo_bridge::IdentificationOptions io;
  io.work_dir = (std::filesystem::path(work) / "experiments").string();
  io.seed = a.seed;
  io.lane_width_m = eo.lane_width_m;
  io.spur_length_m = eo.spur_length_m;
  const sumo_bridge::Identification measured = sumo_bridge::Identify(scenario, exported, io);
  network::Calibration calibration = sumo_bridge::CalibrationFrom(scenario, measured, a.seed);
  calibration.source_path = a.out;
  network::ValidateCalibration(calibration, scenario);
  core::WriteFileAtomically(a.out, network::CalibrationYaml(calibration));

  network::Scenario after = scenario;
  after.calibration = std::make_shared<const network::Calibration>(calibration);
  fmt::print("calibration of {} (layout {}), SUMO seed {}\n\n{}\ncalibration file: {}\nexperiments: {}\n",
             scenario.name, calibration.layout_sha256.substr(0, 12), a.seed,
             network::ModelVsSumoTable(scenario, after, calibration), a.out, work);
  std::fflush(stdout);
}

}  // namespace

void RegisterCalibrateCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand(
      "calibrate",
      "measure on SUMO what a scenario's stations, tracks and merges achieve; write a calibration");
  auto a = std::make_shared<CalibrateArgs>();
  cmd->add_option("SCENARIO", a->scenario, "scenario YAML file (node or link view)")->required();
  AddTextOption(cmd, "--out", &a->out, "the calibration file to write")->required();
  AddIntOption(cmd, "--seed", &a->seed, kSeedRange, "SUMO's seed of the experiments (default 1)");
  AddTextOption(cmd, "--work-dir", &a->work_dir,
                "the experiments' SUMO files (default: runs/calibrate-<scenario>)");
  cmd->callback([a, &result] {
    Run(*a);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
