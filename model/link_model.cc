#include "model/link_model.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.h"
#include "network/calibration.h"

namespace bagflow::model {
namespace {

using network::CartClass;
using network::LinkRole;
using Triplets = std::vector<Eigen::Triplet<double>>;

SparseMatrix FromTriplets(int rows, int cols, const Triplets& triplets) {
  SparseMatrix m(rows, cols);
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

bool Contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

bool CarriesLoaded(LinkRole role) {
  return role == LinkRole::kNetwork || role == LinkRole::kStorage || role == LinkRole::kDestination;
}

}  // namespace

double MostNegativeEntry(const SparseMatrix& matrix) {
  double most = 0.0;
  for (int k = 0; k < matrix.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(matrix, k); it; ++it) most = std::min(most, it.value());
  }
  return most;
}

// Checks the §4.5 structure and builds states, inputs, the compact and augmented matrices and the capacity
// data.
class LinkModelBuilder {
 public:
  LinkModelBuilder(const network::Scenario& scenario, const network::NetworkGraph& graph, LinkModel* model)
      : scenario_(scenario), graph_(graph), m_(*model) {}

  void Run() {
    CheckStructure();
    AddStates();
    AddInputs();
    AddDelayStateNames();
    BuildCompactForm();
    BuildAugmentedForm();
    BuildCapacityData();
    CountFleet();
  }

 private:
  const std::vector<network::Link>& Links() const { return graph_.links(); }
  int NumLinks() const { return static_cast<int>(Links().size()); }
  // The loaded destinations (unloading stations) in graph order.
  std::vector<int> LoadedDestinations() const {
    std::vector<int> result;
    for (int z = 0; z < static_cast<int>(graph_.destinations().size()); ++z) {
      if (graph_.destinations()[z].cart_class == CartClass::kLoaded) result.push_back(z);
    }
    return result;
  }
  [[noreturn]] void Fail(const std::string& detail) const {
    throw core::InputError(scenario_.source_path, "link-density model: " + detail);
  }

  // One CDS link; every destination link feeds it and it feeds every source link directly (§4.5: empty
  // carts exist only in the CDS and on source links); every origin link has its station's source link.
  void CheckStructure() {
    m_.source_of_origin_.assign(NumLinks(), -1);
    std::vector<int> sources;
    for (int l = 0; l < NumLinks(); ++l) {
      if (Links()[l].role == LinkRole::kDepot) {
        if (m_.cds_link_ >= 0) {
          Fail(fmt::format("two CDS links, '{}' and '{}'", Links()[m_.cds_link_].id, Links()[l].id));
        }
        m_.cds_link_ = l;
      }
      if (Links()[l].role == LinkRole::kSource) sources.push_back(l);
    }
    if (m_.cds_link_ < 0) Fail("no CDS link (a station of kind 'depot' with a link)");
    const std::vector<int>& cds_next = graph_.Successors(m_.cds_link_, CartClass::kEmpty);
    for (int l = 0; l < NumLinks(); ++l) {
      const network::Link& link = Links()[l];
      if (link.role == LinkRole::kDestination &&
          !Contains(graph_.Successors(l, CartClass::kEmpty), m_.cds_link_)) {
        Fail(fmt::format("destination link '{}': its successors must include the CDS link '{}'", link.id,
                         Links()[m_.cds_link_].id));
      }
      if (link.role == LinkRole::kSource && !Contains(cds_next, l)) {
        Fail(fmt::format("source link '{}' must be a successor of the CDS link '{}'", link.id,
                         Links()[m_.cds_link_].id));
      }
      if (link.role != LinkRole::kOrigin) continue;
      for (int s : sources) {
        if (Links()[s].station == link.station) m_.source_of_origin_[l] = s;
      }
      if (m_.source_of_origin_[l] < 0) Fail(fmt::format("origin link '{}' has no source link", link.id));
    }
  }

  int AddState(LinkStateKind kind, int link, int z, std::string name) {
    const int index = static_cast<int>(m_.states_.size());
    m_.states_.push_back({kind, link, z});
    m_.state_of_[link][z + 1] = index;
    m_.state_names_.Add(std::move(name));
    return index;
  }

  // (4.29), (4.32), (4.35)–(4.41): per link in link order.
  void AddStates() {
    const int num_dest = static_cast<int>(graph_.destinations().size());
    m_.state_of_.assign(NumLinks(), std::vector<int>(num_dest + 1, -1));
    for (int l = 0; l < NumLinks(); ++l) {
      const network::Link& link = Links()[l];
      if (link.role == LinkRole::kSource || link.role == LinkRole::kDepot) {
        const int s = AddState(LinkStateKind::kEmpty, l, -1, fmt::format("x[{}]", link.id));
        if (link.role == LinkRole::kDepot) m_.cds_state_ = s;
        continue;
      }
      for (int z : LoadedDestinations()) {
        if (!graph_.IsOnPathTo(l, z)) continue;  // x_{n,d} only for n ∈ P_d
        const LinkStateKind kind =
            link.role == LinkRole::kOrigin ? LinkStateKind::kBags : LinkStateKind::kLoaded;
        AddState(kind, l, z, fmt::format("x[{}, {}]", link.id, graph_.destinations()[z].id));
      }
    }
  }

  void AddInput(LinkInput in, std::string name) {
    in.delay_steps = Links()[in.to_link].delay_steps;
    m_.delay_depth_ = std::max(m_.delay_depth_, in.delay_steps);
    m_.inputs_.push_back(in);
    m_.input_names_.Add(std::move(name));
  }

  // (4.25), (4.26), (4.28), grouped by the link they leave.
  void AddInputs() {
    for (int l = 0; l < NumLinks(); ++l) {
      const network::Link& link = Links()[l];
      if (link.role == LinkRole::kOrigin || link.role == LinkRole::kNetwork ||
          link.role == LinkRole::kStorage) {
        AddRoutes(l);
      } else if (link.role == LinkRole::kDestination) {
        const int z = graph_.DestinationIndex(scenario_.stations[link.station].id);
        LinkInput in{LinkInputKind::kUnload, l, m_.cds_link_, z, m_.StateIndex(l, z), -1, m_.cds_state_};
        BAGFLOW_ASSERT(in.from_state >= 0, "destination link '{}' lacks its state", link.id);
        AddInput(in, fmt::format("q_out[{}, {}]", link.id, graph_.destinations()[z].id));
      } else if (link.role == LinkRole::kDepot) {
        for (int s : graph_.Successors(l, CartClass::kEmpty)) {
          if (Links()[s].role != LinkRole::kSource) continue;
          LinkInput in{LinkInputKind::kDispatch, l, s, -1, m_.cds_state_, -1, m_.StateIndex(s, -1)};
          AddInput(in, fmt::format("q_in[{}]", Links()[s].id));
        }
      }
    }
  }

  void AddRoutes(int l) {
    const network::Link& link = Links()[l];
    for (int y : graph_.Successors(l, CartClass::kLoaded)) {
      if (!CarriesLoaded(Links()[y].role)) continue;
      for (int z : LoadedDestinations()) {
        if (!graph_.IsOnPathTo(y, z)) continue;  // (4.25): zero unless y ∈ P_d ∩ L_x^+
        LinkInput in;
        in.kind = LinkInputKind::kRoute;
        in.from_link = l;
        in.to_link = y;
        in.destination = z;
        in.from_state = m_.StateIndex(l, z);
        in.to_state = m_.StateIndex(y, z);
        if (link.role == LinkRole::kOrigin) in.empty_state = m_.StateIndex(m_.source_of_origin_[l], -1);
        BAGFLOW_ASSERT(in.from_state >= 0 && in.to_state >= 0, "route {} → {} lacks a state", link.id,
                       Links()[y].id);
        AddInput(in, fmt::format("q[{} → {}, {}]", link.id, Links()[y].id, graph_.destinations()[z].id));
      }
    }
  }

  // (4.52): u(t−1) … u(t−d), the whole input vector per lag.
  void AddDelayStateNames() {
    for (int lag = 1; lag <= m_.delay_depth_; ++lag) {
      for (int i = 0; i < m_.num_inputs(); ++i) {
        m_.state_names_.Add(fmt::format("{}(t-{})", m_.input_names_.Name(i), lag));
      }
    }
  }

  void BuildCompactForm() {
    const int n = m_.num_queue_states(), nu = m_.num_inputs();
    Triplets bu, bw;
    std::vector<Triplets> a_tau(m_.delay_depth_);
    for (int i = 0; i < nu; ++i) {
      const LinkInput& in = m_.inputs_[i];
      bu.emplace_back(in.from_state, i, -1.0);  // outflows (4.31), (4.35), (4.37), (4.41)
      if (in.empty_state >= 0) bu.emplace_back(in.empty_state, i, -1.0);  // (4.34): F_s^out = Σ_d F_{o,d}^out
      a_tau[in.delay_steps - 1].emplace_back(in.to_state, i, 1.0);  // inflow after t_y: (4.32), (4.35)–(4.41)
    }
    for (int p = 0; p < m_.demand_.size(); ++p) {  // (4.29): q^in_{o,d} joins x_{o,d} at once
      const DemandPair& pair = m_.demand_.pairs()[p];
      int state = -1;
      for (int l = 0; l < NumLinks(); ++l) {
        if (Links()[l].role == LinkRole::kOrigin && Links()[l].station == pair.origin_station) {
          state = m_.StateIndex(l, pair.destination);
        }
      }
      BAGFLOW_ASSERT(state >= 0, "demand pair {} has no origin-link state", m_.demand_.names().Name(p));
      m_.demand_state_.push_back(state);
      bw.emplace_back(state, p, 1.0);
    }
    m_.bu_ = FromTriplets(n, nu, bu);
    m_.bw_ = FromTriplets(n, m_.demand_.size(), bw);
    for (const Triplets& t : a_tau) m_.a_tau_.push_back(FromTriplets(n, nu, t));
  }

  // (4.52a): [[I, Δt A_12], [0, shift]], B₂ = [Δt B_u; I; 0], B₁ = [Δt B_ω; 0]; (4.52b): C = [I 0].
  void BuildAugmentedForm() {
    const double dt = scenario_.time.dt_s;
    const int n = m_.num_queue_states(), nu = m_.num_inputs(), total = m_.num_states();
    Triplets a, b1, b2, c;
    for (int q = 0; q < n; ++q) {
      a.emplace_back(q, q, 1.0);
      c.emplace_back(q, q, 1.0);
    }
    for (int tau = 1; tau <= m_.delay_depth_; ++tau) {
      const SparseMatrix& at = m_.a_tau_[tau - 1];
      for (int k = 0; k < at.outerSize(); ++k) {
        for (SparseMatrix::InnerIterator it(at, k); it; ++it) {
          a.emplace_back(it.row(), m_.DelayState(it.col(), tau), dt * it.value());
        }
      }
    }
    for (int lag = 2; lag <= m_.delay_depth_; ++lag) {  // u(t−lag+1) moves to lag
      for (int i = 0; i < nu; ++i) a.emplace_back(m_.DelayState(i, lag), m_.DelayState(i, lag - 1), 1.0);
    }
    for (int k = 0; k < m_.bu_.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(m_.bu_, k); it; ++it)
        b2.emplace_back(it.row(), it.col(), dt * it.value());
    }
    for (int i = 0; i < nu; ++i) b2.emplace_back(m_.DelayState(i, 1), i, 1.0);
    for (int k = 0; k < m_.bw_.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(m_.bw_, k); it; ++it)
        b1.emplace_back(it.row(), it.col(), dt * it.value());
    }
    m_.a_ = FromTriplets(total, total, a);
    m_.b1_ = FromTriplets(total, m_.demand_.size(), b1);
    m_.b2_ = FromTriplets(total, nu, b2);
    m_.c_ = FromTriplets(n, total, c);
  }

  // (4.43)–(4.51) and the §4.6.1 box.
  void BuildCapacityData() {
    const int n = m_.num_queue_states(), nu = m_.num_inputs();
    m_.link_capacity_.resize(NumLinks());
    for (int l = 0; l < NumLinks(); ++l) {
      const network::Link& link = Links()[l];
      const bool station_holds = link.role == LinkRole::kStorage || link.role == LinkRole::kDepot;
      m_.link_capacity_[l] =
          station_holds ? scenario_.stations[link.station].capacity_carts : link.capacity_carts;
    }
    m_.length_m_.resize(n);
    m_.x_max_.resize(n);
    Triplets h;
    std::vector<double> h_max;
    std::vector<int> row_of(NumLinks(), -1);
    for (int q = 0; q < n; ++q) {
      const int l = m_.states_[q].link;
      m_.length_m_[q] = Links()[l].length_m;
      m_.x_max_[q] = m_.link_capacity_[l];
      if (row_of[l] < 0) {
        row_of[l] = m_.capacity_row_names_.Add(fmt::format("cap[{}]", Links()[l].id));
        h_max.push_back(m_.link_capacity_[l]);
      }
      h.emplace_back(row_of[l], q, 1.0);
    }
    m_.h_ = FromTriplets(m_.capacity_row_names_.size(), n, h);
    m_.h_max_ = Eigen::Map<Eigen::VectorXd>(h_max.data(), static_cast<int>(h_max.size()));
    Triplets g;
    std::fill(row_of.begin(), row_of.end(), -1);
    for (int i = 0; i < nu; ++i) {
      const int l = m_.inputs_[i].from_link;
      if (row_of[l] < 0) row_of[l] = m_.outflow_row_names_.Add(fmt::format("out[{}]", Links()[l].id));
      g.emplace_back(row_of[l], i, 1.0);
    }
    std::vector<double> u_max(m_.outflow_row_names_.size(), scenario_.controller.u_max_carts_per_s);
    if (scenario_.calibration != nullptr) Calibrate(*scenario_.calibration, &g, &u_max);
    m_.g_ = FromTriplets(m_.outflow_row_names_.size(), nu, g);
    m_.u_max_ = Eigen::Map<Eigen::VectorXd>(u_max.data(), static_cast<int>(u_max.size()));
  }

  // docs/calibration.md, "What the models take": a link's outflow row is bounded by its track's saturation
  // flow and, on a station's link, by the station's out-rate (never above u_max: a controller's bound stays a
  // bound); every merge and every station's in-rate adds a row. The tracks' capacities come calibrated from
  // the graph (network_graph.cc).
  void Calibrate(const network::Calibration& c, Triplets* g, std::vector<double>* u_max) {
    for (int r = 0; r < static_cast<int>(u_max->size()); ++r) {
      const std::string& row = m_.outflow_row_names_.Name(r);
      const int l = LinkIndexOf(row.substr(4, row.size() - 5));  // "out[<link>]"
      const network::Link& link = Links()[l];
      if (const network::TrackCalibration* t = c.Track(link.id))
        (*u_max)[r] = std::min((*u_max)[r], t->saturation_flow_carts_per_s);
      if (link.station >= 0 && link.role != LinkRole::kSource) {
        if (const network::StationCalibration* st = c.Station(scenario_.stations[link.station].id))
          (*u_max)[r] = std::min((*u_max)[r], st->out_rate_carts_per_s);
      }
    }
    const int nu = m_.num_inputs();
    for (const network::MergeCalibration& m : c.merges) {
      const int row = m_.outflow_row_names_.Add(fmt::format("merge[{}]", m.junction));
      u_max->push_back(m.capacity_carts_per_s);
      for (int i = 0; i < nu; ++i) {
        const std::string& from = Links()[m_.inputs_[i].from_link].id;
        for (const network::MergeInput& in : m.inputs) {
          if (in.link == from) g->emplace_back(row, i, 1.0);
        }
      }
    }
    for (const network::StationCalibration& st : c.stations) {
      const network::Station& station = scenario_.stations[scenario_.StationIndex(st.id)];
      const std::string& link_id =
          station.kind == network::StationKind::kLoading ? station.source_link : station.link;
      const int row = m_.outflow_row_names_.Add(fmt::format("in[{}]", st.id));
      u_max->push_back(st.in_rate_carts_per_s);
      for (int i = 0; i < nu; ++i) {
        if (Links()[m_.inputs_[i].to_link].id == link_id) g->emplace_back(row, i, 1.0);
      }
    }
  }

  int LinkIndexOf(const std::string& id) const {
    for (int l = 0; l < NumLinks(); ++l) {
      if (Links()[l].id == id) return l;
    }
    BAGFLOW_ASSERT(false, "no link '{}'", id);
    return -1;
  }

  void CountFleet() {
    for (const auto& [station, carts] : scenario_.carts.initial_by_station) m_.fleet_carts_ += carts;
  }

  const network::Scenario& scenario_;
  const network::NetworkGraph& graph_;
  LinkModel& m_;
};

LinkModel LinkModel::Build(const network::Scenario& scenario, const network::NetworkGraph& graph) {
  if (scenario.view != network::View::kLink || graph.view() != network::View::kLink) {
    throw core::InputError(
        scenario.source_path,
        fmt::format("the link-density model needs view 'link', not '{}'", network::ToString(scenario.view)));
  }
  LinkModel model;
  model.scenario_ = &scenario;
  model.graph_ = &graph;
  model.demand_ = DemandIndex::Build(scenario, graph);
  LinkModelBuilder(scenario, graph, &model).Run();
  return model;
}

int LinkModel::StateIndex(int link, int destination) const {
  if (link < 0 || link >= static_cast<int>(state_of_.size())) return -1;
  if (destination < -1 || destination + 1 >= static_cast<int>(state_of_[link].size())) return -1;
  return state_of_[link][destination + 1];
}

const SparseMatrix& LinkModel::Atau(int tau) const {
  BAGFLOW_ASSERT(tau >= 1 && tau <= delay_depth_, "delay {} outside 1 … {}", tau, delay_depth_);
  return a_tau_[tau - 1];
}

Eigen::VectorXd LinkModel::AugmentedXMax() const {
  Eigen::VectorXd x_max(num_states());
  x_max << x_max_, Eigen::VectorXd::Constant(num_delay_states(), scenario_->controller.u_max_carts_per_s);
  return x_max;
}

Eigen::VectorXd LinkModel::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(num_queue_states());
  for (const auto& [station_id, carts] : scenario_->carts.initial_by_station) {
    // Empties of a loading station wait on its source link; all others (depot, and the stacks the link view
    // does not model) start in the CDS.
    int state = cds_state_;
    for (int l = 0; l < static_cast<int>(graph_->links().size()); ++l) {
      const network::Link& link = graph_->links()[l];
      if (link.role == LinkRole::kSource && scenario_->stations[link.station].id == station_id) {
        state = StateIndex(l, -1);
      }
    }
    x[state] += carts;
  }
  const Eigen::VectorXd bags = InitialBags(*scenario_, demand_);
  for (int p = 0; p < demand_.size(); ++p) x[demand_state_[p]] += bags[p];
  return x;
}

Eigen::VectorXd LinkModel::CompactNext(const Eigen::VectorXd& x, const std::vector<Eigen::VectorXd>& history,
                                       const Eigen::VectorXd& omega) const {
  BAGFLOW_ASSERT(static_cast<int>(history.size()) == delay_depth_ + 1, "history has {} entries, expected {}",
                 history.size(), delay_depth_ + 1);
  Eigen::VectorXd rate = bu_ * history[0] + bw_ * omega;
  for (int tau = 1; tau <= delay_depth_; ++tau) rate += a_tau_[tau - 1] * history[tau];
  return x + dt_s() * rate;
}

Eigen::VectorXd LinkModel::AugmentedNext(const Eigen::VectorXd& xi, const Eigen::VectorXd& omega,
                                         const Eigen::VectorXd& u) const {
  BAGFLOW_ASSERT(xi.size() == num_states() && omega.size() == num_disturbances() && u.size() == num_inputs());
  return a_ * xi + b1_ * omega + b2_ * u;
}

Eigen::VectorXd LinkModel::Augment(const Eigen::VectorXd& x, const std::vector<Eigen::VectorXd>& past) const {
  BAGFLOW_ASSERT(x.size() == num_queue_states());
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(num_states());
  xi.head(num_queue_states()) = x;
  for (int j = 0; j < std::min<int>(delay_depth_, past.size()); ++j) {
    BAGFLOW_ASSERT(past[j].size() == num_inputs());
    xi.segment(DelayState(0, j + 1), num_inputs()) = past[j];
  }
  return xi;
}

std::vector<Eigen::VectorXd> LinkModel::PastInputs(const Eigen::VectorXd& xi) const {
  BAGFLOW_ASSERT(xi.size() == num_states());
  std::vector<Eigen::VectorXd> past;
  for (int lag = 1; lag <= delay_depth_; ++lag) past.push_back(xi.segment(DelayState(0, lag), num_inputs()));
  return past;
}

}  // namespace bagflow::model
