// The rules of docs/scenario-format.md, checked on a parsed scenario. Each failure names the file, the entry,
// the value and the rule: "scenarios/x.yaml: track 'T12': to-junction 'J99' is not defined".
//
// Every rule a later stage relies on (the models, the plants, the controllers, the SUMO export) is checked
// here, so that a scenario that validates is never refused by a run. Numbers are checked against their
// bounds (scenario_bounds.h) first, and times against Δt in floating point, before the network graph turns
// them into integer step counts.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/network_graph.h"
#include "network/scenario_bounds.h"
#include "network/scenario_loader.h"

namespace bagflow::network {
namespace {

using core::FormatNumber;

// SUMO refuses ids holding these characters and reserves a leading ':' for its internal edges.
constexpr std::string_view kSumoForbiddenChars = " \t\n\r|\\'\";,<>&";
// The car-following models SUMO 1.15 loads from a vType's attributes alone (CC needs more attributes).
const std::set<std::string> kCarFollowingModels = {
    "Krauss", "KraussOrig1", "KraussPS", "KraussX", "PWagner2009", "BKerner", "IDM",     "IDMM",
    "EIDM",   "Wiedemann",   "W99",      "ACC",     "CACC",        "Rail",    "SmartSK", "Daniel1"};
// netconvert merges nodes closer than this (sumo_bridge/export.cc keeps the same distance).
constexpr double kSamePositionM = 1e-3;

bool HasControlChar(std::string_view text) {
  return std::any_of(text.begin(), text.end(), [](char c) { return (c >= 0 && c < 0x20) || c == 0x7f; });
}

class Checker {
 public:
  explicit Checker(const Scenario& s) : s_(s) {}

  [[noreturn]] void Fail(const std::string& detail) const { throw core::InputError(s_.source_path, detail); }

  // `entry value unit rule`, e.g. "time: dt_s 1e-10 s must be in [0.001, 3600] s".
  void Bounded(double value, const char* bound, const std::string& entry) const {
    const Bound& b = BoundOf(bound);
    if (const std::string rule = CheckBound(value, b); !rule.empty()) {
      Fail(fmt::format("{} {}{}{} {}", entry, FormatNumber(value), *b.unit != '\0' ? " " : "", b.unit, rule));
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
    Ids();
    CartPhysics();  // before the layout: a track's default capacity divides by the cart's length + gap
    Layout();
    Stations();
    Carts();
    Demand();
    Sections();
    Delays();
    Connectivity();
  }

 private:
  void Basics() const {
    Bounded(s_.time.dt_s, "time.dt_s", "time: dt_s");
    Bounded(s_.time.duration_s, "time.duration_s", "time: duration_s");
    // In floating point, before any step count becomes an int.
    const double run_steps = s_.time.duration_s / s_.time.dt_s;
    if (run_steps > kMaxRunSteps) {
      Fail(fmt::format("time: duration_s {} s is {} steps of dt_s {} s; a run holds at most {} steps",
                       FormatNumber(s_.time.duration_s), FormatNumber(run_steps), FormatNumber(s_.time.dt_s),
                       FormatNumber(kMaxRunSteps)));
    }
    Bounded(s_.sumo.step_s, "sumo.step_s", "sumo: step_s");
    Bounded(s_.sumo.tau_s, "sumo.tau_s", "sumo: tau_s");
    if (s_.sumo.step_s > s_.sumo.tau_s + 1e-12) {
      Fail(fmt::format("sumo: step_s {} s must not exceed tau_s {} s", FormatNumber(s_.sumo.step_s),
                       FormatNumber(s_.sumo.tau_s)));
    }
    ValidateSumoOutputs();
    Bounded(s_.sumo.sigma, "sumo.sigma", "sumo: sigma");
    if (!kCarFollowingModels.count(s_.sumo.car_following)) {
      Fail(fmt::format("sumo: car_following '{}' is not a SUMO car-following model; expected one of {}",
                       core::Shortened(s_.sumo.car_following), fmt::join(kCarFollowingModels, ", ")));
    }
  }

  // The name becomes file and directory names (runs/<name>-…, <name>.net.xml); ids become SUMO ids.
  void Ids() const {
    const std::string& name = s_.name;
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
        HasControlChar(name) || name.size() > kMaxIdChars) {
      Fail(
          fmt::format("name '{}': a scenario's name must be 1 to {} characters without '/' or control "
                      "characters, and not '.' or '..' (it names files and directories)",
                      core::Shortened(name), kMaxIdChars));
    }
    Unique(s_.junctions, "junction");
    Unique(s_.tracks, "track");
    Unique(s_.stations, "station");
  }

  template <typename T>
  void Unique(const std::vector<T>& items, const char* what) const {
    std::set<std::string> seen;
    for (const T& item : items) {
      if (item.id.empty()) Fail(fmt::format("a {} has an empty id", what));
      if (item.id.size() > kMaxIdChars) {
        Fail(fmt::format("{} id '{}' is {} characters long; an id holds at most {}", what,
                         core::Shortened(item.id), item.id.size(), kMaxIdChars));
      }
      if (item.id.find_first_of(kSumoForbiddenChars) != std::string::npos || HasControlChar(item.id) ||
          item.id.front() == ':') {
        Fail(
            fmt::format("{} id '{}' is not a valid SUMO id: no blanks, control characters or any of "
                        "|\\'\";,<>&, and no leading ':'",
                        what, item.id));
      }
      if (!seen.insert(item.id).second) Fail(fmt::format("{} id '{}' is defined twice", what, item.id));
    }
  }

  void Layout() const {
    if (s_.tracks.empty()) Fail("tracks: at least one track is required");
    for (const Junction& j : s_.junctions) {
      const std::string entry = fmt::format("junction '{}'", j.id);
      if (j.x_m) Bounded(*j.x_m, "junctions.x_m", entry + ": x_m");
      if (j.y_m) Bounded(*j.y_m, "junctions.y_m", entry + ": y_m");
    }
    if (s_.view != View::kVertical) DistinctPositions();
    for (const Track& t : s_.tracks) {
      const std::string entry = fmt::format("track '{}'", t.id);
      if (s_.JunctionIndex(t.from) < 0)
        Fail(fmt::format("{}: from-junction '{}' is not defined", entry, t.from));
      if (s_.JunctionIndex(t.to) < 0) Fail(fmt::format("{}: to-junction '{}' is not defined", entry, t.to));
      if (t.from == t.to)
        Fail(fmt::format("{}: from and to are both '{}'; a track joins two junctions", entry, t.to));
      Bounded(t.length_m, "tracks.length_m", entry + ": length_m");
      if (t.speed_limit_mps)
        Bounded(*t.speed_limit_mps, "tracks.speed_limit_mps", entry + ": speed_limit_mps");
      if (t.capacity_given) {
        Bounded(t.capacity_carts, "tracks.capacity_carts", entry + ": capacity_carts");
      } else {
        DefaultCapacity(t, entry);
      }
      if (s_.view != View::kLink && !t.successors.empty()) {
        Fail(fmt::format("{}: successors are given only in the link view (this scenario is the {} view)",
                         entry, ToString(s_.view)));
      }
      for (const std::string& p : t.successors) {
        if (s_.TrackIndex(p) < 0) Fail(fmt::format("{}: successor '{}' is not a track", entry, p));
        if (p == t.id) Fail(fmt::format("{}: lists itself as a successor", entry));
        // SUMO connects edges only where they meet, and the flow plant must run what SUMO runs.
        const Track& next = s_.tracks[s_.TrackIndex(p)];
        if (next.from != t.to) {
          Fail(
              fmt::format("{}: ends at junction '{}' but its successor '{}' starts at '{}'; a successor "
                          "starts where its track ends",
                          entry, t.to, p, next.from));
        }
      }
    }
  }

  // ⌊length / (cart length + gap)⌋, computed in floating point (the loader leaves it 0 when it does not fit
  // an int).
  void DefaultCapacity(const Track& t, const std::string& entry) const {
    const double space = s_.carts.SpaceM();
    const double exact = space > 0.0 ? t.length_m / space : 0.0;
    const Bound& b = BoundOf("tracks.capacity_carts");
    if (!(exact >= b.min - 1e-9)) {
      Fail(fmt::format("{}: length {} m holds no cart of {} m (length + gap); capacity must be >= 1", entry,
                       FormatNumber(t.length_m), FormatNumber(space)));
    }
    if (exact > b.max + 1) {
      Fail(
          fmt::format("{}: length {} m holds {} carts of {} m (length + gap); give capacity_carts (at most "
                      "{})",
                      entry, FormatNumber(t.length_m), FormatNumber(std::floor(exact)), FormatNumber(space),
                      FormatNumber(b.max)));
    }
  }

  // Given positions at least 1 mm apart: netconvert would merge the nodes (node and link views).
  void DistinctPositions() const {
    std::vector<const Junction*> placed;
    for (const Junction& j : s_.junctions) {
      if (j.x_m && j.y_m) placed.push_back(&j);
    }
    std::sort(placed.begin(), placed.end(),
              [](const Junction* a, const Junction* b) { return *a->x_m < *b->x_m; });
    for (std::size_t a = 0; a < placed.size(); ++a) {
      for (std::size_t b = a + 1; b < placed.size() && *placed[b]->x_m - *placed[a]->x_m < kSamePositionM;
           ++b) {
        if (std::hypot(*placed[a]->x_m - *placed[b]->x_m, *placed[a]->y_m - *placed[b]->y_m) <
            kSamePositionM) {
          Fail(fmt::format(
              "junctions '{}' and '{}' are both at ({}, {}): SUMO needs distinct node positions, "
              "at least 1 mm apart (netconvert would merge them)",
              placed[a]->id, placed[b]->id, FormatNumber(*placed[a]->x_m), FormatNumber(*placed[a]->y_m)));
        }
      }
    }
  }

  void StationLink(const Station& st, const std::string& entry, const char* key,
                   const std::string& id) const {
    if (id.empty()) Fail(fmt::format("{}: {} is required in the link view", entry, key));
    if (s_.TrackIndex(id) < 0) Fail(fmt::format("{}: {} '{}' is not a track", entry, key, id));
  }

  void Stations() const {
    std::map<std::string, std::string> role_of_track;  // link view: a track has at most one station role
    for (const Station& st : s_.stations) {
      const std::string entry = fmt::format("station '{}'", st.id);
      if (s_.view == View::kLink) {
        auto role = [&](const char* key, const std::string& id) {
          StationLink(st, entry, key, id);
          const std::string what = fmt::format("{} of station '{}'", key, st.id);
          const auto [it, inserted] = role_of_track.emplace(id, what);
          if (!inserted) {
            Fail(fmt::format(
                "{}: track '{}' is both the {} and the {}; every station link is a link of its own", entry,
                id, it->second, what));
          }
        };
        if (st.kind == StationKind::kLoading) {
          role("origin_link", st.origin_link);
          role("source_link", st.source_link);
        } else {
          role("link", st.link);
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
        for (const char* spur : {".in", ".out"}) {  // the node view's virtual links (and SUMO's spurs)
          if (s_.view == View::kNode && s_.TrackIndex(st.id + spur) >= 0) {
            Fail(fmt::format("{}: track '{}{}' has the name of the station's own {} link", entry, st.id, spur,
                             spur + 1));
          }
        }
      }
      if (s_.view != View::kVertical) {
        Bounded(st.capacity_carts, "stations.capacity_carts", entry + ": capacity_carts");
      }
      Bounded(st.in_time_s, "stations.time_s", entry + ": in time");
      Bounded(st.out_time_s, "stations.time_s", entry + ": out time");
      Bounded(st.servers, "stations.servers", entry + ": servers");
      if (st.window && st.kind != StationKind::kUnloading) {
        Fail(fmt::format("{}: window_s is for unloading stations only (this one is {})", entry,
                         ToString(st.kind)));
      }
      if (st.window) {
        Bounded(st.window->open_s, "stations.window_s", entry + ": window open");
        Bounded(st.window->close_s, "stations.window_s", entry + ": window close");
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

  void CartPhysics() const {
    const network::Carts& c = s_.carts;
    Bounded(c.length_m, "carts.length_m", "carts: length_m");
    Bounded(c.gap_m, "carts.gap_m", "carts: gap_m");
    Bounded(c.max_speed_mps, "carts.max_speed_mps", "carts: max_speed_mps");
    Bounded(c.accel_mps2, "carts.accel_mps2", "carts: accel_mps2");
    Bounded(c.decel_mps2, "carts.decel_mps2", "carts: decel_mps2");
    Bounded(c.emergency_decel_mps2, "carts.emergency_decel_mps2", "carts: emergency_decel_mps2");
    if (c.emergency_decel_mps2 < c.decel_mps2) {
      Fail(fmt::format("carts: emergency_decel_mps2 {} must be >= decel_mps2 {}",
                       FormatNumber(c.emergency_decel_mps2), FormatNumber(c.decel_mps2)));
    }
  }

  void Carts() const {
    const network::Carts& c = s_.carts;
    Bounded(c.fleet, "carts.fleet", "carts: fleet");
    double total = 0;
    for (const auto& [id, n] : c.initial_by_station) {
      const int s = s_.StationIndex(id);
      if (s < 0) Fail(fmt::format("carts: initial: station '{}' is not defined", core::Shortened(id)));
      if (n < 0) Fail(fmt::format("carts: initial: station '{}': {} carts must be >= 0", id, n));
      if (s_.view != View::kVertical && n > s_.stations[s].capacity_carts) {
        Fail(fmt::format("carts: initial: station '{}': {} carts exceed its capacity {}", id, n,
                         s_.stations[s].capacity_carts));
      }
      total += n;
    }
    if (s_.view != View::kVertical && total != c.fleet) {
      Fail(fmt::format("carts: initial carts sum to {}, but the fleet is {}; every cart starts in a stack",
                       FormatNumber(total), c.fleet));
    }
  }

  void OdPair(const std::string& entry, const std::string& o, const std::string& d) const {
    const int so = s_.StationIndex(o);
    const int sd = s_.StationIndex(d);
    if (so < 0 || s_.stations[so].kind != StationKind::kLoading) {
      Fail(fmt::format("{}: from '{}' is not a loading station", entry, core::Shortened(o)));
    }
    if (sd < 0 || s_.stations[sd].kind != StationKind::kUnloading) {
      Fail(fmt::format("{}: to '{}' is not an unloading station", entry, core::Shortened(d)));
    }
  }

  void Demand() const {
    for (const OdDemand& od : s_.demand.nominal) {
      const std::string entry =
          fmt::format("demand: rates {}→{}", core::Shortened(od.origin), core::Shortened(od.destination));
      OdPair(entry, od.origin, od.destination);
      for (const RateSegment& seg : od.segments) {
        Bounded(seg.start_s, "demand.time_s", entry + ": start_s");
        Bounded(seg.end_s, "demand.time_s", entry + ": end_s");
        Bounded(seg.bags_per_s, "demand.bags_per_s", entry + ": rate");
        if (!(seg.start_s < seg.end_s)) {
          Fail(fmt::format("{}: segment [{}, {}) s must start before it ends", entry,
                           FormatNumber(seg.start_s), FormatNumber(seg.end_s)));
        }
      }
    }
    for (const ManifestBag& bag : s_.demand.manifest) {
      OdPair(fmt::format("demand: manifest '{}': bag '{}'", core::Shortened(s_.demand.manifest_path), bag.id),
             bag.origin, bag.destination);
    }
    for (const InitialBags& b : s_.demand.initial_bags) {
      const std::string entry = fmt::format("demand: initial_bags {}→{}", core::Shortened(b.origin),
                                            core::Shortened(b.destination));
      OdPair(entry, b.origin, b.destination);
      Bounded(b.bags, "demand.initial_bags", entry + ": bags");
    }
    const DisturbanceSpec& d = s_.demand.disturbance;
    for (const auto& [od, bound] : d.bound_bags_per_s) {
      const std::string entry = fmt::format("demand: disturbance bound {}→{}", core::Shortened(od.first),
                                            core::Shortened(od.second));
      OdPair(entry, od.first, od.second);
      Bounded(bound, "demand.disturbance.bound", entry);
    }
    for (const auto& [name, value] : d.normalised_demand) {
      Bounded(value, "demand.disturbance.normalised_demand",
              fmt::format("demand: disturbance: normalised_demand '{}'", core::Shortened(name)));
    }
    if (d.perturbation_energy) {
      const std::string entry = "demand: disturbance: perturbation";
      Bounded(*d.perturbation_energy, "demand.disturbance.perturbation.energy", entry + ": energy");
      Bounded(d.perturbation_first_step, "demand.disturbance.perturbation.steps", entry + ": first_step");
      Bounded(d.perturbation_end_step, "demand.disturbance.perturbation.steps", entry + ": end_step");
      Bounded(d.perturbation_seed, "demand.disturbance.perturbation.seed", entry + ": seed");
      if (d.perturbation_end_step < d.perturbation_first_step) {
        Fail(fmt::format("{}: end_step {} must not come before first_step {}", entry, d.perturbation_end_step,
                         d.perturbation_first_step));
      }
    }
  }

  void Sections() const {
    const ControllerSpec& c = s_.controller;
    static const std::set<std::string> kControllers = {"static", "soa",    "sumo-reroute", "lp",
                                                       "ilp",    "nlp",    "vlp",          "two-level",
                                                       "mpc",    "tb-mpc", "tb-mpc-opt"};
    if (!kControllers.count(c.name)) {
      Fail(fmt::format("controller: name '{}' is not a controller", core::Shortened(c.name)));
    }
    ControllerForView(c.name);
    Bounded(c.horizon_steps, "controller.horizon_steps", "controller: horizon_steps");
    Bounded(c.ilp_iterations, "controller.ilp_iterations", "controller: ilp_iterations");
    Bounded(c.control_every_steps, "controller.control_every_steps", "controller: control_every_steps");
    Bounded(c.mpc_every_steps, "controller.mpc_every_steps", "controller: mpc_every_steps");
    Bounded(c.time_limit_s, "controller.time_limit_s", "controller: time_limit_s");
    Bounded(c.u_max_carts_per_s, "controller.u_max_carts_per_s", "controller: u_max");
    Weights();
    if (s_.plant.kind != "sumo" && s_.plant.kind != "flow") {
      Fail(fmt::format("plant: kind '{}' must be sumo or flow", core::Shortened(s_.plant.kind)));
    }
    if (s_.plant.kind == "sumo" && s_.view == View::kVertical) {
      Fail(
          "plant: kind 'sumo' needs the node or link view (the vertical view is a model of queues without "
          "a track layout); use kind: flow");
    }
    if (c.name == "sumo-reroute" && s_.plant.kind != "sumo") {
      Fail("controller: name 'sumo-reroute' is SUMO's own rerouting and needs plant: kind: sumo");
    }
    // 0 is `gridlock_s: none`, the stop switched off.
    if (s_.plant.gridlock_s != 0.0) Bounded(s_.plant.gridlock_s, "plant.gridlock_s", "plant: gridlock_s");
    Bounded(s_.kpi.warmup_s, "kpi.warmup_s", "kpi: warmup_s");
    Bounded(s_.kpi.period_s, "kpi.period_s", "kpi: period_s");
    // A period holds at least one step, so that a run has no more periods than steps.
    if (s_.kpi.period_s < s_.time.dt_s) {
      Fail(fmt::format("kpi: period_s {} s must be at least time.dt_s {} s", FormatNumber(s_.kpi.period_s),
                       FormatNumber(s_.time.dt_s)));
    }
    for (const FaultSpec& f : s_.faults) Fault(f);
  }

  // The scenario's own controller must exist in its view, as a run without --controller uses it.
  void ControllerForView(const std::string& name) const {
    static const std::set<std::string> kNode = {"soa", "static", "lp", "ilp", "nlp", "sumo-reroute"};
    static const std::set<std::string> kLink = {"soa",    "static",     "mpc",
                                                "tb-mpc", "tb-mpc-opt", "sumo-reroute"};
    static const std::set<std::string> kVertical = {"vlp", "two-level"};
    const std::set<std::string>& names = s_.view == View::kNode   ? kNode
                                         : s_.view == View::kLink ? kLink
                                                                  : kVertical;
    if (!names.count(name)) {
      Fail(fmt::format("controller: name '{}' is not a controller of the {} view (it has: {})", name,
                       ToString(s_.view), fmt::join(names, ", ")));
    }
  }

  void Weights() const {
    const char* kEntry = "controller.weights";
    auto check = [&](std::initializer_list<std::pair<const char*, double>> weights,
                     const char* table = "weights") {
      for (const auto& [name, value] : weights) {
        Bounded(value, std::string_view(name) == "c_gamma" ? "controller.weights.c_gamma" : kEntry,
                fmt::format("controller: {}: {}", table, name));
      }
    };
    const NodeCostWeights& n = s_.controller.node;
    const VerticalCostWeights& v = s_.controller.vertical;
    if (s_.view == View::kVertical) {
      check({{"alpha1", v.alpha1},
             {"alpha2", v.alpha2},
             {"alpha3", v.alpha3},
             {"c1_flow", v.c1_flow},
             {"c2_flow", v.c2_flow},
             {"c_tw", v.c_tw},
             {"c_gamma", v.c_gamma}});
    } else {
      check({{"alpha1", n.alpha1},
             {"alpha2", n.alpha2},
             {"s0", n.s0},
             {"s1", n.s1},
             {"n1", n.n1},
             {"n2", n.n2},
             {"r0", n.r0},
             {"m1", n.m1},
             {"m2", n.m2},
             {"t1", n.t1}});
    }
    const OperatorCostWeights& o = s_.controller.operator_weights;
    check({{"on_time", o.on_time},
           {"late", o.late},
           {"early", o.early},
           {"waiting", o.waiting},
           {"moving", o.moving},
           {"blocking", o.blocking}},
          "operator_weights");
  }

  void Fault(const FaultSpec& f) const {
    const std::string entry = fmt::format("faults: {} on '{}'", ToString(f.kind), core::Shortened(f.target));
    const bool on_track = f.kind == FaultKind::kTrackClosure || f.kind == FaultKind::kCapacityDrop;
    if (s_.view == View::kVertical && (on_track || f.kind == FaultKind::kStationOutage)) {
      Fail(
          fmt::format("{}: the vertical view has no tracks or stations to fault (only demand_surge and "
                      "controller_budget apply)",
                      entry));
    }
    if (on_track && s_.TrackIndex(f.target) < 0) Fail(fmt::format("{}: target is not a track", entry));
    if (f.kind == FaultKind::kStationOutage && s_.StationIndex(f.target) < 0) {
      Fail(fmt::format("{}: target is not a station", entry));
    }
    if (f.kind == FaultKind::kDemandSurge && !f.target.empty() &&
        (s_.StationIndex(f.target) < 0 ||
         s_.stations[s_.StationIndex(f.target)].kind != StationKind::kLoading)) {
      Fail(fmt::format("{}: target must be a loading station, or empty for all demand", entry));
    }
    Bounded(f.start_s, "faults.time_s", entry + ": start_s");
    Bounded(f.end_s, "faults.time_s", entry + ": end_s");
    if (!(f.start_s < f.end_s)) {
      Fail(fmt::format("{}: [{}, {}) s must start before it ends", entry, FormatNumber(f.start_s),
                       FormatNumber(f.end_s)));
    }
    const char* factor = f.kind == FaultKind::kCapacityDrop       ? "faults.factor.capacity_drop"
                         : f.kind == FaultKind::kDemandSurge      ? "faults.factor.demand_surge"
                         : f.kind == FaultKind::kControllerBudget ? "faults.factor.controller_budget"
                                                                  : "faults.factor";
    Bounded(f.factor, factor, entry + ": factor");
  }

  // Every delay in steps, in floating point, before the network graph rounds them to ints.
  void Delays() const {
    auto check = [&](double time_s, const std::string& what) {
      const double steps = time_s / s_.time.dt_s;
      if (steps > kMaxDelaySteps) {
        Fail(fmt::format("{} {} s is {} steps of dt_s {} s; a delay holds at most {} steps", what,
                         FormatNumber(time_s), FormatNumber(steps), FormatNumber(s_.time.dt_s),
                         FormatNumber(kMaxDelaySteps)));
      }
    };
    for (const Track& t : s_.tracks) {
      check(t.length_m / s_.TrackSpeedMps(t), fmt::format("track '{}': free-flow travel time", t.id));
    }
    if (s_.view != View::kNode) return;  // station times are delays in the node view only
    for (const Station& st : s_.stations) {
      check(st.in_time_s, fmt::format("station '{}': in time", st.id));
      check(st.out_time_s, fmt::format("station '{}': out time", st.id));
    }
  }

  // Reachability rules, on the derived graph.
  void Connectivity() const {
    const NetworkGraph g = NetworkGraph::Build(s_);
    ModelSize(g);
    if (s_.view == View::kLink) LinkStructure(g);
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

  // What the flow models and their MPCs hold (scenario_bounds.h): delay slots, and the MPCs' columns.
  void ModelSize(const NetworkGraph& g) const {
    const int num_links = static_cast<int>(g.links().size());
    const int num_dest = static_cast<int>(g.destinations().size());
    double pairs = 0.0;
    int longest = 0;
    std::string longest_link;
    for (int l = 0; l < num_links; ++l) {
      for (int z = 0; z < num_dest; ++z) pairs += g.IsOnPathTo(l, z) ? 1.0 : 0.0;
      if (g.links()[l].delay_steps > longest) {
        longest = g.links()[l].delay_steps;
        longest_link = g.links()[l].id;
      }
    }
    const double slots = (longest + 1.0) * std::max(pairs, double(num_links));
    if (slots > kMaxDelaySlots) {
      Fail(
          fmt::format("the flow model would hold {} delay slots (longest delay {} steps, on '{}', + 1) × {} "
                      "(link, destination) pairs; at most {}: a longer dt_s or shorter tracks hold fewer",
                      FormatNumber(slots), longest, longest_link,
                      FormatNumber(std::max(pairs, double(num_links))), FormatNumber(kMaxDelaySlots)));
    }
  }

  // The link-density model's structure (§4.5): one CDS link; every destination link feeds it and it feeds
  // every source link (empty carts exist only in the CDS and on source links); every origin link has its
  // station's source link; a source link continues where its origin link does, so its successors meet.
  void LinkStructure(const NetworkGraph& g) const {
    int cds = -1;
    for (int l = 0; l < static_cast<int>(g.links().size()); ++l) {
      if (g.links()[l].role != LinkRole::kDepot) continue;
      if (cds >= 0) {
        Fail(fmt::format("link view: two CDS links, '{}' and '{}' (one station of kind 'depot')",
                         g.links()[cds].id, g.links()[l].id));
      }
      cds = l;
    }
    if (cds < 0) Fail("link view: no CDS link (a station of kind 'depot' with a link)");
    const std::vector<int>& cds_next = g.Successors(cds, CartClass::kEmpty);
    for (int l = 0; l < static_cast<int>(g.links().size()); ++l) {
      const Link& link = g.links()[l];
      const std::vector<int>& next = g.Successors(l, CartClass::kEmpty);
      if (link.role == LinkRole::kDestination && std::find(next.begin(), next.end(), cds) == next.end()) {
        Fail(fmt::format("link view: destination link '{}': its successors must include the CDS link '{}'",
                         link.id, g.links()[cds].id));
      }
      if (link.role == LinkRole::kSource &&
          std::find(cds_next.begin(), cds_next.end(), l) == cds_next.end()) {
        Fail(fmt::format("link view: source link '{}' must be a successor of the CDS link '{}'", link.id,
                         g.links()[cds].id));
      }
    }
    for (const Station& st : s_.stations) {
      if (st.kind != StationKind::kLoading) continue;
      const Track& origin = s_.tracks[s_.TrackIndex(st.origin_link)];
      const Track& source = s_.tracks[s_.TrackIndex(st.source_link)];
      for (const std::string& id : origin.successors) {
        const Track& next = s_.tracks[s_.TrackIndex(id)];
        if (next.from != source.to) {
          Fail(
              fmt::format("station '{}': source link '{}' ends at junction '{}' but the origin link's "
                          "successor '{}' starts at '{}'; empty carts take their bags where the source "
                          "link ends and continue on the origin link's successors",
                          st.id, source.id, source.to, id, next.from));
        }
      }
    }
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
