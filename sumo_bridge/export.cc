#include "sumo_bridge/export.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/files.h"
#include "core/process.h"
#include "core/steps.h"
#include "sumo_bridge/detectors.h"
#include "sumo_bridge/sumo_files.h"
#include "sumo_bridge/xml.h"

#ifndef BAGFLOW_NETCONVERT_PATH
#define BAGFLOW_NETCONVERT_PATH "netconvert"
#endif

namespace bagflow::sumo_bridge {
namespace {

using internal::XmlEscape;
using network::Scenario;
using network::Station;
using network::StationKind;
using network::Track;
using network::View;

constexpr char kVTypeId[] = "dcv";
constexpr double kSamePositionM = 1e-3;  // nodes closer than this would be merged by netconvert

struct NodeXy {
  std::string id;
  double x_m = 0.0;
  double y_m = 0.0;
};

// Everything the files are written from.
struct Plan {
  std::vector<NodeXy> nodes;
  std::vector<ExportedEdge> edges;
  std::vector<ExportedConnection> connections;
  std::vector<ExportedParkingArea> parking_areas;
  std::vector<TrackCapacity> capacities;
};

std::string Where(const Scenario& scenario) {
  return scenario.source_path.empty() ? fmt::format("scenario '{}'", scenario.name) : scenario.source_path;
}

// ---------------------------------------------------------------------------------------------------------
// Layout

struct Centre {
  double x_m = 0.0;
  double y_m = 0.0;
};

// The mean of the points' positions; (0, 0) for none.
Centre CentreOf(const std::vector<NodeXy>& points) {
  Centre c;
  for (const NodeXy& p : points) {
    c.x_m += p.x_m / points.size();
    c.y_m += p.y_m / points.size();
  }
  return c;
}

// Junction positions: x/y when given; the others on a circle in file order, clockwise from the top, around
// (and outside) the given ones.
std::vector<NodeXy> JunctionPositions(const Scenario& scenario, const ExportOptions& options) {
  std::vector<NodeXy> positions, given;
  std::vector<int> missing;
  for (int i = 0; i < static_cast<int>(scenario.junctions.size()); ++i) {
    const auto& j = scenario.junctions[i];
    positions.push_back({j.id, j.x_m.value_or(0.0), j.y_m.value_or(0.0)});
    if (j.x_m && j.y_m) {
      given.push_back(positions.back());
    } else {
      missing.push_back(i);
    }
  }
  const Centre centre = CentreOf(given);
  double extent_m = given.empty() ? -options.layout_spacing_m : 0.0;
  for (const NodeXy& p : given)
    extent_m = std::max(extent_m, std::hypot(p.x_m - centre.x_m, p.y_m - centre.y_m));
  const int n = static_cast<int>(missing.size());
  const double radius_m =
      extent_m + options.layout_spacing_m +
      std::max(options.layout_spacing_m, options.layout_spacing_m * n / (2 * std::numbers::pi));
  for (int k = 0; k < n; ++k) {
    const double angle = std::numbers::pi / 2 - 2 * std::numbers::pi * k / n;
    positions[missing[k]].x_m = centre.x_m + radius_m * std::cos(angle);
    positions[missing[k]].y_m = centre.y_m + radius_m * std::sin(angle);
  }
  return positions;
}

bool SamePosition(const NodeXy& a, const NodeXy& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) < kSamePositionM;
}

void CheckDistinctPositions(const Scenario& scenario, const std::vector<NodeXy>& nodes) {
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    for (std::size_t b = a + 1; b < nodes.size(); ++b) {
      if (SamePosition(nodes[a], nodes[b])) {
        throw core::InputError(
            Where(scenario),
            fmt::format("junctions '{}' and '{}' are both at ({}, {}): SUMO needs distinct node positions "
                        "(netconvert would merge or distort them)",
                        nodes[a].id, nodes[b].id, nodes[a].x_m, nodes[a].y_m));
      }
    }
  }
}

// Node view: a station node lies spur_length_m from its junction, to the right of the through direction there
// (ExportOptions::station_right_side; else, or when the tracks there cancel out, pointing away from the
// layout's centre); further stations at the same junction (or a clash with another node) turn the direction
// by 45°. Spurs to the right: the in-spur (drawn right of its direction) lies on the side the tracks come
// from, the out-spur on the side they leave to, so entering and leaving cross nothing; to the left, a cart
// turning into the in-spur crosses the out-spur's lane and netconvert makes the two foes.
NodeXy StationNode(const Scenario& scenario, const NodeXy& junction, const std::string& id, Centre centre,
                   const std::vector<NodeXy>& taken, const ExportOptions& options,
                   const std::map<std::string, const NodeXy*>& junction_at) {
  double dx = junction.x_m - centre.x_m, dy = junction.y_m - centre.y_m;
  if (options.station_right_side) {
    // The through direction at the junction: the mean unit direction of its tracks (in and out).
    double tx = 0.0, ty = 0.0;
    for (const Track& t : scenario.tracks) {
      if (t.to != junction.id && t.from != junction.id) continue;
      const auto a = junction_at.find(t.from), b = junction_at.find(t.to);
      if (a == junction_at.end() || b == junction_at.end()) continue;
      const double ux = b->second->x_m - a->second->x_m, uy = b->second->y_m - a->second->y_m;
      const double len = std::hypot(ux, uy);
      if (len < kSamePositionM) continue;
      tx += ux / len;
      ty += uy / len;
    }
    if (std::hypot(tx, ty) > 1e-6) dx = ty, dy = -tx;  // right of the through direction
  }
  const double base = std::hypot(dx, dy) < kSamePositionM ? -std::numbers::pi / 2 : std::atan2(dy, dx);
  auto nearest_m = [&](const NodeXy& candidate) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const NodeXy& other : taken)
      nearest = std::min(nearest, std::hypot(other.x_m - candidate.x_m, other.y_m - candidate.y_m));
    return nearest;
  };
  // Every direction clashes (many stations at one junction, or nodes close by): the candidate farthest from
  // the others, on a wider circle each round until it is at least kSamePositionM clear, so that the export
  // never refuses a layout validation accepted.
  NodeXy best{id, 0.0, 0.0};
  double best_clear_m = -1.0;
  for (double radius_m = options.spur_length_m; best_clear_m < kSamePositionM; radius_m *= 2.0) {
    for (int turn = 0; turn < 8; ++turn) {
      const double angle = base + turn * std::numbers::pi / 4;
      const NodeXy candidate{id, junction.x_m + radius_m * std::cos(angle),
                             junction.y_m + radius_m * std::sin(angle)};
      const double clear_m = nearest_m(candidate);
      if (radius_m == options.spur_length_m && clear_m >= options.spur_length_m / 4) return candidate;
      if (clear_m > best_clear_m) best = candidate, best_clear_m = clear_m;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------------------
// Edges, connections, parking areas

// Link view: the loading stations' origin links are bag conveyors, not SUMO edges.
std::set<std::string> OriginLinks(const Scenario& scenario) {
  std::set<std::string> origins;
  if (scenario.view != View::kLink) return origins;
  for (const Station& st : scenario.stations) {
    if (st.kind == StationKind::kLoading && !st.origin_link.empty()) origins.insert(st.origin_link);
  }
  return origins;
}

std::vector<ExportedEdge> TrackEdges(const Scenario& scenario, const std::set<std::string>& skipped) {
  std::vector<ExportedEdge> edges;
  for (int t = 0; t < static_cast<int>(scenario.tracks.size()); ++t) {
    const Track& track = scenario.tracks[t];
    if (skipped.contains(track.id)) continue;
    edges.push_back({track.id, EdgeKind::kTrack, track.from, track.to, track.length_m,
                     scenario.TrackSpeedMps(track), t, -1});
  }
  return edges;
}

// Node view: the in- and out-spur of every station, with its node; the parking area lies on the in-spur.
void AddSpurs(const Scenario& scenario, const ExportOptions& options, Plan& plan) {
  const Centre centre = CentreOf(plan.nodes);
  std::map<std::string, const NodeXy*> junction_at;
  for (const NodeXy& n : plan.nodes) junction_at[n.id] = &n;
  std::vector<NodeXy> station_nodes;
  for (int s = 0; s < static_cast<int>(scenario.stations.size()); ++s) {
    const Station& st = scenario.stations[s];
    const auto junction = junction_at.find(st.junction);
    if (junction == junction_at.end()) {
      throw core::InputError(Where(scenario),
                             fmt::format("station '{}': junction '{}' is not defined (the node "
                                         "view attaches every station to a junction)",
                                         st.id, st.junction));
    }
    std::vector<NodeXy> taken = plan.nodes;
    taken.insert(taken.end(), station_nodes.begin(), station_nodes.end());
    station_nodes.push_back(
        StationNode(scenario, *junction->second, st.id, centre, taken, options, junction_at));
    const double speed = scenario.carts.max_speed_mps;
    plan.edges.push_back(
        {st.id + ".in", EdgeKind::kSpurIn, st.junction, st.id, options.spur_length_m, speed, -1, s});
    plan.edges.push_back(
        {st.id + ".out", EdgeKind::kSpurOut, st.id, st.junction, options.spur_length_m, speed, -1, s});
  }
  plan.nodes.insert(plan.nodes.end(), station_nodes.begin(), station_nodes.end());
}

// Node view: at each junction every in-track continues on every out-track except its own reverse (no U-turns,
// unless the reverse is the only way on); tracks enter the stations there, and stations' out-spurs lead to
// every out-track and to the other stations' in-spurs; a station's in-spur turns into its out-spur.
std::vector<ExportedConnection> NodeViewConnections(const Scenario& scenario) {
  std::vector<ExportedConnection> connections;
  for (const auto& junction : scenario.junctions) {
    std::vector<const Track*> in, out;
    for (const Track& t : scenario.tracks) {
      if (t.to == junction.id) in.push_back(&t);
      if (t.from == junction.id) out.push_back(&t);
    }
    std::vector<const Station*> stations;
    for (const Station& st : scenario.stations) {
      if (st.junction == junction.id) stations.push_back(&st);
    }
    for (const Track* a : in) {
      for (const Track* b : out) {
        const bool u_turn = b->to == a->from;
        if (!u_turn || out.size() == 1) connections.push_back({a->id, b->id});
      }
      for (const Station* st : stations) connections.push_back({a->id, st->id + ".in"});
    }
    for (const Station* st : stations) {
      connections.push_back({st->id + ".in", st->id + ".out"});
      for (const Track* b : out) connections.push_back({st->id + ".out", b->id});
      for (const Station* other : stations) {
        if (other != st) connections.push_back({st->id + ".out", other->id + ".in"});
      }
    }
  }
  return connections;
}

// Link view: the listed successors, plus each loading station's source link → its origin link's successors
// (an empty cart takes its bag at the loading point and continues where the loaded carts continue).
std::vector<ExportedConnection> LinkViewConnections(const Scenario& scenario,
                                                    const std::set<std::string>& edges) {
  std::vector<ExportedConnection> connections;
  auto add = [&](const Track& from, const std::string& to_id) {
    if (!edges.contains(from.id) || !edges.contains(to_id)) return;
    const Track& to = scenario.tracks[scenario.TrackIndex(to_id)];
    if (from.to != to.from) {
      throw core::InputError(
          Where(scenario),
          fmt::format("track '{}' ends at junction '{}' but its successor '{}' starts at '{}': "
                      "SUMO connects edges only where they meet",
                      from.id, from.to, to.id, to.from));
    }
    connections.push_back({from.id, to_id});
  };
  for (const Track& track : scenario.tracks) {
    for (const std::string& next : track.successors) add(track, next);
  }
  for (const Station& st : scenario.stations) {
    const int origin = scenario.TrackIndex(st.origin_link);
    const int source = scenario.TrackIndex(st.source_link);
    if (st.kind != StationKind::kLoading || origin < 0 || source < 0) continue;
    for (const std::string& next : scenario.tracks[origin].successors) add(scenario.tracks[source], next);
  }
  return connections;
}

// The area covers the last parking_length_m of the edge: carts park where the station is, at its end.
ExportedParkingArea ParkingOn(const Scenario& scenario, int station, const ExportedEdge& edge,
                              const ExportOptions& options) {
  const Station& st = scenario.stations[station];
  const double area_m = std::min(options.parking_length_m, edge.length_m);
  return {"pa_" + st.id, station, edge.id, edge.length_m - area_m, edge.length_m, st.capacity_carts};
}

// One parking area per station with a capacity: node view on its in-spur; link view on its link (loading
// stations: on the source link, where empty carts wait for bags).
std::vector<ExportedParkingArea> ParkingAreas(const Scenario& scenario,
                                              const std::vector<ExportedEdge>& edges,
                                              const ExportOptions& options) {
  std::vector<ExportedParkingArea> areas;
  for (int s = 0; s < static_cast<int>(scenario.stations.size()); ++s) {
    const Station& st = scenario.stations[s];
    if (st.capacity_carts <= 0) continue;
    std::string edge_id = st.id + ".in";
    if (scenario.view == View::kLink) edge_id = st.kind == StationKind::kLoading ? st.source_link : st.link;
    const auto edge =
        std::find_if(edges.begin(), edges.end(), [&](const ExportedEdge& e) { return e.id == edge_id; });
    if (edge == edges.end()) {
      throw core::InputError(Where(scenario),
                             fmt::format("station '{}': its stack needs the link '{}' as a SUMO "
                                         "edge, which the export does not have",
                                         st.id, edge_id));
    }
    areas.push_back(ParkingOn(scenario, s, *edge, options));
  }
  return areas;
}

int ModelCapacity(const network::NetworkGraph& graph, const Track& track) {
  const int link = graph.LinkIndex(track.id);
  return link >= 0 ? graph.links()[link].capacity_carts : track.capacity_carts;
}

std::vector<TrackCapacity> Capacities(const Scenario& scenario, const network::NetworkGraph& graph,
                                      const std::set<std::string>& skipped) {
  std::vector<TrackCapacity> capacities;
  for (const Track& track : scenario.tracks) {
    const bool exported = !skipped.contains(track.id);
    const int sumo = SumoLaneCapacity(track.length_m, scenario.carts.length_m, scenario.carts.gap_m);
    capacities.push_back(
        {track.id, track.length_m, ModelCapacity(graph, track), exported ? sumo : 0, exported});
  }
  return capacities;
}

void CheckUniqueIds(const Scenario& scenario, const Plan& plan) {
  std::set<std::string> seen;
  for (const ExportedEdge& e : plan.edges) {
    if (!seen.insert(e.id).second) {
      throw core::InputError(Where(scenario), fmt::format("SUMO edge id '{}' would be used twice (a track id "
                                                          "clashes with a station spur)",
                                                          e.id));
    }
  }
  seen.clear();
  for (const NodeXy& n : plan.nodes) {
    if (!seen.insert(n.id).second) {
      throw core::InputError(Where(scenario),
                             fmt::format("SUMO node id '{}' would be used twice (a station id "
                                         "clashes with a junction id)",
                                         n.id));
    }
  }
}

// Keeps the nodes some edge uses (netconvert drops isolated nodes; the link view's conveyor ends are such).
std::vector<NodeXy> UsedNodes(const std::vector<NodeXy>& nodes, const std::vector<ExportedEdge>& edges) {
  std::set<std::string> used;
  for (const ExportedEdge& e : edges) used.insert(e.from_node), used.insert(e.to_node);
  std::vector<NodeXy> kept;
  std::copy_if(nodes.begin(), nodes.end(), std::back_inserter(kept),
               [&](const NodeXy& n) { return used.contains(n.id); });
  return kept;
}

Plan MakePlan(const Scenario& scenario, const network::NetworkGraph& graph, const ExportOptions& options) {
  Plan plan;
  const std::set<std::string> origins = OriginLinks(scenario);
  plan.nodes = JunctionPositions(scenario, options);
  CheckDistinctPositions(scenario, plan.nodes);
  plan.edges = TrackEdges(scenario, origins);
  if (scenario.view == View::kNode) {
    AddSpurs(scenario, options, plan);
    plan.connections = NodeViewConnections(scenario);
  } else {
    std::set<std::string> edge_ids;
    for (const ExportedEdge& e : plan.edges) edge_ids.insert(e.id);
    plan.connections = LinkViewConnections(scenario, edge_ids);
  }
  for (ExportedEdge& e : plan.edges) {
    e.link = graph.LinkIndex(e.id);
    BAGFLOW_ASSERT(e.link >= 0, "exported edge '{}' is no link of the network graph", e.id);
  }
  plan.nodes = UsedNodes(plan.nodes, plan.edges);
  CheckUniqueIds(scenario, plan);
  std::sort(plan.connections.begin(), plan.connections.end());
  plan.connections.erase(std::unique(plan.connections.begin(), plan.connections.end()),
                         plan.connections.end());
  plan.parking_areas = ParkingAreas(scenario, plan.edges, options);
  plan.capacities = Capacities(scenario, graph, origins);
  return plan;
}

// ---------------------------------------------------------------------------------------------------------
// Files

void WriteFile(const std::string& path, const std::string& content, ExportResult& result) {
  core::WriteFileAtomically(path, content);
  result.files_written.push_back(path);
}

std::string NodesXml(const Plan& plan, const ExportOptions& options) {
  std::set<std::string> exits;  // junctions a station's out-spur enters
  for (const ExportedEdge& e : plan.edges) {
    if (e.kind == EdgeKind::kSpurOut) exits.insert(e.to_node);
  }
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nodes>\n";
  for (const NodeXy& n : plan.nodes) {
    const bool by_priority = options.station_exit_priority && exits.contains(n.id);
    xml += fmt::format("    <node id=\"{}\" x=\"{:.3f}\" y=\"{:.3f}\" type=\"priority\"{}/>\n",
                       XmlEscape(n.id), n.x_m, n.y_m, by_priority ? " rightOfWay=\"edgePriority\"" : "");
  }
  return xml + "</nodes>\n";
}

// An edge with a twin in the other direction is drawn right of the centre line so the two do not overlap.
std::string EdgesXml(const Plan& plan, const ExportOptions& options) {
  std::set<std::pair<std::string, std::string>> directions;
  for (const ExportedEdge& e : plan.edges) directions.insert({e.from_node, e.to_node});
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<edges>\n";
  for (const ExportedEdge& e : plan.edges) {
    const bool twin = directions.contains({e.to_node, e.from_node});
    xml += fmt::format(
        "    <edge id=\"{}\" from=\"{}\" to=\"{}\" numLanes=\"1\" length=\"{}\" speed=\"{}\" width=\"{}\" "
        "spreadType=\"{}\"{}/>\n",
        XmlEscape(e.id), XmlEscape(e.from_node), XmlEscape(e.to_node), e.length_m, e.speed_mps,
        options.lane_width_m, twin ? "right" : "center",
        options.station_exit_priority && e.kind == EdgeKind::kSpurOut ? " priority=\"1\"" : "");
  }
  return xml + "</edges>\n";
}

// Every edge's connections are explicit; an edge without successors says so, so netconvert guesses none.
std::string ConnectionsXml(const Plan& plan) {
  std::set<std::string> has_successor;
  for (const ExportedConnection& c : plan.connections) has_successor.insert(c.from_edge);
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<connections>\n";
  for (const ExportedConnection& c : plan.connections) {
    xml += fmt::format("    <connection from=\"{}\" to=\"{}\" fromLane=\"0\" toLane=\"0\"/>\n",
                       XmlEscape(c.from_edge), XmlEscape(c.to_edge));
  }
  for (const ExportedEdge& e : plan.edges) {
    if (!has_successor.contains(e.id)) xml += fmt::format("    <connection from=\"{}\"/>\n", XmlEscape(e.id));
  }
  return xml + "</connections>\n";
}

// roadsideCapacity is the stack's capacity; parked carts are off the lane, so it does not depend on the
// length.
std::string AdditionalXml(const Scenario& scenario, const Plan& plan, const ExportOptions& options) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<additional>\n";
  if (options.detectors) {
    for (const ExportedEdge& e : plan.edges)
      xml += DetectorEntriesXml(e.id, e.length_m, options.detector_period_s);
  }
  for (const ExportedParkingArea& a : plan.parking_areas) {
    const Station& st = scenario.stations[a.station];
    xml += fmt::format(
        "    <parkingArea id=\"{}\" name=\"{} ({})\" lane=\"{}_0\" startPos=\"{}\" endPos=\"{}\" "
        "roadsideCapacity=\"{}\" friendlyPos=\"true\"/>\n",
        XmlEscape(a.id), XmlEscape(st.id), network::ToString(st.kind), XmlEscape(a.edge_id), a.start_m,
        a.end_m, a.capacity_carts);
  }
  return xml + "</additional>\n";
}

// speedFactor 1 / speedDev 0: every cart drives at the limit (SUMO would otherwise draw a speed factor per
// vehicle); the width only draws the cart inside its narrow lane.
std::string RoutesXml(const Scenario& scenario, const ExportOptions& options) {
  const auto& c = scenario.carts;
  const auto& s = scenario.sumo;
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<routes>\n"
      "    <vType id=\"{}\" length=\"{}\" minGap=\"{}\" maxSpeed=\"{}\" accel=\"{}\" decel=\"{}\" "
      "emergencyDecel=\"{}\" sigma=\"{}\" tau=\"{}\" carFollowModel=\"{}\" speedFactor=\"1\" speedDev=\"0\" "
      "width=\"{}\"/>\n"
      "</routes>\n",
      kVTypeId, c.length_m, c.gap_m, c.max_speed_mps, c.accel_mps2, c.decel_mps2, c.emergency_decel_mps2,
      s.sigma, s.tau_s, XmlEscape(s.car_following), 0.8 * options.lane_width_m);
}

// ---------------------------------------------------------------------------------------------------------
// netconvert

template <typename T>
std::string Difference(const std::set<T>& a, const std::set<T>& b, auto format) {
  std::vector<std::string> items;
  for (const T& x : a) {
    if (!b.contains(x)) items.push_back(format(x));
  }
  return fmt::format("{}", fmt::join(items, ", "));
}

// netconvert must have built exactly the planned edges and connections (no merges, no guessed turns).
void CheckNet(ExportResult& result) {
  const NetFileSummary net = ReadNetFile(result.net_path);
  result.net_edge_count = static_cast<int>(net.edge_ids.size());
  result.net_connection_count = static_cast<int>(net.connections.size());
  const auto& internal = net.internal_lane_lengths_m;
  result.internal_lane_count = static_cast<int>(internal.size());
  if (!internal.empty()) {
    for (const double length_m : internal) result.internal_length_mean_m += length_m / internal.size();
    result.internal_length_max_m = *std::max_element(internal.begin(), internal.end());
  }
  std::set<std::string> planned_edges, built_edges(net.edge_ids.begin(), net.edge_ids.end());
  for (const ExportedEdge& e : result.edges) planned_edges.insert(e.id);
  const std::set<ExportedConnection> planned(result.connections.begin(), result.connections.end());
  const std::set<ExportedConnection> built(net.connections.begin(), net.connections.end());
  if (planned_edges == built_edges && planned == built) return;
  auto id = [](const std::string& s) { return s; };
  auto arrow = [](const ExportedConnection& c) { return c.from_edge + "->" + c.to_edge; };
  throw core::RuntimeError(fmt::format(
      "netconvert's network '{}' differs from the export: edges missing [{}], extra [{}]; connections "
      "missing "
      "[{}], extra [{}]",
      result.net_path, Difference(planned_edges, built_edges, id), Difference(built_edges, planned_edges, id),
      Difference(planned, built, arrow), Difference(built, planned, arrow)));
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::RuntimeError(fmt::format("cannot read '{}'", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

const char* ToString(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kTrack:
      return "track";
    case EdgeKind::kSpurIn:
      return "spur-in";
    case EdgeKind::kSpurOut:
      return "spur-out";
  }
  return "?";
}

std::string ExportOptions::Validate() const {
  if (output_dir.empty()) return "output_dir must be given";
  if (!(spur_length_m > 0)) return fmt::format("spur_length_m {} must be > 0", spur_length_m);
  if (!(parking_length_m > 0)) return fmt::format("parking_length_m {} must be > 0", parking_length_m);
  if (!(lane_width_m > 0)) return fmt::format("lane_width_m {} must be > 0", lane_width_m);
  if (!(layout_spacing_m > 0)) return fmt::format("layout_spacing_m {} must be > 0", layout_spacing_m);
  if (!(detector_period_s > 0)) return fmt::format("detector_period_s {} must be > 0", detector_period_s);
  if (name.find('/') != std::string::npos) return fmt::format("name '{}' must not contain '/'", name);
  return "";
}

int SumoLaneCapacity(double length_m, double cart_length_m, double min_gap_m) {
  BAGFLOW_ASSERT(cart_length_m + min_gap_m > 0, "cart space {} m must be > 0", cart_length_m + min_gap_m);
  const double exact = length_m / (cart_length_m + min_gap_m);
  const double nearest = std::round(exact);
  if (std::abs(exact - nearest) <= core::kStepSnapTolerance * std::max(1.0, std::abs(exact))) {
    return static_cast<int>(nearest);
  }
  return static_cast<int>(std::floor(exact));
}

NetFileSummary ReadNetFile(const std::string& net_path) {
  const std::string text = ReadText(net_path);
  NetFileSummary summary;
  std::set<ExportedConnection> connections;
  for (const internal::XmlElement& e : internal::ScanElements(text, {"edge", "lane", "connection"})) {
    const std::string id = e.Attribute(e.name == "connection" ? "from" : "id");
    if (e.name == "lane") {
      if (!id.empty() && id.front() == ':')
        summary.internal_lane_lengths_m.push_back(std::strtod(e.Attribute("length").c_str(), nullptr));
      continue;
    }
    if (id.empty() || id.front() == ':') continue;
    if (e.name == "edge") {
      if (e.Attribute("function") != "internal") summary.edge_ids.push_back(id);
    } else {
      const std::string to = e.Attribute("to");
      if (!to.empty() && to.front() != ':') connections.insert({id, to});
    }
  }
  summary.connections.assign(connections.begin(), connections.end());
  return summary;
}

ExportResult PlanSumoExport(const Scenario& scenario, const network::NetworkGraph& graph,
                            const ExportOptions& options) {
  ExportOptions checked = options;
  if (checked.output_dir.empty()) checked.output_dir = ".";  // nothing is written
  if (const std::string problem = checked.Validate(); !problem.empty()) {
    throw core::InputError("export options", problem);
  }
  if (scenario.view == View::kVertical) {
    throw core::InputError(Where(scenario), "the SUMO export needs the node or link view");
  }
  const Plan plan = MakePlan(scenario, graph, checked);
  ExportResult result;
  result.vtype_id = kVTypeId;
  result.edges = plan.edges;
  result.connections = plan.connections;
  result.parking_areas = plan.parking_areas;
  result.capacities = plan.capacities;
  return result;
}

ExportResult ExportSumo(const Scenario& scenario, const network::NetworkGraph& graph,
                        const ExportOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("export options", problem);
  }
  if (scenario.view == View::kVertical) {
    throw core::InputError(Where(scenario),
                           fmt::format("export-sumo needs the node or link view; scenario '{}' is "
                                       "the vertical view",
                                       scenario.name));
  }
  const Plan plan = MakePlan(scenario, graph, options);
  const std::string name = options.name.empty() ? scenario.name : options.name;
  std::error_code error;
  std::filesystem::create_directories(options.output_dir, error);
  if (error) {
    throw core::RuntimeError(
        fmt::format("cannot create directory '{}': {}", options.output_dir, error.message()));
  }
  const std::string base = (std::filesystem::path(options.output_dir) / name).string();
  ExportResult result;
  result.nodes_path = base + ".nod.xml";
  result.edges_path = base + ".edg.xml";
  result.connections_path = base + ".con.xml";
  result.net_path = base + ".net.xml";
  result.additional_path = base + ".add.xml";
  result.routes_path = base + ".rou.xml";
  result.config_path = base + ".sumocfg";
  result.netconvert_log_path = base + ".netconvert.log";
  result.vtype_id = kVTypeId;
  result.edges = plan.edges;
  result.connections = plan.connections;
  result.parking_areas = plan.parking_areas;
  result.capacities = plan.capacities;

  WriteFile(result.nodes_path, NodesXml(plan, options), result);
  WriteFile(result.edges_path, EdgesXml(plan, options), result);
  WriteFile(result.connections_path, ConnectionsXml(plan), result);
  internal::RunNetconvert(
      {result.nodes_path, result.edges_path, result.connections_path, result.net_path,
       result.netconvert_log_path, options.internal_links, options.netconvert_path, options.sumo_home},
      "");
  result.files_written.push_back(result.net_path);
  CheckNet(result);
  WriteFile(result.additional_path, AdditionalXml(scenario, plan, options), result);
  if (options.detectors) {
    const std::filesystem::path dir(options.output_dir);
    result.lane_area_output_path = (dir / kLaneAreaOutputFile).string();
    result.induction_loop_output_path = (dir / kInductionLoopOutputFile).string();
  }
  WriteFile(result.routes_path, RoutesXml(scenario, options), result);
  WriteFile(result.config_path, internal::SumoConfigXml(name, name + ".rou.xml", scenario.sumo.step_s),
            result);
  return result;
}

}  // namespace bagflow::sumo_bridge
