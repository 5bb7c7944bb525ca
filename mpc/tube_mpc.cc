#include "mpc/tube_mpc.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"

namespace bagflow::mpc {
namespace {

// Per OccupancyLinks entry, the most the tube adds to a link's carts queued, in transit and entering this
// step: its queues' p, plus Δt·(K p) on the inputs into it and Δt·p on their delay states.
Eigen::VectorXd TubeSpreadOnLinks(const model::LinkModel& m, const Eigen::VectorXd& p,
                                  const Eigen::VectorXd& kp) {
  const std::vector<int> links = OccupancyLinks(m);
  Eigen::VectorXd spread = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(links.size()));
  for (std::size_t o = 0; o < links.size(); ++o) {
    const auto e = static_cast<Eigen::Index>(o);
    for (int s = 0; s < m.num_queue_states(); ++s) {
      if (m.states()[s].link == links[o]) spread[e] += p[s];
    }
    for (int i = 0; i < m.num_inputs(); ++i) {
      const model::LinkInput& in = m.inputs()[i];
      if (in.to_link != links[o]) continue;
      spread[e] += m.dt_s() * kp[i];
      for (int lag = 1; lag <= in.delay_steps; ++lag) spread[e] += m.dt_s() * p[m.DelayState(i, lag)];
    }
  }
  return spread;
}

}  // namespace

LinkTubeMpcOptions LinkTubeMpcOptions::FromSpec(const network::ControllerSpec& spec, bool optimise_base) {
  LinkTubeMpcOptions o;
  o.mpc = LinkMpcOptions::FromSpec(spec);
  o.optimise_base = optimise_base;
  return o;
}

std::string LinkTubeMpcOptions::Validate() const {
  if (std::string e = mpc.Validate(); !e.empty()) return e;
  if (std::string e = tube.Validate(); !e.empty()) return e;
  if (!(tube_tolerance >= 0.0)) return fmt::format("tube_tolerance {} must be >= 0", tube_tolerance);
  if (error_cost_steps < 1) return fmt::format("error_cost_steps {} must be >= 1", error_cost_steps);
  if (!(reserve_cost >= 0.0) || !std::isfinite(reserve_cost))
    return fmt::format("reserve_cost {} must be finite and >= 0", reserve_cost);
  return "";
}

LinkTubeMpc::LinkTubeMpc(const model::LinkModel& model, const LinkTubeMpcOptions& options)
    : model_(model), options_(options), cost_(model) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("TB-MPC options", error);
  tube_ = DesignLinkTube(model, options.tube);
  if (!tube_.feasible) {
    throw core::InputError("TB-MPC", fmt::format("no tube: Thm 4.2's LP is {} for U = {} carts/min",
                                                 tube_.status, options.tube.control_budget_per_min));
  }
  terminal_ = DesignLinkTerminal(model, options.mpc.terminal);
  constraints_ = TightenedConstraints();
  closed_loop_transpose_ = Eigen::SparseMatrix<double>(model.A() + model.B2() * tube_.k).transpose();
  problem_ = std::make_unique<LinkMpcProblem>(model, cost_, options.mpc.horizon_steps, constraints_);
}

// The tube's tightening of (4.10c) (§4.4.2): every bound the actual trajectory must meet is moved in by the
// largest deviation the tube allows, so that ξ̄ within the tightened set and 0 ≤ ξ − ξ̄ ≤ p keep ξ within
// the original one, and 0 ≤ K(ξ − ξ̄) ≤ K p keeps u within u_max.
LinkMpcConstraints LinkTubeMpc::TightenedConstraints() const {
  const model::LinkModel& m = model_;
  const int n = m.num_queue_states();
  const double dt = m.dt_s();
  const Eigen::VectorXd& p = tube_.p;
  const Eigen::VectorXd& kp = tube_.kp;
  LinkMpcConstraints c = NominalLinkConstraints(m);
  c.outflow_upper = (m.u_max() - m.G() * kp).cwiseMax(0.0);  // G ū ≤ u_max − G K p, row by row
  for (int s = 0; s < n; ++s) {
    if (tube_.in_tube[s]) c.x_upper[s] = std::max(0.0, c.x_upper[s] - p[s]);
  }
  // The empty-cart queues are not in the tube (docs/positive-lps.md) and are re-based on the observation
  // every step. The feedback's extra loading at an origin link needs empties on its source link that the
  // nominal plan does not use, else the plant clips it and the bags the disturbance added stay on the origin
  // link. So the nominal keeps a reserve on each source link: the tube's width on its origin link's bags
  // plus one step of the feedback's pick-ups. It is soft (a start without empties on the source links must
  // stay feasible), at a cost per missing cart and step far above a dispatch's (12 · 0.01).
  for (int i = 0; i < m.num_inputs(); ++i) {
    const model::LinkInput& in = m.inputs()[i];
    if (in.empty_state >= 0) c.reserve[in.empty_state] += p[in.from_state] + dt * kp[i];
  }
  c.reserve_cost = options_.reserve_cost;
  const Eigen::VectorXd spread = TubeSpreadOnLinks(m, p, kp);
  c.occupancy_upper = (c.occupancy_upper - spread).cwiseMax(0.0);
  // X̄_f: the nominal end state keeps the tube inside X_f, p̄_f = p_f − p; where the tube is as wide as the
  // box (delay states: p up to U = 10 carts/min against p_f ≥ 5.17) a tenth of p_f is kept instead.
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(m.num_states());
  for (int a = 0; a < m.num_states(); ++a) {
    if (terminal_.box[a] <= 0.0) continue;
    inverse[a] = 1.0 / std::max(terminal_.box[a] - p[a], 0.1 * terminal_.box[a]);
  }
  internal::ApplyTerminal(terminal_, options_.mpc, inverse, &c);
  return c;
}

Eigen::VectorXd LinkTubeMpc::NominalBase(const model::Observation& obs, const Eigen::VectorXd& xi) {
  const model::LinkModel& m = model_;
  const int n = m.num_queue_states(), nu = m.num_inputs(), d = m.delay_depth();
  Eigen::VectorXd base = xi;
  const int shift = obs.step - prediction_step_;
  if (prediction_step_ >= 0 && shift >= 1 && shift <= options_.mpc.horizon_steps) {
    // (4.14): the nominal system moves along the last prediction; its input history is ū, not u.
    const LinkMpcSolution& sol = prediction_.solution;
    base.head(n) = sol.states[shift];
    for (int tau = 1; tau <= d; ++tau) {
      const int j = shift - tau;
      base.segment(m.DelayState(0, tau), nu) = j >= 0 ? sol.inputs[j] : sol.history[tau - shift - 1];
    }
  }
  last_.left_tube = false;
  last_.worst_entry = -1;
  last_.worst_violation = 0.0;
  for (int a = 0; a < m.num_states(); ++a) {
    if (!tube_.in_tube[a]) {
      base[a] = xi[a];  // the empty-cart queues: not in the tube
      continue;
    }
    const double e = xi[a] - base[a];
    const double violation = std::max(-e, e - tube_.p[a]);
    if (violation > options_.tube_tolerance) last_.left_tube = true;
    if (violation > last_.worst_violation) {
      last_.worst_violation = violation;
      last_.worst_entry = a;
    }
    base[a] = std::max(0.0, std::clamp(base[a], xi[a] - tube_.p[a], xi[a]));
  }
  if (last_.left_tube) ++tube_exits_;
  return base;
}

// Horner on cₑ = Σ_{j=0}^{N} (Aₑᵀ)ʲ aⱼ with a₀ = Kᵀw_u(k), aⱼ = Cᵀw_z(k+j) + Kᵀw_u(k+j) for 0 < j < N and
// a_N = Cᵀw_z(k+N): the stage costs of (4.10b) along the error trajectory, as the engine counts them.
Eigen::VectorXd LinkTubeMpc::ErrorCost(int step) const {
  const int n = model_.num_queue_states(), horizon = options_.error_cost_steps;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(model_.num_states());
  for (int j = horizon; j >= 0; --j) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(model_.num_states());
    if (j >= 1) a.head(n) = cost_.StateWeights(step + j);
    if (j < horizon) a += tube_.k.transpose() * cost_.InputWeights(step + j);
    c = j == horizon ? a : Eigen::VectorXd(a + closed_loop_transpose_ * c);
  }
  return c;
}

// (4.16): u = ū + K(ξ − ξ̄), then a safety clamp that scales the feedback of a link down when it would push
// the link's outflow above u_max — it acts only when the state has left the tube.
Eigen::VectorXd LinkTubeMpc::Feedback(const Eigen::VectorXd& nominal, const Eigen::VectorXd& error) {
  const Eigen::VectorXd feedback = tube_.k * error;
  Eigen::VectorXd u = (nominal + feedback).cwiseMax(0.0);
  const Eigen::VectorXd total = model_.G() * u;
  const Eigen::VectorXd base = model_.G() * nominal.cwiseMax(0.0);
  last_.clamped = false;
  for (int r = 0; r < total.size(); ++r) {
    if (total[r] <= model_.u_max()[r] + 1e-9) continue;
    const double extra = total[r] - base[r];
    const double factor = extra > 0.0 ? std::max(0.0, (model_.u_max()[r] - base[r]) / extra) : 0.0;
    for (int i = 0; i < u.size(); ++i) {
      if (model_.G().coeff(r, i) != 0.0) u[i] = nominal[i] + factor * (u[i] - nominal[i]);
    }
    last_.clamped = true;
  }
  if (last_.clamped) ++clamps_;
  return u.cwiseMax(0.0);
}

model::ControlPlan LinkTubeMpc::Plan(const model::Observation& obs, const model::Forecast& forecast) {
  const model::LinkModel& m = model_;
  const int n = m.num_queue_states(), nu = m.num_inputs(), d = m.delay_depth();
  held_.step = obs.step;
  held_.xi = m.Augment(obs.state.cwiseMax(0.0), internal::HistoryOf(m, obs));
  held_.base = NominalBase(obs, held_.xi);
  const Eigen::VectorXd& xi = held_.xi;
  // TB-MPC: the base is the nominal state; (4.21): any v with ξ − p ≤ v ≤ ξ (the empties stay at ξ).
  Eigen::VectorXd lower = held_.base, upper = held_.base;
  if (options_.optimise_base) {
    upper = xi;
    lower = (xi - tube_.p).cwiseMax(0.0);
  }
  std::vector<Eigen::VectorXd> h_lower, h_upper;
  for (int tau = 1; tau <= d; ++tau) {
    h_lower.push_back(lower.segment(m.DelayState(0, tau), nu));
    h_upper.push_back(upper.segment(m.DelayState(0, tau), nu));
  }
  Eigen::VectorXd base_cost;
  if (options_.optimise_base && options_.charge_error) base_cost = -ErrorCost(obs.step);
  problem_->SetStep(obs.step, lower.head(n), upper.head(n), h_lower, h_upper, forecast, base_cost);
  LinkMpcPrediction found;
  model::ControlPlan plan;
  plan.first_step = obs.step;
  plan.info = SolveLinkMpcStep(*problem_, options_.mpc, &found);
  plan.info.iterations = found.solves;
  if (!model::Succeeded(plan.info.status)) {
    plan.info.objective = std::numeric_limits<double>::quiet_NaN();
    return plan;  // the nominal in force stays; OnFallback applies the feedback to the engine's plan
  }

  const LinkMpcSolution& sol = found.solution;
  Eigen::VectorXd base = m.Augment(sol.states[0], {});
  for (int tau = 1; tau <= d; ++tau) base.segment(m.DelayState(0, tau), nu) = sol.history[tau - 1];
  superseded_ = std::move(prediction_);
  superseded_step_ = prediction_step_;
  prediction_ = std::move(found);
  prediction_step_ = obs.step;
  last_.step = obs.step;
  last_.base = base;
  last_.error = xi - base;
  last_.nominal_input = prediction_.solution.inputs[0];
  last_.applied = Feedback(last_.nominal_input, last_.error);
  plan.inputs = prediction_.solution.inputs;  // later steps: the nominal ū (the feedback needs ξ then)
  plan.inputs[0] = last_.applied;
  plan.info.objective = prediction_.solution.objective;
  return plan;
}

// The engine's shifted plan is the nominal ū in force from this step on: the feedback acts on it around the
// shifted nominal state, and the nominal system keeps moving along that prediction (4.14). After SOA the
// nominal system restarts from the next observation.
void LinkTubeMpc::OnFallback(const model::Observation& obs, model::FallbackKind kind,
                             model::ControlPlan* plan) {
  if (prediction_step_ == obs.step) {  // this step's plan was discarded (controller budget)
    prediction_ = std::move(superseded_);
    prediction_step_ = superseded_step_;
  }
  if (kind == model::FallbackKind::kBaseline || plan->inputs.empty()) {
    prediction_step_ = -1;
    return;
  }
  if (held_.step != obs.step) {  // Plan did not get as far as the base
    held_.step = obs.step;
    held_.xi = model_.Augment(obs.state.cwiseMax(0.0), internal::HistoryOf(model_, obs));
    held_.base = NominalBase(obs, held_.xi);
  }
  last_.step = obs.step;
  last_.base = held_.base;
  last_.error = held_.xi - held_.base;
  last_.nominal_input = plan->inputs[0];
  last_.applied = Feedback(plan->inputs[0], last_.error);
  plan->inputs[0] = last_.applied;
}

}  // namespace bagflow::mpc
