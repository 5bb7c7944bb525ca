#include "mpc/two_level.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"

namespace bagflow::mpc {

QueueDeviationModel BuildQueueDeviationModel(const model::VerticalModel& model, const VerticalCost& cost) {
  const int nx = model.num_queues(), np = model.demand().size();
  QueueDeviationModel d;
  d.primary_input.assign(nx, -1);
  // The shortest-route input of each queue (DetourSteps = 0; the first when several tie): extra carts the
  // feedback sends should arrive as early as the nominal ones, and the MPC already chose the routing split.
  for (int i = 0; i < model.num_inputs(); ++i) {
    const model::VerticalInput& in = model.inputs()[i];
    int& p = d.primary_input[in.from_queue];
    if (p < 0 || cost.DetourSteps()[i] < cost.DetourSteps()[p]) p = i;
  }
  const double dt = model.dt_s();
  L2System& s = d.system;
  s.a = Eigen::MatrixXd::Identity(nx, nx);
  s.b1 = Eigen::MatrixXd::Zero(nx, np);
  for (int pair = 0; pair < np; ++pair) s.b1(model.DemandQueue(pair), pair) = dt;
  s.b2 = Eigen::MatrixXd::Zero(nx, nx);
  for (int q = 0; q < nx; ++q) {
    if (d.primary_input[q] < 0) {
      throw core::InputError(model.scenario().name,
                             fmt::format("queue '{}' has no outgoing track", model.state_names().names()[q]));
    }
    const model::VerticalInput& in = model.inputs()[d.primary_input[q]];
    s.b2(q, q) = -dt;
    if (in.to_queue >= 0) s.b2(in.to_queue, q) = dt;  // transport delay dropped (see the header)
  }
  s.c1 = Eigen::MatrixXd::Identity(nx, nx);
  s.d1 = Eigen::MatrixXd::Zero(nx, np);
  s.d2 = Eigen::MatrixXd::Zero(nx, nx);
  return d;
}

std::string TwoLevelOptions::Validate() const {
  if (std::string e = mpc.Validate(); !e.empty()) return e;
  if (mpc_every_steps < 1) return fmt::format("two-level: mpc_every_steps {} must be >= 1", mpc_every_steps);
  if (synthesis.form == L2ConstraintForm::kHard) {
    return "two-level: the hard form needs state constraints around a changing nominal trajectory (thesis "
           "§3.5); use the soft form";
  }
  return synthesis.Validate(1);
}

TwoLevelController::TwoLevelController(const model::VerticalModel& model, const TwoLevelOptions& options)
    : model_(model), options_(options) {
  if (std::string e = options.Validate(); !e.empty()) throw core::InputError("two-level controller", e);
  mpc_ = std::make_unique<VerticalLpMpc>(model, options.mpc);
  deviation_ = BuildQueueDeviationModel(model, mpc_->cost());
  synthesis_ = SynthesizeL2(deviation_.system, options.synthesis);
  spill_order_.assign(model.num_queues(), {});
  for (int i = 0; i < model.num_inputs(); ++i) spill_order_[model.inputs()[i].from_queue].push_back(i);
  for (int q = 0; q < model.num_queues(); ++q) {
    const int primary = deviation_.primary_input[q];
    std::stable_sort(spill_order_[q].begin(), spill_order_[q].end(), [&](int a, int b) {
      if (a == primary || b == primary) return a == primary && b != primary;
      return mpc_->cost().DetourSteps()[a] < mpc_->cost().DetourSteps()[b];
    });
  }
  gain_ = Eigen::MatrixXd::Zero(model.num_inputs(), model.num_queues());
  if (synthesis_.feasible()) {
    for (int q = 0; q < model.num_queues(); ++q) gain_.row(deviation_.primary_input[q]) = synthesis_.k.row(q);
  } else {
    core::Log(core::LogLevel::kWarning, "two-level: L2 synthesis {} ({}); feedback off",
              solvers::ToString(synthesis_.sdp.model_status), synthesis_.sdp.raw_message);
  }
}

TwoLevelController::~TwoLevelController() = default;

// The full model state from an observation: the queues as observed, the delay states rebuilt from the carts
// in transit (VerticalModel::InTransit is invertible: q_i(k − j) reaches the end at k + k_i − j).
Eigen::VectorXd TwoLevelController::StateFromObservation(const model::Observation& observation) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model_.num_states());
  x.head(model_.num_queues()) = observation.state;
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const model::VerticalInput& in = model_.inputs()[i];
    for (int j = 1; j <= in.delay_steps; ++j) {
      const int when = in.delay_steps - j;
      if (when < static_cast<int>(observation.in_transit.size())) {
        x[in.first_delay_state + j - 1] = observation.in_transit[when][i] / model_.dt_s();
      }
    }
  }
  return x;
}

// Moves x* forward to `to_step` with the last nominal plan and forecast (the engine may call the controller
// only every few steps).
void TwoLevelController::AdvanceNominal(int to_step) {
  while (nominal_step_ < to_step) {
    const int j = nominal_step_ - nominal_plan_.first_step;
    const int nu = model_.num_inputs(), np = model_.demand().size();
    const Eigen::VectorXd u = j >= 0 && j < static_cast<int>(nominal_plan_.inputs.size())
                                  ? nominal_plan_.inputs[j]
                                  : Eigen::VectorXd::Zero(nu);
    const int f = nominal_step_ - nominal_forecast_.first_step;
    const Eigen::VectorXd d = f >= 0 && f < static_cast<int>(nominal_forecast_.demand.size())
                                  ? nominal_forecast_.demand[f]
                                  : Eigen::VectorXd::Zero(np);
    nominal_ = model_.Next(nominal_, d, u);
    ++nominal_step_;
  }
}

// y: the queues with the carts that reach each node during this step (Observation::in_transit[0]). (3.1a)
// lets those carts leave in the same step, so a deviation that is already arriving is one the feedback can
// act on now; in the delay-free deviation model it is the upstream flow that has just arrived.
Eigen::VectorXd TwoLevelController::MeasuredQueues(const model::Observation& observation) const {
  Eigen::VectorXd y = observation.state;
  if (observation.in_transit.empty()) return y;
  for (int i = 0; i < model_.num_inputs(); ++i) {
    const int to = model_.inputs()[i].to_queue;
    if (to >= 0) y[to] += observation.in_transit[0][i];
  }
  return y;
}

// u = u* + K (y − y*), realised within the MPC's own bounds [0, u_max] (3.1c): per queue, the feedback's
// change goes on its shortest-route input and, where that saturates, spills onto the queue's other inputs in
// order of detour (the MPC's routing preference).
Eigen::VectorXd TwoLevelController::ApplyFeedback(const Eigen::VectorXd& nominal_input,
                                                  const Eigen::VectorXd& deviation) const {
  const double u_max = options_.mpc.u_max_carts_per_s;
  Eigen::VectorXd u = nominal_input;
  const Eigen::VectorXd change = gain_ * deviation;  // non-zero on primary inputs only
  for (int q = 0; q < model_.num_queues(); ++q) {
    double rest = change[deviation_.primary_input[q]];
    for (int i : spill_order_[q]) {
      if (rest == 0.0) break;
      const double next = std::clamp(u[i] + rest, 0.0, u_max);
      rest -= next - u[i];
      u[i] = next;
    }
  }
  return u;
}

// x*(k) as an observation, moving x* to this step first (on the first call: the observed state).
model::Observation TwoLevelController::NominalObservation(const model::Observation& observation) {
  if (nominal_step_ < 0) {
    nominal_ = StateFromObservation(observation);
    nominal_step_ = observation.step;
  }
  AdvanceNominal(observation.step);
  model::Observation nominal_observation = observation;
  nominal_observation.state = nominal_.head(model_.num_queues());
  nominal_observation.in_transit = model_.InTransit(nominal_);
  return nominal_observation;
}

model::ControlPlan TwoLevelController::Plan(const model::Observation& observation,
                                            const model::Forecast& forecast) {
  const model::Observation nominal_observation = NominalObservation(observation);
  const int held = observation.step - nominal_plan_.first_step;
  model::ControlPlan plan;
  if (last_mpc_step_ < 0 || observation.step - last_mpc_step_ >= options_.mpc_every_steps ||
      held >= static_cast<int>(nominal_plan_.inputs.size())) {
    plan = mpc_->Plan(nominal_observation, forecast);
    last_mpc_step_ = observation.step;
    if (model::Succeeded(plan.info.status)) nominal_plan_ = plan;  // else OnFallback gives the nominal
  } else {
    // Between MPC solves: the last nominal plan from this step on.
    plan = nominal_plan_;
    plan.first_step = observation.step;
    plan.inputs.erase(plan.inputs.begin(), plan.inputs.begin() + held);
    plan.info.solve_ms = 0.0;
    plan.info.iterations = 0;
  }
  nominal_forecast_ = forecast;  // d*(k) for advancing x* at the next call
  if (!plan.inputs.empty()) {
    const Eigen::VectorXd deviation = MeasuredQueues(observation) - MeasuredQueues(nominal_observation);
    plan.inputs[0] = ApplyFeedback(plan.inputs[0], deviation);  // K = 0 when the synthesis failed
  }
  if (!synthesis_.feasible())
    plan.info.reason = plan.info.reason.empty() ? "feedback off" : plan.info.reason + "; feedback off";
  return plan;
}

// The engine's plan becomes u* from this step on (x* advances along it), and the feedback acts on it as on
// any nominal input.
void TwoLevelController::OnFallback(const model::Observation& observation, model::FallbackKind kind,
                                    model::ControlPlan* plan) {
  const model::Observation nominal_observation = NominalObservation(observation);
  nominal_plan_ = *plan;
  nominal_plan_.info = {};  // followed between MPC solves as the controller's own plan
  nominal_plan_.info.reason = "fallback plan followed";
  nominal_plan_.info.objective = std::numeric_limits<double>::quiet_NaN();
  mpc_->OnFallback(nominal_observation, kind, &nominal_plan_);
  if (!plan->inputs.empty()) {
    const Eigen::VectorXd deviation = MeasuredQueues(observation) - MeasuredQueues(nominal_observation);
    plan->inputs[0] = ApplyFeedback(plan->inputs[0], deviation);
  }
}

}  // namespace bagflow::mpc
