#include "sumo_bridge/identification.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "core/error.h"
#include "core/files.h"
#include "network/calibration.h"
#include "sumo_bridge/libsumo_call.h"
#include "sumo_bridge/sumo_files.h"
#include "sumo_bridge/sumo_session.h"
#include "sumo_bridge/xml.h"

namespace bagflow::sumo_bridge {
namespace {

using internal::Must;
using internal::XmlEscape;

constexpr char kLab[] = "identify";
constexpr double kExitM = 60.0;          // room for the released carts to leave
constexpr double kLoopPositionM = 1.0;   // the loop lies this far onto the exit edge
constexpr double kChainSpacingM = 20.0;  // lateral distance between the straight chains
constexpr double kHoldBackM = 0.1;       // a held cart's front stops this far before its lane's end
constexpr double kHaltingMps = 0.1;      // the fleet's halting speed
constexpr double kNeverS = 1e7;          // a stop that lasts until resumed
constexpr double kSame = 1e-9;

// One straight chain of edges "<id><suffix>" (feeder f, measured edge m, for a node-view station its
// out-spur o, exit x), standing for every track or station with the same figures.
struct Chain {
  std::string id;
  bool station = false;
  double speed_mps = 0.0;
  std::vector<std::pair<char, double>> edges;  // suffix, length
  int carts = 0;                               // a track's queue: the stopped leader included
  // A station's parking area on edge m and its handling.
  int capacity = 0;
  int servers = 1;
  double in_s = 0.0, out_s = 0.0;
  double area_start_m = 0.0, area_end_m = 0.0;
  int skip = 0;
  std::vector<int> members;  // scenario track or station indices
  double y_m = 0.0;

  std::string Edge(char suffix) const { return id + suffix; }
  double Length(char suffix) const {
    for (const auto& [s, l] : edges) {
      if (s == suffix) return l;
    }
    return 0.0;
  }
};

// SUMO's stop state bits (TraCI): stopped and parking.
bool Parked(const std::string& id) {
  const int state = Must("stop state", [&] { return libsumo::Vehicle::getStopState(id); });
  return (state & 0x01) != 0 && (state & 0x02) != 0;
}

std::string CartId(const Chain& c, int k) { return fmt::format("{}_{}", c.id, k); }
int CartIndex(const std::string& vehicle) {
  return std::atoi(vehicle.substr(vehicle.rfind('_') + 1).c_str());
}

// Tracks with the same length and speed behave the same on the synthetic chain.
std::vector<Chain> TrackChains(const network::Scenario& s, const IdentificationOptions& o) {
  std::vector<Chain> chains;
  const double space_m = s.carts.SpaceM();
  for (const std::string& id : network::CalibratedTracksOf(s)) {
    const int t = s.TrackIndex(id);
    const double length = s.tracks[t].length_m, speed = s.TrackSpeedMps(s.tracks[t]);
    auto same = std::find_if(chains.begin(), chains.end(), [&](const Chain& c) {
      return std::abs(c.Length('m') - length) <= kSame && std::abs(c.speed_mps - speed) <= kSame;
    });
    if (same != chains.end()) {
      same->members.push_back(t);
      continue;
    }
    Chain c;
    c.id = fmt::format("t{}", chains.size());
    c.speed_mps = speed;
    const int behind = o.counted_carts + o.skip_first + 3;  // queued on the feeder, behind the track
    const int on_track = static_cast<int>(std::floor((length - kHoldBackM) / space_m)) + 1;
    c.carts = on_track + behind + 1;
    c.edges = {{'f', behind * space_m + 20.0}, {'m', length}, {'x', kExitM}};
    c.skip = o.skip_first;
    c.members = {t};
    chains.push_back(c);
  }
  return chains;
}

// Stations with the same geometry, capacity, servers and handling times behave the same.
std::vector<Chain> StationChains(const network::Scenario& s, const IdentificationOptions& o, int first) {
  std::vector<Chain> chains;
  const double space_m = s.carts.SpaceM();
  for (int i = 0; i < static_cast<int>(s.stations.size()); ++i) {
    const network::Station& st = s.stations[i];
    Chain c;
    c.station = true;
    c.capacity = st.capacity_carts;
    c.servers = st.servers;
    c.in_s = st.in_time_s;
    c.out_s = st.out_time_s;
    double edge_m = o.spur_length_m;
    c.speed_mps = s.carts.max_speed_mps;
    if (s.view == network::View::kLink) {
      const std::string& link = st.kind == network::StationKind::kLoading ? st.source_link : st.link;
      const network::Track& t = s.tracks[s.TrackIndex(link)];
      edge_m = t.length_m;
      c.speed_mps = s.TrackSpeedMps(t);
    }
    auto same = std::find_if(chains.begin(), chains.end(), [&](const Chain& k) {
      return k.capacity == c.capacity && k.servers == c.servers && std::abs(k.in_s - c.in_s) <= kSame &&
             std::abs(k.out_s - c.out_s) <= kSame && std::abs(k.Length('m') - edge_m) <= kSame &&
             std::abs(k.speed_mps - c.speed_mps) <= kSame;
    });
    if (same != chains.end()) {
      same->members.push_back(i);
      continue;
    }
    c.carts = std::min(c.capacity, o.counted_carts + o.skip_first);
    if (c.carts < 3) {
      throw core::RuntimeError(
          fmt::format("calibrate: station '{}' holds {} carts; its rates are measured over at least 3", st.id,
                      c.capacity));
    }
    c.skip = std::min(o.skip_first, c.carts - 3);
    c.id = fmt::format("s{}", first + chains.size());
    c.edges = {{'f', c.carts * space_m + 20.0}, {'m', edge_m}};
    if (s.view == network::View::kNode) c.edges.push_back({'o', o.spur_length_m});
    c.edges.push_back({'x', kExitM});
    c.area_start_m = std::max(0.0, edge_m - 10.0);  // ExportOptions::parking_length_m
    c.area_end_m = edge_m;
    c.members = {i};
    chains.push_back(c);
  }
  return chains;
}

std::string NodesXml(const std::vector<Chain>& chains) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nodes>\n";
  for (const Chain& c : chains) {
    double x = 0.0;
    for (std::size_t k = 0; k <= c.edges.size(); ++k) {
      xml += fmt::format("    <node id=\"{}_n{}\" x=\"{:.3f}\" y=\"{:.3f}\" type=\"priority\"/>\n", c.id, k,
                         x, c.y_m);
      if (k < c.edges.size()) x += c.edges[k].second;
    }
  }
  return xml + "</nodes>\n";
}

std::string EdgesXml(const std::vector<Chain>& chains, const IdentificationOptions& o) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<edges>\n";
  for (const Chain& c : chains) {
    for (std::size_t k = 0; k < c.edges.size(); ++k) {
      xml += fmt::format(
          "    <edge id=\"{}\" from=\"{}_n{}\" to=\"{}_n{}\" numLanes=\"1\" length=\"{}\" speed=\"{}\" "
          "width=\"{}\" spreadType=\"center\"/>\n",
          c.Edge(c.edges[k].first), c.id, k, c.id, k + 1, c.edges[k].second, c.speed_mps, o.lane_width_m);
    }
  }
  return xml + "</edges>\n";
}

std::string ConnectionsXml(const std::vector<Chain>& chains) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<connections>\n";
  for (const Chain& c : chains) {
    for (std::size_t k = 0; k + 1 < c.edges.size(); ++k) {
      xml += fmt::format("    <connection from=\"{}\" to=\"{}\" fromLane=\"0\" toLane=\"0\"/>\n",
                         c.Edge(c.edges[k].first), c.Edge(c.edges[k + 1].first));
    }
    xml += fmt::format("    <connection from=\"{}\"/>\n", c.Edge('x'));
  }
  return xml + "</connections>\n";
}

// Every cart wants to depart at t = 0 at the feeder's start; SUMO inserts them one by one as there is room.
// A track's leader holds at the track's end until the release; a station's carts park in its area.
std::string RoutesXml(const std::vector<Chain>& chains, double release_s) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<routes>\n";
  for (const Chain& c : chains) {
    std::string edges;
    for (const auto& [suffix, length] : c.edges) edges += (edges.empty() ? "" : " ") + c.Edge(suffix);
    xml += fmt::format("    <route id=\"r_{}\" edges=\"{}\"/>\n", c.id, edges);
  }
  for (const Chain& c : chains) {
    for (int k = 0; k < c.carts; ++k) {
      xml += fmt::format(
          "    <vehicle id=\"{}\" type=\"dcv\" route=\"r_{}\" depart=\"0\" departLane=\"0\" "
          "departPos=\"base\" "
          "departSpeed=\"max\"",
          CartId(c, k), c.id);
      if (c.station) {
        xml += fmt::format(
            ">\n        <stop parkingArea=\"pa_{}\" parking=\"true\" duration=\"{}\"/>\n    "
            "</vehicle>\n",
            c.id, kNeverS);
      } else if (k == 0) {
        xml += fmt::format(">\n        <stop lane=\"{}_0\" endPos=\"{}\" until=\"{}\"/>\n    </vehicle>\n",
                           c.Edge('m'), c.Length('m') - kHoldBackM, release_s);
      } else {
        xml += "/>\n";
      }
    }
  }
  return xml + "</routes>\n";
}

std::string AdditionalXml(const std::vector<Chain>& chains) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<additional>\n";
  for (const Chain& c : chains) {
    xml += fmt::format(
        "    <inductionLoop id=\"loop_{0}\" lane=\"{1}_0\" pos=\"{2}\" period=\"1e6\" file=\"NUL\"/>\n", c.id,
        c.Edge('x'), kLoopPositionM);
    if (c.station) {
      xml += fmt::format(
          "    <parkingArea id=\"pa_{}\" lane=\"{}_0\" startPos=\"{}\" endPos=\"{}\" roadsideCapacity=\"{}\" "
          "friendlyPos=\"true\"/>\n",
          c.id, c.Edge('m'), c.area_start_m, c.area_end_m, c.capacity);
    }
  }
  return xml + "</additional>\n";
}

// One experiment's files next to its network (<base>.net.xml): routes, additional, a .sumocfg whose route
// files start with the export's (it defines the cart's vType "dcv"); then its session.
struct RunFiles {
  std::string base, name, routes_xml, additional_xml;
};

SumoSession StartRun(const RunFiles& f, const network::Scenario& s, const ExportResult& exported,
                     const IdentificationOptions& o) {
  core::WriteFileAtomically(f.base + ".rou.xml", f.routes_xml);
  core::WriteFileAtomically(f.base + ".add.xml", f.additional_xml);
  core::WriteFileAtomically(
      f.base + ".sumocfg",
      internal::SumoConfigXml(
          f.name, std::filesystem::absolute(exported.routes_path).string() + "," + f.name + ".rou.xml",
          s.sumo.step_s));
  SumoSessionOptions so;
  so.config_path = f.base + ".sumocfg";
  so.seed = o.seed;
  so.sumo_home = o.sumo_home;
  return SumoSession::Start(so);
}

// Steady rate over sorted event times after the first `skip`, at most `counted` of them: (n − 1) / span.
double SteadyRate(std::vector<double> times, int skip, int counted, const std::string& what) {
  std::sort(times.begin(), times.end());
  if (static_cast<int>(times.size()) > skip) times.erase(times.begin(), times.begin() + skip);
  if (static_cast<int>(times.size()) > counted) times.resize(counted);
  if (times.size() < 3 || times.back() - times.front() <= 0.0) {
    throw core::RuntimeError(
        fmt::format("calibrate: only {} events of {} after the first {}; too few to measure a rate",
                    times.size(), what, skip));
  }
  return (times.size() - 1) / (times.back() - times.front());
}

// What one chain measured.
struct ChainResult {
  std::vector<double> exits_s;  // loop entries past the measured edge, carts after the leader
  int jam_carts = 0;
  double jam_spacing_m = 0.0;
  std::vector<double> parked_s;  // station: when each cart parked (cart order)
  std::vector<double> in_done_s;
  bool released = false;
};

// A station's release, as the SUMO plant does it (docs/sumo-plant.md, "Station logic"): each parked cart is
// handled for the out-time on one of `servers` servers, the one farthest along the area first; handled carts
// leave in the order their handling ended, at most `servers` still on the station edge at once.
class StationRelease {
 public:
  explicit StationRelease(const Chain& c) : c_(c), started_(c.carts, false), resumed_(c.carts, false) {}

  void Step(double now_s) {
    std::erase_if(handling_, [&](const std::pair<double, int>& h) {
      if (h.first > now_s + kSame) return false;
      ready_.push_back(h.second);
      return true;
    });
    while (static_cast<int>(handling_.size()) < c_.servers) {
      const int next = FarthestWaiting();
      if (next < 0) break;
      started_[next] = true;
      if (c_.out_s <= 0.0) {
        ready_.push_back(next);
      } else {
        handling_.push_back({now_s + c_.out_s, next});
      }
    }
    int leaving = 0;
    for (int k = 0; k < c_.carts; ++k) {
      if (!resumed_[k] || gone_.count(k)) continue;
      const std::string road = Must("road", [&] { return libsumo::Vehicle::getRoadID(CartId(c_, k)); });
      if (road == c_.Edge('m')) {
        ++leaving;
      } else {
        gone_.insert(k);
      }
    }
    while (leaving < c_.servers && !ready_.empty()) {
      const int k = ready_.front();
      ready_.erase(ready_.begin());
      Must("resume", [&] { libsumo::Vehicle::resume(CartId(c_, k)); });
      resumed_[k] = true;
      ++leaving;
    }
  }

 private:
  int FarthestWaiting() const {
    int best = -1;
    double best_m = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < c_.carts; ++k) {
      if (started_[k]) continue;
      // A parked cart is off its lane (no lane position); the chain runs along x.
      const double pos = Must("position", [&] { return libsumo::Vehicle::getPosition(CartId(c_, k)).x; });
      if (pos > best_m + kSame) best = k, best_m = pos;
    }
    return best;
  }

  const Chain& c_;
  std::vector<bool> started_, resumed_;
  std::vector<std::pair<double, int>> handling_;  // (done s, cart)
  std::vector<int> ready_;
  std::set<int> gone_;
};

// In-handling: first come first served on `servers` servers, each cart for the in-time from when it parked.
std::vector<double> InHandlingDone(std::vector<double> parked_s, int servers, double in_s) {
  std::sort(parked_s.begin(), parked_s.end());
  std::vector<double> free_at(servers, 0.0), done;
  for (double t : parked_s) {
    auto server = std::min_element(free_at.begin(), free_at.end());
    *server = std::max(*server, t) + in_s;
    done.push_back(*server);
  }
  return done;
}

void MeasureJam(const Chain& c, ChainResult* r) {
  const std::string lane = c.Edge('m') + "_0";
  const auto ids = Must("lane vehicles", [&] { return libsumo::Lane::getLastStepVehicleIDs(lane); });
  std::vector<double> fronts;
  for (const std::string& id : ids) {
    const double speed = Must("speed", [&] { return libsumo::Vehicle::getSpeed(id); });
    if (speed >= kHaltingMps) {
      throw core::RuntimeError(
          fmt::format("calibrate: at the release cart '{}' still moves on track chain '{}' ({} m/s); the jam "
                      "did not form",
                      id, c.id, speed));
    }
    fronts.push_back(Must("position", [&] { return libsumo::Vehicle::getLanePosition(id); }));
  }
  std::sort(fronts.begin(), fronts.end());
  r->jam_carts = static_cast<int>(fronts.size());
  if (fronts.size() >= 2) r->jam_spacing_m = (fronts.back() - fronts.front()) / (fronts.size() - 1);
}

struct LabRun {
  double release_s = 0.0;
  double end_s = 0.0;
};

LabRun PlanLab(const std::vector<Chain>& chains, const network::Scenario& s) {
  const double space_m = s.carts.SpaceM();
  LabRun run;
  double fill_s = 0.0, drain_s = 0.0;
  for (const Chain& c : chains) {
    double length = 0.0;
    for (const auto& [suffix, l] : c.edges) length += l;
    fill_s = std::max(fill_s, c.carts * (space_m / c.speed_mps + 1.0) + length / c.speed_mps + 10.0);
    const double handle_s = (c.in_s + c.out_s) / std::max(1, c.servers) + 3.0;
    drain_s =
        std::max(drain_s, c.carts * (2.0 * space_m / c.speed_mps + 2.0 + handle_s) + length / c.speed_mps);
  }
  run.release_s = std::ceil(fill_s);
  run.end_s = run.release_s + drain_s + 60.0;
  return run;
}

}  // namespace

std::string IdentificationOptions::Validate() const {
  if (work_dir.empty()) return "work_dir must be given";
  if (counted_carts < 3) return fmt::format("counted_carts {} must be >= 3", counted_carts);
  if (skip_first < 0) return fmt::format("skip_first {} must be >= 0", skip_first);
  if (!(lane_width_m > 0)) return fmt::format("lane_width_m {} must be > 0", lane_width_m);
  if (!(spur_length_m > 0)) return fmt::format("spur_length_m {} must be > 0", spur_length_m);
  if (!(merge_warmup_s >= 0)) return fmt::format("merge_warmup_s {} must be >= 0", merge_warmup_s);
  if (!(merge_window_s > 0)) return fmt::format("merge_window_s {} must be > 0", merge_window_s);
  return "";
}

Identification IdentifyTracksAndStations(const network::Scenario& s, const ExportResult& exported,
                                         const IdentificationOptions& o) {
  if (const std::string problem = o.Validate(); !problem.empty()) {
    throw core::InputError("identification options", problem);
  }
  if (s.view == network::View::kVertical) {
    throw core::InputError(s.source_path, "calibrate needs the node or link view; this is the vertical view");
  }
  std::filesystem::create_directories(o.work_dir);
  std::vector<Chain> chains = TrackChains(s, o);
  const int tracks = static_cast<int>(chains.size());
  for (Chain& c : StationChains(s, o, 0)) chains.push_back(std::move(c));
  for (std::size_t i = 0; i < chains.size(); ++i) chains[i].y_m = kChainSpacingM * i;
  const LabRun plan = PlanLab(chains, s);

  const std::string base = (std::filesystem::path(o.work_dir) / kLab).string();
  core::WriteFileAtomically(base + ".nod.xml", NodesXml(chains));
  core::WriteFileAtomically(base + ".edg.xml", EdgesXml(chains, o));
  core::WriteFileAtomically(base + ".con.xml", ConnectionsXml(chains));
  internal::RunNetconvert({base + ".nod.xml", base + ".edg.xml", base + ".con.xml", base + ".net.xml",
                           base + ".netconvert.log", true, o.netconvert_path, o.sumo_home},
                          "calibrate: ");
  SumoSession session =
      StartRun({base, kLab, RoutesXml(chains, plan.release_s), AdditionalXml(chains)}, s, exported, o);
  std::vector<ChainResult> results(chains.size());
  std::vector<StationRelease> releases;
  for (std::size_t i = tracks; i < chains.size(); ++i) {
    releases.emplace_back(chains[i]);
    results[i].parked_s.assign(chains[i].carts, -1.0);
  }
  bool jam_measured = false;
  auto done = [&] {
    for (std::size_t i = 0; i < chains.size(); ++i) {
      if (static_cast<int>(results[i].exits_s.size()) < chains[i].carts - (chains[i].station ? 0 : 1))
        return false;
    }
    return true;
  };
  while (session.time_s() < plan.end_s && !done()) {
    session.Step();
    const double now = session.time_s();
    const std::vector<std::string> ids = Must("vehicles", [] { return libsumo::Vehicle::getIDList(); });
    const std::set<std::string> present(ids.begin(), ids.end());
    if (!jam_measured && now >= plan.release_s - session.step_length_s() / 2) {
      for (int i = 0; i < tracks; ++i) MeasureJam(chains[i], &results[i]);
      jam_measured = true;
    }
    for (std::size_t i = 0; i < chains.size(); ++i) {
      const Chain& c = chains[i];
      ChainResult& r = results[i];
      for (const auto& d :
           Must("loop data", [&] { return libsumo::InductionLoop::getVehicleData("loop_" + c.id); })) {
        const int k = CartIndex(d.id);
        if (!c.station && k == 0) continue;
        if (std::find(r.exits_s.begin(), r.exits_s.end(), d.entryTime) == r.exits_s.end())
          r.exits_s.push_back(d.entryTime);
      }
      if (!c.station || r.released) {
        if (r.released) releases[i - tracks].Step(now);
        continue;
      }
      bool all_parked = true;
      for (int k = 0; k < c.carts; ++k) {
        if (r.parked_s[k] >= 0.0) continue;
        const std::string id = CartId(c, k);
        if (present.count(id) && Parked(id)) {
          r.parked_s[k] = now;
        } else {
          all_parked = false;
        }
      }
      r.released = all_parked;
    }
  }
  session.Close();

  Identification id;
  std::map<int, TrackMeasurement> by_track;
  for (int i = 0; i < tracks; ++i) {
    const Chain& c = chains[i];
    const double rate = SteadyRate(results[i].exits_s, c.skip, o.counted_carts, "track chain " + c.id);
    for (int t : c.members) {
      by_track[t] = {s.tracks[t].id, rate, results[i].jam_carts, results[i].jam_spacing_m,
                     std::min(o.counted_carts, static_cast<int>(results[i].exits_s.size()) - c.skip)};
    }
  }
  for (const std::string& t : network::CalibratedTracksOf(s))
    id.tracks.push_back(by_track.at(s.TrackIndex(t)));
  std::vector<StationMeasurement> stations(s.stations.size());
  for (std::size_t i = tracks; i < chains.size(); ++i) {
    const Chain& c = chains[i];
    const ChainResult& r = results[i];
    const double in_rate = SteadyRate(InHandlingDone(r.parked_s, c.servers, c.in_s), c.skip, c.carts,
                                      "station chain " + c.id + " parking");
    const double out_rate = SteadyRate(r.exits_s, c.skip, c.carts, "station chain " + c.id + " leaving");
    for (int st : c.members) stations[st] = {s.stations[st].id, in_rate, out_rate, c.carts - c.skip};
  }
  id.stations = std::move(stations);
  return id;
}

namespace {

// The edge most of a merge's inputs connect to (ties: the first in the export's order).
std::string MergeOutput(const network::MergeLayout& merge, const ExportResult& exported) {
  std::map<std::string, int> votes;
  for (const std::string& in : merge.inputs) {
    for (const ExportedConnection& c : exported.connections) {
      if (c.from_edge == in) ++votes[c.to_edge];
    }
  }
  std::string best;
  for (const ExportedEdge& e : exported.edges) {
    if (votes.count(e.id) && (best.empty() || votes[e.id] > votes[best])) best = e.id;
  }
  if (best.empty())
    throw core::RuntimeError(fmt::format("calibrate: merge '{}' has no output", merge.junction));
  return best;
}

std::string RouteTo(const std::string& in, const std::string& output, const ExportResult& exported) {
  for (const ExportedConnection& c : exported.connections) {
    if (c.from_edge == in && c.to_edge == output) return in + " " + output;
  }
  for (const ExportedConnection& c : exported.connections) {
    if (c.from_edge == in) return in + " " + c.to_edge;
  }
  return in;
}

double EdgeLength(const ExportResult& exported, const std::string& id) {
  for (const ExportedEdge& e : exported.edges) {
    if (e.id == id) return e.length_m;
  }
  throw core::RuntimeError(fmt::format("calibrate: '{}' is not an exported edge", id));
}

// What a merge experiment feeds into one input: nothing, a cart wanting to depart every SUMO step, or random
// arrivals of `rate` carts/s (SUMO's flow `probability`, drawn each step with the run's seed).
struct Feed {
  enum Kind { kOff, kSaturated, kRandom } kind = kOff;
  double rate_carts_per_s = 0.0;
};

// One run of a merge on the exported network: input i fed as feeds[i] says, all to `output`; a loop at each
// input's end counts the carts entering the junction during [warmup_s, warmup_s + window_s). The rates per
// input, in carts/s.
std::vector<double> FeedMerge(const network::Scenario& s, const network::MergeLayout& merge,
                              const std::string& output, const std::string& name,
                              const std::vector<Feed>& feeds, double window_s, const ExportResult& exported,
                              const IdentificationOptions& o) {
  const std::string base = (std::filesystem::path(o.work_dir) / name).string();
  std::filesystem::copy_file(exported.net_path, base + ".net.xml",
                             std::filesystem::copy_options::overwrite_existing);
  const double end_s = o.merge_warmup_s + window_s;
  std::string routes = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<routes>\n";
  std::string add = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<additional>\n";
  for (std::size_t i = 0; i < merge.inputs.size(); ++i) {
    const std::string& in = merge.inputs[i];
    if (feeds[i].kind != Feed::kOff) {
      routes +=
          fmt::format("    <route id=\"r{}\" edges=\"{}\"/>\n", i, XmlEscape(RouteTo(in, output, exported)));
      const std::string how = feeds[i].kind == Feed::kSaturated
                                  ? fmt::format("period=\"{}\"", s.sumo.step_s)
                                  : fmt::format("probability=\"{}\"", feeds[i].rate_carts_per_s);
      routes += fmt::format(
          "    <flow id=\"f{0}\" type=\"dcv\" route=\"r{0}\" begin=\"0\" end=\"{1}\" {2} "
          "departLane=\"0\" departPos=\"base\" departSpeed=\"max\"/>\n",
          i, end_s, how);
    }
    add += fmt::format(
        "    <inductionLoop id=\"loop{}\" lane=\"{}_0\" pos=\"{}\" period=\"1e6\" file=\"NUL\"/>\n", i,
        XmlEscape(in), std::max(0.0, EdgeLength(exported, in) - kHoldBackM));
  }
  SumoSession session =
      StartRun({base, name, routes + "</routes>\n", add + "</additional>\n"}, s, exported, o);
  std::vector<std::set<std::string>> counted(merge.inputs.size());
  while (session.time_s() < end_s - session.step_length_s() / 2) {
    session.Step();
    for (std::size_t i = 0; i < merge.inputs.size(); ++i) {
      for (const auto& d : Must("loop data", [&] {
             return libsumo::InductionLoop::getVehicleData(fmt::format("loop{}", i));
           })) {
        if (d.entryTime >= o.merge_warmup_s && d.entryTime < end_s) counted[i].insert(d.id);
      }
    }
  }
  session.Close();
  std::vector<double> rates;
  for (const std::set<std::string>& ids : counted) rates.push_back(ids.size() / window_s);
  return rates;
}

// docs/calibration.md, "Merges": the minor of a two-input merge whose other input took at least
// kMajorShare of it at saturation — alone (the major not fed), then with random major arrivals of q carts/s
// for each probe q; block_s is the least-squares slope of 1 − minor / alone against the major's flow over
// the probes where the minor still passes at least a tenth of alone (the first probe always).
constexpr double kMajorShare = 0.9;
constexpr double kProbeRates[] = {0.05, 0.1, 0.2, 0.4};  // carts/s on the major

std::optional<network::MergeYield> MeasureYield(const network::Scenario& s, const network::MergeLayout& merge,
                                                const MergeMeasurement& saturated, int index,
                                                const ExportResult& exported,
                                                const IdentificationOptions& o) {
  if (merge.inputs.size() != 2 || !(saturated.capacity_carts_per_s > 0.0)) return std::nullopt;
  int major = -1;
  for (int i = 0; i < 2; ++i) {
    if (saturated.inputs[i].carts_per_s >= kMajorShare * saturated.capacity_carts_per_s) major = i;
  }
  if (major < 0) return std::nullopt;
  const int minor = 1 - major;
  const double window = 4.0 * o.merge_window_s;  // the slowest probe sends a cart every 20 s on average
  std::vector<Feed> feeds(2);
  feeds[minor].kind = Feed::kSaturated;
  network::MergeYield y;
  y.minor = merge.inputs[minor];
  y.major = merge.inputs[major];
  y.alone_carts_per_s = FeedMerge(s, merge, saturated.output, fmt::format("merge{}-alone", index), feeds,
                                  window, exported, o)[minor];
  if (!(y.alone_carts_per_s > 0.0)) return std::nullopt;
  double xy = 0.0, xx = 0.0;
  for (std::size_t k = 0; k < std::size(kProbeRates); ++k) {
    feeds[major] = {Feed::kRandom, kProbeRates[k]};
    const std::vector<double> rates = FeedMerge(
        s, merge, saturated.output, fmt::format("merge{}-probe{}", index, k), feeds, window, exported, o);
    y.probes.push_back({rates[major], rates[minor]});
    const double lost = 1.0 - rates[minor] / y.alone_carts_per_s;
    if (k == 0 || rates[minor] >= 0.1 * y.alone_carts_per_s) {
      xy += rates[major] * lost;
      xx += rates[major] * rates[major];
    }
  }
  y.block_s = xx > 0.0 ? std::max(0.0, xy / xx) : 0.0;
  return y;
}

// Every input fed as fast as SUMO inserts carts (one wanting to depart every SUMO step), all to one output,
// on the exported network; a loop at each input's end counts the carts entering the junction.
MergeMeasurement MeasureMerge(const network::Scenario& s, const network::MergeLayout& merge, int index,
                              const ExportResult& exported, const IdentificationOptions& o) {
  MergeMeasurement m;
  m.junction = merge.junction;
  m.output = MergeOutput(merge, exported);
  const std::vector<double> rates = FeedMerge(s, merge, m.output, fmt::format("merge{}", index),
                                              std::vector<Feed>(merge.inputs.size(), {Feed::kSaturated, 0.0}),
                                              o.merge_window_s, exported, o);
  for (std::size_t i = 0; i < merge.inputs.size(); ++i) {
    m.inputs.push_back({merge.inputs[i], rates[i]});
    m.capacity_carts_per_s += rates[i];
  }
  m.yield = MeasureYield(s, merge, m, index, exported, o);
  return m;
}

}  // namespace

Identification Identify(const network::Scenario& scenario, const ExportResult& exported,
                        const IdentificationOptions& options) {
  Identification id = IdentifyTracksAndStations(scenario, exported, options);
  const std::vector<network::MergeLayout> merges = network::MergesOf(scenario);
  for (std::size_t k = 0; k < merges.size(); ++k) {
    id.merges.push_back(MeasureMerge(scenario, merges[k], static_cast<int>(k), exported, options));
  }
  return id;
}

network::Calibration CalibrationFrom(const network::Scenario& scenario, const Identification& measured,
                                     int seed) {
  network::Calibration c;
  c.scenario_name = scenario.name;
  c.layout_sha256 = network::LayoutSha256(scenario);
  c.seed = seed;
  for (const StationMeasurement& st : measured.stations)
    c.stations.push_back({st.station_id, st.in_rate_carts_per_s, st.out_rate_carts_per_s});
  for (const TrackMeasurement& t : measured.tracks)
    c.tracks.push_back({t.track_id, t.saturation_flow_carts_per_s, t.capacity_carts, t.jam_spacing_m});
  for (const MergeMeasurement& m : measured.merges) {
    network::MergeCalibration merge{m.junction, m.capacity_carts_per_s, {}, std::nullopt};
    for (const MergeInputMeasurement& in : m.inputs) merge.inputs.push_back({in.link, in.carts_per_s});
    merge.yield = m.yield;
    c.merges.push_back(std::move(merge));
  }
  return c;
}

}  // namespace bagflow::sumo_bridge
