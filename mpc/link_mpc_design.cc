#include "mpc/link_mpc_design.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "model/link_cost.h"
#include "mpc/link_positive_system.h"
#include "positive/invariance.h"
#include "positive/terminal.h"

namespace bagflow::mpc {
namespace {

// T of mpc/link_positive_system.h: the positive system's unit over the model's, per ξ entry (1 on queues,
// 60 on delay states: carts/min over carts/s).
double UnitScale(const model::LinkModel& m, int a) {
  return a < m.num_queue_states() ? 1.0 : kSecondsPerMinute;
}

}  // namespace

std::string LinkTerminalOptions::Validate() const {
  if (!(lambda >= 0.0 && lambda < 1.0)) return fmt::format("lambda {} must be in [0, 1)", lambda);
  if (!(state_weight_max >= 0.0) || !std::isfinite(state_weight_max))
    return fmt::format("state_weight_max {} must be finite and >= 0", state_weight_max);
  if (!(input_weight_max >= 0.0) || !std::isfinite(input_weight_max))
    return fmt::format("input_weight_max {} must be finite and >= 0", input_weight_max);
  return "";
}

std::string LinkTubeOptions::Validate() const {
  if (!(control_budget_per_min > 0.0) || !std::isfinite(control_budget_per_min))
    return fmt::format("control_budget_per_min {} must be finite and > 0", control_budget_per_min);
  return "";
}

LinkTerminalDesign DesignLinkTerminal(const model::LinkModel& m, const LinkTerminalOptions& options) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("link MPC terminal options", error);
  const LinkPositiveSystem g = BuildLinkPositiveSystem(m, /*loaded_only=*/true);
  positive::TerminalOptions t;
  t.lambda = options.lambda;
  t.control_rows = g.g_rows;
  t.control_upper = g.u_max_per_min;  // ū = 0 without nominal demand (4.24e)
  t.box_upper = g.x_max;              // X_f ⊆ X
  // Stage cost Σ w_z x + 12 Σ w_u u (x carts, u carts/s) = Σ (l w_z) z + Σ (12 w_u / 60) u' with z = x / l
  // in carts/m and u' in carts/min: the LP's ‖q_z‖, ‖q_u‖, so that r comes out in the stage cost's units.
  t.output_weight_max = options.state_weight_max * m.state_length_m().maxCoeff();
  t.input_weight_max = options.input_weight_max * model::LinkCost::kInputScale / kSecondsPerMinute;
  const positive::TerminalResult r = positive::ComputeTerminalSet(g.system, g.omega_max_per_min, t);
  LinkTerminalDesign d;
  d.feasible = r.feasible();
  d.status = std::string(solvers::ToString(r.lp.status));
  d.box = Eigen::VectorXd::Zero(m.num_states());
  d.inverse_box = Eigen::VectorXd::Zero(m.num_states());
  if (!d.feasible) return d;
  d.cost_weight = r.r;
  d.box_scale = r.box_scale;
  d.min_queue_box_carts = std::numeric_limits<double>::infinity();
  for (int row = 0; row < static_cast<int>(g.kept_states.size()); ++row) {
    const int a = g.kept_states[row];
    d.box[a] = r.p[row] / UnitScale(m, a);
    d.inverse_box[a] = UnitScale(m, a) / r.p[row];
    if (a < m.num_queue_states()) {
      d.min_queue_box_carts = std::min(d.min_queue_box_carts, d.box[a]);
      d.max_queue_box_carts = std::max(d.max_queue_box_carts, d.box[a]);
    }
  }
  return d;
}

LinkTubeDesign DesignLinkTube(const model::LinkModel& m, const LinkTubeOptions& options) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("TB-MPC tube options", error);
  const LinkPositiveSystem g = BuildLinkPositiveSystem(m, /*loaded_only=*/true);
  const int n = g.system.n(), nu = g.system.num_inputs();
  positive::FeedbackOptions o;
  o.control = positive::ControlConstraint::kRowSum;
  o.control_budget = Eigen::VectorXd::Constant(nu, options.control_budget_per_min);
  o.y2_zero = true;
  o.min_box = positive::MinimumBoxFromVertices(Eigen::MatrixXd::Identity(n, n));  // M = I
  const positive::FeedbackResult f = positive::SynthesizeFeedback(g.system, g.omega_max_per_min, o);
  LinkTubeDesign d;
  d.feasible = f.feasible();
  d.status = std::string(solvers::ToString(f.lp.status));
  d.p = Eigen::VectorXd::Zero(m.num_states());
  d.in_tube.assign(m.num_states(), false);
  d.k.resize(m.num_inputs(), m.num_states());
  d.kp = Eigen::VectorXd::Zero(m.num_inputs());
  if (!d.feasible) return d;
  d.gamma = f.gamma;
  for (int row = 0; row < n; ++row) {
    const int a = g.kept_states[row];
    d.p[a] = f.p[row] / UnitScale(m, a);
    d.in_tube[a] = true;
  }
  // u' = K' ξ' with u' = 60 u and ξ'_a = T_a ξ_a: K(i, a) = K'(i, row) T_a / 60.
  std::vector<Eigen::Triplet<double>> entries;
  for (int row = 0; row < f.k.outerSize(); ++row) {
    for (positive::SparseMatrix::InnerIterator it(f.k, row); it; ++it) {
      const int a = g.kept_states[it.col()];
      entries.emplace_back(it.row(), a, it.value() * UnitScale(m, a) / kSecondsPerMinute);
    }
  }
  d.k.setFromTriplets(entries.begin(), entries.end());
  d.kp = d.k * d.p;
  return d;
}

}  // namespace bagflow::mpc
