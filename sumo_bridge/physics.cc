#include "sumo_bridge/physics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "core/error.h"
#include "core/files.h"
#include "core/process.h"
#include "sumo_bridge/libsumo_call.h"
#include "sumo_bridge/sumo_files.h"
#include "sumo_bridge/sumo_session.h"
#include "sumo_bridge/xml.h"

#ifndef BAGFLOW_NETCONVERT_PATH
#define BAGFLOW_NETCONVERT_PATH "netconvert"
#endif

namespace bagflow::sumo_bridge {
namespace {

using internal::Must;

constexpr char kName[] = "physics";
constexpr double kSecondEdgeM = 60.0;    // room for the released carts to leave
constexpr double kLoopPositionM = 1.0;   // the loop lies this far past the end of the first edge
constexpr double kChainSpacingM = 20.0;  // lateral distance between the straight chains
constexpr double kSpeedToleranceMps = 1e-9;

// One straight two-edge chain: "<id>a" → "<id>b", a loop on "<id>b" just past the junction.
struct Chain {
  std::string id;
  double speed_mps = 0.0;
  double first_m = 0.0;
  bool queue = false;  // a standing queue released at release_s; else a platoon inserted at full speed
  int carts = 0;       // including the queue's stopped leader
  double y_m = 0.0;
};

struct Experiment {
  std::vector<Chain> chains;
  double release_s = 0.0;
  double end_s = 0.0;
};

std::vector<double> DistinctSpeeds(const network::Scenario& scenario) {
  std::vector<double> speeds;
  for (const network::Track& t : scenario.tracks) speeds.push_back(scenario.TrackSpeedMps(t));
  std::sort(speeds.begin(), speeds.end());
  speeds.erase(std::unique(speeds.begin(), speeds.end(),
                           [](double a, double b) { return std::abs(a - b) <= kSpeedToleranceMps; }),
               speeds.end());
  return speeds;
}

// The queue's first edge holds the whole queue with room to spare; the release waits until the last cart,
// inserted one by one at the edge's start, has driven up to the queue (checked at the release).
Experiment Plan(const network::Scenario& s, const PhysicsOptions& o) {
  Experiment e;
  const double space_m = s.carts.SpaceM();
  double slowest_mps = 1e9;
  const std::vector<double> speeds = DistinctSpeeds(s);
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    const double queue_m = (o.queue_carts + 1) * space_m + 20.0;
    e.chains.push_back(
        {fmt::format("q{}", i), speeds[i], queue_m, true, o.queue_carts + 1, kChainSpacingM * (2 * i)});
    e.chains.push_back(
        {fmt::format("p{}", i), speeds[i], 20.0, false, o.platoon_carts, kChainSpacingM * (2 * i + 1)});
    slowest_mps = std::min(slowest_mps, speeds[i]);
  }
  double longest_m = 0.0;
  for (const Chain& c : e.chains) longest_m = std::max(longest_m, c.first_m);
  const double insertion_s = (o.queue_carts + 1) * (space_m / slowest_mps + 1.0);
  e.release_s = std::ceil(insertion_s + longest_m / slowest_mps + 10.0);
  const int most = std::max(o.queue_carts + 1, o.platoon_carts);
  e.end_s = e.release_s + most * 2.0 * (space_m / slowest_mps + 1.0) +
            (longest_m + kSecondEdgeM) / slowest_mps + 30.0;
  return e;
}

void Write(const std::string& path, const std::string& text) { core::WriteFileAtomically(path, text); }

std::string NodesXml(const Experiment& e) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nodes>\n";
  for (const Chain& c : e.chains) {
    const double xs[] = {0.0, c.first_m, c.first_m + kSecondEdgeM};
    for (int k = 0; k < 3; ++k) {
      xml += fmt::format("    <node id=\"{}_n{}\" x=\"{:.3f}\" y=\"{:.3f}\" type=\"priority\"/>\n", c.id, k,
                         xs[k], c.y_m);
    }
  }
  return xml + "</nodes>\n";
}

std::string EdgesXml(const Experiment& e, const PhysicsOptions& o) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<edges>\n";
  for (const Chain& c : e.chains) {
    const double lengths[] = {c.first_m, kSecondEdgeM};
    for (int k = 0; k < 2; ++k) {
      xml += fmt::format(
          "    <edge id=\"{0}{1}\" from=\"{0}_n{2}\" to=\"{0}_n{3}\" numLanes=\"1\" length=\"{4}\" "
          "speed=\"{5}\" width=\"{6}\" spreadType=\"center\"/>\n",
          c.id, k == 0 ? 'a' : 'b', k, k + 1, lengths[k], c.speed_mps, o.lane_width_m);
    }
  }
  return xml + "</edges>\n";
}

std::string ConnectionsXml(const Experiment& e) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<connections>\n";
  for (const Chain& c : e.chains) {
    xml += fmt::format("    <connection from=\"{0}a\" to=\"{0}b\" fromLane=\"0\" toLane=\"0\"/>\n", c.id);
    xml += fmt::format("    <connection from=\"{}b\"/>\n", c.id);
  }
  return xml + "</connections>\n";
}

// Queue: the leader stops at the end of the first edge until the release; the others, inserted at the
// edge's start as fast as SUMO lets them, drive up and stand behind it at minGap. Platoon: every cart wants
// to depart at t = 0 at the lane's speed ("desired": SUMO waits until that is safe), so they enter at SUMO's
// minimum insertion headway at that speed, a whole number of SUMO steps (SUMO inserts at most one vehicle per
// lane and step; explicit positions at Krauss' equilibrium spacing were each delayed by one step, 2.78
// carts/s at 10 m/s, so the figure is SUMO's insertion limit, not a lane property).
std::string RoutesXml(const Experiment& e) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<routes>\n";
  for (const Chain& c : e.chains) {
    xml += fmt::format("    <route id=\"r_{0}\" edges=\"{0}a {0}b\"/>\n", c.id);
  }
  for (const Chain& c : e.chains) {
    for (int k = 0; k < c.carts; ++k) {
      xml += fmt::format(
          "    <vehicle id=\"{0}_{1}\" type=\"dcv\" route=\"r_{0}\" depart=\"0\" departLane=\"0\" "
          "departPos=\"base\" departSpeed=\"{2}\"",
          c.id, k, c.queue ? "max" : "desired");
      if (c.queue && k == 0) {
        xml += fmt::format(">\n        <stop lane=\"{}a_0\" endPos=\"{}\" until=\"{}\"/>\n    </vehicle>\n",
                           c.id, c.first_m - 0.5, e.release_s);
      } else {
        xml += "/>\n";
      }
    }
  }
  return xml + "</routes>\n";
}

std::string AdditionalXml(const Experiment& e) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<additional>\n";
  for (const Chain& c : e.chains) {
    xml += fmt::format(
        "    <inductionLoop id=\"loop_{0}\" lane=\"{0}b_0\" pos=\"{1}\" period=\"1e6\" file=\"NUL\"/>\n",
        c.id, kLoopPositionM);
  }
  return xml + "</additional>\n";
}

// Per chain: each cart's loop entry time (SUMO interpolates it within the step) and speed, in cart order.
struct Crossings {
  std::vector<std::map<int, std::pair<double, double>>> by_chain;  // cart index → (entry s, speed m/s)
};

int CartIndex(const std::string& vehicle) {
  return std::atoi(vehicle.substr(vehicle.rfind('_') + 1).c_str());
}

void CheckQueueStanding(const Experiment& e) {
  for (const Chain& c : e.chains) {
    if (!c.queue) continue;
    const int halting =
        Must("halting number", [&] { return libsumo::Lane::getLastStepHaltingNumber(c.id + "a_0"); });
    if (halting != c.carts) {
      throw core::RuntimeError(fmt::format(
          "physics: at the release (t = {} s) {} of the {} carts of chain '{}' stand in the queue; the "
          "queue did not form",
          e.release_s, halting, c.carts, c.id));
    }
  }
}

Crossings Run(const Experiment& e, const std::string& config, const PhysicsOptions& o) {
  SumoSessionOptions so;
  so.config_path = config;
  so.seed = o.seed;
  so.sumo_home = o.sumo_home;
  SumoSession session = SumoSession::Start(so);
  Crossings x;
  x.by_chain.resize(e.chains.size());
  bool checked = false;
  std::size_t expected = 0, seen = 0;
  for (const Chain& c : e.chains) expected += c.carts;
  while (session.time_s() < e.end_s && seen < expected) {
    session.Step();
    if (!checked && session.time_s() >= e.release_s - session.step_length_s() / 2) {
      CheckQueueStanding(e);
      checked = true;
    }
    for (std::size_t i = 0; i < e.chains.size(); ++i) {
      const auto data =
          Must("loop data", [&] { return libsumo::InductionLoop::getVehicleData("loop_" + e.chains[i].id); });
      for (const auto& d : data) {
        const int cart = CartIndex(d.id);
        if (x.by_chain[i].contains(cart)) continue;
        const double speed = Must("speed", [&] { return libsumo::Vehicle::getSpeed(d.id); });
        x.by_chain[i][cart] = {d.entryTime, speed};
        ++seen;
      }
    }
  }
  session.Close();
  return x;
}

struct Rate {
  double carts_per_s = 0.0;
  int counted = 0;
  double mean_speed_mps = 0.0;
};

// Steady rate over the crossings after the first `skip`: (n − 1) / (last − first).
Rate SteadyRate(const Chain& c, const std::map<int, std::pair<double, double>>& crossings, int skip) {
  std::vector<std::pair<double, double>> times;
  for (const auto& [cart, entry] : crossings) {
    if (cart >= skip + (c.queue ? 1 : 0)) times.push_back(entry);
  }
  std::sort(times.begin(), times.end());
  if (times.size() < 3) {
    throw core::RuntimeError(fmt::format(
        "physics: only {} carts of chain '{}' crossed the loop after the first {}; too few to measure",
        times.size(), c.id, skip));
  }
  Rate r;
  r.counted = static_cast<int>(times.size());
  r.carts_per_s = (times.size() - 1) / (times.back().first - times.front().first);
  for (const auto& t : times) r.mean_speed_mps += t.second / times.size();
  return r;
}

double Length(const std::map<std::string, double>& lanes, const std::string& lane) {
  const auto it = lanes.find(lane);
  return it == lanes.end() ? 0.0 : it->second;
}

std::string EdgeOfLane(const std::string& lane) { return lane.substr(0, lane.rfind('_')); }

}  // namespace

std::string PhysicsOptions::Validate() const {
  if (work_dir.empty()) return "work_dir must be given";
  if (queue_carts < 3) return fmt::format("queue_carts {} must be >= 3", queue_carts);
  if (platoon_carts < 3) return fmt::format("platoon_carts {} must be >= 3", platoon_carts);
  if (skip_first < 0) return fmt::format("skip_first {} must be >= 0", skip_first);
  if (skip_first + 3 > std::min(queue_carts, platoon_carts)) {
    return fmt::format("skip_first {} leaves fewer than 3 carts to count", skip_first);
  }
  if (!(lane_width_m > 0)) return fmt::format("lane_width_m {} must be > 0", lane_width_m);
  return "";
}

std::vector<LaneFlow> MeasureLaneFlows(const network::Scenario& scenario, const ExportResult& exported,
                                       const PhysicsOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("physics options", problem);
  }
  std::error_code error;
  std::filesystem::create_directories(options.work_dir, error);
  if (error) {
    throw core::RuntimeError(
        fmt::format("physics: cannot create directory '{}': {}", options.work_dir, error.message()));
  }
  const Experiment e = Plan(scenario, options);
  const std::string base = (std::filesystem::path(options.work_dir) / kName).string();
  Write(base + ".nod.xml", NodesXml(e));
  Write(base + ".edg.xml", EdgesXml(e, options));
  Write(base + ".con.xml", ConnectionsXml(e));
  internal::RunNetconvert(
      {base + ".nod.xml", base + ".edg.xml", base + ".con.xml", base + ".net.xml", base + ".netconvert.log",
       /*internal_links=*/true, options.netconvert_path, options.sumo_home},
      "physics: ");
  Write(base + ".rou.xml", RoutesXml(e));
  Write(base + ".add.xml", AdditionalXml(e));
  // The export's route file comes first: it defines the cart's vType "dcv".
  Write(base + ".sumocfg",
        internal::SumoConfigXml(
            kName, std::filesystem::absolute(exported.routes_path).string() + "," + kName + ".rou.xml",
            scenario.sumo.step_s));
  const Crossings x = Run(e, base + ".sumocfg", options);

  std::vector<LaneFlow> flows;
  const double space_m = scenario.carts.SpaceM();
  for (std::size_t i = 0; i + 1 < e.chains.size(); i += 2) {
    const Chain& queue = e.chains[i];
    const Chain& platoon = e.chains[i + 1];
    const Rate q = SteadyRate(queue, x.by_chain[i], options.skip_first);
    const Rate p = SteadyRate(platoon, x.by_chain[i + 1], options.skip_first);
    LaneFlow f;
    f.speed_mps = queue.speed_mps;
    f.saturation_from_standing_carts_per_s = q.carts_per_s;
    f.queue_counted = q.counted;
    f.queue_exit_speed_mps = q.mean_speed_mps;
    f.free_flow_carts_per_s = p.carts_per_s;
    f.platoon_counted = p.counted;
    f.jam_spacing_bound_carts_per_s = f.speed_mps / space_m;
    f.krauss_bound_carts_per_s = f.speed_mps / (space_m + f.speed_mps * scenario.sumo.tau_s);
    flows.push_back(f);
  }
  return flows;
}

std::vector<std::pair<std::string, std::vector<double>>> JunctionLengthsByEdge(const std::string& net_path) {
  std::ifstream in(net_path, std::ios::binary);
  if (!in) throw core::RuntimeError(fmt::format("cannot read '{}'", net_path));
  std::ostringstream text;
  text << in.rdbuf();
  std::map<std::string, double> lanes;
  std::vector<std::pair<std::string, std::string>> connections;  // (from edge, via lane)
  std::map<std::string, std::string> next_via;  // internal edge → the internal lane its connection goes via
  std::vector<std::string> normal_edges;
  for (const internal::XmlElement& el : internal::ScanElements(text.str(), {"edge", "lane", "connection"})) {
    if (el.name == "lane") {
      lanes[el.Attribute("id")] = std::strtod(el.Attribute("length").c_str(), nullptr);
    } else if (el.name == "edge") {
      const std::string id = el.Attribute("id");
      if (!id.empty() && id.front() != ':' && el.Attribute("function") != "internal")
        normal_edges.push_back(id);
    } else {
      const std::string from = el.Attribute("from"), via = el.Attribute("via");
      if (via.empty() || from.empty()) continue;
      if (from.front() == ':') {
        next_via[from] = via;
      } else {
        connections.push_back({from, via});
      }
    }
  }
  std::map<std::string, std::vector<double>> by_edge;
  for (const auto& [from, via] : connections) {
    double length_m = Length(lanes, via);
    std::string lane = via;
    for (int hop = 0; hop < 16; ++hop) {  // internal junctions split a crossing into several lanes
      const auto next = next_via.find(EdgeOfLane(lane));
      if (next == next_via.end()) break;
      lane = next->second;
      length_m += Length(lanes, lane);
    }
    by_edge[from].push_back(length_m);
  }
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const std::string& edge : normal_edges) out.push_back({edge, by_edge[edge]});
  return out;
}

PhysicsReport MakePhysicsReport(const network::Scenario& scenario, const ExportResult& exported,
                                std::vector<LaneFlow> flows) {
  PhysicsReport report;
  report.flows = std::move(flows);
  const auto junctions = JunctionLengthsByEdge(exported.net_path);
  const std::map<std::string, std::vector<double>> by_edge(junctions.begin(), junctions.end());
  for (std::size_t t = 0; t < scenario.tracks.size(); ++t) {
    const network::Track& track = scenario.tracks[t];
    const TrackCapacity& cap = exported.capacities[t];
    TrackPhysics p;
    p.track_id = track.id;
    p.length_m = track.length_m;
    p.speed_mps = scenario.TrackSpeedMps(track);
    p.model_capacity_carts = cap.model_capacity_carts;
    p.sumo_capacity_carts = cap.sumo_capacity_carts;
    p.exported = cap.exported;
    p.model_u_max_carts_per_s = scenario.controller.u_max_carts_per_s;
    if (const auto it = by_edge.find(track.id); it != by_edge.end() && !it->second.empty()) {
      for (const double l : it->second) p.junction_mean_m += l / it->second.size();
      p.junction_max_m = *std::max_element(it->second.begin(), it->second.end());
    }
    for (std::size_t f = 0; f < report.flows.size(); ++f) {
      if (std::abs(report.flows[f].speed_mps - p.speed_mps) <= kSpeedToleranceMps)
        p.flow = static_cast<int>(f);
    }
    report.tracks.push_back(p);
  }
  return report;
}

}  // namespace bagflow::sumo_bridge
