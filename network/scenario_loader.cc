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
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/files.h"
#include "core/sha256.h"
#include "core/steps.h"
#include "network/flight_schedule.h"
#include "network/scenario_bounds.h"
#include "network/yaml_value.h"

namespace bagflow::network {
namespace {

// A value as messages quote it: in quotes, shortened when long.
std::string Echo(const std::string& text) { return "'" + core::Shortened(text) + "'"; }

// Integers are read as numbers and must fit an int.
constexpr double kMaxIntegerValue = 2147483647.0;
// Largest bag manifest read (tens of millions of bags).
constexpr std::size_t kMaxManifestBytes = std::size_t{1} << 30;

// A YAML map with the path that leads to it, for messages such as
// "x.yaml: line 12: tracks[3] ('T3').length_m: 'abc' is not a number".
class Section {
 public:
  // `node` may be absent (a section the file leaves out): then every key is absent. yaml-cpp's non-const
  // operator[] inserts keys, so every lookup goes through the const Lookup().
  Section(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), present_(node.IsDefined() && !node.IsNull()), path_(std::move(path)), file_(file) {
    if (present_ && !node_.IsMap()) Fail(path_, "must be a map of keys to values");
  }
  bool Has(const std::string& key) const {
    return present_ && Lookup(key).IsDefined() && !Lookup(key).IsNull();
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void Fail(const std::string& entry, const std::string& rule) const {
    const int line = present_ ? node_.Mark().line + 1 : 0;
    throw core::InputError(file_, line > 0 ? fmt::format("line {}: {}: {}", line, entry, rule)
                                           : fmt::format("{}: {}", entry, rule));
  }

  // Every key must be one of `allowed`: typos are errors, not silently ignored.
  void AllowOnly(std::initializer_list<const char*> allowed) const {
    if (!present_) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || key == a;
        list += list.empty() ? a : std::string(", ") + a;
      }
      if (!ok) Fail(Path(core::Shortened(key)), fmt::format("unknown key; expected one of: {}", list));
    }
  }

  template <typename T>
  T Get(const std::string& key, T fallback) const {
    return Has(key) ? Convert<T>(Lookup(key), key) : fallback;
  }
  template <typename T>
  T Require(const std::string& key) const {
    if (!Has(key)) Fail(Path(key), "is required");
    return Convert<T>(Lookup(key), key);
  }
  template <typename T>
  std::optional<T> Optional(const std::string& key) const {
    if (!Has(key)) return std::nullopt;
    return Convert<T>(Lookup(key), key);
  }

  /// A map of names to values (`initial: {L1: 20}`), each value converted and checked as a single one.
  template <typename T>
  std::map<std::string, T> GetMap(const std::string& key) const {
    std::map<std::string, T> result;
    if (!Has(key)) return result;
    const YAML::Node map = Lookup(key);
    if (!map.IsMap()) Fail(Path(key), "must be a map of names to values");
    for (const auto& kv : map) {
      const std::string name = kv.first.Scalar();
      result[name] = Child(key).template Convert<T>(kv.second, name);
    }
    return result;
  }
  /// A list of values (`window_s: [30, 45]`, `successors: [a, b]`), each converted as a single one.
  template <typename T>
  std::vector<T> GetList(const std::string& key) const {
    std::vector<T> result;
    if (!Has(key)) return result;
    const YAML::Node list = Lookup(key);
    if (!list.IsSequence()) Fail(Path(key), "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      result.push_back(Convert<T>(list[i], fmt::format("{}[{}]", key, i)));
    }
    return result;
  }

  Section Child(const std::string& key) const { return Section(Raw(key), Path(key), file_); }
  /// The value under `key`, or an undefined node when absent.
  YAML::Node Raw(const std::string& key) const {
    return Has(key) ? Lookup(key) : YAML::Node(YAML::NodeType::Undefined);
  }
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

  // A value given in either of two units (e.g. bags_per_s or bags_per_min); exactly one must be present
  // unless `required` is false, in which case `fallback` (in the first unit) is returned.
  double EitherUnit(const std::string& key_a, const std::string& key_b, double b_to_a, bool required,
                    double fallback = 0.0) const {
    if (Has(key_a) && Has(key_b))
      Fail(Path(key_b), fmt::format("give either {} or {}, not both", key_a, key_b));
    if (Has(key_a)) return Require<double>(key_a);
    if (Has(key_b)) return Require<double>(key_b) * b_to_a;
    if (required) Fail(Path(key_a), fmt::format("is required (or {})", key_b));
    return fallback;
  }

 private:
  // Numbers are finite (YAML's .inf and .nan are refused here, with the line), and integers are read as
  // numbers first, so that a value beyond the integer range is refused before any conversion.
  template <typename T>
  T Convert(const YAML::Node& value, const std::string& key) const {
    if constexpr (std::is_same_v<T, int>) {
      const double number = Convert<double>(value, key);
      if (number != std::floor(number))
        Fail(Path(key), fmt::format("{} is not an integer", Echo(value.Scalar())));
      if (std::abs(number) > kMaxIntegerValue) {
        Fail(Path(key),
             fmt::format("{} is outside the integer range [-2147483647, 2147483647]", Echo(value.Scalar())));
      }
      return static_cast<int>(number);
    } else {
      T converted{};
      try {
        converted = value.as<T>();
      } catch (const YAML::Exception&) {
        const std::string text = value.IsScalar() ? Echo(value.Scalar())
                                                  : std::string("(a ") +
                                                        (value.IsMap()        ? "map"
                                                         : value.IsSequence() ? "list"
                                                                              : "null") +
                                                        ")";
        Fail(Path(key), fmt::format("{} is not {}", text, TypeName<T>()));
      }
      if constexpr (std::is_same_v<T, double>) {
        if (!std::isfinite(converted))
          Fail(Path(key), fmt::format("{} is not a finite number", Echo(value.Scalar())));
      }
      return converted;
    }
  }
  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, double>) return "a number";
    if constexpr (std::is_same_v<T, int>) return "an integer";
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    return "a string";
  }

  const YAML::Node Lookup(const std::string& key) const {
    const YAML::Node& node = node_;
    return node[key];
  }

  YAML::Node node_;
  bool present_ = false;
  std::string path_;
  const std::string& file_;
};

// Iterates a list of maps, naming each item by its id when it has one.
template <typename F>
void ForEachItem(const Section& parent, const std::string& key, F&& visit) {
  const YAML::Node list = parent.Raw(key);
  if (!list.IsDefined()) return;
  if (!list.IsSequence()) parent.Fail(parent.Path(key), "must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::string name = fmt::format("{}[{}]", parent.Path(key), i);
    if (list[i].IsMap() && list[i]["id"] && list[i]["id"].IsScalar()) {
      name += fmt::format(" ('{}')", core::Shortened(list[i]["id"].Scalar()));
    }
    visit(Section(list[i], name, parent.file()));
  }
}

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

void ParseController(const Section& root, Scenario* s) {
  const Section c = root.Child("controller");
  c.AllowOnly({"name", "horizon_steps", "ilp_iterations", "time_limit_s", "warm_start_from_previous",
               "control_every_steps", "mpc_every_steps", "u_max_carts_per_s", "u_max_carts_per_min",
               "weights"});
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

// Where each document of a YAML stream starts; the events themselves are not needed.
class DocumentStarts : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
  }
  void OnMapEnd() override {}
  std::vector<YAML::Mark> marks;
};

// The file as one YAML document: a second document ('---') is refused, not ignored. The documents are
// counted by a parser asked for at most two, not by YAML::LoadAll: yaml-cpp 0.7's LoadAll never returns on
// some malformed input (a stray ',' at block level makes every further call report one more empty
// document), growing without bound.
YAML::Node LoadSingleDocument(const std::string& yaml_text, const std::string& source) {
  if (yaml_text.size() > kMaxScenarioBytes) {
    throw core::InputError(source, fmt::format("the scenario holds {} bytes, more than the {} bagflow reads",
                                               yaml_text.size(), kMaxScenarioBytes));
  }
  YAML::Node doc;
  DocumentStarts starts;
  try {
    doc = YAML::Load(yaml_text);
    std::istringstream in(yaml_text);
    YAML::Parser parser(in);
    if (parser.HandleNextDocument(starts)) parser.HandleNextDocument(starts);
  } catch (const YAML::Exception& e) {
    throw core::InputError(
        source, fmt::format("line {}: not valid YAML: {}", e.mark.line + 1, core::Shortened(e.msg)));
  }
  if (starts.marks.size() > 1) {
    const int line = starts.marks[1].line;
    throw core::InputError(source,
                           fmt::format("{}a second YAML document (after '---', or where the YAML stops "
                                       "being one): a scenario file holds exactly one",
                                       line >= 0 ? fmt::format("line {}: ", line + 1) : ""));
  }
  return doc;
}

// What no entry may hold, checked over the whole document before it is read: keys that are not plain names,
// a key given twice in one map (yaml-cpp would keep the first silently), text longer than kMaxTextChars.
// Aliases are followed; the walk stops after kMaxYamlNodes nodes, so a document of nested aliases cannot
// make it run long.
void CheckDocument(const YAML::Node& doc, const std::string& source) {
  struct Item {
    YAML::Node node;
    std::string path;
  };
  std::vector<Item> stack = {{doc, ""}};
  std::size_t visited = 0;
  auto fail = [&](const YAML::Node& at, const std::string& path, const std::string& rule) {
    const int line = at.Mark().line;
    throw core::InputError(source, fmt::format("{}{}{}", line >= 0 ? fmt::format("line {}: ", line + 1) : "",
                                               path.empty() ? "" : path + ": ", rule));
  };
  while (!stack.empty()) {
    const Item item = std::move(stack.back());
    stack.pop_back();
    if (++visited > kMaxYamlNodes) {
      fail(item.node, item.path,
           fmt::format("the document has more than {} YAML nodes (aliases counted at each use)",
                       kMaxYamlNodes));
    }
    if (item.node.IsScalar() && item.node.Scalar().size() > kMaxTextChars) {
      fail(item.node, item.path,
           fmt::format("{} is {} characters long; a value holds at most {}", Echo(item.node.Scalar()),
                       item.node.Scalar().size(), kMaxTextChars));
    }
    if (item.node.IsSequence()) {
      for (std::size_t i = 0; i < item.node.size(); ++i)
        stack.push_back({item.node[i], fmt::format("{}[{}]", item.path, i)});
    }
    if (!item.node.IsMap()) continue;
    std::map<std::string, int> first_line;
    for (const auto& kv : item.node) {
      if (!kv.first.IsScalar()) fail(kv.first, item.path, "a key must be a plain name, not a list or a map");
      const std::string& key = kv.first.Scalar();
      const std::string path = item.path.empty() ? key : item.path + "." + key;
      if (key.size() > kMaxTextChars) fail(kv.first, item.path, fmt::format("key {} is too long", Echo(key)));
      const auto [seen, inserted] = first_line.emplace(key, kv.first.Mark().line + 1);
      if (!inserted) {
        fail(kv.first, path,
             fmt::format("the key is given twice in one map (first on line {}); give it once", seen->second));
      }
      stack.push_back({kv.second, path});
    }
  }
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

YamlValue ToValue(const YAML::Node& node) {
  YamlValue v;
  v.line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  if (node.IsScalar()) {
    v.kind = YamlValue::Kind::kScalar;
    v.scalar = node.Scalar();
  } else if (node.IsSequence()) {
    v.kind = YamlValue::Kind::kList;
    for (const YAML::Node& item : node) v.items.push_back(ToValue(item));
  } else if (node.IsMap()) {
    v.kind = YamlValue::Kind::kMap;
    for (const auto& kv : node) v.entries.push_back({kv.first.Scalar(), ToValue(kv.second)});
  }
  return v;
}

// A calibration file (docs/calibration.md); its rules against the scenario are network/calibration.cc's.
Calibration ParseCalibration(const YAML::Node& doc, const std::string& source) {
  if (!doc.IsDefined() || !doc.IsMap())
    throw core::InputError(source, "a calibration file must be a YAML map");
  const Section root(doc, "", source);
  root.AllowOnly(
      {"format", "scenario", "layout_sha256", "seed", "stations", "tracks", "merges", "travel_time"});
  if (const std::string format = root.Require<std::string>("format"); format != kCalibrationFormat) {
    root.Fail("format",
              fmt::format("{} is not {}, the format this bagflow reads", Echo(format), kCalibrationFormat));
  }
  Calibration c;
  c.source_path = source;
  c.scenario_name = root.Get<std::string>("scenario", "");
  c.layout_sha256 = root.Require<std::string>("layout_sha256");
  c.seed = root.Get<int>("seed", c.seed);
  ForEachItem(root, "stations", [&](const Section& st) {
    st.AllowOnly({"id", "in_rate_carts_per_s", "out_rate_carts_per_s"});
    c.stations.push_back({st.Require<std::string>("id"), st.Require<double>("in_rate_carts_per_s"),
                          st.Require<double>("out_rate_carts_per_s")});
  });
  ForEachItem(root, "tracks", [&](const Section& t) {
    t.AllowOnly({"id", "saturation_flow_carts_per_s", "capacity_carts", "jam_spacing_m"});
    c.tracks.push_back({t.Require<std::string>("id"), t.Require<double>("saturation_flow_carts_per_s"),
                        t.Require<int>("capacity_carts"), t.Require<double>("jam_spacing_m")});
  });
  ForEachItem(root, "merges", [&](const Section& m) {
    m.AllowOnly({"junction", "capacity_carts_per_s", "inputs"});
    MergeCalibration merge{m.Require<std::string>("junction"), m.Require<double>("capacity_carts_per_s"), {}};
    if (!m.Has("inputs")) m.Fail(m.Path("inputs"), "is required");
    ForEachItem(m, "inputs", [&](const Section& in) {
      in.AllowOnly({"link", "capacity_carts_per_s"});
      merge.inputs.push_back({in.Require<std::string>("link"), in.Require<double>("capacity_carts_per_s")});
    });
    c.merges.push_back(std::move(merge));
  });
  if (root.Has("travel_time")) {
    const Section t = root.Child("travel_time");
    t.AllowOnly({"experiment", "traversals", "jam_density_per_m", "discharge_carts_per_s",
                 "greenshields_jam_density_per_m", "triangular_wave_speed_mps", "bpr_alpha", "bpr_beta"});
    TravelTimeCalibration fit;
    fit.experiment = t.Require<std::string>("experiment");
    fit.traversals = t.Require<int>("traversals");
    fit.jam_density_per_m = t.Require<double>("jam_density_per_m");
    fit.discharge_carts_per_s = t.Require<double>("discharge_carts_per_s");
    fit.greenshields_jam_density_per_m = t.Require<double>("greenshields_jam_density_per_m");
    fit.triangular_wave_speed_mps = t.Require<double>("triangular_wave_speed_mps");
    fit.bpr_alpha = t.Require<double>("bpr_alpha");
    fit.bpr_beta = t.Require<double>("bpr_beta");
    c.travel_time = fit;
  }
  return c;
}

}  // namespace

const YamlValue* YamlValue::Find(const std::string& key) const {
  for (const auto& [name, value] : entries) {
    if (name == key) return &value;
  }
  return nullptr;
}

YamlValue LoadYamlValue(const std::string& text, const std::string& source) {
  const YAML::Node doc = LoadSingleDocument(text, source);
  CheckDocument(doc, source);
  return ToValue(doc);
}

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

Calibration LoadCalibration(const std::string& path, const Scenario& scenario) {
  return LoadCalibrationFromString(core::ReadRegularFile(path, "calibration file", kMaxScenarioBytes), path,
                                   scenario);
}

Calibration LoadCalibrationFromString(const std::string& yaml_text, const std::string& source_name,
                                      const Scenario& scenario) {
  const YAML::Node doc = LoadSingleDocument(yaml_text, source_name);
  CheckDocument(doc, source_name);
  Calibration calibration = ParseCalibration(doc, source_name);
  ValidateCalibration(calibration, scenario);
  return calibration;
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
