#include "mpc/vertical_lp_mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/SparseCore>

#include "core/error.h"
#include "core/log.h"
#include "mpc/plan_status.h"

namespace bagflow::mpc {
namespace {

using solvers::kInfinity;

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// The cost coefficients.

VerticalCost::VerticalCost(const model::VerticalModel& model, const network::VerticalCostWeights& weights)
    : model_(model), weights_(weights) {
  const network::NetworkGraph& g = model.graph();
  for (const model::VerticalQueue& q : model.queues())
    queue_steps_.push_back(g.NominalStepsFromNode(q.node, q.destination));
  detour_steps_.resize(model.num_inputs());
  for (int i = 0; i < model.num_inputs(); ++i) {
    const model::VerticalInput& in = model.inputs()[i];
    const int from_node = model.queues()[in.from_queue].node;
    input_steps_.push_back(g.NominalStepsFromNode(from_node, in.destination));
    detour_steps_[i] = g.NominalStepsFromLink(in.link, in.destination) - input_steps_.back();
  }
  for (const network::Destination& d : g.destinations()) {
    open_.push_back(d.open_step);
    close_.push_back(d.close_step);
  }
}

double VerticalCost::TimeWindowWeight(int queue, int k) const {
  const int d = model_.queues()[queue].destination;
  const int arrival = k + queue_steps_[queue];  // k + k_{v,d}
  // (3.6): nothing before the window opens (seen from v), rising by c^tw per step inside it, flat after.
  if (arrival <= open_[d]) return 0.0;
  if (arrival <= close_[d]) return weights_.c_tw * (arrival - open_[d]);
  return weights_.c_tw * (close_[d] - open_[d]);
}

double VerticalCost::FlowWeight(int input, int k) const {
  const int d = model_.inputs()[input].destination;
  const int arrival = k + input_steps_[input];
  // (3.8): falling to 0 at the opening (early flows), 0 inside, rising slowly after the close (late flows
  // are still allowed, c₂ ≪ c₁).
  if (arrival <= open_[d]) return -weights_.c1_flow * (arrival - open_[d]);
  if (arrival <= close_[d]) return 0.0;
  return weights_.c2_flow * (arrival - close_[d]);
}

Eigen::VectorXd VerticalCost::QueueWeights(int k) const {
  Eigen::VectorXd w(model_.num_queues());
  for (int q = 0; q < w.size(); ++q) w[q] = TimeWindowWeight(q, k);
  return w;
}

Eigen::VectorXd VerticalCost::InputWeights(int k) const {
  Eigen::VectorXd w(model_.num_inputs());
  for (int i = 0; i < w.size(); ++i) w[i] = weights_.alpha1 * FlowWeight(i, k) + weights_.alpha2;  // (3.9)
  return w;
}

double VerticalCost::Stage(int k, const Eigen::VectorXd& queues_after, const Eigen::VectorXd& inputs,
                           const Eigen::VectorXd& previous_inputs) const {
  BAGFLOW_ASSERT(queues_after.size() == model_.num_queues() && inputs.size() == model_.num_inputs() &&
                 previous_inputs.size() == model_.num_inputs());
  return QueueWeights(k + 1).dot(queues_after) + InputWeights(k).dot(inputs) +
         weights_.alpha3 * (inputs - previous_inputs).cwiseAbs().sum();  // (3.10)
}

// ---------------------------------------------------------------------------------------------------------
// Options.

VerticalLpMpcOptions VerticalLpMpcOptions::FromSpec(const network::ControllerSpec& spec) {
  VerticalLpMpcOptions o;
  o.horizon_steps = spec.horizon_steps;
  o.u_max_carts_per_s = spec.u_max_carts_per_s;
  o.weights = spec.vertical;
  o.time_limit_s = spec.time_limit_s;
  return o;
}

std::string VerticalLpMpcOptions::Validate() const {
  if (horizon_steps < 1) return fmt::format("horizon_steps {} must be >= 1", horizon_steps);
  if (!(u_max_carts_per_s > 0.0) || !std::isfinite(u_max_carts_per_s))
    return fmt::format("u_max_carts_per_s {} must be finite and > 0", u_max_carts_per_s);
  const network::VerticalCostWeights& w = weights;
  for (const auto& [name, value] : {std::pair{"alpha1", w.alpha1},
                                    {"alpha2", w.alpha2},
                                    {"alpha3", w.alpha3},
                                    {"c1_flow", w.c1_flow},
                                    {"c2_flow", w.c2_flow},
                                    {"c_tw", w.c_tw}}) {
    if (!(value >= 0.0) || !std::isfinite(value))
      return fmt::format("weight {} = {} must be finite and >= 0", name, value);
  }
  if (!(detour_weight >= 0.0) || !std::isfinite(detour_weight))
    return fmt::format("detour_weight {} must be finite and >= 0", detour_weight);
  if (!(time_limit_s > 0.0)) return fmt::format("time_limit_s {} must be > 0", time_limit_s);
  if (lp_iteration_limit < 1) return fmt::format("lp_iteration_limit {} must be >= 1", lp_iteration_limit);
  return "";
}

// ---------------------------------------------------------------------------------------------------------
// The LP (3.13) in sparse form: columns q(j) (j = 0 … N−1), x(j) (j = 0 … N, x(0) fixed to the
// observation), s(j) (j = 0 … N−1); rows: the queue dynamics (3.1a)–(3.3) per step and queue (equalities),
// then the two switching rows s ≥ ±(q(j) − q(j−1)) per step and input (Remark R2).

class VerticalLpMpc::Layout {
 public:
  Layout(const model::VerticalModel& m, int horizon)
      : n(horizon), nu(m.num_inputs()), nx(m.num_queues()), u0(0), x0(n * nu), s0(x0 + (n + 1) * nx) {}

  int U(int i, int j) const { return u0 + j * nu + i; }
  int X(int q, int j) const { return x0 + j * nx + q; }
  int S(int i, int j) const { return s0 + j * nu + i; }
  int Cols() const { return s0 + n * nu; }
  int Dyn(int q, int j) const { return j * nx + q; }
  int SwUp(int i, int j) const { return n * nx + 2 * (j * nu + i); }  ///< s − q(j) + q(j−1) ≥ 0
  int SwDown(int i, int j) const { return SwUp(i, j) + 1; }           ///< s + q(j) − q(j−1) ≥ 0
  int Rows() const { return n * nx + 2 * n * nu; }
  solvers::LpProblem Build(const model::VerticalModel& m, double u_max) const;

  const int n, nu, nx, u0, x0, s0;
};

solvers::LpProblem VerticalLpMpc::Layout::Build(const model::VerticalModel& m, double u_max) const {
  const Layout& L = *this;
  const double dt = m.dt_s();
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < L.n; ++j) {
    for (int q = 0; q < L.nx; ++q) {  // (3.1a): x(j+1) − x(j) + Δt·F^out − Δt·F^in(routed) = known inflow
      t.emplace_back(L.Dyn(q, j), L.X(q, j + 1), 1.0);
      t.emplace_back(L.Dyn(q, j), L.X(q, j), -1.0);
    }
    for (int i = 0; i < L.nu; ++i) {
      const model::VerticalInput& in = m.inputs()[i];
      t.emplace_back(L.Dyn(in.from_queue, j), L.U(i, j), dt);  // (3.3)
      // (3.2): q(j) reaches x_{w,d} k_{v,w} steps later; later than the horizon, it is not modelled.
      if (in.to_queue >= 0 && j + in.delay_steps < L.n)
        t.emplace_back(L.Dyn(in.to_queue, j + in.delay_steps), L.U(i, j), -dt);
      t.emplace_back(L.SwUp(i, j), L.S(i, j), 1.0);
      t.emplace_back(L.SwUp(i, j), L.U(i, j), -1.0);
      t.emplace_back(L.SwDown(i, j), L.S(i, j), 1.0);
      t.emplace_back(L.SwDown(i, j), L.U(i, j), 1.0);
      if (j > 0) {
        t.emplace_back(L.SwUp(i, j), L.U(i, j - 1), 1.0);
        t.emplace_back(L.SwDown(i, j), L.U(i, j - 1), -1.0);
      }
    }
  }
  solvers::LpProblem lp;
  lp.constraints.resize(L.Rows(), L.Cols());
  lp.constraints.setFromTriplets(t.begin(), t.end());
  lp.row_lower = Eigen::VectorXd::Zero(L.Rows());
  lp.row_upper = Eigen::VectorXd::Zero(L.Rows());
  lp.row_upper.tail(2 * L.n * L.nu).setConstant(kInfinity);
  lp.col_lower = Eigen::VectorXd::Zero(L.Cols());  // (3.1b), (3.1c), s ≥ 0
  lp.col_upper = Eigen::VectorXd::Constant(L.Cols(), kInfinity);
  lp.col_upper.head(L.n * L.nu).setConstant(u_max);
  lp.cost = Eigen::VectorXd::Zero(L.Cols());
  return lp;
}

VerticalLpMpc::VerticalLpMpc(const model::VerticalModel& model, const VerticalLpMpcOptions& options)
    : model_(model), options_(options), cost_(model, options.weights) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("vertical LP-MPC options", error);
  layout_ = std::make_unique<Layout>(model, options.horizon_steps);
  backend_ = solvers::MakeClpBackend();
  backend_->Build(layout_->Build(model, options.u_max_carts_per_s));
}

VerticalLpMpc::~VerticalLpMpc() = default;

int VerticalLpMpc::num_rows() const { return layout_->Rows(); }
int VerticalLpMpc::num_cols() const { return layout_->Cols(); }

// q(k − 1) for the first switching term: what the last plan commanded for step k − 1, else 0.
Eigen::VectorXd VerticalLpMpc::PreviousInput(int step) const {
  const int index = step - 1 - previous_.first_step;
  if (index >= 0 && index < static_cast<int>(previous_.inputs.size())) return previous_.inputs[index];
  return Eigen::VectorXd::Zero(model_.num_inputs());
}

void VerticalLpMpc::SetStep(const model::Observation& observation, const model::Forecast& forecast,
                            const Eigen::VectorXd& previous_input) {
  const Layout& L = *layout_;
  BAGFLOW_ASSERT(observation.state.size() == L.nx, "state size {} != {}", observation.state.size(), L.nx);
  const double dt = model_.dt_s();
  for (int q = 0; q < L.nx; ++q) {
    const double x = std::max(0.0, observation.state[q]);
    backend_->SetColumnBounds(L.X(q, 0), x, x);
  }
  Eigen::VectorXd lower = Eigen::VectorXd::Zero(L.Rows()), upper = lower;
  upper.tail(2 * L.n * L.nu).setConstant(kInfinity);
  for (int j = 0; j < L.n; ++j) {
    // (3.2): carts already on a track arriving at k + j, and the forecast demand Δt·Q(k + j).
    if (j < static_cast<int>(observation.in_transit.size())) {
      for (int i = 0; i < L.nu; ++i) {
        const int to = model_.inputs()[i].to_queue;
        if (to >= 0) lower[L.Dyn(to, j)] += observation.in_transit[j][i];
      }
    }
    if (j < static_cast<int>(forecast.demand.size())) {
      for (int p = 0; p < model_.demand().size(); ++p)
        lower[L.Dyn(model_.DemandQueue(p), j)] += dt * forecast.demand[j][p];
    }
  }
  upper.head(L.n * L.nx) = lower.head(L.n * L.nx);
  for (int i = 0; i < L.nu; ++i) {  // s(0) ≥ |q(0) − q(k − 1)|
    lower[L.SwUp(i, 0)] = -previous_input[i];
    lower[L.SwDown(i, 0)] = previous_input[i];
  }
  backend_->SetRowBounds(lower, upper);
  // (3.12) over the horizon: C^tw(k + j)·x(k + j) for j = 1 … N_p; q(k + j) and s(k + j) for j = 0 … N_p − 1.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(L.Cols());
  const int k = observation.step;
  for (int j = 0; j < L.n; ++j) {
    c.segment(L.U(0, j), L.nu) = cost_.InputWeights(k + j) + options_.detour_weight * cost_.DetourSteps();
    c.segment(L.X(0, j + 1), L.nx) = cost_.QueueWeights(k + j + 1);
    c.segment(L.S(0, j), L.nu).setConstant(options_.weights.alpha3);
  }
  backend_->SetCosts(c);
}

VerticalLpSolution VerticalLpMpc::Extract(const solvers::SolveResult& result,
                                          const Eigen::VectorXd& previous_input) const {
  const Layout& L = *layout_;
  BAGFLOW_ASSERT(result.primal.size() == L.Cols(), "no primal point to extract");
  VerticalLpSolution s;
  s.objective = result.objective;
  s.previous_input = previous_input;
  for (int j = 0; j <= L.n; ++j) s.queues.push_back(result.primal.segment(L.X(0, j), L.nx));
  for (int j = 0; j < L.n; ++j) {
    s.inputs.push_back(
        result.primal.segment(L.U(0, j), L.nu).cwiseMax(0.0).cwiseMin(options_.u_max_carts_per_s));
    s.switching.push_back(result.primal.segment(L.S(0, j), L.nu));
  }
  return s;
}

model::ControlPlan VerticalLpMpc::Plan(const model::Observation& observation,
                                       const model::Forecast& forecast) {
  const Eigen::VectorXd previous_input = PreviousInput(observation.step);
  SetStep(observation, forecast, previous_input);
  solvers::LpSolveOptions lp;
  lp.warm_start = options_.lp_warm_start;
  lp.time_limit_s = options_.time_limit_s;
  lp.iteration_limit = options_.lp_iteration_limit;
  if (!options_.lp_warm_start) backend_->ResetBasis();
  const solvers::SolveResult result = backend_->Solve(lp);
  model::ControlPlan plan;
  plan.first_step = observation.step;
  if (!result.optimal()) {
    backend_->ResetBasis();  // a basis from a failed solve is no good start
    plan.info = SolveInfoOf(result);
    plan.info.objective = std::numeric_limits<double>::quiet_NaN();
  } else {
    solution_ = Extract(result, previous_input);
    plan.inputs = solution_.inputs;
    plan.info.status = model::PlanStatus::kOptimal;
    plan.info.objective = solution_.objective;
    previous_ = plan;
  }
  plan.info.iterations = 1;
  return plan;
}

// q(k − 1) of the next step is what the engine applies instead.
void VerticalLpMpc::OnFallback(const model::Observation& /*observation*/, model::FallbackKind /*kind*/,
                               model::ControlPlan* plan) {
  previous_ = *plan;
}

model::ControlPlan VerticalHoldController::Plan(const model::Observation& observation,
                                                const model::Forecast& forecast) {
  model::ControlPlan plan;
  plan.first_step = observation.step;
  const int steps = std::max<int>(1, static_cast<int>(forecast.demand.size()));
  plan.inputs.assign(steps, Eigen::VectorXd::Zero(model_.num_inputs()));
  plan.info.objective = std::numeric_limits<double>::quiet_NaN();
  return plan;
}

}  // namespace bagflow::mpc
