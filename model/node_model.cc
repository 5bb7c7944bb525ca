#include "model/node_model.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"

namespace bagflow::model {

using network::CartClass;
using network::LinkKind;
using network::StationKind;

class NodeModelBuilder {
 public:
  NodeModelBuilder(NodeModel* m, const network::Scenario& s, const network::NetworkGraph& g)
      : m_(*m), s_(s), g_(g) {}

  void Run() {
    m_.scenario_ = &s_;
    m_.graph_ = &g_;
    m_.demand_ = DemandIndex::Build(s_, g_);
    AddStates();
    AddLinkDests();
    AddInputs();
    for (const network::Link& l : g_.links())
      m_.max_delay_steps_ = std::max(m_.max_delay_steps_, l.delay_steps);
    AddAcceptance();
  }

 private:
  // docs/design.md, "Early unloading": with `early_unloading: refuse` a route into an unloading station's own
  // in-link carries nothing before the station's window opens.
  void AddAcceptance() {
    m_.accepts_from_step_.assign(m_.inputs_.size(), 0);
    if (s_.early_unloading != network::EarlyUnloading::kRefuse) return;
    for (std::size_t i = 0; i < m_.inputs_.size(); ++i) {
      const NodeInput& in = m_.inputs_[i];
      if (in.kind != NodeInputKind::kRoute) continue;
      const network::Link& to = g_.links()[in.to_link];
      const network::Destination& dest = g_.destinations()[in.destination];
      if (to.kind == LinkKind::kStationIn && dest.cart_class == network::CartClass::kLoaded &&
          to.station == dest.station)
        m_.accepts_from_step_[i] = std::max(0, dest.open_step);
    }
  }

  const std::string& StationId(int s) const { return s_.stations[s].id; }
  const std::string& DestId(int z) const { return g_.destinations()[z].id; }

  int AddState(NodeState state, const std::string& name) {
    m_.states_.push_back(state);
    return m_.state_names_.Add(name);
  }

  // Order: bag queues, stacks, EBS queues, track queues — each in station / link order.
  void AddStates() {
    m_.stack_of_.assign(s_.stations.size(), -1);
    for (int i = 0; i < m_.demand_.size(); ++i) {
      const DemandPair& p = m_.demand_.pairs()[i];
      AddState({NodeStateKind::kBagQueue, p.origin_station, -1, p.destination, i, 0.0},
               fmt::format("bag[{}, {}]", StationId(p.origin_station), StationId(p.destination_station)));
    }
    for (int st = 0; st < static_cast<int>(s_.stations.size()); ++st) {
      if (s_.stations[st].kind == StationKind::kStorage) continue;
      m_.stack_of_[st] =
          AddState({NodeStateKind::kStack, st, -1, -1, -1, double(s_.stations[st].capacity_carts)},
                   fmt::format("stack[{}]", StationId(st)));
    }
    for (int st : s_.StationsOfKind(StationKind::kStorage)) {
      for (int z = 0; z < static_cast<int>(g_.destinations().size()); ++z) {
        if (g_.destinations()[z].cart_class != CartClass::kLoaded) continue;
        if (!g_.IsOnPathTo(OutLinkOf(st), z)) continue;  // (2.10): only destinations reachable from the EBS
        AddState({NodeStateKind::kEbsQueue, st, -1, z, -1, double(s_.stations[st].capacity_carts)},
                 fmt::format("ebs[{}, {}]", StationId(st), DestId(z)));
      }
    }
    for (int l = 0; l < static_cast<int>(g_.links().size()); ++l) {
      if (g_.links()[l].kind != LinkKind::kTrack) continue;
      for (int z = 0; z < static_cast<int>(g_.destinations().size()); ++z) {
        if (!g_.IsOnPathTo(l, z)) continue;
        AddState({NodeStateKind::kTrackQueue, -1, l, z, -1, double(g_.links()[l].capacity_carts)},
                 fmt::format("x[{}, {}]", g_.links()[l].id, DestId(z)));
      }
    }
  }

  int OutLinkOf(int station) const { return LinkOfStation(station, LinkKind::kStationOut); }
  int InLinkOf(int station) const { return LinkOfStation(station, LinkKind::kStationIn); }
  int LinkOfStation(int station, LinkKind kind) const {
    for (int l = 0; l < static_cast<int>(g_.links().size()); ++l) {
      if (g_.links()[l].kind == kind && g_.links()[l].station == station) return l;
    }
    BAGFLOW_ASSERT(false, "station {} has no {} link", station, network::ToString(kind));
    return -1;
  }

  int FindState(NodeStateKind kind, int station, int link, int z) const {
    for (int i = 0; i < static_cast<int>(m_.states_.size()); ++i) {
      const NodeState& st = m_.states_[i];
      if (st.kind == kind && st.station == station && st.link == link && st.destination == z) return i;
    }
    return -1;
  }

  void AddLinkDests() {
    const int num_links = static_cast<int>(g_.links().size());
    const int num_dest = static_cast<int>(g_.destinations().size());
    m_.pair_of_.assign(num_links, std::vector<int>(num_dest, -1));
    for (int l = 0; l < num_links; ++l) {
      for (int z = 0; z < num_dest; ++z) {
        if (!g_.IsOnPathTo(l, z)) continue;
        const bool track = g_.links()[l].kind == LinkKind::kTrack;
        m_.pair_of_[l][z] = static_cast<int>(m_.link_dests_.size());
        m_.link_dests_.push_back({l, z, track ? FindState(NodeStateKind::kTrackQueue, -1, l, z) : -1});
        m_.pair_names_.Add(fmt::format("{}, {}", g_.links()[l].id, DestId(z)));
      }
    }
    m_.receiving_state_.assign(m_.link_dests_.size(), -1);
    for (int p = 0; p < static_cast<int>(m_.link_dests_.size()); ++p) {
      const network::Link& link = g_.links()[m_.link_dests_[p].link];
      if (link.kind != LinkKind::kStationIn) continue;
      m_.receiving_state_[p] =
          s_.stations[link.station].kind == StationKind::kStorage
              ? FindState(NodeStateKind::kEbsQueue, link.station, -1, m_.link_dests_[p].destination)
              : m_.stack_of_[link.station];
      BAGFLOW_ASSERT(m_.receiving_state_[p] >= 0, "in-link pair {} feeds no state", p);
    }
    m_.leaving_.assign(m_.link_dests_.size(), {});
    m_.entering_.assign(m_.link_dests_.size(), {});
    m_.dispatches_from_.assign(m_.states_.size(), {});
  }

  void AddInput(NodeInput in, const std::string& name) {
    const int index = m_.input_names_.Add(name);
    if (in.from_pair >= 0) m_.leaving_[in.from_pair].push_back(index);
    m_.entering_[in.to_pair].push_back(index);
    if (in.kind == NodeInputKind::kDispatch) m_.dispatches_from_[in.from_state].push_back(index);
    m_.inputs_.push_back(in);
  }

  // Station dispatches first (per station, per destination), then routing flows (per link, per successor,
  // per destination).
  void AddInputs() {
    for (int st = 0; st < static_cast<int>(s_.stations.size()); ++st) {
      const int out = OutLinkOf(st);
      for (int z = 0; z < static_cast<int>(g_.destinations().size()); ++z) {
        const int pair = m_.pair_of_[out][z];
        if (pair < 0) continue;  // (2.1), (2.6), (2.10): the out-link carries only flows that can reach z
        NodeInput in;
        in.kind = NodeInputKind::kDispatch;
        in.destination = z;
        in.station = st;
        in.to_link = out;
        in.to_pair = pair;
        in.from_state = s_.stations[st].kind == StationKind::kStorage
                            ? FindState(NodeStateKind::kEbsQueue, st, -1, z)
                            : m_.stack_of_[st];
        BAGFLOW_ASSERT(in.from_state >= 0, "dispatch of station {} for {} has no source state", st, z);
        AddInput(in, fmt::format("dispatch[{}, {}]", StationId(st), DestId(z)));
      }
    }
    for (int l = 0; l < static_cast<int>(g_.links().size()); ++l) {
      if (g_.links()[l].kind == LinkKind::kStationIn) continue;  // its end is a stack, not a diverge
      for (int z = 0; z < static_cast<int>(g_.destinations().size()); ++z) {
        const int from = m_.pair_of_[l][z];
        if (from < 0) continue;
        for (int p : g_.Successors(l, g_.destinations()[z].cart_class)) {
          const int to = m_.pair_of_[p][z];
          if (to < 0) continue;  // (2.14): only into links on a path to z
          NodeInput in;
          in.kind = NodeInputKind::kRoute;
          in.destination = z;
          in.from_link = l;
          in.to_link = p;
          in.from_pair = from;
          in.to_pair = to;
          in.from_state = m_.link_dests_[from].queue_state;
          AddInput(in, fmt::format("q[{} → {}, {}]", g_.links()[l].id, g_.links()[p].id, DestId(z)));
        }
      }
    }
  }

  NodeModel& m_;
  const network::Scenario& s_;
  const network::NetworkGraph& g_;
};

NodeModel NodeModel::Build(const network::Scenario& scenario, const network::NetworkGraph& graph) {
  if (scenario.view != network::View::kNode) {
    throw core::InputError(scenario.source_path,
                           fmt::format("the node model needs the node view; scenario '{}' is "
                                       "the {} view",
                                       scenario.name, ToString(scenario.view)));
  }
  NodeModel model;
  NodeModelBuilder(&model, scenario, graph).Run();
  return model;
}

int NodeModel::DueStep(int destination) const {
  const network::Destination& d = graph_->destinations()[destination];
  if (scenario_->early_unloading != network::EarlyUnloading::kRefuse || d.terminal_links.empty())
    return d.open_step;
  return d.open_step + graph_->links()[d.terminal_links.front()].delay_steps;
}

int EarlyDetour(const NodeModel& model, const std::vector<int>& candidates) {
  const network::NetworkGraph& g = model.graph();
  int best = -1, best_steps = 0;
  for (int i : candidates) {
    const NodeInput& in = model.inputs()[i];
    const network::Link& to = g.links()[in.to_link];
    if (to.kind == LinkKind::kStationIn &&
        model.scenario().stations[to.station].kind == StationKind::kStorage)
      return i;  // the EBS stores the cart until it is due
    const int steps = g.NominalStepsFromLink(in.to_link, in.destination);
    if (steps == network::kUnreachable) continue;
    if (best < 0 || steps < best_steps) best = i, best_steps = steps;
  }
  return best;
}

int NodeModel::TravelSteps(int link, double queue_carts) const {
  const network::Link& l = graph_->links()[link];
  if (l.kind != LinkKind::kTrack) return l.delay_steps;
  // (2.15): the free part of the track is travelled at v_DCV; the queue shortens the trip.
  const network::Track& track = scenario_->tracks[l.track];
  const double free_m = std::max(0.0, l.length_m - queue_carts * cart_space_m());
  return core::CeilSteps(free_m / scenario_->TrackSpeedMps(track), dt_s(), 1).steps;
}

}  // namespace bagflow::model
