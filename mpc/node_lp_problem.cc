#include "mpc/node_lp_problem.h"

#include <algorithm>

#include <Eigen/SparseCore>

#include "core/error.h"
#include "model/node_limits.h"
#include "model/node_occupancy.h"
#include "network/calibration.h"

namespace bagflow::mpc {
namespace {

using model::NodeInputKind;
using model::NodeStateKind;
using network::LinkKind;
using network::StationKind;
using solvers::kInfinity;

// The smallest and the largest travel time of a flow entering `link`: a track's queue can shorten the trip
// down to one step (2.15); a virtual link's delay is fixed.
std::pair<int, int> TapRange(const model::NodeModel& model, int link) {
  const int free_flow = model.TravelSteps(link, 0.0);
  if (model.graph().links()[link].kind != LinkKind::kTrack) return {free_flow, free_flow};
  return {1, free_flow};
}

}  // namespace

/// Lays out columns and rows and collects the constraint triplets (stored zeros included: the delay taps).
class NodeLpProblem::Builder {
 public:
  explicit Builder(NodeLpProblem* p) : p_(*p), m_(p->model_), dt_(p->model_.dt_s()) {}

  solvers::LpProblem Run() {
    AddUnits();
    AddReturns();
    AddSupplies();
    LayOut();
    for (int j = 0; j < p_.horizon_; ++j) {
      AddStateEntries(j);
      AddInputEntries(j);
      AddUnitEntries(j);
      AddReturnEntries(j);
    }
    AddSupplyEntries();
    solvers::LpProblem lp;
    lp.constraints.resize(num_rows_, p_.s0_ + static_cast<int>(p_.supplies_.size()));
    lp.constraints.setFromTriplets(triplets_.begin(), triplets_.end());  // keeps the stored zeros
    lp.row_lower = Eigen::Map<const Eigen::VectorXd>(row_lower_.data(), num_rows_);
    lp.row_upper = Eigen::Map<const Eigen::VectorXd>(row_upper_.data(), num_rows_);
    lp.col_lower = Eigen::VectorXd::Zero(lp.num_cols());
    lp.col_upper = Eigen::VectorXd::Constant(lp.num_cols(), kInfinity);
    lp.col_upper.segment(p_.u0_, p_.horizon_ * p_.num_inputs_).setConstant(m_.u_max_carts_per_s());  // (2.17)
    for (int o = 0; o < static_cast<int>(p_.supplies_.size()); ++o)
      lp.col_upper[p_.s0_ + o] = p_.supplies_[o].most;
    lp.cost = Eigen::VectorXd::Zero(lp.num_cols());
    p_.row_lower_ = lp.row_lower;
    p_.row_upper_ = lp.row_upper;
    return lp;
  }

 private:
  // Occupancy units: every track (its carts, queued and in transit, within capacity) and every station with a
  // virtual in-link (its stack or EBS plus the carts on its virtual links within the station's capacity).
  void AddUnits() {
    const auto& links = m_.graph().links();
    unit_into_.assign(links.size(), -1);
    unit_from_.assign(links.size(), -1);
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (links[l].kind == LinkKind::kTrack) {
        unit_into_[l] = unit_from_[l] = static_cast<int>(p_.units_.size());
        p_.units_.push_back({l, -1, double(links[l].capacity_carts), {}, {}});
      }
    }
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (links[l].kind != LinkKind::kStationIn) continue;
      const int st = links[l].station;
      unit_into_[l] = static_cast<int>(p_.units_.size());
      for (int o = 0; o < static_cast<int>(links.size()); ++o) {
        if (links[o].kind == LinkKind::kStationOut && links[o].station == st) unit_from_[o] = unit_into_[l];
      }
      p_.units_.push_back({l, st, double(m_.scenario().stations[st].capacity_carts), {}, {}});
    }
    for (int i = 0; i < static_cast<int>(m_.inputs().size()); ++i) {
      const model::NodeInput& in = m_.inputs()[i];
      if (unit_into_[in.to_link] >= 0) p_.units_[unit_into_[in.to_link]].in.push_back(i);
      if (in.kind == NodeInputKind::kRoute && unit_from_[in.from_link] >= 0)
        p_.units_[unit_from_[in.from_link]].out.push_back(i);
    }
  }

  // A return slack on every station out-link pair fed by a dispatch (docs/design.md, "Plants enforce
  // capacity": a cart that finds no room after the out-link waits in the stack it came from).
  void AddReturns() {
    const auto& pairs = m_.link_dests();
    return_dispatch_.clear();
    for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
      if (m_.graph().links()[pairs[p].link].kind != LinkKind::kStationOut) continue;
      for (int i : m_.InputsEntering(p)) {
        if (m_.inputs()[i].kind != NodeInputKind::kDispatch) continue;
        p_.return_pairs_.push_back(p);
        return_dispatch_.push_back(i);
        break;
      }
    }
  }

  // Columns: u(j), x(j) (j = 0 … N, x(0) fixed to the observation), c(j) (occupancy, c(0) fixed), r(j).
  // Rows: state dynamics (per step, per state), out-link balances (per step, per out-link pair), occupancy
  // dynamics (j < N − 1), capacities, per-track discharge, then a calibration's groups.
  void LayOut() {
    const int n = p_.horizon_;
    p_.num_inputs_ = static_cast<int>(m_.inputs().size());
    p_.num_states_ = static_cast<int>(m_.states().size());
    p_.num_units_ = static_cast<int>(p_.units_.size());
    p_.num_returns_ = static_cast<int>(p_.return_pairs_.size());
    p_.u0_ = 0;
    p_.x0_ = p_.u0_ + n * p_.num_inputs_;
    p_.c0_ = p_.x0_ + (n + 1) * p_.num_states_;
    p_.r0_ = p_.c0_ + n * p_.num_units_;
    p_.s0_ = p_.r0_ + n * p_.num_returns_;
    const auto& pairs = m_.link_dests();
    p_.arrival_row_.assign(pairs.size(), std::vector<int>(n, -1));
    dyn_row_.assign(n, std::vector<int>(p_.num_states_));
    for (int j = 0; j < n; ++j) {
      for (int s = 0; s < p_.num_states_; ++s) dyn_row_[j][s] = AddRow(0.0, 0.0);
    }
    balance_row_.assign(n, std::vector<int>(pairs.size(), -1));
    for (int j = 0; j < n; ++j) {
      for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
        const LinkKind kind = m_.graph().links()[pairs[p].link].kind;
        if (kind == LinkKind::kStationOut) balance_row_[j][p] = AddRow(0.0, 0.0);
        if (kind == LinkKind::kStationOut) p_.arrival_row_[p][j] = balance_row_[j][p];
        if (kind == LinkKind::kTrack) p_.arrival_row_[p][j] = dyn_row_[j][pairs[p].queue_state];
        if (kind == LinkKind::kStationIn) p_.arrival_row_[p][j] = dyn_row_[j][m_.ReceivingState(p)];
      }
    }
    occ_dyn_row_.assign(n, std::vector<int>(p_.num_units_, -1));
    cap_row_.assign(n, std::vector<int>(p_.num_units_, -1));
    discharge_row_.assign(n, std::vector<int>(m_.graph().links().size(), -1));
    for (int j = 0; j < n; ++j) {
      for (int u = 0; u < p_.num_units_; ++u) {
        if (j + 1 < n) occ_dyn_row_[j][u] = AddRow(0.0, 0.0);
        cap_row_[j][u] = AddRow(-kInfinity, p_.units_[u].capacity);
        if (p_.units_[u].station < 0 && !p_.units_[u].out.empty()) {
          const int link = p_.units_[u].link;
          discharge_row_[j][link] = AddRow(-kInfinity, limits_.discharge_carts_per_s[link]);
        }
      }
    }
    // A calibration's groups (model/node_limits.h), per step: the plant keeps the same bounds.
    groups_of_input_.assign(p_.num_inputs_, {});
    for (int g = 0; g < static_cast<int>(limits_.groups.size()); ++g) {
      for (int i : limits_.groups[g].inputs) groups_of_input_[i].push_back(g);
    }
    group_row_.assign(n, std::vector<int>(limits_.groups.size(), -1));
    // A priority merge's minor: Σ minor + alone·block_s·Σ major ≤ alone (model/node_limits.h).
    yields_of_input_.assign(p_.num_inputs_, {});
    for (int y = 0; y < static_cast<int>(limits_.yields.size()); ++y) {
      const model::NodeYieldRow& row = limits_.yields[y];
      for (int i : row.minor) yields_of_input_[i].emplace_back(y, 1.0);
      for (int i : row.major) yields_of_input_[i].emplace_back(y, row.alone_carts_per_s * row.block_s);
    }
    yield_row_.assign(n, std::vector<int>(limits_.yields.size(), -1));
    for (int j = 0; j < n; ++j) {
      for (std::size_t g = 0; g < limits_.groups.size(); ++g)
        group_row_[j][g] = AddRow(-kInfinity, limits_.groups[g].limit_carts_per_s);
      for (std::size_t y = 0; y < limits_.yields.size(); ++y)
        yield_row_[j][y] = AddRow(-kInfinity, limits_.yields[y].alone_carts_per_s);
    }
  }

  // docs/lp-mpc.md, "Operator cost": with that cost, per loading station o a column m_o of the bags at o at
  // the horizon's end that have an empty cart to take them (m_o ≤ bags, m_o ≤ empties), each worth what it
  // saves against waiting for the next empty, T_o steps away; at most what o loads in T_o.
  void AddSupplies() {
    if (!p_.operator_cost_) return;
    const auto& stations = m_.scenario().stations;
    const network::OperatorCostWeights& w = m_.scenario().controller.operator_weights;
    for (int st = 0; st < static_cast<int>(stations.size()); ++st) {
      if (stations[st].kind != StationKind::kLoading) continue;
      const int dest = m_.graph().DestinationIndex(stations[st].id);
      int next = network::kUnreachable;  // T_o: the nearest station that sends empties out
      for (int from = 0; from < static_cast<int>(stations.size()); ++from) {
        if (stations[from].kind != StationKind::kUnloading && stations[from].kind != StationKind::kDepot)
          continue;
        const int steps = m_.graph().NominalStepsFromStation(from, dest);
        if (steps != network::kUnreachable && (next == network::kUnreachable || steps < next)) next = steps;
      }
      if (dest < 0 || next == network::kUnreachable) continue;
      const double time_s = stations[st].out_time_s;  // the load time
      double rate = time_s > 0.0 ? stations[st].servers / time_s : m_.u_max_carts_per_s();
      if (const network::Calibration* c = m_.scenario().calibration.get()) {
        if (const network::StationCalibration* cal = c->Station(stations[st].id))
          rate = std::min(rate, cal->out_rate_carts_per_s);  // what SUMO lets the station load (out[o])
      }
      p_.supplies_.push_back({st, dest, -1, -1, (w.waiting + w.on_time) * next, rate * dt_ * next});
    }
  }

  void AddSupplyEntries() {
    const int n = p_.horizon_;
    for (int o = 0; o < static_cast<int>(p_.supplies_.size()); ++o) {
      NodeLpProblem::Supply& sup = p_.supplies_[o];
      sup.bag_row = AddRow(-kInfinity, 0.0);
      sup.empty_row = AddRow(-kInfinity, 0.0);
      Add(sup.bag_row, p_.s0_ + o, 1.0);
      Add(sup.empty_row, p_.s0_ + o, 1.0);
      for (int s = 0; s < p_.num_states_; ++s) {
        const model::NodeState& st = m_.states()[s];
        if (st.kind == NodeStateKind::kBagQueue && st.station == sup.station)
          Add(sup.bag_row, p_.X(s, n), -1.0);
        const bool empties = (st.kind == NodeStateKind::kStack && st.station == sup.station) ||
                             (st.kind == NodeStateKind::kTrackQueue && st.destination == sup.destination);
        if (empties) Add(sup.empty_row, p_.X(s, n), -1.0);
      }
      // Empties still on a link at the horizon's end: switched by SetDelays like the delay taps.
      for (int i = 0; i < p_.num_inputs_; ++i) {
        const model::NodeInput& in = m_.inputs()[i];
        if (in.destination != sup.destination) continue;
        const int free_flow = TapRange(m_, in.to_link).second;
        for (int j = std::max(0, n - free_flow); j < n; ++j) {
          Add(sup.empty_row, p_.U(i, j), -dt_);
          p_.supply_taps_.push_back({sup.empty_row, p_.U(i, j), in.to_link, j, -1, -dt_});
        }
      }
    }
  }

  int AddRow(double lower, double upper) {
    row_lower_.push_back(lower);
    row_upper_.push_back(upper);
    return num_rows_++;
  }
  void Add(int row, int col, double value) { triplets_.emplace_back(row, col, value); }

  // (2.3), (2.4), (2.8), (2.12), (2.16): x(j + 1) − x(j) + outflows − arrivals − returns = known inflow.
  void AddStateEntries(int j) {
    for (int s = 0; s < p_.num_states_; ++s) {
      Add(dyn_row_[j][s], p_.X(s, j + 1), 1.0);
      Add(dyn_row_[j][s], p_.X(s, j), -1.0);
    }
  }

  int BagStateOfDispatch(const model::NodeInput& in) const {
    if (m_.scenario().stations[in.station].kind != StationKind::kLoading) return -1;
    const int pair = m_.demand().Find(in.station, m_.graph().destinations()[in.destination].station);
    BAGFLOW_ASSERT(pair >= 0, "loading dispatch {} has no demand pair", in.station);
    return m_.BagQueueState(pair);
  }

  void AddInputEntries(int j) {
    for (int i = 0; i < p_.num_inputs_; ++i) {
      const model::NodeInput& in = m_.inputs()[i];
      const int col = p_.U(i, j);
      if (in.kind == NodeInputKind::kDispatch) {
        Add(dyn_row_[j][in.from_state], col, dt_);  // the stack or EBS queue loses the carts
        if (const int bag = BagStateOfDispatch(in); bag >= 0) Add(dyn_row_[j][bag], col, dt_);  // (2.4)
      } else if (in.from_state >= 0) {
        Add(dyn_row_[j][in.from_state], col, dt_);       // (2.16): F^out of the track's end
        Add(discharge_row_[j][in.from_link], col, 1.0);  // docs/lp-mpc.md: Σ_{p,z} q_{l,p,z} ≤ u_max
      } else {
        BAGFLOW_ASSERT(balance_row_[j][in.from_pair] >= 0, "route {} leaves a link without a balance", i);
        Add(balance_row_[j][in.from_pair], col, dt_);  // (2.5), (2.9), (2.13): no queue on the out-link
      }
      for (int g : groups_of_input_[i]) Add(group_row_[j][g], col, 1.0);
      for (const auto& [y, coefficient] : yields_of_input_[i]) Add(yield_row_[j][y], col, coefficient);
      AddTaps(i, j);
      if (const int u = unit_into_[in.to_link]; u >= 0) {
        Add(cap_row_[j][u], col, dt_);  // room at the start of the step
        if (j + 1 < p_.horizon_) Add(occ_dyn_row_[j][u], col, -dt_);
      }
      if (in.kind == NodeInputKind::kRoute && j + 1 < p_.horizon_) {
        if (const int u = unit_from_[in.from_link]; u >= 0) Add(occ_dyn_row_[j][u], col, dt_);
      }
    }
  }

  // (2.15): a flow entering link l at k + j arrives at its end at k + j + k_l; one stored entry per possible
  // delay, switched between −Δt and 0 by SetDelays.
  void AddTaps(int i, int j) {
    const model::NodeInput& in = m_.inputs()[i];
    const auto [lo, hi] = TapRange(m_, in.to_link);
    for (int d = lo; d <= hi; ++d) {
      if (j + d >= p_.horizon_) break;  // arrives after the horizon
      const int row = p_.arrival_row_[in.to_pair][j + d];
      const double value = d == hi ? -dt_ : 0.0;
      Add(row, p_.U(i, j), value);
      p_.taps_.push_back({row, p_.U(i, j), in.to_link, j, d, value});
    }
  }

  // c(j + 1) = c(j) + Δt(inflow − outflow); c(j) + Δt·inflow(j) ≤ capacity.
  void AddUnitEntries(int j) {
    for (int u = 0; u < p_.num_units_; ++u) {
      Add(cap_row_[j][u], p_.C(u, j), 1.0);
      if (j + 1 < p_.horizon_) {
        Add(occ_dyn_row_[j][u], p_.C(u, j + 1), 1.0);
        Add(occ_dyn_row_[j][u], p_.C(u, j), -1.0);
      }
    }
  }

  // A returned cart leaves the out-link's end and re-enters its stack (a loaded one with its bag).
  void AddReturnEntries(int j) {
    for (int r = 0; r < p_.num_returns_; ++r) {
      const model::NodeInput& in = m_.inputs()[return_dispatch_[r]];
      const int col = p_.R(r, j);
      Add(balance_row_[j][p_.return_pairs_[r]], col, 1.0);
      Add(dyn_row_[j][in.from_state], col, -1.0);
      if (const int bag = BagStateOfDispatch(in); bag >= 0) Add(dyn_row_[j][bag], col, -1.0);
    }
  }

  NodeLpProblem& p_;
  const model::NodeModel& m_;
  const double dt_;
  int num_rows_ = 0;
  std::vector<double> row_lower_, row_upper_;
  std::vector<Eigen::Triplet<double>> triplets_;
  std::vector<int> unit_into_, unit_from_, return_dispatch_;
  std::vector<std::vector<int>> dyn_row_, balance_row_, occ_dyn_row_, cap_row_, discharge_row_;
  const model::NodeLimits limits_ = model::NodeLimitsOf(m_);
  std::vector<std::vector<int>> groups_of_input_, group_row_, yield_row_;
  std::vector<std::vector<std::pair<int, double>>> yields_of_input_;  ///< per input: (yield, coefficient)
};

NodeLpProblem::NodeLpProblem(const model::NodeModel& model, const model::NodeCost& cost, int horizon_steps,
                             double return_penalty)
    : model_(model),
      cost_(cost),
      horizon_(horizon_steps),
      return_penalty_(return_penalty),
      operator_cost_(model.scenario().controller.node_cost == network::NodeCostKind::kOperator) {
  BAGFLOW_ASSERT(horizon_steps >= 1, "horizon {} < 1", horizon_steps);
  lp_ = Builder(this).Run();
  backend_ = solvers::MakeClpBackend();
  backend_->Build(lp_);
}

void NodeLpProblem::SetStep(const model::Observation& observation, const model::Forecast& forecast) {
  BAGFLOW_ASSERT(observation.state.size() == num_states_, "state size {} != {}", observation.state.size(),
                 num_states_);
  const double dt = model_.dt_s();
  // x(0) and c(0) are fixed to the observation.
  for (int s = 0; s < num_states_; ++s) {
    backend_->SetColumnBounds(X(s, 0), observation.state[s], observation.state[s]);
    lp_.col_lower[X(s, 0)] = lp_.col_upper[X(s, 0)] = observation.state[s];
  }
  const model::NodeOccupancy occupancy(model_, observation.state, observation.in_transit);
  for (int u = 0; u < num_units_; ++u) {
    const double carts =
        units_[u].station < 0 ? occupancy.Carts(units_[u].link) : occupancy.StationCarts(units_[u].station);
    backend_->SetColumnBounds(C(u, 0), carts, carts);
    lp_.col_lower[C(u, 0)] = lp_.col_upper[C(u, 0)] = carts;
  }
  // docs/design.md, "Early unloading": a refusing station's in-link takes nothing before k^open, so the plan
  // holds nothing the plant would refuse.
  for (int i = 0; i < num_inputs_; ++i) {
    if (model_.AcceptsFromStep(i) == 0) continue;  // (columns are per horizon step: set them every step)
    for (int j = 0; j < horizon_; ++j) {
      const double upper = model_.Refuses(i, observation.step + j) ? 0.0 : model_.u_max_carts_per_s();
      backend_->SetColumnBounds(U(i, j), 0.0, upper);
      lp_.col_upper[U(i, j)] = upper;
    }
  }
  // Equality right-hand sides: carts already in transit arriving at k + j, and Δt·Q(k + j) for bag queues.
  Eigen::VectorXd lower = row_lower_, upper = row_upper_;
  for (int p = 0; p < static_cast<int>(arrival_row_.size()); ++p) {
    for (int j = 0; j < horizon_ && j < static_cast<int>(observation.in_transit.size()); ++j) {
      const int row = arrival_row_[p][j];
      lower[row] += observation.in_transit[j][p];
      upper[row] += observation.in_transit[j][p];
    }
  }
  for (int s = 0; s < num_states_; ++s) {
    const model::NodeState& st = model_.states()[s];
    if (st.kind != NodeStateKind::kBagQueue) continue;
    for (int j = 0; j < horizon_ && j < static_cast<int>(forecast.demand.size()); ++j) {
      const int row = j * num_states_ + s;  // the dynamics rows come first, per step
      lower[row] += dt * forecast.demand[j][st.demand_pair];
      upper[row] += dt * forecast.demand[j][st.demand_pair];
    }
  }
  backend_->SetRowBounds(lower, upper);
  lp_.row_lower = lower;
  lp_.row_upper = upper;
  step_ = observation.step;
  if (operator_cost_) return;  // its costs depend on the delays: SetDelays sets them
  // (2.27) with normalisers 1: Σ_{j=1}^{N_p} J₁(k + j) + Σ_{j=0}^{N_p−1} [α₁J₂ + α₂Jᵉ](k + j).
  Eigen::VectorXd c = Eigen::VectorXd::Zero(num_cols());
  const int k = observation.step;
  for (int j = 0; j < horizon_; ++j) {
    c.segment(U(0, j), num_inputs_) = cost_.InputWeights(k + j);
    c.segment(X(0, j + 1), num_states_) = cost_.StateWeights(k + j + 1);
  }
  c.segment(r0_, horizon_ * num_returns_).setConstant(return_penalty_);
  backend_->SetCosts(c);
  lp_.cost = c;
}

void NodeLpProblem::SetDelays(const FrozenDelays& delays) {
  BAGFLOW_ASSERT(static_cast<int>(delays.size()) >= horizon_, "delays for {} steps, horizon {}",
                 delays.size(), horizon_);
  const double dt = model_.dt_s();
  auto set = [&](Tap& tap, bool on) {  // only the coefficients that change are written
    const double value = on ? -dt : 0.0;
    if (value == tap.value) return;
    backend_->SetCoefficient(tap.row, tap.col, value);
    tap.value = value;
  };
  for (Tap& tap : taps_) set(tap, delays[tap.step][tap.link] == tap.delay);
  // An empty counts for its station when it is still on the way at N.
  for (Tap& tap : supply_taps_) set(tap, tap.step + delays[tap.step][tap.link] >= horizon_);
  if (!operator_cost_) return;
  lp_.cost = OperatorCosts(step_, delays);
  backend_->SetCosts(lp_.cost);
}

FrozenDelays NodeLpProblem::DelaysAt(const Eigen::VectorXd& state) const {
  return DelaysAlong(std::vector<Eigen::VectorXd>(horizon_, state));
}

FrozenDelays NodeLpProblem::DelaysAlong(const std::vector<Eigen::VectorXd>& states) const {
  BAGFLOW_ASSERT(static_cast<int>(states.size()) >= horizon_, "{} states for horizon {}", states.size(),
                 horizon_);
  const int num_links = static_cast<int>(model_.graph().links().size());
  FrozenDelays delays(horizon_, std::vector<int>(num_links));
  for (int j = 0; j < horizon_; ++j) {
    std::vector<double> queue(num_links, 0.0);  // x_l = Σ_z x_{l,z}
    for (int s = 0; s < num_states_; ++s) {
      const model::NodeState& st = model_.states()[s];
      if (st.kind == NodeStateKind::kTrackQueue) queue[st.link] += std::max(0.0, states[j][s]);
    }
    for (int l = 0; l < num_links; ++l) delays[j][l] = model_.TravelSteps(l, queue[l]);  // (2.15)
  }
  return delays;
}

NodeLpSolution NodeLpProblem::Extract(const solvers::SolveResult& result) const {
  BAGFLOW_ASSERT(result.primal.size() == num_cols(), "no primal point to extract");
  NodeLpSolution s;
  s.objective = result.objective;
  s.primal = result.primal;
  const double u_max = model_.u_max_carts_per_s();
  for (int j = 0; j <= horizon_; ++j) s.states.push_back(result.primal.segment(X(0, j), num_states_));
  for (int j = 0; j < horizon_; ++j) {
    s.inputs.push_back(result.primal.segment(U(0, j), num_inputs_).cwiseMax(0.0).cwiseMin(u_max));
    Eigen::VectorXd back = Eigen::VectorXd::Zero(static_cast<int>(model_.link_dests().size()));
    for (int r = 0; r < num_returns_; ++r) back[return_pairs_[r]] = result.primal[R(r, j)];
    s.returned.push_back(back);
  }
  return s;
}

}  // namespace bagflow::mpc
