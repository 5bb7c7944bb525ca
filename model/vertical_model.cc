#include "model/vertical_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::model {
namespace {}  // namespace

// Builds queues, inputs, delay states and the matrices of (3.4a).
class VerticalModelBuilder {
 public:
  VerticalModelBuilder(const network::Scenario& scenario, const network::NetworkGraph& graph,
                       VerticalModel* model)
      : scenario_(scenario), graph_(graph), m_(*model) {}

  void Run() {
    AddQueues();
    AddInputs();
    AddDelayStates();
    MapDemand();
    BuildMatrices();
  }

 private:
  int NumDestinations() const { return static_cast<int>(graph_.destinations().size()); }
  const std::string& NodeId(int node) const { return graph_.nodes()[node].id; }
  const std::string& DestId(int z) const { return graph_.destinations()[z].id; }

  // A4: queues x_{v,d} at every node v ∈ V_d that is not a destination node; v ∈ V_d when one of its
  // out-tracks lies on a path to d.
  void AddQueues() {
    const int num_nodes = static_cast<int>(graph_.nodes().size());
    m_.queue_of_.assign(num_nodes, std::vector<int>(NumDestinations(), -1));
    for (int v = 0; v < num_nodes; ++v) {
      if (IsDestinationNode(scenario_, graph_.nodes()[v])) continue;
      for (int z = 0; z < NumDestinations(); ++z) {
        bool in_vd = false;
        for (int l : graph_.OutLinks(v, network::CartClass::kLoaded))
          in_vd = in_vd || graph_.IsOnPathTo(l, z);
        if (!in_vd) continue;
        m_.queue_of_[v][z] = static_cast<int>(m_.queues_.size());
        m_.queues_.push_back({v, z});
        m_.state_names_.Add(fmt::format("x[{}, {}]", NodeId(v), DestId(z)));
      }
    }
  }

  // q_{v,w,d} for every track (v, w) ∈ L_d leaving a non-destination node (3.1c).
  void AddInputs() {
    const auto& links = graph_.links();
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      const network::Link& link = links[l];
      if (IsDestinationNode(scenario_, graph_.nodes()[link.from_node])) continue;
      for (int z = 0; z < NumDestinations(); ++z) {
        if (!graph_.IsOnPathTo(l, z)) continue;
        VerticalInput in;
        in.link = l;
        in.destination = z;
        in.from_queue = m_.queue_of_[link.from_node][z];
        const bool delivered = IsDestinationNode(scenario_, graph_.nodes()[link.to_node]);
        in.to_queue = delivered ? -1 : m_.queue_of_[link.to_node][z];
        BAGFLOW_ASSERT(in.from_queue >= 0 && (delivered || in.to_queue >= 0),
                       "track '{}' on a path to '{}' lacks an end queue", link.id, DestId(z));
        in.delay_steps = link.delay_steps;
        m_.max_delay_steps_ = std::max(m_.max_delay_steps_, in.delay_steps);
        std::string name =
            fmt::format("q[{} → {}, {}]", NodeId(link.from_node), NodeId(link.to_node), DestId(z));
        if (m_.input_names_.Find(name) >= 0) {  // parallel tracks: name the track too
          name = fmt::format("q[{} → {} ({}), {}]", NodeId(link.from_node), NodeId(link.to_node), link.id,
                             DestId(z));
        }
        m_.input_names_.Add(std::move(name));
        m_.inputs_.push_back(in);
      }
    }
  }

  // (3.4): the delayed samples q_i(k − j), j = 1 … k_i, of every input, input-major.
  void AddDelayStates() {
    for (int i = 0; i < m_.num_inputs(); ++i) {
      VerticalInput& in = m_.inputs_[i];
      in.first_delay_state = m_.state_names_.size();
      for (int j = 1; j <= in.delay_steps; ++j) {
        m_.state_names_.Add(fmt::format("{}(k-{})", m_.input_names_.Name(i), j));
      }
    }
  }

  // (3.2): Q_{o,d} enters x_{o,d} at the origin node o.
  void MapDemand() {
    m_.demand_ = DemandIndex::Build(scenario_, graph_);
    for (const DemandPair& p : m_.demand_.pairs()) {
      int queue = -1;
      for (int v = 0; v < static_cast<int>(graph_.nodes().size()); ++v) {
        if (graph_.nodes()[v].station == p.origin_station) queue = m_.queue_of_[v][p.destination];
      }
      BAGFLOW_ASSERT(queue >= 0, "demand pair of station {} has no origin queue", p.origin_station);
      m_.demand_queue_.push_back(queue);
    }
  }

  void BuildMatrices() {
    const double dt = scenario_.time.dt_s;
    const int n = m_.num_states();
    std::vector<Eigen::Triplet<double>> a, b1, b2, arr;
    for (int q = 0; q < m_.num_queues(); ++q) a.emplace_back(q, q, 1.0);  // (3.1a): x(k) carries over
    for (int i = 0; i < m_.num_inputs(); ++i) {
      const VerticalInput& in = m_.inputs_[i];
      const int oldest = in.first_delay_state + in.delay_steps - 1;  // q_i(k − k_i)
      // (3.2): the flow sent k_{w,v} steps ago enters x_{w,d} now, or is delivered at w = d (3.3).
      if (in.to_queue >= 0) {
        a.emplace_back(in.to_queue, oldest, dt);
      } else {
        arr.emplace_back(in.destination, oldest, dt);
      }
      for (int j = 2; j <= in.delay_steps; ++j) {  // shift: q(k−j) ← q(k−j+1)
        a.emplace_back(in.first_delay_state + j - 1, in.first_delay_state + j - 2, 1.0);
      }
      b2.emplace_back(in.from_queue, i, -dt);         // (3.3): outflow of x_{v,d}
      b2.emplace_back(in.first_delay_state, i, 1.0);  // q(k) becomes q((k+1) − 1)
    }
    for (int p = 0; p < m_.demand_.size(); ++p) b1.emplace_back(m_.demand_queue_[p], p, dt);  // (3.2)
    m_.a_.resize(n, n);
    m_.a_.setFromTriplets(a.begin(), a.end());
    m_.b1_.resize(n, m_.demand_.size());
    m_.b1_.setFromTriplets(b1.begin(), b1.end());
    m_.b2_.resize(n, m_.num_inputs());
    m_.b2_.setFromTriplets(b2.begin(), b2.end());
    m_.arrivals_.resize(NumDestinations(), n);
    m_.arrivals_.setFromTriplets(arr.begin(), arr.end());
  }

  const network::Scenario& scenario_;
  const network::NetworkGraph& graph_;
  VerticalModel& m_;
};

VerticalModel VerticalModel::Build(const network::Scenario& scenario, const network::NetworkGraph& graph) {
  if (scenario.view != network::View::kVertical || graph.view() != network::View::kVertical) {
    throw core::InputError(scenario.source_path,
                           fmt::format("the vertical-queue model needs view 'vertical', not '{}'",
                                       network::ToString(scenario.view)));
  }
  VerticalModel model;
  model.scenario_ = &scenario;
  model.graph_ = &graph;
  VerticalModelBuilder(scenario, graph, &model).Run();
  return model;
}

int VerticalModel::QueueIndex(int node, int destination) const {
  if (node < 0 || node >= static_cast<int>(queue_of_.size())) return -1;
  if (destination < 0 || destination >= static_cast<int>(queue_of_[node].size())) return -1;
  return queue_of_[node][destination];
}

Eigen::VectorXd VerticalModel::Next(const Eigen::VectorXd& x, const Eigen::VectorXd& demand,
                                    const Eigen::VectorXd& u) const {
  BAGFLOW_ASSERT(x.size() == num_states() && demand.size() == demand_.size() && u.size() == num_inputs());
  return a_ * x + b1_ * demand + b2_ * u;
}

Eigen::VectorXd VerticalModel::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(num_states());
  const Eigen::VectorXd bags = InitialBags(*scenario_, demand_);
  for (int p = 0; p < demand_.size(); ++p) x[demand_queue_[p]] += bags[p];
  return x;
}

std::vector<Eigen::VectorXd> VerticalModel::InTransit(const Eigen::VectorXd& x) const {
  BAGFLOW_ASSERT(x.size() == num_states());
  std::vector<Eigen::VectorXd> in_transit(max_delay_steps_ + 1, Eigen::VectorXd::Zero(num_inputs()));
  for (int i = 0; i < num_inputs(); ++i) {
    const VerticalInput& in = inputs_[i];
    // q(k − j) reaches the track's end during step k + (k_i − j).
    for (int j = 1; j <= in.delay_steps; ++j) {
      in_transit[in.delay_steps - j][i] = dt_s() * x[in.first_delay_state + j - 1];
    }
  }
  return in_transit;
}

bool IsDestinationNode(const network::Scenario& scenario, const network::Node& node) {
  return node.station >= 0 && scenario.stations[node.station].kind == network::StationKind::kUnloading;
}

}  // namespace bagflow::model
