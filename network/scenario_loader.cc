// YAML → Scenario. Parsing only; the rules of docs/scenario-format.md are checked in scenario_validation.cc.
#include "network/scenario_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/files.h"
#include "core/sha256.h"
#include "core/steps.h"
#include "network/flight_schedule.h"
#include "network/scenario_bounds.h"
#include "network/yaml_reading_internal.h"

namespace bagflow::network {
namespace {

using yaml_reading::CheckDocument;
using yaml_reading::Echo;
using yaml_reading::ForEachItem;
using yaml_reading::kMaxIntegerValue;
using yaml_reading::LoadSingleDocument;
using yaml_reading::Section;

// Largest bag manifest read (tens of millions of bags).
constexpr std::size_t kMaxManifestBytes = std::size_t{1} << 30;

// A path a scenario names, relative to the scenario file's folder unless absolute.
std::string Resolved(const std::string& scenario_path, const std::string& path) {
  const std::filesystem::path given = path;
  const std::filesystem::path base = std::filesystem::path(scenario_path).parent_path();
  return (given.is_absolute() ? given : base / given).string();
}

View ParseView(const Section& root) {
  const std::string v = root.Require<std::string>("view");
  if (v == "node") return View::kNode;
  if (v == "vertical") return View::kVertical;
  if (v == "link") return View::kLink;
  root.Fail("view", fmt::format("{} is not a view; expected node, vertical or link", Echo(v)));
}

void ParseLayout(const Section& root, Scenario* s) {
  ForEachItem(root, "junctions", [&](const Section& j) {
    j.AllowOnly({"id", "x_m", "y_m"});
    s->junctions.push_back(
        {j.Require<std::string>("id"), j.Optional<double>("x_m"), j.Optional<double>("y_m")});
  });
  ForEachItem(root, "tracks", [&](const Section& t) {
    t.AllowOnly({"id", "from", "to", "length_m", "speed_limit_mps", "capacity_carts", "successors"});
    Track track;
    track.id = t.Require<std::string>("id");
    track.from = t.Require<std::string>("from");
    track.to = t.Require<std::string>("to");
    track.length_m = t.Require<double>("length_m");
    track.speed_limit_mps = t.Optional<double>("speed_limit_mps");
    if (t.Has("capacity_carts")) {
      track.capacity_carts = t.Require<int>("capacity_carts");
      track.capacity_given = true;
    }
    track.successors = t.GetList<std::string>("successors");
    s->tracks.push_back(track);
  });
}

StationKind ParseStationKind(const Section& st) {
  const std::string k = st.Require<std::string>("kind");
  if (k == "loading") return StationKind::kLoading;
  if (k == "unloading") return StationKind::kUnloading;
  if (k == "storage") return StationKind::kStorage;
  if (k == "depot") return StationKind::kDepot;
  st.Fail(st.Path("kind"),
          fmt::format("{} is not a station kind; expected loading, unloading, storage or depot", Echo(k)));
}

void ParseStations(const Section& root, Scenario* s) {
  ForEachItem(root, "stations", [&](const Section& st) {
    Station station;
    station.id = st.Require<std::string>("id");
    station.kind = ParseStationKind(st);
    // The names of the two virtual-link times depend on the kind (docs/scenario-format.md).
    const char* in_key = "store_time_s";
    const char* out_key = "release_time_s";
    if (station.kind == StationKind::kLoading) {
      in_key = "store_empty_time_s";
      out_key = "load_time_s";
    } else if (station.kind == StationKind::kUnloading) {
      in_key = "unload_time_s";
    }
    st.AllowOnly({"id", "kind", "junction", "link", "origin_link", "source_link", "capacity_carts", in_key,
                  out_key, "servers", "window_s"});
    station.junction = st.Get<std::string>("junction", "");
    station.link = st.Get<std::string>("link", "");
    station.origin_link = st.Get<std::string>("origin_link", "");
    station.source_link = st.Get<std::string>("source_link", "");
    station.capacity_carts = st.Get<int>("capacity_carts", 0);
    station.in_time_s = st.Get<double>(in_key, 0.0);
    station.out_time_s = st.Get<double>(out_key, 0.0);
    station.servers = st.Get<int>("servers", 1);
    if (st.Has("window_s")) {
      const auto w = st.GetList<double>("window_s");
      if (w.size() != 2) st.Fail(st.Path("window_s"), "must be [open, close] in seconds");
      station.window = TimeWindow{w[0], w[1]};
    }
    s->stations.push_back(station);
  });
}

void ParseCartsTimeSumo(const Section& root, Scenario* s) {
  const Section c = root.Child("carts");
  c.AllowOnly({"fleet", "initial", "length_m", "gap_m", "max_speed_mps", "accel_mps2", "decel_mps2",
               "emergency_decel_mps2"});
  Carts& carts = s->carts;
  carts.fleet = c.Get<int>("fleet", 0);
  carts.initial_by_station = c.GetMap<int>("initial");
  carts.length_m = c.Get<double>("length_m", carts.length_m);
  carts.gap_m = c.Get<double>("gap_m", carts.gap_m);
  carts.max_speed_mps = c.Get<double>("max_speed_mps", carts.max_speed_mps);
  carts.accel_mps2 = c.Get<double>("accel_mps2", carts.accel_mps2);
  carts.decel_mps2 = c.Get<double>("decel_mps2", carts.decel_mps2);
  carts.emergency_decel_mps2 = c.Get<double>("emergency_decel_mps2", carts.emergency_decel_mps2);

  const Section t = root.Child("time");
  if (!root.Has("time")) root.Fail("time", "is required (dt_s and duration_s)");
  t.AllowOnly({"dt_s", "duration_s", "sim_steps"});
  s->time.dt_s = t.Require<double>("dt_s");
  if (t.Has("duration_s") && t.Has("sim_steps"))
    t.Fail(t.Path("sim_steps"), "give either duration_s or sim_steps");
  s->time.duration_s =
      t.Has("sim_steps") ? t.Require<int>("sim_steps") * s->time.dt_s : t.Require<double>("duration_s");

  const Section u = root.Child("sumo");
  u.AllowOnly({"step_s", "tau_s", "car_following", "sigma", "outputs"});
  s->sumo.step_s = u.Get<double>("step_s", s->sumo.step_s);
  s->sumo.tau_s = u.Get<double>("tau_s", s->sumo.tau_s);
  s->sumo.car_following = u.Get<std::string>("car_following", s->sumo.car_following);
  s->sumo.sigma = u.Get<double>("sigma", s->sumo.sigma);
  s->sumo.outputs = u.Get<std::vector<std::string>>("outputs", s->sumo.outputs);
}

constexpr double kPerMinute = 1.0 / 60.0;

RateSegment ParseSegment(const Section& seg) {
  seg.AllowOnly({"start_s", "end_s", "bags_per_s", "bags_per_min"});
  return {seg.Require<double>("start_s"), seg.Require<double>("end_s"),
          seg.EitherUnit("bags_per_s", "bags_per_min", kPerMinute, true)};
}

void ParseDisturbance(const Section& d, DisturbanceSpec* dist) {
  d.AllowOnly({"bound", "normalised_demand", "perturbation"});
  ForEachItem(d, "bound", [&](const Section& b) {
    b.AllowOnly({"from", "to", "bags_per_s", "bags_per_min"});
    dist->bound_bags_per_s[{b.Require<std::string>("from"), b.Require<std::string>("to")}] =
        b.EitherUnit("bags_per_s", "bags_per_min", kPerMinute, true);
  });
  dist->normalised_demand = d.GetMap<double>("normalised_demand");
  const Section p = d.Child("perturbation");
  p.AllowOnly({"energy", "first_step", "end_step", "seed"});
  dist->perturbation_energy = p.Optional<double>("energy");
  dist->perturbation_first_step = p.Get<int>("first_step", 0);
  dist->perturbation_end_step = p.Get<int>("end_step", 0);
  dist->perturbation_seed = p.Get<int>("seed", 1);
}

// A map of loading station ids to weights, in the file's order (the round robin's tie order).
std::vector<std::pair<std::string, double>> ParseShares(const Section& parent) {
  std::vector<std::pair<std::string, double>> shares;
  if (!parent.Has("shares")) return shares;
  const Section map = parent.Child("shares");
  for (const auto& kv : map.node()) {
    const std::string station = kv.first.Scalar();
    shares.emplace_back(station, map.Require<double>(station));
  }
  return shares;
}

void ParseFlights(const Section& f, FlightSchedule* schedule) {
  f.AllowOnly({"makeup", "checkin", "list"});
  for (const char* key : {"makeup", "checkin", "list"}) {
    if (!f.Has(key)) f.Fail(f.Path(key), "is required");
  }
  const Section m = f.Child("makeup");
  m.AllowOnly({"open_before_s", "close_before_s"});
  schedule->makeup = {m.Require<double>("open_before_s"), m.Require<double>("close_before_s")};
  const Section c = f.Child("checkin");
  c.AllowOnly({"open_before_s", "peak_before_s", "close_before_s", "shares"});
  schedule->checkin = {c.Require<double>("open_before_s"), c.Require<double>("peak_before_s"),
                       c.Require<double>("close_before_s"), ParseShares(c)};
  ForEachItem(f, "list", [&](const Section& fl) {
    fl.AllowOnly({"id", "station", "departure_s", "bags", "shares"});
    schedule->flights.push_back({fl.Require<std::string>("id"), fl.Require<std::string>("station"),
                                 fl.Require<double>("departure_s"), fl.Require<int>("bags"),
                                 ParseShares(fl)});
  });
}

void ParseDemand(const Section& root, Scenario* s) {
  const Section d = root.Child("demand");
  d.AllowOnly({"rates", "manifest", "flights", "initial_bags", "poisson", "disturbance"});
  if (d.Has("flights") && d.Has("manifest"))
    d.Fail(d.Path("flights"), "give either a manifest or flights, not both (each is the list of bags)");
  ForEachItem(d, "rates", [&](const Section& r) {
    r.AllowOnly({"from", "to", "segments", "start_s", "end_s", "bags_per_s", "bags_per_min"});
    OdDemand od{r.Require<std::string>("from"), r.Require<std::string>("to"), {}};
    if (r.Has("segments")) {
      if (r.Has("start_s") || r.Has("bags_per_s") || r.Has("bags_per_min")) {
        r.Fail(r.Path("segments"), "give either segments or one start_s/end_s/rate, not both");
      }
      ForEachItem(r, "segments", [&](const Section& seg) { od.segments.push_back(ParseSegment(seg)); });
    } else {
      od.segments.push_back({r.Require<double>("start_s"), r.Require<double>("end_s"),
                             r.EitherUnit("bags_per_s", "bags_per_min", kPerMinute, true)});
    }
    s->demand.nominal.push_back(od);
  });
  ForEachItem(d, "initial_bags", [&](const Section& b) {
    b.AllowOnly({"from", "to", "bags"});
    s->demand.initial_bags.push_back(
        {b.Require<std::string>("from"), b.Require<std::string>("to"), b.Require<double>("bags")});
  });
  s->demand.poisson = d.Get<bool>("poisson", false);
  if (d.Has("manifest")) {
    const std::filesystem::path manifest = d.Require<std::string>("manifest");
    s->demand.manifest_path = Resolved(s->source_path, manifest.string());
    if (!std::filesystem::is_regular_file(s->demand.manifest_path)) {
      throw core::InputError(s->source_path,
                             fmt::format("demand: manifest: {} is not a readable file (resolved against the "
                                         "scenario's folder: {})",
                                         Echo(manifest.string()), Echo(s->demand.manifest_path)));
    }
    s->demand.manifest = LoadManifest(s->demand.manifest_path);
    s->source_files.push_back({s->demand.manifest_path, core::Sha256OfFile(s->demand.manifest_path)});
  }
  if (d.Has("disturbance")) ParseDisturbance(d.Child("disturbance"), &s->demand.disturbance);
  if (d.Has("flights")) ParseFlights(d.Child("flights"), &s->demand.flights);
}

// A schedule's windows and bags (network/flight_schedule.h) into the stations and the manifest, after the
// schedule's own rules and its references to the scenario's stations are checked.
void ApplyFlights(Scenario* s) {
  const FlightSchedule& schedule = s->demand.flights;
  if (schedule.flights.empty()) return;
  auto fail = [&](const std::string& rule) {
    throw core::InputError(s->source_path, "demand: flights: " + rule);
  };
  if (const std::string rule = CheckSchedule(schedule); !rule.empty()) fail(rule);
  auto check_shares = [&](const std::vector<std::pair<std::string, double>>& shares,
                          const std::string& entry) {
    for (const auto& share : shares) {
      const int st = s->StationIndex(share.first);
      if (st < 0 || s->stations[st].kind != StationKind::kLoading)
        fail(fmt::format("{}: {} is not a loading station", entry, Echo(share.first)));
    }
  };
  check_shares(schedule.checkin.shares, "checkin: shares");
  std::map<std::string, std::string> flight_of_station;
  for (const Flight& f : schedule.flights) {
    const std::string entry = fmt::format("list: flight '{}'", f.id);
    check_shares(f.shares, entry + ": shares");
    const int st = s->StationIndex(f.station);
    if (st < 0 || s->stations[st].kind != StationKind::kUnloading)
      fail(fmt::format("{}: station {} is not an unloading station", entry, Echo(f.station)));
    if (const auto [it, inserted] = flight_of_station.emplace(f.station, f.id); !inserted) {
      fail(
          fmt::format("{}: station '{}' already makes up flight '{}'; a station has one window, so one "
                      "flight",
                      entry, f.station, it->second));
    }
    const TimeWindow window = MakeupWindow(f, schedule.makeup);
    Station& station = s->stations[st];
    if (station.window &&
        (station.window->open_s != window.open_s || station.window->close_s != window.close_s)) {
      fail(
          fmt::format("{}: station '{}' gives window_s [{}, {}) s, but the flight's make-up window is "
                      "[{}, {}) s; leave window_s out",
                      entry, f.station, core::FormatNumber(station.window->open_s),
                      core::FormatNumber(station.window->close_s), core::FormatNumber(window.open_s),
                      core::FormatNumber(window.close_s)));
    }
    station.window = window;
  }
  s->demand.manifest = ScheduleBags(schedule);  // `manifest` and `flights` exclude each other
}

// docs/lp-mpc.md, "Operator cost": `cost: thesis | operator` and the operator's weights (node view only).
void ParseOperatorCost(const Section& c, View view, ControllerSpec* spec) {
  if (!c.Has("cost") && !c.Has("operator_weights")) return;
  if (view != View::kNode) {
    c.Fail(c.Path(c.Has("cost") ? "cost" : "operator_weights"),
           "the operator cost is defined for the node view only (the node-view LP, ILP and NLP-MPC)");
  }
  const std::string kind = c.Get<std::string>("cost", "thesis");
  if (kind != "thesis" && kind != "operator")
    c.Fail(c.Path("cost"), fmt::format("{} is not a cost; expected thesis or operator", Echo(kind)));
  spec->node_cost = kind == "operator" ? NodeCostKind::kOperator : NodeCostKind::kThesis;
  const Section w = c.Child("operator_weights");
  w.AllowOnly({"on_time", "late", "early", "waiting", "moving", "blocking"});
  OperatorCostWeights& o = spec->operator_weights;
  o.on_time = w.Get("on_time", o.on_time), o.late = w.Get("late", o.late), o.early = w.Get("early", o.early);
  o.waiting = w.Get("waiting", o.waiting), o.moving = w.Get("moving", o.moving);
  o.blocking = w.Get("blocking", o.blocking);
}

void ParseController(const Section& root, Scenario* s) {
  const Section c = root.Child("controller");
  c.AllowOnly({"name", "horizon_steps", "ilp_iterations", "time_limit_s", "warm_start_from_previous",
               "control_every_steps", "mpc_every_steps", "u_max_carts_per_s", "u_max_carts_per_min", "cost",
               "operator_weights", "weights"});
  ControllerSpec& spec = s->controller;
  // The default is the view's own MPC (the node view's ILP-MPC is the default of docs/design.md), so that a
  // scenario that names no controller runs in every view.
  const std::string view_default = s->view == View::kLink       ? "mpc"
                                   : s->view == View::kVertical ? "vlp"
                                                                : spec.name;
  spec.name = c.Get<std::string>("name", view_default);
  spec.horizon_steps = c.Get<int>("horizon_steps", spec.horizon_steps);
  spec.ilp_iterations = c.Get<int>("ilp_iterations", spec.ilp_iterations);
  spec.time_limit_s = c.Get<double>("time_limit_s", spec.time_limit_s);
  spec.warm_start_from_previous = c.Get<bool>("warm_start_from_previous", spec.warm_start_from_previous);
  spec.control_every_steps = c.Get<int>("control_every_steps", spec.control_every_steps);
  spec.mpc_every_steps = c.Get<int>("mpc_every_steps", spec.mpc_every_steps);
  spec.u_max_carts_per_s =
      c.EitherUnit("u_max_carts_per_s", "u_max_carts_per_min", kPerMinute, false, spec.u_max_carts_per_s);
  const Section w = c.Child("weights");
  if (s->view == View::kVertical) {
    w.AllowOnly({"alpha1", "alpha2", "alpha3", "c1_flow", "c2_flow", "c_tw", "c_gamma"});
    VerticalCostWeights& v = spec.vertical;
    v.alpha1 = w.Get("alpha1", v.alpha1), v.alpha2 = w.Get("alpha2", v.alpha2),
    v.alpha3 = w.Get("alpha3", v.alpha3);
    v.c1_flow = w.Get("c1_flow", v.c1_flow), v.c2_flow = w.Get("c2_flow", v.c2_flow),
    v.c_tw = w.Get("c_tw", v.c_tw);
    v.c_gamma = w.Get("c_gamma", v.c_gamma);
  } else {
    w.AllowOnly({"alpha1", "alpha2", "s0", "s1", "n1", "n2", "r0", "m1", "m2", "t1"});
    NodeCostWeights& n = spec.node;
    n.alpha1 = w.Get("alpha1", n.alpha1), n.alpha2 = w.Get("alpha2", n.alpha2);
    n.s0 = w.Get("s0", n.s0), n.s1 = w.Get("s1", n.s1), n.n1 = w.Get("n1", n.n1), n.n2 = w.Get("n2", n.n2);
    n.r0 = w.Get("r0", n.r0), n.m1 = w.Get("m1", n.m1), n.m2 = w.Get("m2", n.m2), n.t1 = w.Get("t1", n.t1);
  }
  ParseOperatorCost(c, s->view, &spec);
}

FaultKind ParseFaultKind(const Section& f) {
  const std::string k = f.Require<std::string>("kind");
  for (FaultKind kind : {FaultKind::kTrackClosure, FaultKind::kCapacityDrop, FaultKind::kStationOutage,
                         FaultKind::kDemandSurge, FaultKind::kControllerBudget}) {
    if (k == ToString(kind)) return kind;
  }
  f.Fail(f.Path("kind"), fmt::format("{} is not a fault kind; expected track_closure, capacity_drop, "
                                     "station_outage, demand_surge or controller_budget",
                                     Echo(k)));
}

void ParsePlantAndFaults(const Section& root, Scenario* s) {
  const Section p = root.Child("plant");
  p.AllowOnly({"kind", "gridlock_s"});
  // The vertical view has no track layout for SUMO: its plant is the flow model unless the file says more.
  s->plant.kind = p.Get<std::string>("kind", s->view == View::kVertical ? "flow" : s->plant.kind);
  const bool no_gridlock = p.Has("gridlock_s") && p.Raw("gridlock_s").IsScalar() &&
                           p.Raw("gridlock_s").Scalar() == "none";  // the stop switched off
  s->plant.gridlock_s = no_gridlock ? 0.0 : p.Get<double>("gridlock_s", s->plant.gridlock_s);
  ForEachItem(root, "faults", [&](const Section& f) {
    f.AllowOnly({"kind", "target", "start_s", "end_s", "factor"});
    s->faults.push_back({ParseFaultKind(f), f.Get<std::string>("target", ""), f.Require<double>("start_s"),
                         f.Require<double>("end_s"), f.Get<double>("factor", 1.0)});
  });
}

void ParseEarlyUnloadingAndKpi(const Section& root, Scenario* s) {
  const std::string mode = root.Get<std::string>("early_unloading", "accept");
  if (mode != "accept" && mode != "refuse") {
    root.Fail("early_unloading", fmt::format("{} is not a mode; expected accept or refuse", Echo(mode)));
  }
  s->early_unloading = mode == "refuse" ? EarlyUnloading::kRefuse : EarlyUnloading::kAccept;
  // Only the node view's plants and controllers implement the refusal (docs/design.md, "Early unloading").
  if (s->early_unloading == EarlyUnloading::kRefuse && s->view != View::kNode) {
    root.Fail("early_unloading", fmt::format("refuse is implemented in the node view only (this scenario's "
                                             "view is {}); use accept",
                                             ToString(s->view)));
  }
  const Section k = root.Child("kpi");
  k.AllowOnly({"warmup_s", "period_s"});
  s->kpi.given = root.Has("kpi");
  s->kpi.warmup_s = k.Get<double>("warmup_s", s->kpi.warmup_s);
  s->kpi.period_s = k.Get<double>("period_s", s->kpi.period_s);
}
// One setting applied to the document: each part of its path steps into a map by key (added when absent,
// a map when more parts follow) or into a list by index or by an item's id; the last part gets the value.
void ApplySetting(YAML::Node doc, const ScenarioSetting& setting, const std::string& source) {
  const std::string entry = fmt::format("--set {}", Echo(setting.Text()));
  auto fail = [&](const std::string& rule) { throw core::InputError(source, entry + ": " + rule); };
  YAML::Node value;
  try {
    value = YAML::Load(setting.value);
  } catch (const YAML::Exception& e) {
    fail(fmt::format("the value is not valid YAML: {}", core::Shortened(e.msg)));
  }
  std::vector<std::string> parts;
  std::stringstream in(setting.path);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  YAML::Node node = doc;
  std::string walked;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& part = parts[k];
    const bool last = k + 1 == parts.size();
    const std::string here = walked.empty() ? part : walked + "." + part;
    if (node.IsSequence()) {
      // The item with that id (what a reader of the file sees), else the item at that index.
      std::optional<std::size_t> index;
      for (std::size_t i = 0; i < node.size() && !index; ++i) {
        const YAML::Node id = node[i].IsMap() ? node[i]["id"] : YAML::Node();
        if (id.IsDefined() && id.IsScalar() && id.Scalar() == part) index = i;
      }
      const bool digits =
          !part.empty() && part.size() < 10 && std::all_of(part.begin(), part.end(), [](char c) {
            return std::isdigit(static_cast<unsigned char>(c)) != 0;
          });
      if (!index && digits && std::stoul(part) < node.size()) index = std::stoul(part);
      if (!index)
        fail(fmt::format("'{}' has no item {} ({} items; give an id or a 0-based index)",
                         walked.empty() ? "the document" : walked, Echo(part), node.size()));
      if (last) {
        node[*index] = value;
        return;
      }
      node.reset(node[*index]);
    } else if (node.IsMap() || node.IsNull()) {
      if (last) {
        node[part] = value;
        return;
      }
      if (!node[part].IsDefined() || node[part].IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
      node.reset(node[part]);
    } else {
      fail(fmt::format("'{}' is a value, not a map or a list, so '{}' cannot be set in it", walked, here));
    }
    walked = here;
  }
}

Scenario ParseScenario(const YAML::Node& doc, const std::string& source) {
  if (!doc.IsDefined() || !doc.IsMap()) throw core::InputError(source, "a scenario file must be a YAML map");
  const Section root(doc, "", source);
  root.AllowOnly({"name", "description", "view", "time", "carts", "sumo", "junctions", "tracks", "stations",
                  "demand", "controller", "plant", "faults", "calibration", "early_unloading", "kpi"});
  Scenario s;
  s.source_path = source;
  const std::string stem = std::filesystem::path(source).stem().string();
  s.name = root.Get<std::string>("name", stem.empty() ? "scenario" : stem);
  s.description = root.Get<std::string>("description", "");
  s.view = ParseView(root);
  ParseLayout(root, &s);
  ParseStations(root, &s);
  ParseCartsTimeSumo(root, &s);
  ParseDemand(root, &s);
  ParseController(root, &s);
  ParsePlantAndFaults(root, &s);
  ParseEarlyUnloadingAndKpi(root, &s);
  if (root.Has("calibration"))
    s.calibration_path = Resolved(s.source_path, root.Require<std::string>("calibration"));
  // Default capacity: the carts a track holds queued, ⌊length / (cart length + gap)⌋ (snapped like steps).
  // Only where the ratio fits an int: validation refuses the lengths that do not (docs/scenario-format.md,
  // "Bounds"), with the entry's own message.
  for (Track& t : s.tracks) {
    if (!t.capacity_given && s.carts.SpaceM() > 0.0 && t.length_m / s.carts.SpaceM() < kMaxIntegerValue) {
      const double exact = t.length_m / s.carts.SpaceM();
      const double nearest = std::round(exact);
      t.capacity_carts = static_cast<int>(
          std::abs(exact - nearest) <= 1e-9 * std::max(1.0, exact) ? nearest : std::floor(exact));
    }
  }
  return s;
}

}  // namespace

Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const CalibrationChoice& calibration,
                                const std::vector<ScenarioSetting>& settings) {
  const YAML::Node doc = LoadSingleDocument(yaml_text, source_name);
  if (!settings.empty() && !doc.IsMap())
    throw core::InputError(source_name, "a scenario file must be a YAML map");
  for (const ScenarioSetting& setting : settings) ApplySetting(doc, setting, source_name);
  CheckDocument(doc, source_name);
  Scenario scenario = ParseScenario(doc, source_name);
  ApplyFlights(&scenario);
  scenario.source_files.insert(scenario.source_files.begin(), {source_name, core::Sha256Hex(yaml_text)});
  scenario.settings = settings;
  ValidateScenario(scenario);
  if (calibration) {
    scenario.calibration_path = *calibration == kNoCalibration ? "" : *calibration;
  } else if (!scenario.calibration_path.empty() &&
             !std::filesystem::is_regular_file(scenario.calibration_path)) {
    throw core::InputError(source_name,
                           fmt::format("calibration: {} is not a readable file (resolved against "
                                       "the scenario's folder)",
                                       Echo(scenario.calibration_path)));
  }
  if (!scenario.calibration_path.empty()) {
    const std::string text =
        core::ReadRegularFile(scenario.calibration_path, "calibration file", kMaxScenarioBytes);
    scenario.calibration = std::make_shared<const Calibration>(
        LoadCalibrationFromString(text, scenario.calibration_path, scenario));
    scenario.source_files.push_back({scenario.calibration_path, core::Sha256Hex(text)});
  }
  return scenario;
}

Scenario LoadScenario(const std::string& path, const CalibrationChoice& calibration,
                      const std::vector<ScenarioSetting>& settings) {
  return LoadScenarioFromString(core::ReadRegularFile(path, "scenario file", kMaxScenarioBytes), path,
                                calibration, settings);
}

std::vector<ManifestBag> LoadManifest(const std::string& path) {
  std::istringstream in(core::ReadRegularFile(path, "bag manifest", kMaxManifestBytes));
  std::vector<ManifestBag> bags;
  std::string line;
  int line_no = 0;
  std::set<std::string> ids;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (line_no == 1 && !fields.empty() && fields[0] == "bag_id") continue;  // header
    if (fields.size() != 4) {
      throw core::InputError(path,
                             fmt::format("line {}: expected 4 fields (bag_id,arrival_s,origin,destination), "
                                         "found {}",
                                         line_no, fields.size()));
    }
    ManifestBag bag{fields[0], 0.0, fields[2], fields[3]};
    try {
      std::size_t used = 0;
      bag.arrival_s = std::stod(fields[1], &used);
      if (used != fields[1].size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw core::InputError(path,
                             fmt::format("line {}: arrival_s {} is not a number", line_no, Echo(fields[1])));
    }
    const Bound& time = BoundOf("demand.time_s");
    if (const std::string rule = CheckBound(bag.arrival_s, time); !rule.empty()) {
      throw core::InputError(path, fmt::format("line {}: arrival_s {} {}", line_no, Echo(fields[1]), rule));
    }
    for (const std::string* text : {&bag.id, &bag.origin, &bag.destination}) {
      if (text->size() > kMaxIdChars) {
        throw core::InputError(path, fmt::format("line {}: {} is {} characters long; an id holds at most {}",
                                                 line_no, Echo(*text), text->size(), kMaxIdChars));
      }
    }
    if (!ids.insert(bag.id).second) {
      throw core::InputError(path, fmt::format("line {}: bag id '{}' appears twice", line_no, bag.id));
    }
    bags.push_back(bag);
  }
  // In arrival order, so that a step's bags are found by binary search.
  std::stable_sort(bags.begin(), bags.end(),
                   [](const ManifestBag& a, const ManifestBag& b) { return a.arrival_s < b.arrival_s; });
  return bags;
}

}  // namespace bagflow::network
