#include "solvers/sdp_backend.h"

#include <cmath>

#include <fmt/format.h>

namespace bagflow::solvers {
namespace {

std::string CheckEntry(const SdpProblem& problem, int b, const SdpEntry& e) {
  const SdpBlock& block = problem.blocks[b];
  if (e.variable < -1 || e.variable >= problem.num_variables) {
    return fmt::format("SDP block {}: entry variable {} out of range [-1, {})", b, e.variable,
                       problem.num_variables);
  }
  if (e.row < 0 || e.row >= block.size || e.col < 0 || e.col >= block.size) {
    return fmt::format("SDP block {}: entry ({}, {}) outside the block of size {}", b, e.row, e.col,
                       block.size);
  }
  if (!std::isfinite(e.value)) {
    return fmt::format("SDP block {}: entry ({}, {}) of variable {}: value {} must be finite", b, e.row,
                       e.col, e.variable, e.value);
  }
  if (block.kind == SdpBlockKind::kDiagonal && e.row != e.col) {
    return fmt::format("SDP block {}: diagonal block has an off-diagonal entry ({}, {})", b, e.row, e.col);
  }
  return {};
}

}  // namespace

std::string SdpProblem::Validate() const {
  if (num_variables < 1) return fmt::format("SDP: {} variables, need at least 1", num_variables);
  if (cost.size() != num_variables) {
    return fmt::format("SDP: cost has {} entries, expected {} (one per variable)", cost.size(),
                       num_variables);
  }
  for (int i = 0; i < num_variables; ++i) {
    if (!std::isfinite(cost[i])) return fmt::format("SDP variable {}: cost {} must be finite", i, cost[i]);
  }
  if (!std::isfinite(objective_offset)) return fmt::format("SDP: offset {} must be finite", objective_offset);
  if (blocks.empty()) return "SDP: no blocks";
  // SDPA's Schur complement is singular when a variable has no coefficient anywhere; that is a modelling
  // slip, so it is rejected here rather than reported as a numerical failure.
  std::vector<bool> used(num_variables, false);
  for (int b = 0; b < static_cast<int>(blocks.size()); ++b) {
    if (blocks[b].size < 1) return fmt::format("SDP block {}: size {} must be >= 1", b, blocks[b].size);
    for (const SdpEntry& e : blocks[b].entries) {
      std::string error = CheckEntry(*this, b, e);
      if (!error.empty()) return error;
      if (e.variable >= 0 && e.value != 0.0) used[e.variable] = true;
    }
  }
  for (int i = 0; i < num_variables; ++i) {
    if (!used[i]) return fmt::format("SDP variable {}: has no nonzero coefficient in any block", i);
  }
  return {};
}

Eigen::MatrixXd SdpProblem::Evaluate(int block, const Eigen::VectorXd& x) const {
  const SdpBlock& b = blocks.at(block);
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(b.size, b.size);
  for (const SdpEntry& e : b.entries) {
    const double v = e.value * (e.variable < 0 ? 1.0 : x[e.variable]);
    f(e.row, e.col) += v;
    if (e.row != e.col) f(e.col, e.row) += v;
  }
  return f;
}

std::string SdpSolveOptions::Validate() const {
  if (iteration_limit < 1)
    return fmt::format("SDP options: iteration_limit {} must be >= 1", iteration_limit);
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    return fmt::format("SDP options: tolerance {} must be in (0, 1)", tolerance);
  }
  if (!(acceptable_gap >= 0.0 && acceptable_gap < 1.0)) {
    return fmt::format("SDP options: acceptable_gap {} must be in [0, 1)", acceptable_gap);
  }
  if (!(objective_bound > 0.0)) {
    return fmt::format("SDP options: objective_bound {} must be > 0", objective_bound);
  }
  return {};
}

SdpSolveResult SolveSdp(const SdpProblem& problem, const SdpSolveOptions& options) {
  return MakeSdpaBackend()->Solve(problem, options);
}

}  // namespace bagflow::solvers
