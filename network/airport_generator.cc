#include "network/airport_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/airport_layout_internal.h"
#include "network/flight_schedule.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::network {
namespace {

using airport_internal::Layout;
using airport_internal::LayoutStation;
using core::FormatNumber;

constexpr char kWhere[] = "bagflow generate";

// The schedule's rules, those of terminal (docs/design.md, "terminal"): make-up from 30 to 5 minutes before
// departure, check-in from 40 to 10 minutes before with its peak 25 minutes before.
constexpr MakeupRules kMakeup{1800.0, 300.0};
constexpr double kCheckinOpenS = 2400.0, kCheckinPeakS = 1500.0, kCheckinCloseS = 600.0;
// Bags per flight before the demand is sized, per unit of a flight's weight.
constexpr double kFirstBagsPerWeight = 100.0;

// splitmix64 (Steele, Lea, Flood 2014): a generator whose output is fixed by its definition, so that a seed
// gives the same file on every platform (std's distributions are not specified bit for bit).
class Rng {
 public:
  explicit Rng(int seed) : state_(0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(seed) + 1)) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
  int Below(int n) { return static_cast<int>(Uniform() * n); }                // [0, n)

 private:
  std::uint64_t state_;
};

template <typename T>
AirportParam Number(std::string_view key, std::string_view meaning, double min, double max,
                    T AirportOptions::*field) {
  AirportParam p;
  p.key = key;
  p.meaning = meaning;
  p.min = min;
  p.max = max;
  p.integer = !std::is_floating_point_v<T>;
  p.set_number = [field](AirportOptions& o, double v) { o.*field = static_cast<T>(v); };
  p.get_number = [field](const AirportOptions& o) { return static_cast<double>(o.*field); };
  return p;
}

template <typename T>
AirportParam Word(std::string_view key, std::string_view meaning, T AirportOptions::*field,
                  std::vector<std::pair<std::string_view, T>> choices) {
  AirportParam p;
  p.key = key;
  p.meaning = meaning;
  for (const auto& choice : choices) p.choices.push_back(choice.first);
  p.set_word = [field, choices](AirportOptions& o, std::string_view w) {
    for (const auto& [word, value] : choices) {
      if (word == w) o.*field = value;
    }
  };
  p.get_word = [field, choices](const AirportOptions& o) {
    for (const auto& [word, value] : choices) {
      if (o.*field == value) return std::string(word);
    }
    return std::string("?");
  };
  return p;
}

std::vector<AirportParam> MakeParams() {
  using O = AirportOptions;
  return {
      Number("terminals", "terminal modules (check-in row, up chord, down chord)", 1, 20, &O::terminals),
      Number("piers", "piers (make-up rows), spread over the modules", 1, 100, &O::piers),
      Number("checkin_per_terminal", "check-in (loading) stations per terminal", 1, 40,
             &O::checkin_per_terminal),
      Number("makeup_per_pier", "make-up (unloading) stations per pier, one flight each", 1, 40,
             &O::makeup_per_pier),
      Number("carts", "the fleet", 1, 100000, &O::carts),
      Number("track_speed", "track and cart speed, m/s; dt = 40 m / speed", 5, 10, &O::track_speed_mps),
      Number("load", "busiest 5-minute demand over the capacity", 0.01, 2, &O::load),
      Number("duration_s", "the run, s; every make-up window closes within it", 2400, 86400, &O::duration_s),
      Number("transfer_m", "chord length between the check-in and pier rows, m (a multiple of 40)", 160,
             10000, &O::transfer_m),
      Number("ebs", "EBS stations (at most one per terminal module)", 1, 20, &O::ebs),
      Number("depots", "depots (at most one per terminal module)", 1, 20, &O::depots),
      Number("sidings", "1: a passing siding beside every chord of 4 or more pieces; 0: none", 0, 1,
             &O::sidings),
      Number("home_share", "share of a flight's bags checked in at its pier's terminal", 0, 1,
             &O::home_share),
      Word("view", "the model view written", &O::view, {{"node", View::kNode}, {"link", View::kLink}}),
      Word("early_unloading", "what a make-up station does with carts before its window", &O::early_unloading,
           {{"accept", EarlyUnloading::kAccept}, {"refuse", EarlyUnloading::kRefuse}}),
  };
}

}  // namespace

const char* ToString(AirportPreset preset) {
  switch (preset) {
    case AirportPreset::kSchiphol:
      return "schiphol";
    case AirportPreset::kDenver:
      return "denver";
    case AirportPreset::kCustom:
      return "custom";
  }
  return "?";
}

std::string AirportParam::Text(const AirportOptions& options) const {
  return choices.empty() ? fmt::format("{}", get_number(options)) : get_word(options);
}

const std::vector<AirportParam>& AirportParams() {
  static const std::vector<AirportParam> params = MakeParams();
  return params;
}

const AirportParam* FindAirportParam(std::string_view key) {
  for (const AirportParam& p : AirportParams()) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

const std::vector<std::string_view>& CustomRequiredParams() {
  static const std::vector<std::string_view> keys = {"terminals", "piers", "checkin_per_terminal",
                                                     "makeup_per_pier", "carts"};
  return keys;
}

AirportOptions PresetOptions(AirportPreset preset) {
  AirportOptions o;
  switch (preset) {
    case AirportPreset::kSchiphol:  // three departure halls, six piers: docs/generate.md, "Presets"
      o.terminals = 3;
      o.piers = 6;
      o.checkin_per_terminal = 4;
      o.makeup_per_pier = 4;
      o.carts = 1200;
      o.transfer_m = 640;
      o.ebs = 3;
      o.depots = 3;
      break;
    case AirportPreset::kDenver:  // a central terminal's five halls, ten concourse piers 1.2 km out
      o.terminals = 5;
      o.piers = 10;
      o.checkin_per_terminal = 6;
      o.makeup_per_pier = 6;
      o.carts = 4000;
      o.transfer_m = 1200;
      o.ebs = 5;
      o.depots = 5;
      break;
    case AirportPreset::kCustom:
      break;
  }
  return o;
}

std::string AirportOptions::Validate() const {
  for (const AirportParam& p : AirportParams()) {
    if (!p.choices.empty()) continue;
    const double v = p.get_number(*this);
    if (!(v >= p.min && v <= p.max) || (p.integer && v != std::floor(v))) {
      return fmt::format("{} {} must be {} in [{}, {}]", p.key, p.Text(*this),
                         p.integer ? "an integer" : "a number", FormatNumber(p.min), FormatNumber(p.max));
    }
  }
  if (transfer_m % 40 != 0) {
    return fmt::format(
        "transfer_m {} must be a multiple of 40 m (every track is a whole number of 40-m steps)", transfer_m);
  }
  if (ebs > terminals)
    return fmt::format("ebs {} must be at most terminals {} (one per up chord)", ebs, terminals);
  if (depots > terminals) {
    return fmt::format("depots {} must be at most terminals {} (one per down chord)", depots, terminals);
  }
  if (carts < terminals * checkin_per_terminal) {
    return fmt::format("carts {} must be at least the {} check-in stations (each starts with a cart)", carts,
                       terminals * checkin_per_terminal);
  }
  if (view != View::kNode) {
    return "view link: the generator writes the node view only (docs/generate.md, \"Views\")";
  }
  return "";
}

namespace {

// One flight before its bags are sized: its slot's departure, its station and its weight.
struct PlannedFlight {
  std::string id;
  int station = -1;  // index into Layout::stations
  double departure_s = 0.0;
  double weight = 1.0;
};

// Departures spread evenly, with jitter, over [check-in open, duration + make-up close]: the first check-in
// opens at t ≥ 0 and the last make-up closes by the end of the run. Make-up stations take the slots in a
// seeded order; a flight's weight (its bags relative to the others') is uniform in [0.6, 1.4].
std::vector<PlannedFlight> PlanFlights(const Layout& layout, const AirportOptions& o, Rng& rng) {
  std::vector<int> makeup;
  for (int i = 0; i < static_cast<int>(layout.stations.size()); ++i) {
    if (layout.stations[i].kind == StationKind::kUnloading) makeup.push_back(i);
  }
  for (int i = static_cast<int>(makeup.size()) - 1; i > 0; --i)
    std::swap(makeup[i], makeup[rng.Below(i + 1)]);
  const int n = static_cast<int>(makeup.size());
  const double first = kCheckinOpenS, last = o.duration_s + kMakeup.close_before_s;
  const double slot = (last - first) / n;
  const int digits = static_cast<int>(std::to_string(n).size());
  std::vector<PlannedFlight> flights;
  for (int s = 0; s < n; ++s) {
    const double jitter = 0.8 * (rng.Uniform() - 0.5);
    const double departure =
        std::clamp(5.0 * std::round((first + (s + 0.5 + jitter) * slot) / 5.0), first, last);
    flights.push_back(
        {fmt::format("F{:0{}d}", s + 1, digits), makeup[s], departure, 0.6 + 0.8 * rng.Uniform()});
  }
  return flights;
}

// The loading stations' weights for a flight to `home` (a module): home_share over the home terminal's
// stations, the rest over the others', scaled so that another terminal's station weighs 1.
std::vector<std::pair<std::string, double>> Shares(const Layout& layout, int home, const AirportOptions& o) {
  const int total = o.terminals * o.checkin_per_terminal, own = o.checkin_per_terminal;
  const double h = o.terminals == 1 ? 1.0 : o.home_share;
  const double home_weight = h >= 1.0 ? 1.0 : h * (total - own) / ((1.0 - h) * own);
  const double other_weight = h >= 1.0 ? 0.0 : 1.0;
  std::vector<std::pair<std::string, double>> shares;
  for (const LayoutStation& st : layout.stations) {
    if (st.kind != StationKind::kLoading) continue;
    const double w = st.module == home ? home_weight : other_weight;
    if (w > 0.0) shares.emplace_back(st.id, w);
  }
  return shares;
}

void EmitFlights(const Layout& layout, const std::vector<PlannedFlight>& flights,
                 const std::vector<int>& bags, const AirportOptions& o, std::string* out) {
  *out += "demand:\n  flights:\n";
  *out += fmt::format("    makeup: {{open_before_s: {}, close_before_s: {}}}\n",
                      FormatNumber(kMakeup.open_before_s), FormatNumber(kMakeup.close_before_s));
  *out += fmt::format("    checkin: {{open_before_s: {}, peak_before_s: {}, close_before_s: {}}}\n",
                      FormatNumber(kCheckinOpenS), FormatNumber(kCheckinPeakS), FormatNumber(kCheckinCloseS));
  *out += "    list:\n";
  for (std::size_t f = 0; f < flights.size(); ++f) {
    const LayoutStation& st = layout.stations[flights[f].station];
    const std::string line =
        fmt::format("      - {{id: {}, station: {}, departure_s: {}, bags: {}, shares: {{", flights[f].id,
                    st.id, FormatNumber(flights[f].departure_s), bags[f]);
    std::vector<std::string> items;
    for (const auto& [id, w] : Shares(layout, layout.piers[st.pier].module, o))
      items.push_back(fmt::format("{}: {:.6g}", id, w));
    *out += airport_internal::WrappedItems(line, items, "          ", "}}");
  }
}

// The file's comment header: what it is and how it was made (docs/generate.md, "The file").
std::string Header(const std::string& name, AirportPreset preset, int seed, const AirportOptions& o,
                   const Layout& layout, const GeneratedAirport* figures) {
  std::string h = fmt::format(
      "# {}: a generated DCV baggage system (`bagflow generate`, docs/generate.md); node view.\n"
      "# Made by: bagflow generate --preset {} --seed {}\n"
      "# Parameters (the preset's after any --param; given as --param KEY=VALUE they make this file "
      "again):\n#  ",
      name, ToString(preset), seed);
  std::size_t column = 3;
  for (const AirportParam& p : AirportParams()) {
    const std::string item = fmt::format(" {}={}", p.key, p.Text(o));
    if (column + item.size() > 108) {
      h += "\n#  ";
      column = 3;
    }
    h += item;
    column += item.size();
  }
  h += fmt::format(
      "\n# Layout (docs/generate.md, \"Layout\"): a one-way main loop of a south row (y = 0, westbound) and "
      "a\n"
      "#   north row (y = {} m, eastbound); each of the {} terminal modules has an up chord at its west end\n"
      "#   and a down chord at its east end; {} EBS on up chords, {} depots on down chords{}.\n"
      "#   A terminal's check-in row (y = -{} m) and a pier's make-up row (y = {} m) leave and rejoin the\n"
      "#   main rows.\n"
      "#   {} junctions, {} tracks, {} km: rows 40 m, connectors and chords 80-200 m, at {} m/s with\n"
      "#   dt = 40 m / speed, so that every track is a whole number of steps. Stations: terminal's.\n",
      o.transfer_m, o.terminals, o.ebs, o.depots, o.sidings ? ", sidings beside chords" : "",
      airport_internal::kLoopDepthM, o.transfer_m + airport_internal::kLoopDepthM, layout.junctions.size(),
      layout.tracks.size(), FormatNumber(layout.TotalLengthM() / 1000.0), FormatNumber(o.track_speed_mps));
  if (figures != nullptr) {
    const AirportCapacity& c = figures->capacity;
    h += fmt::format(
        "# Capacity {:.3f} carts/s: check-in {:.3f} (where the first station saturates at its share of the\n"
        "#   bags), loop {:.3f} (where track '{}' carries the lane flow {:.3f}; bags on shortest routes,\n"
        "#   their carts back empty to the same station).\n"
        "# Demand: {} flights (one per make-up station), {} bags, departures {}-{} s, {} % of a\n"
        "#   flight's bags from its pier's terminal; the busiest 5 minutes bring {:.3f} bags/s = {:.3f} x\n"
        "#   capacity.\n",
        c.carts_per_s(), c.checkin_carts_per_s, c.loop_carts_per_s, c.busiest_track, c.lane_carts_per_s,
        figures->flights, figures->bags, FormatNumber(kCheckinOpenS),
        FormatNumber(o.duration_s + kMakeup.close_before_s),
        FormatNumber(100.0 * (o.terminals == 1 ? 1.0 : o.home_share)), figures->peak_bags_per_s,
        figures->peak_bags_per_s / c.carts_per_s());
  }
  return h;
}

// Everything before the demand: the scenario's sections and its layout.
std::string Body(const std::string& name, AirportPreset preset, int seed, const AirportOptions& o,
                 const Layout& layout) {
  std::string b;
  b += fmt::format("name: {}\n", name);
  b += fmt::format(
      "description: \"Generated ({}, seed {}): {} terminals, {} piers, {} + {} stations, {} carts\"\n",
      ToString(preset), seed, o.terminals, o.piers, o.terminals * o.checkin_per_terminal,
      o.piers * o.makeup_per_pier, o.carts);
  b += "view: node\n";
  b += fmt::format("early_unloading: {}\n\n", ToString(o.early_unloading));
  // The warm-up ends when the first make-up opens: before it the loop only fills.
  b += fmt::format("kpi: {{warmup_s: {}, period_s: 900}}\n\n",
                   FormatNumber(kCheckinOpenS - kMakeup.open_before_s));
  b += fmt::format("time: {{dt_s: {:.10g}, duration_s: {}}}\n\n", airport_internal::kRowM / o.track_speed_mps,
                   FormatNumber(o.duration_s));
  b += layout.CartsYaml(o);
  b += "\nsumo: {step_s: 0.1, tau_s: 0.1}\n\n";
  b += layout.JunctionsYaml() + "\n" + layout.TracksYaml() + "\n" + layout.StationsYaml() + "\n";
  return b;
}

// After the demand: static control (the MPCs' steps at this size are not yet within a control step), and
// u_max at SUMO's Krauss bound for these carts, the most a lane discharges (docs/sumo-export.md).
std::string Tail(const AirportOptions& o) {
  const double lane = Layout::LaneFlowCartsPerS(o.track_speed_mps);
  return fmt::format(
      "\ncontroller: {{name: static, horizon_steps: 16, ilp_iterations: 3, u_max_carts_per_s: {}}}\n\n"
      "plant: {{kind: sumo}}\n",
      FormatNumber(std::floor(lane * 1000.0) / 1000.0));
}

// The busiest kPeakWindowS of arrivals, in bags/s (the manifest is in arrival order).
double PeakRate(const std::vector<ManifestBag>& bags) {
  std::size_t best = 0;
  for (std::size_t lo = 0, hi = 0; hi < bags.size(); ++hi) {
    while (bags[hi].arrival_s - bags[lo].arrival_s >= kPeakWindowS) ++lo;
    best = std::max(best, hi - lo + 1);
  }
  return static_cast<double>(best) / kPeakWindowS;
}

AirportCapacity Capacity(const Scenario& s, const NetworkGraph& g) {
  std::map<std::pair<std::string, std::string>, double> pair_bags;
  std::map<std::string, double> origin_bags;
  for (const ManifestBag& bag : s.demand.manifest) {
    pair_bags[{bag.origin, bag.destination}] += 1.0;
    origin_bags[bag.origin] += 1.0;
  }
  const double total = static_cast<double>(s.demand.manifest.size());
  AirportCapacity c;
  c.checkin_carts_per_s = HUGE_VAL;
  for (const auto& [id, bags] : origin_bags) {
    const Station& st = s.stations[s.StationIndex(id)];
    c.checkin_carts_per_s = std::min(c.checkin_carts_per_s, st.servers / st.out_time_s / (bags / total));
  }
  std::vector<double> use(s.tracks.size(), 0.0);  // carts per second on each track per bag per second
  auto ride = [&](const std::string& from, const std::string& to, double share) {
    for (int l : g.ShortestRoute(g.LinkIndex(from + ".out"), g.DestinationIndex(to))) {
      if (g.links()[l].kind == LinkKind::kTrack) use[g.links()[l].track] += share;
    }
  };
  for (const auto& [pair, bags] : pair_bags) {
    ride(pair.first, pair.second, bags / total);  // the bag
    ride(pair.second, pair.first, bags / total);  // its cart, back empty
  }
  const int busiest = static_cast<int>(std::max_element(use.begin(), use.end()) - use.begin());
  const double v = std::min(s.TrackSpeedMps(s.tracks[busiest]), s.carts.max_speed_mps);
  c.lane_carts_per_s = v / (s.carts.SpaceM() + v * s.sumo.tau_s);
  c.loop_carts_per_s = c.lane_carts_per_s / use[busiest];
  c.busiest_track = s.tracks[busiest].id;
  return c;
}

}  // namespace

GeneratedAirport GenerateAirport(AirportPreset preset, int seed, const AirportOptions& options) {
  if (std::string rule = options.Validate(); !rule.empty()) throw core::InputError(kWhere, rule);
  if (seed < 0) throw core::InputError(kWhere, fmt::format("--seed {} must be ≥ 0", seed));
  Rng rng(seed);
  const Layout layout = airport_internal::BuildLayout(options);
  const std::vector<PlannedFlight> flights = PlanFlights(layout, options, rng);
  GeneratedAirport out;
  out.name = fmt::format("{}-s{}", ToString(preset), seed);
  out.flights = static_cast<int>(flights.size());
  const std::string body = Body(out.name, preset, seed, options, layout);
  auto text = [&](const std::vector<int>& bags, const GeneratedAirport* figures) {
    std::string t = Header(out.name, preset, seed, options, layout, figures) + body;
    EmitFlights(layout, flights, bags, options, &t);
    return t + Tail(options);
  };
  auto bags_at = [&](double per_weight) {
    std::vector<int> bags;
    for (const PlannedFlight& f : flights)
      bags.push_back(std::max(1, static_cast<int>(std::lround(f.weight * per_weight))));
    return bags;
  };
  // Size the demand: the capacity depends on the bags' shares only, which scaling keeps; the peak is found
  // on the schedule's own bags (network/flight_schedule.h) and the scale corrected until it is on target.
  double per_weight = kFirstBagsPerWeight;
  std::vector<int> bags = bags_at(per_weight);
  const std::string source = fmt::format("generated {}", out.name);
  Scenario first = LoadScenarioFromString(text(bags, nullptr), source);
  const AirportCapacity capacity = Capacity(first, NetworkGraph::Build(first));
  const double target = options.load * capacity.carts_per_s();
  FlightSchedule schedule = first.demand.flights;
  for (int iteration = 0; iteration < 8; ++iteration) {
    for (std::size_t f = 0; f < flights.size(); ++f) schedule.flights[f].bags = bags[f];
    const double peak = PeakRate(ScheduleBags(schedule));
    if (std::abs(peak - target) <= 0.002 * target) break;
    per_weight *= target / peak;
    bags = bags_at(per_weight);
  }
  // The figures of the file as it is loaded.
  const Scenario final_scenario = LoadScenarioFromString(text(bags, nullptr), source);
  out.capacity = Capacity(final_scenario, NetworkGraph::Build(final_scenario));
  out.peak_bags_per_s = PeakRate(final_scenario.demand.manifest);
  out.bags = static_cast<int>(final_scenario.demand.manifest.size());
  out.yaml = text(bags, &out);
  return out;
}

}  // namespace bagflow::network
