// A calibration's layout hash, its rules against its scenario (docs/calibration.md) and its file text.
#include "network/calibration.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/sha256.h"
#include "core/steps.h"
#include "network/scenario_bounds.h"

namespace bagflow::network {
namespace {

using core::FormatNumber;

template <typename T>
const T* FindById(const std::vector<T>& items, const std::string& id) {
  const auto it = std::find_if(items.begin(), items.end(), [&](const T& item) { return item.id == id; });
  return it == items.end() ? nullptr : &*it;
}

// Exact in the hash: a number printed with 17 significant digits reads back as the same double.
std::string Exact(double value) { return fmt::format("{:.17g}", value); }
std::string Exact(const std::optional<double>& value) { return value ? Exact(*value) : "-"; }

// The shares of a merge are measured over one window as its capacity is; the file rounds each to six
// significant digits, so their sum stays within this of the capacity.
constexpr double kMergeSumTolerance = 0.01;

class CalibrationChecker {
 public:
  CalibrationChecker(const Calibration& c, const Scenario& s) : c_(c), s_(s) {}

  void Run() const {
    Hash();
    Bounded(c_.seed, "calibration.seed", "seed");
    Stations();
    Tracks();
    Merges();
    if (c_.travel_time) TravelTime(*c_.travel_time);
  }

 private:
  [[noreturn]] void Fail(const std::string& detail) const {
    throw core::InputError(c_.source_path.empty() ? "calibration" : c_.source_path, detail);
  }
  void Bounded(double value, const char* bound, const std::string& entry) const {
    const Bound& b = BoundOf(bound);
    if (const std::string rule = CheckBound(value, b); !rule.empty()) {
      Fail(fmt::format("{} {}{}{} {}", entry, FormatNumber(value), *b.unit != '\0' ? " " : "", b.unit, rule));
    }
  }

  // A calibration measured on another layout or cart type describes another system.
  void Hash() const {
    const std::string expected = LayoutSha256(s_);
    if (c_.layout_sha256 != expected) {
      Fail(
          fmt::format("layout_sha256 '{}' does not match scenario '{}' ({}: layout_sha256 {}); the "
                      "calibration was measured on another layout or cart type: run bagflow calibrate again",
                      core::Shortened(c_.layout_sha256), s_.name, s_.source_path, expected));
    }
  }

  void Stations() const {
    std::set<std::string> seen;
    for (const StationCalibration& st : c_.stations) {
      const std::string entry = fmt::format("stations: '{}'", core::Shortened(st.id));
      if (s_.StationIndex(st.id) < 0) Fail(fmt::format("{}: is not a station of '{}'", entry, s_.name));
      if (!seen.insert(st.id).second) Fail(fmt::format("{}: is given twice", entry));
      Bounded(st.in_rate_carts_per_s, "calibration.rate_carts_per_s", entry + ": in_rate_carts_per_s");
      Bounded(st.out_rate_carts_per_s, "calibration.rate_carts_per_s", entry + ": out_rate_carts_per_s");
    }
    for (const Station& st : s_.stations) {
      if (!seen.count(st.id))
        Fail(fmt::format("stations: station '{}' is missing; every station has its rates", st.id));
    }
  }

  void Tracks() const {
    const std::vector<std::string> covered = CalibratedTracksOf(s_);
    const std::set<std::string> expected(covered.begin(), covered.end());
    std::set<std::string> seen;
    for (const TrackCalibration& t : c_.tracks) {
      const std::string entry = fmt::format("tracks: '{}'", core::Shortened(t.id));
      if (s_.TrackIndex(t.id) < 0) Fail(fmt::format("{}: is not a track of '{}'", entry, s_.name));
      if (!expected.count(t.id))
        Fail(fmt::format("{}: is an origin link (a bag conveyor, no SUMO lane)", entry));
      if (!seen.insert(t.id).second) Fail(fmt::format("{}: is given twice", entry));
      Bounded(t.saturation_flow_carts_per_s, "calibration.rate_carts_per_s",
              entry + ": saturation_flow_carts_per_s");
      Bounded(t.capacity_carts, "calibration.capacity_carts", entry + ": capacity_carts");
      Bounded(t.jam_spacing_m, "calibration.jam_spacing_m", entry + ": jam_spacing_m");
    }
    for (const std::string& id : covered) {
      if (!seen.count(id))
        Fail(fmt::format("tracks: track '{}' is missing; every SUMO track has its figures", id));
    }
  }

  void Merges() const {
    const std::vector<MergeLayout> layout = MergesOf(s_);
    std::set<std::string> seen;
    for (const MergeCalibration& m : c_.merges) {
      const std::string entry = fmt::format("merges: '{}'", core::Shortened(m.junction));
      const auto it = std::find_if(layout.begin(), layout.end(),
                                   [&](const MergeLayout& l) { return l.junction == m.junction; });
      if (it == layout.end()) {
        Fail(fmt::format("{}: is not a merge of '{}' (a junction where two or more links enter)", entry,
                         s_.name));
      }
      if (!seen.insert(m.junction).second) Fail(fmt::format("{}: is given twice", entry));
      Bounded(m.capacity_carts_per_s, "calibration.rate_carts_per_s", entry + ": capacity_carts_per_s");
      std::set<std::string> inputs;
      double sum = 0.0;
      for (const MergeInput& in : m.inputs) {
        const std::string in_entry = fmt::format("{}: input '{}'", entry, core::Shortened(in.link));
        if (std::find(it->inputs.begin(), it->inputs.end(), in.link) == it->inputs.end()) {
          Fail(fmt::format("{}: does not enter the junction; its inputs are {}", in_entry,
                           fmt::join(it->inputs, ", ")));
        }
        if (!inputs.insert(in.link).second) Fail(fmt::format("{}: is given twice", in_entry));
        // An input may get nothing at all while the others are saturated (it has no right of way).
        if (in.capacity_carts_per_s != 0.0) {
          Bounded(in.capacity_carts_per_s, "calibration.rate_carts_per_s",
                  in_entry + ": capacity_carts_per_s");
        }
        sum += in.capacity_carts_per_s;
      }
      for (const std::string& link : it->inputs) {
        if (!inputs.count(link)) Fail(fmt::format("{}: input '{}' is missing", entry, link));
      }
      if (m.yield) Yield(*m.yield, *it, entry + ": yield");
      if (std::abs(sum - m.capacity_carts_per_s) > kMergeSumTolerance * m.capacity_carts_per_s) {
        Fail(
            fmt::format("{}: the inputs' capacities sum to {} carts/s, not the merge's {} carts/s (within "
                        "1 %): they share what leaves the merge",
                        entry, FormatNumber(sum), FormatNumber(m.capacity_carts_per_s)));
      }
    }
    for (const MergeLayout& l : layout) {
      if (!seen.count(l.junction))
        Fail(fmt::format("merges: junction '{}' is missing; every merge has its capacity", l.junction));
    }
  }

  void Yield(const MergeYield& y, const MergeLayout& layout, const std::string& entry) const {
    for (const auto& [link, key] : {std::pair{&y.minor, "minor"}, std::pair{&y.major, "major"}}) {
      if (std::find(layout.inputs.begin(), layout.inputs.end(), *link) == layout.inputs.end()) {
        Fail(fmt::format("{}: {} '{}' does not enter the junction; its inputs are {}", entry, key,
                         core::Shortened(*link), fmt::join(layout.inputs, ", ")));
      }
    }
    if (y.minor == y.major)
      Fail(fmt::format("{}: minor and major are both '{}'; they are two inputs", entry,
                       core::Shortened(y.minor)));
    if (layout.inputs.size() != 2) {
      Fail(fmt::format("{}: the junction has {} inputs; a yield is for a merge of two", entry,
                       layout.inputs.size()));
    }
    Bounded(y.alone_carts_per_s, "calibration.rate_carts_per_s", entry + ": alone_carts_per_s");
    Bounded(y.block_s, "calibration.block_s", entry + ": block_s");
  }

  void TravelTime(const TravelTimeCalibration& t) const {
    if (t.experiment != "jam" && t.experiment != "ramp") {
      Fail(fmt::format("travel_time: experiment '{}' must be jam or ramp", core::Shortened(t.experiment)));
    }
    Bounded(t.traversals, "calibration.travel_time.traversals", "travel_time: traversals");
    Bounded(t.jam_density_per_m, "calibration.travel_time.density_per_m", "travel_time: jam_density_per_m");
    Bounded(t.discharge_carts_per_s, "calibration.travel_time.discharge_carts_per_s",
            "travel_time: discharge_carts_per_s");
    Bounded(t.greenshields_jam_density_per_m, "calibration.travel_time.density_per_m",
            "travel_time: greenshields_jam_density_per_m");
    Bounded(t.triangular_wave_speed_mps, "calibration.travel_time.wave_speed_mps",
            "travel_time: triangular_wave_speed_mps");
    Bounded(t.bpr_alpha, "calibration.travel_time.bpr_alpha", "travel_time: bpr_alpha");
    Bounded(t.bpr_beta, "calibration.travel_time.bpr_beta", "travel_time: bpr_beta");
  }

  const Calibration& c_;
  const Scenario& s_;
};

std::string Six(double value) { return fmt::format("{:.6g}", value); }
std::string Quoted(const std::string& text) { return "\"" + text + "\""; }

}  // namespace

const StationCalibration* Calibration::Station(const std::string& id) const { return FindById(stations, id); }
const TrackCalibration* Calibration::Track(const std::string& id) const { return FindById(tracks, id); }

std::string LayoutText(const Scenario& s) {
  std::string text = fmt::format("view {}\n", ToString(s.view));
  const Carts& c = s.carts;
  text += fmt::format(
      "cart length_m {} gap_m {} max_speed_mps {} accel_mps2 {} decel_mps2 {} "
      "emergency_decel_mps2 {}\n",
      Exact(c.length_m), Exact(c.gap_m), Exact(c.max_speed_mps), Exact(c.accel_mps2), Exact(c.decel_mps2),
      Exact(c.emergency_decel_mps2));
  text += fmt::format("sumo step_s {} tau_s {} car_following {} sigma {}\n", Exact(s.sumo.step_s),
                      Exact(s.sumo.tau_s), s.sumo.car_following, Exact(s.sumo.sigma));
  for (const Junction& j : s.junctions)
    text += fmt::format("junction {} {} {}\n", j.id, Exact(j.x_m), Exact(j.y_m));
  for (const network::Track& t : s.tracks) {
    text += fmt::format("track {} {} {} length_m {} speed_mps {} successors [{}]\n", t.id, t.from, t.to,
                        Exact(t.length_m), Exact(s.TrackSpeedMps(t)), fmt::join(t.successors, ","));
  }
  for (const network::Station& st : s.stations) {
    text += fmt::format(
        "station {} {} junction {} link {} origin {} source {} capacity {} servers {} in_s {} "
        "out_s {}\n",
        st.id, ToString(st.kind), st.junction, st.link, st.origin_link, st.source_link, st.capacity_carts,
        st.servers, Exact(st.in_time_s), Exact(st.out_time_s));
  }
  return text;
}

std::string LayoutSha256(const Scenario& scenario) { return core::Sha256Hex(LayoutText(scenario)); }

std::vector<MergeLayout> MergesOf(const Scenario& s) {
  std::set<std::string> origin_links;
  for (const network::Station& st : s.stations) {
    if (s.view == View::kLink && st.kind == StationKind::kLoading) origin_links.insert(st.origin_link);
  }
  std::vector<MergeLayout> merges;
  for (const Junction& j : s.junctions) {
    MergeLayout merge{j.id, {}};
    for (const network::Track& t : s.tracks) {
      if (t.to == j.id && !origin_links.count(t.id)) merge.inputs.push_back(t.id);
    }
    if (s.view == View::kNode) {
      for (const network::Station& st : s.stations) {
        if (st.junction == j.id) merge.inputs.push_back(st.id + ".out");
      }
    }
    if (merge.inputs.size() >= 2) merges.push_back(std::move(merge));
  }
  return merges;
}

std::vector<std::string> CalibratedTracksOf(const Scenario& s) {
  std::set<std::string> origin_links;
  for (const network::Station& st : s.stations) {
    if (s.view == View::kLink && st.kind == StationKind::kLoading) origin_links.insert(st.origin_link);
  }
  std::vector<std::string> tracks;
  for (const network::Track& t : s.tracks) {
    if (!origin_links.count(t.id)) tracks.push_back(t.id);
  }
  return tracks;
}

void ValidateCalibration(const Calibration& calibration, const Scenario& scenario) {
  CalibrationChecker(calibration, scenario).Run();
}

std::vector<ModelFigure> ModelFigures(const Scenario& s, const Calibration& measured) {
  const Calibration* c = s.calibration.get();
  const double u_max = s.controller.u_max_carts_per_s;
  std::vector<ModelFigure> figures;
  for (const StationCalibration& st : measured.stations) {
    const StationCalibration* cal = c != nullptr ? c->Station(st.id) : nullptr;
    figures.push_back({fmt::format("station {} in", st.id), "carts/s",
                       cal != nullptr ? cal->in_rate_carts_per_s : u_max, st.in_rate_carts_per_s});
    figures.push_back({fmt::format("station {} out", st.id), "carts/s",
                       cal != nullptr ? cal->out_rate_carts_per_s : u_max, st.out_rate_carts_per_s});
  }
  for (const TrackCalibration& t : measured.tracks) {
    const TrackCalibration* cal = c != nullptr ? c->Track(t.id) : nullptr;
    const network::Track& track = s.tracks[s.TrackIndex(t.id)];
    figures.push_back({fmt::format("track {} saturation", t.id), "carts/s",
                       cal != nullptr ? cal->saturation_flow_carts_per_s : u_max,
                       t.saturation_flow_carts_per_s});
    figures.push_back({fmt::format("track {} capacity", t.id), "carts",
                       static_cast<double>(cal != nullptr ? cal->capacity_carts : track.capacity_carts),
                       static_cast<double>(t.capacity_carts)});
    figures.push_back({fmt::format("track {} jam spacing", t.id), "m",
                       cal != nullptr ? cal->jam_spacing_m : s.carts.SpaceM(), t.jam_spacing_m});
  }
  for (const MergeCalibration& m : measured.merges) {
    const MergeCalibration* cal = nullptr;
    if (c != nullptr) {
      for (const MergeCalibration& k : c->merges) cal = k.junction == m.junction ? &k : cal;
    }
    const bool has = cal != nullptr;
    // Without a calibration a merge has no row of its own: each input discharges up to u_max.
    figures.push_back({fmt::format("merge {}", m.junction), "carts/s",
                       has ? cal->capacity_carts_per_s : u_max * m.inputs.size(), m.capacity_carts_per_s});
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
      figures.push_back({fmt::format("merge {} from {}", m.junction, m.inputs[i].link), "carts/s",
                         has ? cal->inputs[i].capacity_carts_per_s : u_max,
                         m.inputs[i].capacity_carts_per_s});
    }
    // The minor beside the major at each probe: what the model lets it pass there (a yield's row, else what
    // the merge's capacity leaves, else u_max) against what SUMO passed.
    if (!m.yield) continue;
    for (const MergeYield::Probe& p : m.yield->probes) {
      double model = u_max;
      if (has && cal->yield) {
        const MergeYield& y = *cal->yield;
        model = std::max(0.0, y.alone_carts_per_s * (1.0 - y.block_s * p.major_carts_per_s));
      } else if (has) {
        model = std::clamp(cal->capacity_carts_per_s - p.major_carts_per_s, 0.0, u_max);
      }
      figures.push_back({fmt::format("merge {} {} beside {}/s", m.junction, m.yield->minor,
                                     FormatNumber(p.major_carts_per_s)),
                         "carts/s", model, p.minor_carts_per_s});
    }
  }
  return figures;
}

std::string ModelVsSumoTable(const Scenario& before, const Scenario& after, const Calibration& measured) {
  const std::vector<ModelFigure> b = ModelFigures(before, measured), a = ModelFigures(after, measured);
  auto error = [](const ModelFigure& f) {
    return f.sumo != 0.0 ? fmt::format("{:+.0f} %", 100.0 * (f.model - f.sumo) / f.sumo)
                         : fmt::format("{:+.3g}", f.model - f.sumo);
  };
  std::string text = fmt::format("{:<34} {:>8} {:>10} {:>10} {:>9} {:>10} {:>9}\n", "figure", "unit", "model",
                                 "SUMO", "error", "calibrated", "error");
  double abs_before = 0.0, abs_after = 0.0;
  int rated = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    text += fmt::format("{:<34} {:>8} {:>10} {:>10} {:>9} {:>10} {:>9}\n", b[i].what, b[i].unit,
                        Six(b[i].model), Six(b[i].sumo), error(b[i]), Six(a[i].model), error(a[i]));
    if (b[i].sumo != 0.0) {
      abs_before += std::abs(b[i].model - b[i].sumo) / b[i].sumo;
      abs_after += std::abs(a[i].model - a[i].sumo) / a[i].sumo;
      ++rated;
    }
  }
  if (rated > 0) {
    text += fmt::format("mean |error| over {} figures: model {:.0f} %, calibrated {:.0f} %\n", rated,
                        100.0 * abs_before / rated, 100.0 * abs_after / rated);
  }
  return text;
}

std::string CalibrationYaml(const Calibration& c) {
  std::string y = "# A bagflow calibration (docs/calibration.md), written by bagflow calibrate.\n";
  y += fmt::format("format: {}\nscenario: {}\nlayout_sha256: {}\nseed: {}\n", kCalibrationFormat,
                   Quoted(c.scenario_name), c.layout_sha256, c.seed);
  y += "stations:\n";
  for (const StationCalibration& st : c.stations) {
    y += fmt::format("  - {{id: {}, in_rate_carts_per_s: {}, out_rate_carts_per_s: {}}}\n", Quoted(st.id),
                     Six(st.in_rate_carts_per_s), Six(st.out_rate_carts_per_s));
  }
  y += "tracks:\n";
  for (const TrackCalibration& t : c.tracks) {
    y += fmt::format(
        "  - {{id: {}, saturation_flow_carts_per_s: {}, capacity_carts: {}, jam_spacing_m: {}}}\n",
        Quoted(t.id), Six(t.saturation_flow_carts_per_s), t.capacity_carts, Six(t.jam_spacing_m));
  }
  y += c.merges.empty() ? "merges: []\n" : "merges:\n";
  for (const MergeCalibration& m : c.merges) {
    y += fmt::format("  - junction: {}\n    capacity_carts_per_s: {}\n    inputs:\n", Quoted(m.junction),
                     Six(m.capacity_carts_per_s));
    for (const MergeInput& in : m.inputs) {
      y += fmt::format("      - {{link: {}, capacity_carts_per_s: {}}}\n", Quoted(in.link),
                       Six(in.capacity_carts_per_s));
    }
    if (m.yield) {
      y += fmt::format("    yield: {{minor: {}, major: {}, alone_carts_per_s: {}, block_s: {}}}\n",
                       Quoted(m.yield->minor), Quoted(m.yield->major), Six(m.yield->alone_carts_per_s),
                       Six(m.yield->block_s));
    }
  }
  if (c.travel_time) {
    const TravelTimeCalibration& t = *c.travel_time;
    y += fmt::format(
        "travel_time:\n  experiment: {}\n  traversals: {}\n  jam_density_per_m: {}\n  discharge_carts_per_s: "
        "{}\n  greenshields_jam_density_per_m: {}\n  triangular_wave_speed_mps: {}\n  bpr_alpha: {}\n  "
        "bpr_beta: {}\n",
        t.experiment, t.traversals, Six(t.jam_density_per_m), Six(t.discharge_carts_per_s),
        Six(t.greenshields_jam_density_per_m), Six(t.triangular_wave_speed_mps), Six(t.bpr_alpha),
        Six(t.bpr_beta));
  }
  return y;
}

}  // namespace bagflow::network
