#include "studies/synth_feedback.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "model/link_model.h"
#include "mpc/link_positive_system.h"
#include "network/network_graph.h"
#include "positive/invariance.h"
#include "positive/terminal.h"

namespace bagflow::studies {
namespace {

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

void PrintLp(std::string& t, const positive::LpStats& lp) {
  t += fmt::format(
      "  LP        {} rows, {} columns, {} nonzeros; build {:.1f} ms, solve {:.1f} ms, {} iterations, {}\n",
      lp.rows, lp.cols, lp.nonzeros, lp.build_ms, lp.solve_ms, lp.iterations, solvers::ToString(lp.status));
  if (!lp.message.empty()) t += fmt::format("  LP status {}\n", lp.message);
}

void PrintBox(std::string& t, const char* label, const Eigen::VectorXd& p,
              const std::vector<std::string>& names) {
  t += fmt::format("  {}  min {:.6g}, max {:.6g}; largest:", label, p.minCoeff(), p.maxCoeff());
  for (const auto& [name, value] : LargestEntries(p, names, 5))
    t += fmt::format(" {} = {:.4g};", name, value);
  t += "\n";
}

}  // namespace

std::string SynthFeedbackRequest::Validate() const {
  if (!(control_budget_per_min > 0.0))
    return fmt::format("--control-budget {} must be > 0", control_budget_per_min);
  const std::vector<std::string> forms = {"rowsum", "column", "soft-column", "vertex", "soft-vertex"};
  if (std::find(forms.begin(), forms.end(), form) == forms.end())
    return fmt::format("--form '{}' must be one of rowsum, column, soft-column, vertex, soft-vertex", form);
  if (states != "loaded" && states != "all")
    return fmt::format("--states '{}' must be loaded or all", states);
  return "";
}

SynthFeedbackReport RunSynthFeedback(const network::Scenario& s, const SynthFeedbackRequest& args) {
  if (const std::string error = args.Validate(); !error.empty())
    throw core::InputError("bagflow synth-feedback", error);
  if (s.view != network::View::kLink) {
    throw core::InputError(
        s.source_path,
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
  std::string text;  // the report `bagflow synth-feedback` prints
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
  text += fmt::format(
      "synth-feedback {} ({} states of (4.52){}, {} inputs, {} disturbances)\n", s.name, n,
      g.dropped_states > 0 ? fmt::format(" without the {} empty-cart queues", g.dropped_states) : "", nu,
      g.system.num_disturbances());
  text += fmt::format(
      "units: z in carts/m, u and omega per minute (thesis); U = {} carts/min per input, M = I, Y2 {}\n",
      args.control_budget_per_min, args.y2_zero ? "= 0" : "free");
  text += fmt::format("feedback (Thm 4.2, {}):\n", positive::ToString(o.control));
  PrintLp(text, f.lp);
  if (f.feasible()) {
    j["gamma"] = f.gamma;
    j["box"] = BoxJson(f.p, g.state_names);
    j["k"] = {{"rows", f.k.rows()},
              {"cols", f.k.cols()},
              {"nonzeros", f.k.nonZeros()},
              {"gain_entries", f.gain_entries}};
    j["verification"] = CheckJson(f.verification);
    text += fmt::format("  gamma     {:.6g}  (thesis: 0.09 on its model)\n", f.gamma);
    PrintBox(text, "box p    ", f.p, g.state_names);
    text += fmt::format("  K         {} x {}, {} nonzeros ({} free entries of Y in the LP)\n", f.k.rows(),
                        f.k.cols(), f.k.nonZeros(), f.gain_entries);
    for (const std::string& line : f.verification.Lines()) text += fmt::format("  verify    {}\n", line);
  } else {
    text += fmt::format("  infeasible: no box and gain meet (4.6) with this budget and these states\n");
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
    text += fmt::format("terminal (Prop 4.6, lambda = {}, zero nominal demand, |q_z| <= {}, |q_u| <= {}):\n",
                        args.lambda, args.qz_max, args.qu_max);
    PrintLp(text, r.lp);
    if (r.feasible()) {
      tj["r"] = r.r;
      tj["r_required"] = r.r_required;
      tj["box_scale"] = r.box_scale;
      tj["box"] = BoxJson(r.p, g.state_names);
      tj["verification"] = CheckJson(r.verification);
      PrintBox(text, "p_f      ", r.p, g.state_names);
      text += fmt::format(
          "  r         {:.6g} (required by (4.24h): {:.6g}); box scale s = {:.6g}  (thesis: p_f = 10*1, r "
          "= 1250)\n",
          r.r, r.r_required, r.box_scale);
      for (const std::string& line : r.verification.Lines()) text += fmt::format("  verify    {}\n", line);
    } else {
      text += fmt::format("  infeasible: no terminal box meets (4.24) for lambda = {}\n", args.lambda);
    }
    j["terminal"] = tj;
  }
  return {j.dump(2), text};
}

}  // namespace bagflow::studies
