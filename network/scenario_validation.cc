// The rules of docs/scenario-format.md, checked on a parsed scenario. Each failure names the file, the entry,
// the value and the rule: "scenarios/x.yaml: track 'T12': to-junction 'J99' is not defined".
#include <cmath>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::network {
namespace {

using core::FormatNumber;

class Checker {
 public:
  explicit Checker(const Scenario& s) : s_(s) {}

  [[noreturn]] void Fail(const std::string& detail) const { throw core::InputError(s_.source_path, detail); }

  void Positive(double value, const std::string& entry, const char* unit) const {
    if (!(value > 0.0) || !std::isfinite(value)) {
      Fail(fmt::format("{} {}{} must be > 0", entry, FormatNumber(value), unit));
    }
  }
  void NonNegative(double value, const std::string& entry, const char* unit) const {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      Fail(fmt::format("{} {}{} must be >= 0", entry, FormatNumber(value), unit));
    }
  }

  void ValidateSumoOutputs() const {
    std::set<std::string> seen;
    for (const std::string& o : s_.sumo.outputs) {
      if (o != "tripinfo" && o != "fcd" && o != "summary" && o != "stops" && o != "detectors") {
        Fail(
            fmt::format("sumo: outputs: '{}' is not a SUMO output; expected tripinfo, fcd, summary, stops "
                        "or detectors",
                        o));
      }
      if (!seen.insert(o).second) Fail(fmt::format("sumo: outputs: '{}' is given twice", o));
    }
  }

  void Run() {
    Basics();
    Layout();
    Stations();
    Carts();
    Demand();
    Sections();
    Connectivity();
  }

 private:
  void Basics() const {
    Positive(s_.time.dt_s, "time: dt_s", " s");
    Positive(s_.time.duration_s, "time: duration_s", " s");
    Positive(s_.sumo.step_s, "sumo: step_s", " s");
    Positive(s_.sumo.tau_s, "sumo: tau_s", " s");
    if (s_.sumo.step_s > s_.sumo.tau_s + 1e-12) {
      Fail(fmt::format("sumo: step_s {} s must not exceed tau_s {} s", FormatNumber(s_.sumo.step_s),
                       FormatNumber(s_.sumo.tau_s)));
    }
    ValidateSumoOutputs();
    if (s_.sumo.sigma < 0.0 || s_.sumo.sigma > 1.0) {
      Fail(fmt::format("sumo: sigma {} must be in [0, 1]", FormatNumber(s_.sumo.sigma)));
    }
  }

  template <typename T>
  void Unique(const std::vector<T>& items, const char* what) const {
    std::set<std::string> seen;
    for (const T& item : items) {
      if (item.id.empty()) Fail(fmt::format("a {} has an empty id", what));
      if (!seen.insert(item.id).second) Fail(fmt::format("{} id '{}' is defined twice", what, item.id));
    }
  }

  void Layout() const {
    Unique(s_.junctions, "junction");
    Unique(s_.tracks, "track");
    Unique(s_.stations, "station");
    if (s_.tracks.empty()) Fail("tracks: at least one track is required");
    for (const Track& t : s_.tracks) {
      const std::string entry = fmt::format("track '{}'", t.id);
      if (s_.JunctionIndex(t.from) < 0)
        Fail(fmt::format("{}: from-junction '{}' is not defined", entry, t.from));
      if (s_.JunctionIndex(t.to) < 0) Fail(fmt::format("{}: to-junction '{}' is not defined", entry, t.to));
      if (t.from == t.to)
        Fail(fmt::format("{}: from and to are both '{}'; a track joins two junctions", entry, t.to));
      Positive(t.length_m, entry + ": length_m", " m");
      if (t.speed_limit_mps) Positive(*t.speed_limit_mps, entry + ": speed_limit_mps", " m/s");
      if (t.capacity_carts < 1) {
        Fail(t.capacity_given
                 ? fmt::format("{}: capacity_carts {} must be >= 1", entry, t.capacity_carts)
                 : fmt::format("{}: length {} m holds no cart of {} m (length + gap); capacity must be >= 1",
                               entry, FormatNumber(t.length_m), FormatNumber(s_.carts.SpaceM())));
      }
      if (s_.view != View::kLink && !t.successors.empty()) {
        Fail(fmt::format("{}: successors are given only in the link view (this scenario is the {} view)",
                         entry, ToString(s_.view)));
      }
      for (const std::string& p : t.successors) {
        if (s_.TrackIndex(p) < 0) Fail(fmt::format("{}: successor '{}' is not a track", entry, p));
        if (p == t.id) Fail(fmt::format("{}: lists itself as a successor", entry));
      }
    }
  }

  void StationLink(const Station& st, const std::string& entry, const char* key,
                   const std::string& id) const {
    if (id.empty()) Fail(fmt::format("{}: {} is required in the link view", entry, key));
    if (s_.TrackIndex(id) < 0) Fail(fmt::format("{}: {} '{}' is not a track", entry, key, id));
  }

  void Stations() const {
    for (const Station& st : s_.stations) {
      const std::string entry = fmt::format("station '{}'", st.id);
      if (s_.view == View::kLink) {
        if (st.kind == StationKind::kLoading) {
          StationLink(st, entry, "origin_link", st.origin_link);
          StationLink(st, entry, "source_link", st.source_link);
        } else {
          StationLink(st, entry, "link", st.link);
        }
      } else {
        if (st.junction.empty())
          Fail(fmt::format("{}: junction is required in the {} view", entry, ToString(s_.view)));
        if (s_.JunctionIndex(st.junction) < 0) {
          Fail(fmt::format("{}: junction '{}' is not defined", entry, st.junction));
        }
        if (s_.view == View::kNode && s_.JunctionIndex(st.id) >= 0) {
          Fail(fmt::format("{}: the id is also a junction's; in the node view a station is a node of its own",
                           entry));
        }
      }
      if (s_.view != View::kVertical && st.capacity_carts < 1) {
        Fail(fmt::format("{}: capacity_carts {} must be >= 1", entry, st.capacity_carts));
      }
      NonNegative(st.in_time_s, entry + ": in time", " s");
      NonNegative(st.out_time_s, entry + ": out time", " s");
      if (st.servers < 1) Fail(fmt::format("{}: servers {} must be >= 1", entry, st.servers));
      if (st.window && st.kind != StationKind::kUnloading) {
        Fail(fmt::format("{}: window_s is for unloading stations only (this one is {})", entry,
                         ToString(st.kind)));
      }
      if (st.window) {
        NonNegative(st.window->open_s, entry + ": window open", " s");
        if (!(st.window->open_s < st.window->close_s)) {
          Fail(fmt::format("{}: window [{}, {}) s must open before it closes", entry,
                           FormatNumber(st.window->open_s), FormatNumber(st.window->close_s)));
        }
      }
    }
    if (s_.StationsOfKind(StationKind::kLoading).empty())
      Fail("stations: at least one loading station is required");
    if (s_.StationsOfKind(StationKind::kUnloading).empty())
      Fail("stations: at least one unloading station is required");
  }

  void Carts() const {
    const network::Carts& c = s_.carts;
    Positive(c.length_m, "carts: length_m", " m");
    NonNegative(c.gap_m, "carts: gap_m", " m");
    Positive(c.max_speed_mps, "carts: max_speed_mps", " m/s");
    Positive(c.accel_mps2, "carts: accel_mps2", " m/s²");
    Positive(c.decel_mps2, "carts: decel_mps2", " m/s²");
    if (c.emergency_decel_mps2 < c.decel_mps2) {
      Fail(fmt::format("carts: emergency_decel_mps2 {} must be >= decel_mps2 {}",
                       FormatNumber(c.emergency_decel_mps2), FormatNumber(c.decel_mps2)));
    }
    if (c.fleet < 0) Fail(fmt::format("carts: fleet {} must be >= 0", c.fleet));
    int total = 0;
    for (const auto& [id, n] : c.initial_by_station) {
      const int s = s_.StationIndex(id);
      if (s < 0) Fail(fmt::format("carts: initial: station '{}' is not defined", id));
      if (n < 0) Fail(fmt::format("carts: initial: station '{}': {} carts must be >= 0", id, n));
      if (s_.view != View::kVertical && n > s_.stations[s].capacity_carts) {
        Fail(fmt::format("carts: initial: station '{}': {} carts exceed its capacity {}", id, n,
                         s_.stations[s].capacity_carts));
      }
      total += n;
    }
    if (s_.view != View::kVertical && total != c.fleet) {
      Fail(fmt::format("carts: initial carts sum to {}, but the fleet is {}; every cart starts in a stack",
                       total, c.fleet));
    }
  }

  void OdPair(const std::string& entry, const std::string& o, const std::string& d) const {
    const int so = s_.StationIndex(o);
    const int sd = s_.StationIndex(d);
    if (so < 0 || s_.stations[so].kind != StationKind::kLoading) {
      Fail(fmt::format("{}: from '{}' is not a loading station", entry, o));
    }
    if (sd < 0 || s_.stations[sd].kind != StationKind::kUnloading) {
      Fail(fmt::format("{}: to '{}' is not an unloading station", entry, d));
    }
  }

  void Demand() const {
    for (const OdDemand& od : s_.demand.nominal) {
      const std::string entry = fmt::format("demand: rates {}→{}", od.origin, od.destination);
      OdPair(entry, od.origin, od.destination);
      for (const RateSegment& seg : od.segments) {
        NonNegative(seg.start_s, entry + ": start_s", " s");
        NonNegative(seg.bags_per_s, entry + ": rate", " bags/s");
        if (!(seg.start_s < seg.end_s)) {
          Fail(fmt::format("{}: segment [{}, {}) s must start before it ends", entry,
                           FormatNumber(seg.start_s), FormatNumber(seg.end_s)));
        }
      }
    }
    for (const ManifestBag& bag : s_.demand.manifest) {
      OdPair(fmt::format("demand: manifest '{}': bag '{}'", s_.demand.manifest_path, bag.id), bag.origin,
             bag.destination);
    }
    for (const InitialBags& b : s_.demand.initial_bags) {
      const std::string entry = fmt::format("demand: initial_bags {}→{}", b.origin, b.destination);
      OdPair(entry, b.origin, b.destination);
      NonNegative(b.bags, entry + ": bags", "");
    }
    for (const auto& [od, bound] : s_.demand.disturbance.bound_bags_per_s) {
      const std::string entry = fmt::format("demand: disturbance bound {}→{}", od.first, od.second);
      OdPair(entry, od.first, od.second);
      NonNegative(bound, entry, " bags/s");
    }
  }

  void Sections() const {
    const ControllerSpec& c = s_.controller;
    static const std::set<std::string> kControllers = {"static", "soa",    "sumo-reroute", "lp",
                                                       "ilp",    "nlp",    "vlp",          "two-level",
                                                       "mpc",    "tb-mpc", "tb-mpc-opt"};
    if (!kControllers.count(c.name)) Fail(fmt::format("controller: name '{}' is not a controller", c.name));
    if (c.horizon_steps < 1) Fail(fmt::format("controller: horizon_steps {} must be >= 1", c.horizon_steps));
    if (c.ilp_iterations < 1)
      Fail(fmt::format("controller: ilp_iterations {} must be >= 1", c.ilp_iterations));
    if (c.control_every_steps < 1) {
      Fail(fmt::format("controller: control_every_steps {} must be >= 1", c.control_every_steps));
    }
    if (c.mpc_every_steps < 1)
      Fail(fmt::format("controller: mpc_every_steps {} must be >= 1", c.mpc_every_steps));
    Positive(c.time_limit_s, "controller: time_limit_s", " s");
    Positive(c.u_max_carts_per_s, "controller: u_max", " carts/s");
    if (s_.plant.kind != "sumo" && s_.plant.kind != "flow") {
      Fail(fmt::format("plant: kind '{}' must be sumo or flow", s_.plant.kind));
    }
    NonNegative(s_.plant.gridlock_s, "plant: gridlock_s", " s");  // 0: never
    for (const FaultSpec& f : s_.faults) {
      const std::string entry = fmt::format("faults: {} on '{}'", ToString(f.kind), f.target);
      const bool on_track = f.kind == FaultKind::kTrackClosure || f.kind == FaultKind::kCapacityDrop;
      if (on_track && s_.TrackIndex(f.target) < 0) Fail(fmt::format("{}: target is not a track", entry));
      if (f.kind == FaultKind::kStationOutage && s_.StationIndex(f.target) < 0) {
        Fail(fmt::format("{}: target is not a station", entry));
      }
      if (f.kind == FaultKind::kDemandSurge && !f.target.empty() &&
          (s_.StationIndex(f.target) < 0 ||
           s_.stations[s_.StationIndex(f.target)].kind != StationKind::kLoading)) {
        Fail(fmt::format("{}: target must be a loading station, or empty for all demand", entry));
      }
      NonNegative(f.start_s, entry + ": start_s", " s");
      if (!(f.start_s < f.end_s)) {
        Fail(fmt::format("{}: [{}, {}) s must start before it ends", entry, FormatNumber(f.start_s),
                         FormatNumber(f.end_s)));
      }
      NonNegative(f.factor, entry + ": factor", "");
    }
  }

  // Reachability rules, on the derived graph.
  void Connectivity() const {
    const NetworkGraph g = NetworkGraph::Build(s_);
    auto reach = [&](const std::string& from, const std::string& to) {
      const int z = g.DestinationIndex(to);
      return z >= 0 && g.NominalStepsFromStation(s_.StationIndex(from), z) != kUnreachable;
    };
    for (const OdDemand& od : s_.demand.nominal) {
      if (!reach(od.origin, od.destination)) {
        Fail(fmt::format(
            "demand: rates {}→{}: unloading station '{}' cannot be reached from loading station '{}'",
            od.origin, od.destination, od.destination, od.origin));
      }
    }
    for (const ManifestBag& bag : s_.demand.manifest) {
      if (!reach(bag.origin, bag.destination)) {
        Fail(fmt::format("demand: manifest bag '{}': '{}' cannot be reached from '{}'", bag.id,
                         bag.destination, bag.origin));
      }
    }
    if (s_.view != View::kVertical) {
      for (int d : s_.StationsOfKind(StationKind::kUnloading)) {
        for (int o : s_.StationsOfKind(StationKind::kLoading)) {
          if (!reach(s_.stations[d].id, s_.stations[o].id)) {
            Fail(fmt::format(
                "station '{}': empty carts cannot return to loading station '{}' (directly or through "
                "the depot)",
                s_.stations[d].id, s_.stations[o].id));
          }
        }
      }
    }
    EveryPartOnAPath(g);
  }

  // Every junction (node and vertical views) or every track (link view) lies on some path of a trip: loading
  // → unloading for loaded carts, or (node and link views) unloading → loading for empty carts.
  void EveryPartOnAPath(const NetworkGraph& g) const {
    const int num_links = static_cast<int>(g.links().size());
    std::vector<bool> used(num_links, false);
    for (int z = 0; z < static_cast<int>(g.destinations().size()); ++z) {
      const CartClass c = g.destinations()[z].cart_class;
      const StationKind from_kind = c == CartClass::kLoaded ? StationKind::kLoading : StationKind::kUnloading;
      for (int st : s_.StationsOfKind(from_kind)) {
        for (int l : StartLinks(g, st, c)) MarkReachableOnPaths(g, l, z, c, &used);
      }
    }
    if (s_.view == View::kLink) {
      for (int l = 0; l < num_links; ++l) {
        if (!used[l]) {
          Fail(fmt::format(
              "track '{}' is on no path of a trip (loading → unloading for loaded carts, unloading → "
              "loading for empty ones)",
              g.links()[l].id));
        }
      }
      return;
    }
    for (int n = 0; n < static_cast<int>(g.nodes().size()); ++n) {
      if (g.nodes()[n].junction < 0 || g.nodes()[n].station >= 0) continue;
      bool touched = false;
      for (int l = 0; l < num_links; ++l) touched = touched || (used[l] && g.links()[l].to_node == n);
      if (!touched) {
        Fail(fmt::format("junction '{}' is on no path from a loading to an unloading station",
                         g.nodes()[n].id));
      }
    }
  }

  std::vector<int> StartLinks(const NetworkGraph& g, int station, CartClass c) const {
    std::vector<int> starts;
    for (int l = 0; l < static_cast<int>(g.links().size()); ++l) {
      const Link& link = g.links()[l];
      if (s_.view == View::kLink) {
        if (link.station == station && link.role == LinkRole::kOrigin && c == CartClass::kLoaded)
          starts.push_back(l);
        if (link.station == station && link.role == LinkRole::kDestination && c == CartClass::kEmpty) {
          for (int p : g.Successors(l, c)) starts.push_back(p);
        }
      } else {
        const int node = g.links()[l].from_node;
        if (g.nodes()[node].station == station) {
          for (int p : g.OutLinks(node, c)) {
            if (p == l) starts.push_back(l);
          }
        }
      }
    }
    return starts;
  }

  // Marks every link reachable from `start` (for class c) from which z can still be reached.
  void MarkReachableOnPaths(const NetworkGraph& g, int start, int z, CartClass c,
                            std::vector<bool>* used) const {
    std::vector<int> stack = {start};
    std::vector<bool> seen(g.links().size(), false);
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      if (seen[l] || !g.IsOnPathTo(l, z)) continue;
      seen[l] = true;
      (*used)[l] = true;
      for (int p : g.Successors(l, c)) stack.push_back(p);
    }
  }

  const Scenario& s_;
};

}  // namespace

void ValidateScenario(const Scenario& scenario) { Checker(scenario).Run(); }

}  // namespace bagflow::network
