#include "network/network_graph.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include "core/error.h"
#include "core/steps.h"
#include "network/calibration.h"

namespace bagflow::network {
namespace {

int ClassIndex(CartClass c) { return c == CartClass::kLoaded ? 0 : 1; }

LinkRole RoleOfTrack(const Scenario& scenario, const std::string& track_id, int* station) {
  for (int s = 0; s < static_cast<int>(scenario.stations.size()); ++s) {
    const Station& st = scenario.stations[s];
    LinkRole role = LinkRole::kNetwork;
    if (st.kind == StationKind::kLoading && st.origin_link == track_id) role = LinkRole::kOrigin;
    if (st.kind == StationKind::kLoading && st.source_link == track_id) role = LinkRole::kSource;
    if (st.link == track_id) {
      role = st.kind == StationKind::kUnloading ? LinkRole::kDestination
             : st.kind == StationKind::kStorage ? LinkRole::kStorage
             : st.kind == StationKind::kDepot   ? LinkRole::kDepot
                                                : LinkRole::kNetwork;
    }
    if (role != LinkRole::kNetwork) {
      *station = s;
      return role;
    }
  }
  return LinkRole::kNetwork;
}

// Shortest steps from entering each link to the end of a terminal link, on the graph `successors` (the
// successor lists of one cart class). Dijkstra on the reversed line graph from a super source attached to the
// terminal links; a link's weight is its own delay. `next` gets the following link on a shortest route.
void ShortestToTerminals(const std::vector<Link>& links, const std::vector<std::vector<int>>& successors,
                         const std::vector<int>& terminals, std::vector<int>* steps, std::vector<int>* next) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, int>>;
  const int n = static_cast<int>(links.size());
  const int source = n;
  Graph graph(n + 1);
  for (int l = 0; l < n; ++l) {
    if (std::find(terminals.begin(), terminals.end(), l) != terminals.end()) continue;  // the trip ends here
    for (int p : successors[l]) boost::add_edge(p, l, links[l].delay_steps, graph);
  }
  for (int t : terminals) boost::add_edge(source, t, links[t].delay_steps, graph);
  std::vector<int> distance(n + 1);
  std::vector<Graph::vertex_descriptor> predecessor(n + 1);
  boost::dijkstra_shortest_paths(graph, source,
                                 boost::predecessor_map(predecessor.data()).distance_map(distance.data()));
  steps->assign(n, kUnreachable);
  next->assign(n, -1);
  for (int l = 0; l < n; ++l) {
    if (distance[l] == std::numeric_limits<int>::max()) continue;
    (*steps)[l] = distance[l];
    const int p = static_cast<int>(predecessor[l]);
    (*next)[l] = p == source ? -1 : p;
  }
}

}  // namespace

const char* ToString(LinkKind kind) {
  switch (kind) {
    case LinkKind::kTrack:
      return "track";
    case LinkKind::kStationIn:
      return "station-in";
    case LinkKind::kStationOut:
      return "station-out";
  }
  return "?";
}

const char* ToString(LinkRole role) {
  switch (role) {
    case LinkRole::kNetwork:
      return "network";
    case LinkRole::kOrigin:
      return "origin";
    case LinkRole::kSource:
      return "source";
    case LinkRole::kDestination:
      return "destination";
    case LinkRole::kStorage:
      return "storage";
    case LinkRole::kDepot:
      return "depot";
  }
  return "?";
}

namespace internal {

// Builds nodes and links of the view, with delays; records roundings.
class GraphBuilder {
 public:
  GraphBuilder(const Scenario& scenario, std::vector<Node>* nodes, std::vector<Link>* links,
               std::vector<Rounding>* roundings)
      : scenario_(scenario), nodes_(*nodes), links_(*links), roundings_(*roundings) {}

  void Run() {
    for (int j = 0; j < static_cast<int>(scenario_.junctions.size()); ++j) {
      nodes_.push_back({scenario_.junctions[j].id, j, -1});
    }
    for (int s = 0; s < static_cast<int>(scenario_.stations.size()); ++s) AddStationNode(s);
    for (int t = 0; t < static_cast<int>(scenario_.tracks.size()); ++t) AddTrack(t);
    if (scenario_.view == View::kNode) {
      for (int s = 0; s < static_cast<int>(scenario_.stations.size()); ++s) AddVirtualLinks(s);
    }
  }

 private:
  int NodeOf(const std::string& junction_id) const {
    for (int i = 0; i < static_cast<int>(nodes_.size()); ++i) {
      if (nodes_[i].junction >= 0 && nodes_[i].id == junction_id) return i;
    }
    throw core::InputError(scenario_.source_path, fmt::format("junction '{}' is not defined", junction_id));
  }

  void AddStationNode(int s) {
    const Station& st = scenario_.stations[s];
    if (scenario_.view == View::kNode) {
      nodes_.push_back({st.id, -1, s});
    } else if (scenario_.view == View::kVertical) {
      nodes_[NodeOf(st.junction)].station = s;
    }
  }

  void AddTrack(int t) {
    const Track& track = scenario_.tracks[t];
    Link link;
    link.id = track.id;
    link.track = t;
    link.from_node = NodeOf(track.from);
    link.to_node = NodeOf(track.to);
    link.length_m = track.length_m;
    link.capacity_carts = track.capacity_carts;
    // A calibration's jam capacity replaces the model's x_max (docs/calibration.md, "What the models take").
    if (scenario_.calibration != nullptr) {
      if (const network::TrackCalibration* c = scenario_.calibration->Track(track.id))
        link.capacity_carts = c->capacity_carts;
    }
    if (scenario_.view == View::kLink) link.role = RoleOfTrack(scenario_, track.id, &link.station);
    SetDelay(&link, track.length_m / scenario_.TrackSpeedMps(track),
             fmt::format("track '{}': travel time", track.id));
    links_.push_back(link);
  }

  // Node view (§2.2.1): a station is a super node with a virtual in-link from its junction and a virtual
  // out-link back to it; their delays are the station times (docs/design.md, "Plants enforce capacity").
  void AddVirtualLinks(int s) {
    const Station& st = scenario_.stations[s];
    const int station_node = static_cast<int>(
        std::find_if(nodes_.begin(), nodes_.end(), [&](const Node& n) { return n.station == s; }) -
        nodes_.begin());
    const int junction_node = NodeOf(st.junction);
    Link in;
    in.id = st.id + ".in";
    in.kind = LinkKind::kStationIn;
    in.station = s;
    in.from_node = junction_node;
    in.to_node = station_node;
    SetDelay(&in, st.in_time_s, fmt::format("station '{}': in-link delay", st.id));
    links_.push_back(in);
    Link out = in;
    out.id = st.id + ".out";
    out.kind = LinkKind::kStationOut;
    out.from_node = station_node;
    out.to_node = junction_node;
    SetDelay(&out, st.out_time_s, fmt::format("station '{}': out-link delay", st.id));
    links_.push_back(out);
  }

  void SetDelay(Link* link, double time_s, const std::string& what) {
    const core::StepCount c = core::CeilSteps(time_s, scenario_.time.dt_s, 1);
    link->delay_steps = c.steps;
    link->delay_exact = c.exact;
    link->delay_rounded = c.rounded;
    if (c.rounded)
      roundings_.push_back({fmt::format("{} {} steps", what, core::FormatNumber(c.exact)), c.exact, c.steps});
  }

  const Scenario& scenario_;
  std::vector<Node>& nodes_;
  std::vector<Link>& links_;
  std::vector<Rounding>& roundings_;
};

// The routing rules of the three views (docs/scenario-format.md, "Routing rules").
class RoutingRules {
 public:
  RoutingRules(const Scenario& scenario, const std::vector<Link>& links)
      : scenario_(scenario), links_(links) {}

  // May a cart of class c enter link l (apart from where it starts)?
  bool CanEnter(int l, CartClass c) const {
    const Link& link = links_[l];
    const bool loaded = c == CartClass::kLoaded;
    if (scenario_.view == View::kVertical) return loaded;
    if (link.kind == LinkKind::kStationIn) {
      const StationKind k = scenario_.stations[link.station].kind;
      return loaded ? (k == StationKind::kUnloading || k == StationKind::kStorage)
                    : (k == StationKind::kLoading || k == StationKind::kDepot);
    }
    if (link.kind ==
        LinkKind::kStationOut) {  // reached only from its own station: where the station's carts go
      const StationKind k = scenario_.stations[link.station].kind;
      return loaded ? (k == StationKind::kLoading || k == StationKind::kStorage)
                    : (k == StationKind::kUnloading || k == StationKind::kDepot);
    }
    switch (link.role) {
      case LinkRole::kNetwork:
        return true;
      case LinkRole::kOrigin:
        return loaded;  // nothing leads into it: loaded trips start there
      case LinkRole::kStorage:
      case LinkRole::kDestination:
        return loaded;
      case LinkRole::kDepot:
      case LinkRole::kSource:
        return !loaded;
    }
    return false;
  }

  // Does a trip of class c end at the end of link l (it goes into a stack or leaves the network)?
  bool EndsTrip(int l, CartClass c) const {
    const Link& link = links_[l];
    const bool loaded = c == CartClass::kLoaded;
    if (scenario_.view == View::kVertical) {
      const int s = StationAtNode(link.to_node);
      return s >= 0 && scenario_.stations[s].kind == StationKind::kUnloading;
    }
    if (link.kind == LinkKind::kStationIn) {
      const StationKind k = scenario_.stations[link.station].kind;
      return !(loaded ? k == StationKind::kStorage : k == StationKind::kDepot);
    }
    return loaded ? link.role == LinkRole::kDestination : link.role == LinkRole::kSource;
  }

  std::vector<int> Candidates(int l) const {
    const Link& link = links_[l];
    std::vector<int> result;
    if (scenario_.view == View::kLink) {
      for (const std::string& id : scenario_.tracks[link.track].successors) {
        const int p = scenario_.TrackIndex(id);
        if (p >= 0) result.push_back(p);
      }
      return result;
    }
    if (link.kind == LinkKind::kStationIn) {  // a pass-through station (EBS, depot) continues on its out-link
      for (int p = 0; p < static_cast<int>(links_.size()); ++p) {
        if (links_[p].kind == LinkKind::kStationOut && links_[p].station == link.station) result.push_back(p);
      }
      return result;
    }
    for (int p = 0; p < static_cast<int>(links_.size()); ++p) {
      if (links_[p].from_node != link.to_node) continue;
      // A station's out-link never turns back into the same station.
      if (link.kind == LinkKind::kStationOut && links_[p].station == link.station) continue;
      result.push_back(p);
    }
    return result;
  }

  std::vector<int> Successors(int l, CartClass c) const {
    std::vector<int> result;
    if (EndsTrip(l, c)) return result;
    for (int p : Candidates(l)) {
      if (CanEnter(p, c)) result.push_back(p);
    }
    return result;
  }

  int StationAtNode(int node) const { return node_station_.empty() ? -1 : node_station_[node]; }
  void SetNodeStations(std::vector<int> node_station) { node_station_ = std::move(node_station); }

 private:
  const Scenario& scenario_;
  const std::vector<Link>& links_;
  std::vector<int> node_station_;
};

}  // namespace internal

NetworkGraph NetworkGraph::Build(const Scenario& scenario) {
  BAGFLOW_ASSERT(scenario.time.dt_s > 0.0, "dt must be validated before building the graph");
  NetworkGraph g;
  g.view_ = scenario.view;
  g.dt_s_ = scenario.time.dt_s;
  internal::GraphBuilder(scenario, &g.nodes_, &g.links_, &g.roundings_).Run();

  internal::RoutingRules rules(scenario, g.links_);
  std::vector<int> node_station;
  for (const Node& n : g.nodes_) node_station.push_back(n.station);
  rules.SetNodeStations(node_station);
  for (CartClass c : {CartClass::kLoaded, CartClass::kEmpty}) {
    auto& succ = g.successors_[ClassIndex(c)];
    auto& enterable = g.enterable_[ClassIndex(c)];
    succ.resize(g.links_.size());
    enterable.resize(g.links_.size());
    for (int l = 0; l < static_cast<int>(g.links_.size()); ++l) {
      succ[l] = rules.Successors(l, c);
      enterable[l] = rules.CanEnter(l, c);
    }
  }

  // Destinations: V3 (unloading, loaded carts) then V1 (loading, empty carts), each in file order.
  for (StationKind kind : {StationKind::kUnloading, StationKind::kLoading}) {
    for (int s : scenario.StationsOfKind(kind)) {
      if (kind == StationKind::kLoading && scenario.view == View::kVertical) continue;  // no empties there
      const Station& st = scenario.stations[s];
      Destination d;
      d.id = st.id;
      d.station = s;
      d.cart_class = kind == StationKind::kUnloading ? CartClass::kLoaded : CartClass::kEmpty;
      for (int l = 0; l < static_cast<int>(g.links_.size()); ++l) {
        const Link& link = g.links_[l];
        bool terminal = false;
        if (scenario.view == View::kNode) terminal = link.kind == LinkKind::kStationIn && link.station == s;
        if (scenario.view == View::kVertical) terminal = g.nodes_[link.to_node].station == s;
        if (scenario.view == View::kLink) {
          terminal = link.track >= 0 && scenario.tracks[link.track].id ==
                                            (kind == StationKind::kUnloading ? st.link : st.source_link);
        }
        if (terminal) d.terminal_links.push_back(l);
      }
      if (st.window) {
        const core::StepCount open = core::CeilSteps(st.window->open_s, g.dt_s_, 0);
        const core::StepCount close = core::CeilSteps(st.window->close_s, g.dt_s_, 0);
        d.open_step = open.steps;
        d.close_step = close.steps;
        d.window_rounded = open.rounded || close.rounded;
        if (d.window_rounded) {
          g.roundings_.push_back(
              {fmt::format("station '{}': window [{}, {}) s as steps [{}, {})", st.id,
                           core::FormatNumber(st.window->open_s), core::FormatNumber(st.window->close_s),
                           open.steps, close.steps),
               open.exact, open.steps});
        }
      }
      g.destinations_.push_back(d);
    }
  }

  const int num_dest = static_cast<int>(g.destinations_.size());
  g.nominal_steps_.resize(num_dest);
  g.next_on_route_.resize(num_dest);
  g.links_to_destination_.resize(num_dest);
  for (int z = 0; z < num_dest; ++z) {
    const Destination& d = g.destinations_[z];
    ShortestToTerminals(g.links_, g.successors_[ClassIndex(d.cart_class)], d.terminal_links,
                        &g.nominal_steps_[z], &g.next_on_route_[z]);
    // L_z holds only links a cart of z's class may be on (an unloading station's out-link carries no loaded
    // cart, (2.6)), so links of the other class are unreachable for z.
    const auto& enterable = g.enterable_[ClassIndex(d.cart_class)];
    for (int l = 0; l < static_cast<int>(g.links_.size()); ++l) {
      if (!enterable[l]) {
        g.nominal_steps_[z][l] = kUnreachable;
        g.next_on_route_[z][l] = -1;
      }
      if (g.nominal_steps_[z][l] != kUnreachable) g.links_to_destination_[z].push_back(l);
    }
  }
  for (int l = 0; l < static_cast<int>(g.links_.size()); ++l) g.link_index_.emplace(g.links_[l].id, l);
  return g;
}

int NetworkGraph::LinkIndex(const std::string& id) const {
  const auto it = link_index_.find(id);  // the SUMO plants look links up by id every SUMO step
  return it == link_index_.end() ? -1 : it->second;
}

int NetworkGraph::NodeIndex(const std::string& id) const {
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    if (nodes_[n].id == id) return n;
  }
  return -1;
}

int NetworkGraph::DestinationIndex(const std::string& station_id) const {
  for (int z = 0; z < static_cast<int>(destinations_.size()); ++z) {
    if (destinations_[z].id == station_id) return z;
  }
  return -1;
}

const std::vector<int>& NetworkGraph::Successors(int link, CartClass cart_class) const {
  BAGFLOW_ASSERT(link >= 0 && link < static_cast<int>(links_.size()), "link {} out of range", link);
  return successors_[ClassIndex(cart_class)][link];
}

std::vector<int> NetworkGraph::OutLinks(int node, CartClass cart_class) const {
  std::vector<int> result;
  for (int l = 0; l < static_cast<int>(links_.size()); ++l) {
    if (links_[l].from_node == node && enterable_[ClassIndex(cart_class)][l]) result.push_back(l);
  }
  return result;
}

bool NetworkGraph::IsOnPathTo(int link, int destination) const {
  return nominal_steps_[destination][link] != kUnreachable;
}

int NetworkGraph::NominalStepsFromLink(int link, int destination) const {
  BAGFLOW_ASSERT(destination >= 0 && destination < static_cast<int>(destinations_.size()));
  BAGFLOW_ASSERT(link >= 0 && link < static_cast<int>(links_.size()));
  return nominal_steps_[destination][link];
}

int NetworkGraph::NominalStepsFromNode(int node, int destination) const {
  int best = kUnreachable;
  for (int l : OutLinks(node, destinations_[destination].cart_class)) {
    const int steps = nominal_steps_[destination][l];
    if (steps != kUnreachable && (best == kUnreachable || steps < best)) best = steps;
  }
  return best;
}

int NetworkGraph::NominalStepsFromStation(int station, int destination) const {
  if (view_ != View::kLink) {
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
      if (nodes_[n].station == station) return NominalStepsFromNode(n, destination);
    }
    return kUnreachable;
  }
  // Link view: a loading station's carts start on its origin link; carts leaving any other station's link
  // continue on that link's successors.
  int best = kUnreachable;
  const CartClass c = destinations_[destination].cart_class;
  for (int l = 0; l < static_cast<int>(links_.size()); ++l) {
    if (links_[l].station != station) continue;
    std::vector<int> starts;
    if (links_[l].role == LinkRole::kOrigin) starts = {l};
    if (links_[l].role == LinkRole::kDestination || links_[l].role == LinkRole::kStorage ||
        links_[l].role == LinkRole::kDepot) {
      starts = successors_[ClassIndex(c)][l];
    }
    for (int p : starts) {
      const int steps = nominal_steps_[destination][p];
      if (steps != kUnreachable && (best == kUnreachable || steps < best)) best = steps;
    }
  }
  return best;
}

std::vector<int> NetworkGraph::ShortestRoute(int link, int destination) const {
  std::vector<int> route;
  if (nominal_steps_[destination][link] == kUnreachable) return route;
  for (int l = link; l >= 0; l = next_on_route_[destination][l]) {
    route.push_back(l);
    BAGFLOW_ASSERT(route.size() <= links_.size(), "route to destination {} loops", destination);
  }
  return route;
}

int NetworkGraph::RelativeOpenStep(int node, int destination) const {
  return destinations_[destination].open_step - NominalStepsFromNode(node, destination);
}

int NetworkGraph::RelativeCloseStep(int node, int destination) const {
  return destinations_[destination].close_step - NominalStepsFromNode(node, destination);
}

}  // namespace bagflow::network
