// `bagflow reach`: reachability of a single-input linear positive system x(t+1) = A x(t) + b u(t) from the
// origin (thesis ch. 5; docs/reachability.md). The analysis lives in positive/; this file maps the command
// line onto it.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "positive/matrix_csv.h"
#include "positive/reachability.h"
#include "positive/report.h"
#include "positive/targets.h"

namespace bagflow::apps {
namespace {

struct ReachArgs {
  std::string a_path;
  std::string b_path;
  std::string targets_path;
  std::string kind = "cone";
  positive::ReachabilityOptions options;
  bool json = false;
};

int RunReach(ReachArgs args) {
  if (const std::string error = args.options.Validate(); !error.empty()) {
    throw core::InputError("bagflow reach", error);
  }
  const Eigen::MatrixXd a = positive::ReadMatrixCsv(args.a_path);
  positive::CheckSystemMatrix(a, args.a_path);
  const int n = static_cast<int>(a.rows());
  const Eigen::VectorXd b = positive::CheckInputVector(positive::ReadMatrixCsv(args.b_path), n, args.b_path);
  std::optional<Eigen::MatrixXd> targets;
  if (!args.targets_path.empty()) {
    targets = positive::CheckTargets(positive::ReadMatrixCsv(args.targets_path), n, args.targets_path);
  }
  const positive::ReachabilityReport report = positive::AnalyzeReachability(a, b, args.options);
  std::optional<positive::TargetReport> target_report;
  if (targets) {
    const positive::TargetKind kind =
        args.kind == "polytope" ? positive::TargetKind::kPolytope : positive::TargetKind::kCone;
    target_report = positive::AnalyzeTargets(a, b, report, *targets, kind);
  }
  std::cout << (args.json ? positive::ReportToJson(report, target_report)
                          : positive::FormatReport(report, target_report));
  return 0;
}

}  // namespace

void RegisterReachCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<ReachArgs>();
  positive::ReachabilityOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "reach", "reachable sets of x(t+1) = A x(t) + b u(t), u >= 0, from the origin (thesis ch. 5)");
  cmd->add_option("--A", args->a_path, "CSV of the n x n system matrix A >= 0")->required();
  cmd->add_option("--b", args->b_path, "CSV of the input vector b >= 0 (one column or one row)")->required();
  AddIntOption(cmd, "--steps", &o.max_steps, {1, 200},
               "bound N of the vertex-number and positive-recursion searches; target horizon when k_vert is "
               "not found");
  CLI::Option* targets =
      cmd->add_option("--targets", args->targets_path, "CSV of target vectors p_i >= 0, one per row");
  cmd->add_option("--kind", args->kind, "the targets generate a cone or are the vertices of a polytope")
      ->check(CLI::IsMember({"cone", "polytope"}))
      ->needs(targets)
      ->capture_default_str();
  AddNumberOption(cmd, "--tol", &o.spectral.modulus_tol, {1e-15, 0.099},
                  "spectral tolerance: relative modulus tolerance (also used as the angle tolerance in rad)");
  AddIntOption(cmd, "--max-order", &o.spectral.max_root_of_unity_order, {1, 1000},
               "largest order q of a root of unity when deciding that an angle is 2*pi*p/q");
  AddNumberOption(cmd, "--lp-tol", &o.cone.membership_tol, {1e-15, 0.0099},
                  "LP cone-membership tolerance (scaled 1-norm residual)");
  cmd->add_flag("--json", args->json, "print the report as JSON");
  cmd->callback([args, &result] {
    ReachArgs run = *args;
    run.options.spectral.angle_tol_rad = run.options.spectral.modulus_tol;
    result.exit_code = RunReach(std::move(run));
  });
}

}  // namespace bagflow::apps
