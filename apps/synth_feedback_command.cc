// `bagflow synth-feedback SCENARIO` (Thm 4.2, Prop 4.6, link view): a thin layer over
// studies::RunSynthFeedback.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "network/scenario_loader.h"
#include "studies/synth_feedback.h"

namespace bagflow::apps {

void RegisterSynthFeedbackCommand(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string scenario;
    studies::SynthFeedbackRequest request;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  studies::SynthFeedbackRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand("synth-feedback",
                                     "L-infinity-optimal constrained feedback and invariant box (Thm 4.2), "
                                     "terminal set (Prop 4.6), link view");
  cmd->add_option("SCENARIO", args->scenario, "scenario file (link view)")->required();
  AddNumberOption(cmd, "--control-budget", &r.control_budget_per_min, {1e-6, 1e6},
                  "U: |K x| bound per input, carts/min");
  cmd->add_flag("--y2-zero", r.y2_zero, "Y2 = 0 (K >= 0)");
  cmd->add_option("--form", r.form, "control constraint: rowsum (4.6e reduced), column, soft-column, vertex")
      ->check(CLI::IsMember({"rowsum", "column", "soft-column", "vertex", "soft-vertex"}))
      ->capture_default_str();
  cmd->add_option("--states", r.states,
                  "loaded: drop the empty-cart queues (source links, CDS); all: every state of (4.52)")
      ->check(CLI::IsMember({"loaded", "all"}))
      ->capture_default_str();
  cmd->add_flag("--terminal", r.terminal, "also compute the terminal box p_f and cost r (Prop 4.6)");
  AddNumberOption(cmd, "--lambda", &r.lambda, {0.0, 0.999999}, "terminal contraction factor");
  AddNumberOption(cmd, "--qz-max", &r.qz_max, {0.0, 1e6}, "terminal: |q_z|_Linf (per carts/m)");
  AddNumberOption(cmd, "--qu-max", &r.qu_max, {0.0, 1e6}, "terminal: |q_u|_Linf (per carts/min)");
  AddNumberOption(cmd, "--terminal-scale", &r.terminal_scale, {0.0, 1e6},
                  "terminal: hold p_f >= S*1 and minimise r (default: the largest S, then the least r)");
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->callback([args, &result] {
    const network::Scenario scenario = network::LoadScenario(args->scenario);
    const studies::SynthFeedbackReport report = studies::RunSynthFeedback(scenario, args->request);
    if (args->json) {
      std::puts(report.json.c_str());
    } else {
      fmt::print("{}", report.text);
    }
    std::fflush(stdout);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
