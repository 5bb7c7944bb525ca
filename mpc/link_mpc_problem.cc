#include "mpc/link_mpc_problem.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::mpc {
namespace {

using network::LinkRole;
using solvers::kInfinity;
using Triplet = Eigen::Triplet<double>;

void CheckSize(const char* what, Eigen::Index got, Eigen::Index expected) {
  if (got != expected) {
    throw core::InputError("link MPC constraints",
                           fmt::format("{} has {} entries, expected {}", what, got, expected));
  }
}

}  // namespace

std::vector<int> OccupancyLinks(const model::LinkModel& m) {
  const auto& links = m.graph().links();
  std::vector<bool> has_inflow(links.size(), false);
  for (const model::LinkInput& in : m.inputs()) has_inflow[in.to_link] = true;
  std::vector<int> out;
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (has_inflow[l] && links[l].role != LinkRole::kOrigin) out.push_back(l);
  }
  return out;
}

LinkMpcConstraints NominalLinkConstraints(const model::LinkModel& m) {
  LinkMpcConstraints c;
  c.x_lower = Eigen::VectorXd::Zero(m.num_queue_states());
  c.x_upper = m.x_max();
  c.outflow_upper = m.u_max();
  const std::vector<int> links = OccupancyLinks(m);
  c.occupancy_upper.resize(static_cast<Eigen::Index>(links.size()));
  for (std::size_t o = 0; o < links.size(); ++o)
    c.occupancy_upper[static_cast<Eigen::Index>(o)] = m.LinkCapacityCarts(links[o]);
  c.terminal_inverse_box = Eigen::VectorXd::Zero(m.num_states());
  c.reserve = Eigen::VectorXd::Zero(m.num_queue_states());
  return c;
}

/// Lays out the columns u(0 … N−1) | u(−1 … −d) | x(0 … N) | s_f | slack and the rows
/// dynamics (N·n) | occupancy (N·links) | outflow (N·rows of G) | terminal box | slack, then the reserve
/// slacks r(1 … N) and their rows.
class LinkMpcProblem::Builder {
 public:
  Builder(LinkMpcProblem* p, const LinkMpcConstraints& c) : p_(*p), m_(p->model_), c_(c) {}

  solvers::LpProblem Run() {
    const int n = p_.n_, mu = p_.m_, d = p_.d_, horizon = p_.horizon_;
    p_.u0_ = 0;
    p_.h0_ = horizon * mu;
    p_.x0_ = p_.h0_ + d * mu;
    p_.sf_col_ = p_.x0_ + (horizon + 1) * n;
    p_.slack_col_ = p_.sf_col_ + 1;
    p_.r0_ = p_.slack_col_ + 1;
    for (int st = 0; st < n; ++st) {
      if (c_.reserve.size() == n && c_.reserve[st] > 0.0) p_.reserve_states_.push_back(st);
    }
    cols_ = p_.r0_ + horizon * static_cast<int>(p_.reserve_states_.size());
    for (int j = 0; j < horizon; ++j) AddDynamics(j);
    for (int j = 0; j < horizon; ++j) AddOccupancy(j);
    for (int j = 0; j < horizon; ++j) AddOutflow(j);
    AddTerminal();
    AddReserve();
    solvers::LpProblem lp;
    lp.constraints.resize(rows_, cols_);
    lp.constraints.setFromTriplets(triplets_.begin(), triplets_.end());
    lp.row_lower = Eigen::Map<const Eigen::VectorXd>(row_lower_.data(), rows_);
    lp.row_upper = Eigen::Map<const Eigen::VectorXd>(row_upper_.data(), rows_);
    lp.col_lower = Eigen::VectorXd::Zero(cols_);
    lp.col_upper = Eigen::VectorXd::Constant(cols_, kInfinity);
    for (int j = 1; j <= horizon; ++j) {
      lp.col_lower.segment(p_.StateCol(0, j), n) = c_.x_lower;
      lp.col_upper.segment(p_.StateCol(0, j), n) = c_.x_upper;
    }
    lp.cost = Eigen::VectorXd::Zero(cols_);
    lp.cost[p_.sf_col_] = c_.terminal_cost;
    lp.cost[p_.slack_col_] = c_.terminal_slack_cost;
    lp.cost.tail(cols_ - p_.r0_).setConstant(c_.reserve_cost);
    return lp;
  }

 private:
  int NewRow(double lower, double upper) {
    row_lower_.push_back(lower);
    row_upper_.push_back(upper);
    return rows_++;
  }

  // x(j+1) − x(j) − Δt B_u u(j) − Δt Σ_τ A_τ u(j − τ) = Δt B_ω ω̄(j); the right-hand side is set per step.
  void AddDynamics(int j) {
    const double dt = m_.dt_s();
    const int first = rows_;
    for (int s = 0; s < p_.n_; ++s) {
      const int row = NewRow(0.0, 0.0);
      triplets_.emplace_back(row, p_.StateCol(s, j + 1), 1.0);
      triplets_.emplace_back(row, p_.StateCol(s, j), -1.0);
    }
    for (int i = 0; i < p_.m_; ++i) {
      for (model::SparseMatrix::InnerIterator it(m_.Bu(), i); it; ++it)
        triplets_.emplace_back(first + it.row(), p_.InputCol(i, j), -dt * it.value());
    }
    for (int tau = 1; tau <= p_.d_; ++tau) {
      const model::SparseMatrix& a = m_.Atau(tau);
      for (int i = 0; i < p_.m_; ++i) {
        for (model::SparseMatrix::InnerIterator it(a, i); it; ++it)
          triplets_.emplace_back(first + it.row(), p_.InputOrHistoryCol(i, j - tau), -dt * it.value());
      }
    }
  }

  // The plant's room (docs/flow-models-vertical-link.md, plant rule 4): the carts queued on link L and in
  // transit into it at the start of step j, plus this step's inflow, stay within its capacity:
  // Σ x_{L,·}(j) + Δt Σ_{i into L} Σ_{lag = 0 … t_i} u_i(j − lag) ≤ cap_L.
  void AddOccupancy(int j) {
    const double dt = m_.dt_s();
    for (std::size_t o = 0; o < p_.occupancy_links_.size(); ++o) {
      const int link = p_.occupancy_links_[o];
      const int row = NewRow(-kInfinity, c_.occupancy_upper[static_cast<Eigen::Index>(o)]);
      for (int s = 0; s < p_.n_; ++s) {
        if (m_.states()[s].link == link) triplets_.emplace_back(row, p_.StateCol(s, j), 1.0);
      }
      for (int i = 0; i < p_.m_; ++i) {
        const model::LinkInput& in = m_.inputs()[i];
        if (in.to_link != link) continue;
        for (int lag = 0; lag <= in.delay_steps; ++lag)
          triplets_.emplace_back(row, p_.InputOrHistoryCol(i, j - lag), dt);
      }
    }
  }

  // (4.43)–(4.45): G u(j) ≤ u_max (or u_max − G K p).
  void AddOutflow(int j) {
    const model::SparseMatrix& g = m_.G();
    const int first = rows_;
    for (int r = 0; r < g.rows(); ++r) NewRow(-kInfinity, c_.outflow_upper[r]);
    for (int i = 0; i < g.cols(); ++i) {
      for (model::SparseMatrix::InnerIterator it(g, i); it; ++it)
        triplets_.emplace_back(first + it.row(), p_.InputCol(i, j), it.value());
    }
  }

  // ξ_a(N) / p_f,a − s_f ≤ 0 for every state in the box; s_f − slack ≤ 1.
  void AddTerminal() {
    const int n = p_.n_, horizon = p_.horizon_;
    for (int a = 0; a < c_.terminal_inverse_box.size(); ++a) {
      const double inv = c_.terminal_inverse_box[a];
      if (inv <= 0.0) continue;
      const int row = NewRow(-kInfinity, 0.0);
      const int col = a < n ? p_.StateCol(a, horizon)
                            : p_.InputOrHistoryCol((a - n) % p_.m_, horizon - ((a - n) / p_.m_ + 1));
      triplets_.emplace_back(row, col, inv);
      triplets_.emplace_back(row, p_.sf_col_, -1.0);
    }
    const int row = NewRow(-kInfinity, 1.0);
    triplets_.emplace_back(row, p_.sf_col_, 1.0);
    triplets_.emplace_back(row, p_.slack_col_, -1.0);
  }

  // x_s(j) + r_s(j) ≥ reserve_s, j = 1 … N.
  void AddReserve() {
    const int count = static_cast<int>(p_.reserve_states_.size());
    for (int j = 1; j <= p_.horizon_; ++j) {
      for (int i = 0; i < count; ++i) {
        const int st = p_.reserve_states_[i];
        const int row = NewRow(c_.reserve[st], kInfinity);
        triplets_.emplace_back(row, p_.StateCol(st, j), 1.0);
        triplets_.emplace_back(row, p_.r0_ + (j - 1) * count + i, 1.0);
      }
    }
  }

  LinkMpcProblem& p_;
  const model::LinkModel& m_;
  const LinkMpcConstraints& c_;
  int rows_ = 0, cols_ = 0;
  std::vector<Triplet> triplets_;
  std::vector<double> row_lower_, row_upper_;
};

LinkMpcProblem::LinkMpcProblem(const model::LinkModel& model, const model::LinkCost& cost, int horizon_steps,
                               const LinkMpcConstraints& constraints)
    : model_(model),
      cost_(cost),
      horizon_(horizon_steps),
      n_(model.num_queue_states()),
      m_(model.num_inputs()),
      d_(model.delay_depth()) {
  if (horizon_steps < 1)
    throw core::InputError("link MPC", fmt::format("horizon_steps {} must be >= 1", horizon_steps));
  CheckSize("x_lower", constraints.x_lower.size(), n_);
  CheckSize("x_upper", constraints.x_upper.size(), n_);
  if (constraints.reserve.size() != 0) CheckSize("reserve", constraints.reserve.size(), n_);
  CheckSize("outflow_upper", constraints.outflow_upper.size(), model.G().rows());
  CheckSize("terminal_inverse_box", constraints.terminal_inverse_box.size(), model.num_states());
  occupancy_links_ = OccupancyLinks(model);
  CheckSize("occupancy_upper", constraints.occupancy_upper.size(),
            static_cast<Eigen::Index>(occupancy_links_.size()));
  Builder builder(this, constraints);
  const solvers::LpProblem lp = builder.Run();
  col_lower_ = lp.col_lower;
  col_upper_ = lp.col_upper;
  terminal_cost_ = constraints.terminal_cost;
  slack_cost_ = constraints.terminal_slack_cost;
  reserve_cost_ = constraints.reserve_cost;
  backend_ = solvers::MakeClpBackend();
  backend_->Build(lp);
}

void LinkMpcProblem::SetStep(int step, const Eigen::VectorXd& x0_lower, const Eigen::VectorXd& x0_upper,
                             const std::vector<Eigen::VectorXd>& history_lower,
                             const std::vector<Eigen::VectorXd>& history_upper,
                             const model::Forecast& forecast, const Eigen::VectorXd& base_cost) {
  BAGFLOW_ASSERT(x0_lower.size() == n_ && x0_upper.size() == n_, "base has {} entries, expected {}",
                 x0_lower.size(), n_);
  BAGFLOW_ASSERT(static_cast<int>(history_lower.size()) == d_ && static_cast<int>(history_upper.size()) == d_,
                 "history has {} lags, expected {}", history_lower.size(), d_);
  col_lower_.segment(StateCol(0, 0), n_) = x0_lower;
  col_upper_.segment(StateCol(0, 0), n_) = x0_upper;
  for (int tau = 1; tau <= d_; ++tau) {
    col_lower_.segment(HistoryCol(0, tau), m_) = history_lower[tau - 1];
    col_upper_.segment(HistoryCol(0, tau), m_) = history_upper[tau - 1];
  }
  backend_->SetColumnBounds(col_lower_, col_upper_);
  // Demand enters the origin links' dynamics rows (rows j·n + s).
  const double dt = model_.dt_s();
  for (int j = 0; j < horizon_; ++j) {
    Eigen::VectorXd omega = Eigen::VectorXd::Zero(model_.num_disturbances());
    if (j < static_cast<int>(forecast.demand.size())) omega = forecast.demand[j];
    const Eigen::VectorXd rhs = dt * (model_.Bw() * omega);
    for (int p = 0; p < model_.num_disturbances(); ++p) {
      const int s = model_.DemandState(p);
      backend_->SetRowBounds(j * n_ + s, rhs[s], rhs[s]);
    }
  }
  Eigen::VectorXd cost = Eigen::VectorXd::Zero(backend_->num_cols());
  for (int j = 0; j < horizon_; ++j) {
    cost.segment(InputCol(0, j), m_) = cost_.InputWeights(step + j);
    cost.segment(StateCol(0, j + 1), n_) = cost_.StateWeights(step + j + 1);
  }
  if (base_cost.size() > 0) {
    BAGFLOW_ASSERT(base_cost.size() == n_ + d_ * m_, "base cost has {} entries", base_cost.size());
    cost.segment(StateCol(0, 0), n_) = base_cost.head(n_);
    for (int tau = 1; tau <= d_; ++tau)
      cost.segment(HistoryCol(0, tau), m_) = base_cost.segment(n_ + (tau - 1) * m_, m_);
  }
  cost[sf_col_] = terminal_cost_;  // V_f = r·s_f
  cost[slack_col_] = slack_cost_;
  for (int c = r0_; c < backend_->num_cols(); ++c) cost[c] = reserve_cost_;
  backend_->SetCosts(cost);
}

void LinkMpcProblem::SetTerminalHard(bool hard) {
  col_upper_[slack_col_] = hard ? 0.0 : kInfinity;
  backend_->SetColumnBounds(slack_col_, 0.0, col_upper_[slack_col_]);
}

LinkMpcSolution LinkMpcProblem::Extract(const solvers::SolveResult& result) const {
  LinkMpcSolution s;
  const Eigen::VectorXd& x = result.primal;
  for (int j = 0; j <= horizon_; ++j) s.states.push_back(x.segment(StateCol(0, j), n_).cwiseMax(0.0));
  for (int j = 0; j < horizon_; ++j) s.inputs.push_back(x.segment(InputCol(0, j), m_).cwiseMax(0.0));
  for (int tau = 1; tau <= d_; ++tau) s.history.push_back(x.segment(HistoryCol(0, tau), m_).cwiseMax(0.0));
  s.terminal_level = x[sf_col_];
  s.objective = result.objective;
  return s;
}

}  // namespace bagflow::mpc
