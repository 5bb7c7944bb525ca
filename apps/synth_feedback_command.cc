// `bagflow synth-feedback SCENARIO`: Thm 4.2's L∞-optimal constrained feedback and robustly positively
// invariant box, and with --terminal Prop 4.6's terminal box and cost, on the augmented link-density model
// (4.52) of a link-view scenario (SPEC §5.5, §10.3). The LPs live in positive/; this file is the scenario
// glue: it builds the generic matrices from the link model in the thesis' units (SPEC §5.5: z in carts/m,
// ω and u in per-minute units) and chooses the states the synthesis sees (docs/positive-lps.md).
#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/error.h"
#include "model/link_model.h"
#include "mpc/link_positive_system.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "positive/invariance.h"
#include "positive/terminal.h"

namespace bagflow::apps {
namespace {

struct SynthArgs {
  std::string scenario_path;
  double control_budget_per_min = 10.0;  // U = 10 carts/min per input (SPEC §10.3)
  bool y2_zero = false;
  bool terminal = false;
  bool json = false;
  std::string form = "rowsum";
  std::string states = "loaded";
  double lambda = 0.99;
  double qz_max = 1.0;
  double qu_max = 1.0;
  double terminal_scale = std::numeric_limits<double>::quiet_NaN();
};

positive::ControlConstraint ParseForm(const std::string& form) {
  if (form == "vertex") return positive::ControlConstraint::kVertex;
  if (form == "column") return positive::ControlConstraint::kColumnNorm;
  if (form == "soft-vertex") return positive::ControlConstraint::kSoftVertex;
  if (form == "soft-column") return positive::ControlConstraint::kSoftColumn;
  return positive::ControlConstraint::kRowSum;
}

// The `count` largest entries of p as "name = value".
std::vector<std::pair<std::string, double>> LargestEntries(const Eigen::VectorXd& p,
                                                           const std::vector<std::string>& names, int count) {
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  count = std::min<int>(count, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + count, order.end(),
                    [&](int a, int b) { return p[a] > p[b]; });
  std::vector<std::pair<std::string, double>> out;
  for (int i = 0; i < count; ++i) out.emplace_back(names[order[i]], p[order[i]]);
  return out;
}

nlohmann::json LpJson(const positive::LpStats& lp) {
  return {{"rows", lp.rows},
          {"columns", lp.cols},
          {"nonzeros", lp.nonzeros},
          {"build_ms", lp.build_ms},
          {"solve_ms", lp.solve_ms},
          {"iterations", lp.iterations},
          {"status", std::string(solvers::ToString(lp.status))},
          {"message", lp.message}};
}

nlohmann::json BoxJson(const Eigen::VectorXd& p, const std::vector<std::string>& names) {
  nlohmann::json largest = nlohmann::json::array();
  for (const auto& [name, value] : LargestEntries(p, names, 5))
    largest.push_back({{"state", name}, {"p", value}});
  return {{"min", p.minCoeff()},
          {"max", p.maxCoeff()},
          {"largest", largest},
          {"p", std::vector<double>(p.data(), p.data() + p.size())}};
}

nlohmann::json CheckJson(const positive::ClosedLoopCheck& c) {
  return {{"passed", c.passed()},
          {"lines", c.Lines()},
          {"min_closed_loop_entry", c.min_closed_loop_entry},
          {"max_residual", c.max_residual},
          {"output_bound", c.output_bound}};
}

void PrintLp(const positive::LpStats& lp) {
  fmt::print(
      "  LP        {} rows, {} columns, {} nonzeros; build {:.1f} ms, solve {:.1f} ms, {} iterations, {}\n",
      lp.rows, lp.cols, lp.nonzeros, lp.build_ms, lp.solve_ms, lp.iterations, solvers::ToString(lp.status));
  if (!lp.message.empty()) fmt::print("  LP status {}\n", lp.message);
}

void PrintBox(const char* label, const Eigen::VectorXd& p, const std::vector<std::string>& names) {
  fmt::print("  {}  min {:.6g}, max {:.6g}; largest:", label, p.minCoeff(), p.maxCoeff());
  for (const auto& [name, value] : LargestEntries(p, names, 5)) fmt::print(" {} = {:.4g};", name, value);
  fmt::print("\n");
}

int RunSynthFeedback(const SynthArgs& args) {
  const network::Scenario s = network::LoadScenario(args.scenario_path);
  if (s.view != network::View::kLink) {
    throw core::InputError(
        args.scenario_path,
        fmt::format("synth-feedback needs a scenario in the link view, not '{}'", network::ToString(s.view)));
  }
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::LinkModel m = model::LinkModel::Build(s, graph);
  const mpc::LinkPositiveSystem g = mpc::BuildLinkPositiveSystem(m, args.states == "loaded");
  const int n = g.system.n(), nu = g.system.num_inputs();
  positive::FeedbackOptions o;
  o.control = ParseForm(args.form);
  o.control_budget = Eigen::VectorXd::Constant(nu, args.control_budget_per_min);
  o.y2_zero = args.y2_zero;
  o.min_box = positive::MinimumBoxFromVertices(Eigen::MatrixXd::Identity(n, n));  // M = I
  const positive::FeedbackResult f = positive::SynthesizeFeedback(g.system, g.omega_max_per_min, o);
  nlohmann::json j = {{"scenario", s.name},
                      {"states", n},
                      {"dropped_empty_cart_states", g.dropped_states},
                      {"inputs", nu},
                      {"disturbances", g.system.num_disturbances()},
                      {"units", "z carts/m; u, omega per minute; p in carts (queues) and carts/min (delays)"},
                      {"form", std::string(positive::ToString(o.control))},
                      {"control_budget_per_min", args.control_budget_per_min},
                      {"y2_zero", args.y2_zero},
                      {"feasible", f.feasible()},
                      {"lp", LpJson(f.lp)}};
  if (!args.json) {
    fmt::print("synth-feedback {} ({} states of (4.52){}, {} inputs, {} disturbances)\n", s.name, n,
               g.dropped_states > 0 ? fmt::format(" without the {} empty-cart queues", g.dropped_states) : "",
               nu, g.system.num_disturbances());
    fmt::print(
        "units: z in carts/m, u and omega per minute (thesis); U = {} carts/min per input, M = I, Y2 {}\n",
        args.control_budget_per_min, args.y2_zero ? "= 0" : "free");
    fmt::print("feedback (Thm 4.2, {}):\n", positive::ToString(o.control));
    PrintLp(f.lp);
  }
  if (f.feasible()) {
    j["gamma"] = f.gamma;
    j["box"] = BoxJson(f.p, g.state_names);
    j["k"] = {{"rows", f.k.rows()},
              {"cols", f.k.cols()},
              {"nonzeros", f.k.nonZeros()},
              {"gain_entries", f.gain_entries}};
    j["verification"] = CheckJson(f.verification);
    if (!args.json) {
      fmt::print("  gamma     {:.6g}  (thesis: 0.09 on its model)\n", f.gamma);
      PrintBox("box p    ", f.p, g.state_names);
      fmt::print("  K         {} x {}, {} nonzeros ({} free entries of Y in the LP)\n", f.k.rows(),
                 f.k.cols(), f.k.nonZeros(), f.gain_entries);
      for (const std::string& line : f.verification.Lines()) fmt::print("  verify    {}\n", line);
    }
  } else if (!args.json) {
    fmt::print("  infeasible: no box and gain meet (4.6) with this budget and these states\n");
  }
  if (args.terminal) {
    positive::TerminalOptions t;
    t.lambda = args.lambda;
    t.control_rows = g.g_rows;
    t.control_upper = g.u_max_per_min;  // ū = 0 in a phase without nominal demand
    t.box_upper = g.x_max;              // X_f ⊆ X
    t.output_weight_max = args.qz_max;
    t.input_weight_max = args.qu_max;
    t.fixed_box_scale = args.terminal_scale;
    const positive::TerminalResult r = positive::ComputeTerminalSet(g.system, g.omega_max_per_min, t);
    nlohmann::json tj = {{"lambda", args.lambda},
                         {"feasible", r.feasible()},
                         {"lp", LpJson(r.lp)},
                         {"qz_max", args.qz_max},
                         {"qu_max", args.qu_max}};
    if (!args.json) {
      fmt::print("terminal (Prop 4.6, lambda = {}, zero nominal demand, |q_z| <= {}, |q_u| <= {}):\n",
                 args.lambda, args.qz_max, args.qu_max);
      PrintLp(r.lp);
    }
    if (r.feasible()) {
      tj["r"] = r.r;
      tj["r_required"] = r.r_required;
      tj["box_scale"] = r.box_scale;
      tj["box"] = BoxJson(r.p, g.state_names);
      tj["verification"] = CheckJson(r.verification);
      if (!args.json) {
        PrintBox("p_f      ", r.p, g.state_names);
        fmt::print(
            "  r         {:.6g} (required by (4.24h): {:.6g}); box scale s = {:.6g}  (thesis: p_f = 10*1, r "
            "= 1250)\n",
            r.r, r.r_required, r.box_scale);
        for (const std::string& line : r.verification.Lines()) fmt::print("  verify    {}\n", line);
      }
    } else if (!args.json) {
      fmt::print("  infeasible: no terminal box meets (4.24) for lambda = {}\n", args.lambda);
    }
    j["terminal"] = tj;
  }
  if (args.json) std::puts(j.dump(2).c_str());
  return 0;
}

}  // namespace

void RegisterSynthFeedbackCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth-feedback",
                                     "L-infinity-optimal constrained feedback and invariant box (Thm 4.2), "
                                     "terminal set (Prop 4.6), link view");
  cmd->add_option("SCENARIO", args->scenario_path, "scenario file (link view)")->required();
  cmd->add_option("--control-budget", args->control_budget_per_min, "U: |K x| bound per input, carts/min")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--y2-zero", args->y2_zero, "Y2 = 0 (K >= 0)");
  cmd->add_option("--form", args->form,
                  "control constraint: rowsum (4.6e reduced), column, soft-column, vertex")
      ->check(CLI::IsMember({"rowsum", "column", "soft-column", "vertex", "soft-vertex"}))
      ->capture_default_str();
  cmd->add_option("--states", args->states,
                  "loaded: drop the empty-cart queues (source links, CDS); all: every state of (4.52)")
      ->check(CLI::IsMember({"loaded", "all"}))
      ->capture_default_str();
  cmd->add_flag("--terminal", args->terminal, "also compute the terminal box p_f and cost r (Prop 4.6)");
  cmd->add_option("--lambda", args->lambda, "terminal contraction factor")->capture_default_str();
  cmd->add_option("--qz-max", args->qz_max, "terminal: |q_z|_Linf (per carts/m)")->capture_default_str();
  cmd->add_option("--qu-max", args->qu_max, "terminal: |q_u|_Linf (per carts/min)")->capture_default_str();
  cmd->add_option("--terminal-scale", args->terminal_scale,
                  "terminal: hold p_f >= S*1 and minimise r (default: the largest S, then the least r)");
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->callback([args, &result] { result.exit_code = RunSynthFeedback(*args); });
}

}  // namespace bagflow::apps
