// `bagflow synth-l2 --A a.csv --B1 b1.csv --B2 b2.csv [--c-gamma C]`: the L2-gain-optimal state feedback of
// thesis §3.4 on generic matrices (docs/l2-two-level.md): γ, λ_max(γQ), K = Y Q⁻¹ and the check of (3.16)
// with P = Q⁻¹; `--sweep-c-gamma LO:HI` prints the trade-off of Fig. 3.3 (γ against the semi-major-axis
// bound) and `--plot FILE.png` draws it with gnuplot. The synthesis lives in mpc/l2_synthesis.h; this file
// reads the matrices, checks them against each other (naming the file) and prints.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "core/files.h"
#include "core/gnuplot.h"
#include "mpc/l2_synthesis.h"
#include "positive/matrix_csv.h"

namespace bagflow::apps {
namespace {

struct SynthL2Args {
  std::string a, b1, b2, c1, d1, d2, constraints;
  double c_gamma = 40.0;
  double alpha = 0.0;
  std::string form = "soft";
  bool diagonal = false;
  std::string sweep;
  int sweep_points = 13;
  std::string plot;
  bool json = false;
};

// The matrix's file for error messages ("B2" → the --B2 path).
std::string FileOf(const SynthL2Args& args, const std::string& message) {
  const std::pair<const char*, const std::string*> files[] = {{"A:", &args.a},   {"B1:", &args.b1},
                                                              {"B2:", &args.b2}, {"C1:", &args.c1},
                                                              {"D1:", &args.d1}, {"D2:", &args.d2}};
  for (const auto& [prefix, path] : files) {
    if (message.rfind(prefix, 0) == 0) return path->empty() ? std::string("--") + prefix : *path;
  }
  return "synth-l2";
}

mpc::L2System ReadSystem(const SynthL2Args& args) {
  mpc::L2System s;
  s.a = positive::ReadMatrixCsv(args.a);
  s.b1 = positive::ReadMatrixCsv(args.b1);
  s.b2 = positive::ReadMatrixCsv(args.b2);
  if (!args.c1.empty()) s.c1 = positive::ReadMatrixCsv(args.c1);
  if (!args.d1.empty()) s.d1 = positive::ReadMatrixCsv(args.d1);
  if (!args.d2.empty()) s.d2 = positive::ReadMatrixCsv(args.d2);
  s = s.WithDefaults();
  if (std::string e = s.Validate(); !e.empty()) throw core::InputError(FileOf(args, e), e);
  return s;
}

mpc::L2SynthesisOptions ReadOptions(const SynthL2Args& args, int n) {
  mpc::L2SynthesisOptions o;
  o.form = args.form == "hard"   ? mpc::L2ConstraintForm::kHard
           : args.form == "none" ? mpc::L2ConstraintForm::kNone
                                 : mpc::L2ConstraintForm::kSoft;
  o.c_gamma = args.c_gamma;
  o.alpha = args.alpha;
  o.diagonal = args.diagonal;
  if (!args.constraints.empty()) o.state_constraints = positive::ReadMatrixCsv(args.constraints);
  if (o.form == mpc::L2ConstraintForm::kHard && args.constraints.empty()) {
    throw core::InputError("--form hard", "needs --constraints FILE with the rows a_i of (3.23)");
  }
  if (std::string e = o.Validate(n); !e.empty()) {
    throw core::InputError(e.rfind("state constraints", 0) == 0 ? args.constraints : "synth-l2", e);
  }
  return o;
}

std::pair<double, double> ParseRange(const std::string& text) {
  const auto colon = text.find(':');
  double lo = NAN, hi = NAN;
  if (colon == std::string::npos) {
    throw core::InputError("bagflow synth-l2", fmt::format("--sweep-c-gamma '{}' must be LO:HI, two numbers",
                                                           core::Shortened(text)));
  }
  lo = ParseNumberOption(text.substr(0, colon), "synth-l2", "--sweep-c-gamma LO", {1e-6, 1e6});
  hi = ParseNumberOption(text.substr(colon + 1), "synth-l2", "--sweep-c-gamma HI", {1e-6, 1e6});
  if (!(hi > lo)) {
    throw core::InputError("bagflow synth-l2",
                           fmt::format("--sweep-c-gamma '{}': need LO < HI", core::Shortened(text)));
  }
  return {lo, hi};
}

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    std::vector<double> row(m.cols());
    for (int j = 0; j < m.cols(); ++j) row[j] = m(i, j);
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json Nullable(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json ResultJson(const mpc::L2System& s, const mpc::L2SynthesisResult& r, double c_gamma) {
  nlohmann::json j = {{"c_gamma", c_gamma},
                      {"status", std::string(solvers::ToString(r.sdp.model_status))},
                      {"sdp_message", r.sdp.raw_message},
                      {"sdp_iterations", r.sdp.iterations},
                      {"feasible", r.feasible()}};
  if (!r.feasible()) return j;
  j["gamma"] = r.gamma;
  j["lambda"] = Nullable(r.lambda);
  j["lambda_max_gamma_q"] = r.lambda_max_gamma_q;
  j["semi_major_axis"] = r.semi_major_axis;
  j["semi_major_axis_bound"] = Nullable(r.semi_major_axis_bound);
  j["max_constraint_value"] = Nullable(r.max_constraint_value);
  j["alpha_premise_holds"] = r.alpha_premise_holds;
  j["k"] = MatrixJson(r.k);
  j["bounded_real_max_eigenvalue"] = r.bounded_real_max_eigenvalue;
  j["bounded_real_holds"] = r.bounded_real_max_eigenvalue <= 0.0;
  j["spectral_radius"] = r.spectral_radius;
  j["l2_gain_frequency_sweep"] = Nullable(mpc::ClosedLoopL2GainBySweep(s, r.k));
  return j;
}

void PrintResult(const mpc::L2System& s, const mpc::L2SynthesisResult& r) {
  fmt::print("SDP        {} ({}), {} iterations, {:.1f} ms, tolerance {:g}\n",
             solvers::ToString(r.sdp.model_status), r.sdp.raw_message.substr(0, 60), r.sdp.iterations,
             r.sdp.solve_time_ms, r.tolerance_used);
  if (!r.feasible()) {
    fmt::print("no gain: the LMIs have no solution with these matrices and options\n");
    return;
  }
  fmt::print("gamma                  {:.6g}\n", r.gamma);
  if (std::isfinite(r.lambda)) {
    fmt::print("lambda (3.33)/(3.34)   {:.6g}   semi-major-axis bound sqrt(lambda) = {:.6g}\n", r.lambda,
               r.semi_major_axis_bound);
  }
  fmt::print("lambda_max(gamma Q)    {:.6g}   semi-major axis of eps_gamma = {:.6g}\n", r.lambda_max_gamma_q,
             r.semi_major_axis);
  if (std::isfinite(r.max_constraint_value)) {
    fmt::print("max_i a_i' gamma Q a_i {:.6g}   (<= 1: eps_gamma inside the polytope (3.24))\n",
               r.max_constraint_value);
  }
  if (!r.alpha_premise_holds)
    fmt::print("warning: sigma_min(gamma I - Q) < alpha: the alpha bound is not valid\n");
  fmt::print("K = Y Q^-1 ({} x {}):\n", r.k.rows(), r.k.cols());
  for (int i = 0; i < r.k.rows(); ++i) {
    fmt::print("  [");
    for (int j = 0; j < r.k.cols(); ++j) fmt::print("{}{:.6g}", j ? ", " : "", r.k(i, j));
    fmt::print("]\n");
  }
  fmt::print("check (3.16) with P = Q^-1: lambda_max = {:.3g}  ({})\n", r.bounded_real_max_eigenvalue,
             r.bounded_real_max_eigenvalue <= 0.0 ? "<= 0, holds" : "> 0, FAILS");
  fmt::print("closed loop: spectral radius of A + B2 K = {:.6g}, L2 gain by frequency sweep = {:.6g}\n",
             r.spectral_radius, mpc::ClosedLoopL2GainBySweep(s, r.k));
}

void WritePlot(const std::string& png, const std::vector<mpc::L2SynthesisResult>& rows,
               const std::vector<double>& cs) {
  const std::filesystem::path out(png);
  const std::filesystem::path dat = std::filesystem::path(png).replace_extension(".dat");
  const std::filesystem::path gp = std::filesystem::path(png).replace_extension(".gp");
  {
    std::string d = "# c_gamma gamma semi_major_axis_bound semi_major_axis\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].feasible()) {
        d += fmt::format("{} {} {} {}\n", cs[i], rows[i].gamma, rows[i].semi_major_axis_bound,
                         rows[i].semi_major_axis);
      }
    }
    core::WriteFileAtomically(dat.string(), d);
  }
  {
    std::ostringstream g;
    g << "set terminal pngcairo size 800,560 noenhanced\n"
      << "set output '" << out.string() << "'\n"
      << "set title 'L2 gain against the semi-major axis of eps_gamma (thesis Fig. 3.3)'\n"
      << "set xlabel 'semi-major axis (bound sqrt(lambda), and sqrt(lambda_max(gamma Q)))'\n"
      << "set ylabel 'gamma'\nset grid\nset key top right\n"
      << "plot '" << dat.string() << "' using 3:2 with linespoints pt 7 title 'bound sqrt(lambda) (3.33)', '"
      << dat.string() << "' using 4:2 with linespoints pt 6 title 'actual sqrt(lambda_max(gamma Q))'\n";
    core::WriteFileAtomically(gp.string(), g.str());
  }
  const std::string log = std::filesystem::path(png).replace_extension(".log").string();
  if (!core::RunGnuplot({"gnuplot", gp.string(), "", log}).ok())
    throw core::RuntimeError(fmt::format("gnuplot failed on {}; see {}", gp.string(), log));
}

int RunSweep(const SynthL2Args& args, const mpc::L2System& s, mpc::L2SynthesisOptions o) {
  const auto [lo, hi] = ParseRange(args.sweep);
  std::vector<double> cs;
  const int points = std::max(2, args.sweep_points);
  for (int i = 0; i < points; ++i)
    cs.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (points - 1)));
  std::vector<mpc::L2SynthesisResult> rows;
  nlohmann::json table = nlohmann::json::array();
  if (!args.json) {
    fmt::print("trade-off (thesis Fig. 3.3): soft form {}, alpha = {}\n",
               args.alpha > 0 ? "(3.34)" : "(3.33)", args.alpha);
    fmt::print("{:>10} {:>12} {:>12} {:>14} {:>14} {:>14}  {}\n", "c_gamma", "gamma", "lambda", "axis bound",
               "lmax(gammaQ)", "semi-major", "status");
  }
  for (double c : cs) {
    o.c_gamma = c;
    rows.push_back(mpc::SynthesizeL2(s, o));
    const mpc::L2SynthesisResult& r = rows.back();
    table.push_back(ResultJson(s, r, c));
    if (!args.json) {
      fmt::print("{:>10.4g} {:>12.6g} {:>12.6g} {:>14.6g} {:>14.6g} {:>14.6g}  {}\n", c, r.gamma, r.lambda,
                 r.semi_major_axis_bound, r.lambda_max_gamma_q, r.semi_major_axis,
                 solvers::ToString(r.sdp.model_status));
    }
  }
  if (!args.plot.empty()) WritePlot(args.plot, rows, cs);
  if (args.json) {
    std::puts(
        nlohmann::json({{"sweep", table},
                        {"plot", args.plot.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.plot)}})
            .dump(2)
            .c_str());
  } else if (!args.plot.empty()) {
    fmt::print("plot: {}\n", args.plot);
  }
  return 0;
}

int RunSynthL2(const SynthL2Args& args) {
  const mpc::L2System s = ReadSystem(args);
  mpc::L2SynthesisOptions o = ReadOptions(args, s.n());
  if (!args.sweep.empty()) {
    if (o.form != mpc::L2ConstraintForm::kSoft) {
      throw core::InputError("--sweep-c-gamma", "the c_gamma sweep needs --form soft");
    }
    return RunSweep(args, s, o);
  }
  const mpc::L2SynthesisResult r = mpc::SynthesizeL2(s, o);
  if (args.json) {
    nlohmann::json j = ResultJson(s, r, o.c_gamma);
    j["form"] = args.form;
    j["alpha"] = args.alpha;
    j["dimensions"] = {{"n", s.n()}, {"m", s.b2.cols()}, {"n_d", s.b1.cols()}, {"n_z", s.c1.rows()}};
    std::puts(j.dump(2).c_str());
  } else {
    fmt::print("synth-l2: n = {}, m = {}, n_d = {}, n_z = {}; form {}, c_gamma = {}, alpha = {}{}\n", s.n(),
               s.b2.cols(), s.b1.cols(), s.c1.rows(), args.form, o.c_gamma, o.alpha,
               o.diagonal ? ", diagonal Q and Y" : "");
    PrintResult(s, r);
  }
  return 0;
}

}  // namespace

void RegisterSynthL2Command(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<SynthL2Args>();
  CLI::App* cmd = app.add_subcommand("synth-l2", "L2-gain-optimal state feedback by LMIs (thesis 3.4), SDPA");
  cmd->add_option("--A", args->a, "A (n x n), CSV")->required();
  cmd->add_option("--B1", args->b1, "B1 (n x n_d), disturbance input, CSV")->required();
  cmd->add_option("--B2", args->b2, "B2 (n x m), control input, CSV")->required();
  cmd->add_option("--C1", args->c1, "C1 (n_z x n), CSV; default I");
  cmd->add_option("--D1", args->d1, "D1 (n_z x n_d), CSV; default 0");
  cmd->add_option("--D2", args->d2, "D2 (n_z x m), CSV; default 0");
  cmd->add_option("--form", args->form, "none: min gamma; hard: (3.29)/(3.30); soft: (3.33)/(3.34)")
      ->check(CLI::IsMember({"none", "hard", "soft"}))
      ->capture_default_str();
  AddNumberOption(cmd, "--c-gamma", &args->c_gamma, {1e-6, 1e6}, "weight of gamma in (3.33)");
  AddNumberOption(cmd, "--alpha", &args->alpha, {0.0, 1e6}, "alpha of (3.30)/(3.34); 0 = (3.29)/(3.33)");
  cmd->add_option("--constraints", args->constraints, "rows a_i of (3.23), r x n CSV (for --form hard)");
  cmd->add_flag("--diagonal", args->diagonal, "Q and Y diagonal (decentralised K; needs m = n)");
  cmd->add_option("--sweep-c-gamma", args->sweep, "LO:HI: the trade-off table of Fig. 3.3 over c_gamma");
  AddIntOption(cmd, "--sweep-points", &args->sweep_points, {2, 1000},
               "c_gamma values in the sweep (log-spaced)");
  cmd->add_option("--plot", args->plot, "with --sweep-c-gamma: draw gamma vs semi-major axis to this PNG");
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->callback([args, &result] { result.exit_code = RunSynthL2(*args); });
}

}  // namespace bagflow::apps
