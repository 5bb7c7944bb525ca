// `bagflow two-level-study SCENARIO --out DIR` (thesis §3.6): a thin layer over studies::RunTwoLevelStudy.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "network/scenario_loader.h"
#include "studies/two_level_study.h"

namespace bagflow::apps {

void RegisterTwoLevelStudyCommand(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario;
    studies::TwoLevelStudyRequest request;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "two-level-study", "thesis 3.6: vlp vs two-level under 'perturbed', deviation norms and gamma");
  cmd->add_option("SCENARIO", args->scenario, "scenario file (vertical view)")->required();
  cmd->add_option("--out", args->request.out_dir,
                  "output directory (default runs/<scenario>-two-level-study)");
  cmd->add_flag("!--no-plots", args->request.plots, "skip the plots");
  AddIntOption(cmd, "--mpc-every", &args->request.mpc_every_steps, {1, 1000},
               "also the variant of thesis 3.5 with the MPC updated every M steps (1: skip)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->callback([args, &result] {
    const network::Scenario scenario = network::LoadScenario(args->scenario);
    const studies::TwoLevelStudyResult study = studies::RunTwoLevelStudy(scenario, args->request);
    if (args->json) {
      std::puts(study.json.c_str());
    } else {
      fmt::print("{}", study.table);
    }
    std::fflush(stdout);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
