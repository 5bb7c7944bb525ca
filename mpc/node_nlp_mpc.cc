#include "mpc/node_nlp_mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>

#include "core/clock.h"
#include "core/error.h"
#include "core/log.h"
#include "solvers/nlp_backend.h"

namespace bagflow::mpc {
namespace {

using core::Clock;
using core::SecondsSince;
using model::NodeStateKind;
using network::LinkKind;

// The fractional travel time of one link and its slope in the link's queue (carts).
struct LinkDelay {
  double lower = 1.0, upper = 1.0;  // the tap range [1, k^free] of a track; the fixed delay of a virtual link
  double free_steps = 1.0;          // s_l / (v Δt)
  double slope = 0.0;               // ∂τ/∂x_l = −l_DCV / (v Δt) inside the clamp
  std::vector<int> queue_states;    // x_{l,z}: x_l = Σ_z x_{l,z}
};

// w_d(τ) = max(0, 1 − |τ − d|) and its derivative in τ (0 at the kinks).
double Weight(double tau, int d) { return std::max(0.0, 1.0 - std::abs(tau - d)); }
double WeightSlope(double tau, int d) {
  const double e = tau - d;
  if (std::abs(e) >= 1.0 || e == 0.0) return 0.0;
  return e < 0.0 ? 1.0 : -1.0;
}

}  // namespace

/// The smoothed NLP on the LP's columns and rows: the LP's entries except the taps are constant Jacobian
/// entries; a tap (row, u) has the value −Δt·w_d(τ_l(x(j))) and adds −Δt·u·w_d'(τ)·τ'(x_l) at (row,
/// x_{l,z}(j)).
class NodeNlpMpc::Smoothed {
 public:
  Smoothed(const model::NodeModel& model, const NodeLpProblem& lp) : model_(model), lp_(lp) {
    BuildLinks();
    BuildPattern();
  }

  // The NLP of the current step (bounds and costs as the LP's last SetStep), from `start`.
  solvers::NlpProblem Problem(const Eigen::VectorXd& start) const {
    const solvers::LpProblem& lp = lp_.lp();
    solvers::NlpProblem p;
    p.num_vars = lp.num_cols();
    p.num_constraints = lp.num_rows();
    p.x_lower = lp.col_lower;
    p.x_upper = lp.col_upper;
    p.g_lower = lp.row_lower;
    p.g_upper = lp.row_upper;
    p.x_start = start.cwiseMax(p.x_lower).cwiseMin(p.x_upper);
    p.objective = [&lp](const Eigen::VectorXd& z) { return lp.cost.dot(z) + lp.objective_offset; };
    p.gradient = [&lp](const Eigen::VectorXd&, Eigen::VectorXd* g) { *g = lp.cost; };
    p.constraints = [this](const Eigen::VectorXd& z, Eigen::VectorXd* g) { Constraints(z, g); };
    p.jacobian_rows = rows_;
    p.jacobian_cols = cols_;
    p.jacobian = [this](const Eigen::VectorXd& z, Eigen::VectorXd* v) { Jacobian(z, v); };
    return p;  // no Hessian: L-BFGS
  }

  NodeExactReplay Replay(const Eigen::VectorXd& columns) const;

 private:
  void BuildLinks() {
    const auto& links = model_.graph().links();
    links_.resize(links.size());
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      LinkDelay& d = links_[l];
      d.upper = model_.TravelSteps(l, 0.0);
      d.lower = links[l].kind == LinkKind::kTrack ? 1.0 : d.upper;
      d.free_steps = d.upper;
      if (links[l].kind != LinkKind::kTrack) continue;
      const double v = model_.scenario().TrackSpeedMps(model_.scenario().tracks[links[l].track]);
      d.free_steps = links[l].length_m / (v * model_.dt_s());
      d.slope = -model_.cart_space_m() / (v * model_.dt_s());
    }
    const auto& states = model_.states();
    for (int s = 0; s < static_cast<int>(states.size()); ++s) {
      if (states[s].kind == NodeStateKind::kTrackQueue) links_[states[s].link].queue_states.push_back(s);
    }
  }

  int Entry(std::map<std::pair<int, int>, int>* index, int row, int col) {
    const auto [it, added] = index->emplace(std::make_pair(row, col), static_cast<int>(rows_.size()));
    if (added) {
      rows_.push_back(row);
      cols_.push_back(col);
      base_.push_back(0.0);
    }
    return it->second;
  }

  // The pattern: the LP's non-tap entries (constant), then per tap its u entry and its queue entries.
  void BuildPattern() {
    const solvers::LpProblem& lp = lp_.lp();
    const auto& taps = lp_.taps();
    std::unordered_set<long long> tap_entries;
    for (const auto& t : taps) tap_entries.insert(static_cast<long long>(t.col) * lp.num_rows() + t.row);
    std::map<std::pair<int, int>, int> index;
    const int num_dyn_rows = lp_.horizon_steps() * static_cast<int>(model_.states().size());
    dyn_entries_.assign(num_dyn_rows, {});
    for (int c = 0; c < lp.num_cols(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(lp.constraints, c); it; ++it) {
        if (tap_entries.count(static_cast<long long>(c) * lp.num_rows() + it.row())) continue;
        base_[Entry(&index, it.row(), c)] += it.value();
        if (it.row() < num_dyn_rows) dyn_entries_[it.row()].push_back({c, it.value()});
      }
    }
    taps_by_row_.assign(num_dyn_rows, {});
    for (int t = 0; t < static_cast<int>(taps.size()); ++t) {
      tap_u_.push_back(Entry(&index, taps[t].row, taps[t].col));
      std::vector<int> xs;
      for (int s : links_[taps[t].link].queue_states)
        xs.push_back(Entry(&index, taps[t].row, lp_.StateCol(s, taps[t].step)));
      tap_x_.push_back(std::move(xs));
      if (taps[t].row < num_dyn_rows) taps_by_row_[taps[t].row].push_back(t);
    }
  }

  // τ_l(x(j)) clamped to its tap range, and ∂τ/∂x_l (0 where clamped), for every step and link.
  void Delays(const Eigen::VectorXd& z, std::vector<double>* tau, std::vector<double>* slope) const {
    const int n = lp_.horizon_steps(), num_links = static_cast<int>(links_.size());
    tau->assign(n * num_links, 0.0);
    slope->assign(n * num_links, 0.0);
    for (int j = 0; j < n; ++j) {
      for (int l = 0; l < num_links; ++l) {
        const LinkDelay& d = links_[l];
        double queue = 0.0;
        for (int s : d.queue_states) queue += z[lp_.StateCol(s, j)];
        const double raw = d.free_steps + d.slope * queue;
        (*tau)[j * num_links + l] = std::clamp(raw, d.lower, d.upper);
        if (raw > d.lower && raw < d.upper) (*slope)[j * num_links + l] = d.slope;
      }
    }
  }

  void Constraints(const Eigen::VectorXd& z, Eigen::VectorXd* g) const {
    g->setZero(lp_.lp().num_rows());
    for (std::size_t e = 0; e < rows_.size(); ++e) (*g)[rows_[e]] += base_[e] * z[cols_[e]];
    std::vector<double> tau, slope;
    Delays(z, &tau, &slope);
    const double dt = model_.dt_s();
    const int num_links = static_cast<int>(links_.size());
    for (const auto& t : lp_.taps())
      (*g)[t.row] -= dt * Weight(tau[t.step * num_links + t.link], t.delay) * z[t.col];
  }

  void Jacobian(const Eigen::VectorXd& z, Eigen::VectorXd* v) const {
    *v = Eigen::Map<const Eigen::VectorXd>(base_.data(), static_cast<int>(base_.size()));
    std::vector<double> tau, slope;
    Delays(z, &tau, &slope);
    const double dt = model_.dt_s();
    const int num_links = static_cast<int>(links_.size());
    const auto& taps = lp_.taps();
    for (int t = 0; t < static_cast<int>(taps.size()); ++t) {
      const int at = taps[t].step * num_links + taps[t].link;
      (*v)[tap_u_[t]] -= dt * Weight(tau[at], taps[t].delay);
      const double dx = -dt * z[taps[t].col] * WeightSlope(tau[at], taps[t].delay) * slope[at];
      for (int e : tap_x_[t]) (*v)[e] += dx;
    }
  }

  const model::NodeModel& model_;
  const NodeLpProblem& lp_;
  std::vector<LinkDelay> links_;
  std::vector<int> rows_, cols_;                                  // the Jacobian pattern
  std::vector<double> base_;                                      // its constant part
  std::vector<int> tap_u_;                                        // per tap: its u entry in the pattern
  std::vector<std::vector<int>> tap_x_;                           // per tap: its queue entries
  std::vector<std::vector<std::pair<int, double>>> dyn_entries_;  // dynamics rows' non-tap entries
  std::vector<std::vector<int>> taps_by_row_;                     // dynamics rows' taps
};

// Forward in time: the travel times of step j come from the replayed x(j) by (2.15); the dynamics row of
// state s at step j gives x_s(j + 1) from everything else in it (its taps arrive from steps before j + 1).
NodeExactReplay NodeNlpMpc::Smoothed::Replay(const Eigen::VectorXd& columns) const {
  const solvers::LpProblem& lp = lp_.lp();
  const auto& taps = lp_.taps();
  const int n = lp_.horizon_steps(), ns = static_cast<int>(model_.states().size());
  const int num_links = static_cast<int>(links_.size());
  Eigen::VectorXd z = columns;
  std::vector<int> delay(n * num_links, 0);
  NodeExactReplay replay;
  replay.states.push_back(z.segment(lp_.StateCol(0, 0), ns));
  for (int j = 0; j < n; ++j) {
    for (int l = 0; l < num_links; ++l) {
      double queue = 0.0;
      for (int s : links_[l].queue_states) queue += std::max(0.0, z[lp_.StateCol(s, j)]);
      delay[j * num_links + l] = model_.TravelSteps(l, queue);
    }
    for (int s = 0; s < ns; ++s) {
      const int row = j * ns + s, next = lp_.StateCol(s, j + 1);
      double value = lp.row_lower[row];
      for (const auto& [col, a] : dyn_entries_[row]) {
        if (col != next) value -= a * z[col];
      }
      for (int t : taps_by_row_[row]) {
        if (delay[taps[t].step * num_links + taps[t].link] == taps[t].delay)
          value += model_.dt_s() * z[taps[t].col];
      }
      z[next] = value;
    }
    replay.states.push_back(z.segment(lp_.StateCol(0, j + 1), ns));
  }
  replay.cost = lp.cost.dot(z) + lp.objective_offset;
  replay.min_state = z.segment(lp_.StateCol(0, 1), n * ns).minCoeff();
  return replay;
}

NodeNlpMpcOptions NodeNlpMpcOptions::FromSpec(const network::ControllerSpec& spec) {
  NodeNlpMpcOptions o;
  o.lp = NodeLpMpcOptions::FromSpec(spec);
  o.lp.ilp_iterations = spec.ilp_iterations;
  return o;
}

std::string NodeNlpMpcOptions::Validate() const {
  if (const std::string e = lp.Validate(); !e.empty()) return "lp." + e;
  if (nlp_iteration_limit < 1) return fmt::format("nlp_iteration_limit {} must be >= 1", nlp_iteration_limit);
  if (!(nlp_tolerance > 0.0)) return fmt::format("nlp_tolerance {} must be > 0", nlp_tolerance);
  return "";
}

namespace {
NodeLpMpcOptions CheckedLp(const NodeNlpMpcOptions& options) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("NLP-MPC options", error);
  return options.lp;
}
}  // namespace

NodeNlpMpc::NodeNlpMpc(const model::NodeModel& model, const NodeNlpMpcOptions& options)
    : model_(model),
      options_(options),
      lp_mpc_(model, CheckedLp(options)),
      nlp_(std::make_unique<Smoothed>(model, lp_mpc_.problem())) {}

NodeNlpMpc::~NodeNlpMpc() = default;

NodeExactReplay NodeNlpMpc::ReplayExact(const Eigen::VectorXd& columns) const {
  BAGFLOW_ASSERT(columns.size() == lp_mpc_.problem().num_cols(), "{} columns, LP has {}", columns.size(),
                 lp_mpc_.problem().num_cols());
  return nlp_->Replay(columns);
}

model::ControlPlan NodeNlpMpc::Plan(const model::Observation& observation, const model::Forecast& forecast) {
  const auto start = Clock::now();
  prediction_ = {};
  model::ControlPlan plan = lp_mpc_.Plan(observation, forecast);
  if (!model::Succeeded(plan.info.status)) return plan;  // no LP plan: the engine falls back
  const NodeLpSolution& lp = lp_mpc_.last_prediction().solution;
  prediction_.lp_cost = lp.objective;
  prediction_.lp_exact_cost = nlp_->Replay(lp.primal).cost;
  solvers::NlpSolveOptions o;
  o.iteration_limit = options_.nlp_iteration_limit;
  o.tolerance = options_.nlp_tolerance;
  o.limited_memory = true;
  o.time_limit_s = std::max(1e-3, options_.lp.time_limit_s - SecondsSince(start));
  const solvers::SolveResult r = solvers::SolveNlpIpopt(nlp_->Problem(lp.primal), o);
  prediction_.nlp_iterations = r.iterations;
  plan.info.iterations += r.iterations;
  if (!r.optimal()) {
    core::Log(core::LogLevel::kInfo, "step {}: NLP ended {}; LP plan kept", observation.step,
              solvers::StatusText(r));
    // §2.3.4 starts the NLP from the LP-MPC's plan, an optimal plan of this step's LP: it stands in.
    plan.info.reason = fmt::format("nlp {}: lp plan", solvers::StatusText(r));
    plan.info.fallback = true;
    return plan;
  }
  const NodeExactReplay exact = nlp_->Replay(r.primal);
  prediction_.smoothed_cost = r.objective;
  prediction_.exact_cost = exact.cost;
  prediction_.exact_min_state = exact.min_state;
  prediction_.nlp_used = true;
  const NodeLpProblem& p = lp_mpc_.problem();
  const int m = static_cast<int>(model_.inputs().size());
  for (int j = 0; j < p.horizon_steps(); ++j)
    plan.inputs[j] = r.primal.segment(p.InputCol(0, j), m).cwiseMax(0.0).cwiseMin(model_.u_max_carts_per_s());
  plan.info.objective = r.objective;
  plan.info.reason = fmt::format("smoothed={:.6g}; exact={:.6g}; lp={:.6g}; lp_exact={:.6g}", r.objective,
                                 exact.cost, lp.objective, prediction_.lp_exact_cost);
  return plan;
}

}  // namespace bagflow::mpc
