// The experiments of the travel-time study (docs/travel-time.md): the demand ramp, the jam behind slowed
// bottleneck tracks, and the fundamental diagram read from SUMO's detectors.
#include "studies/travel_time.h"

#include <algorithm>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "core/error.h"
#include "sumo_plant/detector_outputs.h"

namespace bagflow::studies {
namespace {

// ---------------------------------------------------------------------------------------------------------
// The stress ramp.

// The highest rate of each (origin, destination) pair, in the scenario's order of first appearance.
std::vector<std::pair<std::pair<std::string, std::string>, double>> PeakRates(const network::Scenario& s) {
  std::vector<std::pair<std::pair<std::string, std::string>, double>> peaks;
  for (const network::OdDemand& od : s.demand.nominal) {
    double rate = 0.0;
    for (const network::RateSegment& seg : od.segments) rate = std::max(rate, seg.bags_per_s);
    const std::pair<std::string, std::string> pair{od.origin, od.destination};
    const auto it = std::find_if(peaks.begin(), peaks.end(), [&](const auto& p) { return p.first == pair; });
    if (it == peaks.end()) {
      peaks.push_back({pair, rate});
    } else {
      it->second = std::max(it->second, rate);
    }
  }
  return peaks;
}

}  // namespace

std::string StressRamp::Validate() const {
  if (!(ramp_s >= 0)) return fmt::format("ramp_s {} must be >= 0 (0: the scenario's duration)", ramp_s);
  if (!(hold_s >= 0)) return fmt::format("hold_s {} must be >= 0", hold_s);
  if (!(peak_factor > 0)) return fmt::format("peak_factor {} must be > 0", peak_factor);
  if (pieces < 1) return fmt::format("pieces {} must be >= 1", pieces);
  return "";
}

network::Scenario StressScenario(const network::Scenario& base, const StressRamp& ramp) {
  if (const std::string error = ramp.Validate(); !error.empty()) throw core::InputError("stress ramp", error);
  const auto peaks = PeakRates(base);
  if (peaks.empty()) {
    throw core::InputError(base.source_path,
                           fmt::format("scenario '{}' has no demand rates to ramp up", base.name));
  }
  network::Scenario s = base;
  s.name = base.name + "-stress";
  const double ramp_s = ramp.ramp_s > 0 ? ramp.ramp_s : base.time.duration_s;
  s.time.duration_s = ramp_s + ramp.hold_s;
  s.demand.nominal.clear();
  s.demand.manifest.clear();
  s.demand.manifest_path.clear();
  s.demand.disturbance = {};
  s.faults.clear();
  const double piece_s = ramp_s / ramp.pieces;
  for (const auto& [pair, rate] : peaks) {
    network::OdDemand od;
    od.origin = pair.first;
    od.destination = pair.second;
    const double peak = ramp.peak_factor * rate;
    for (int i = 0; i < ramp.pieces; ++i) {
      od.segments.push_back({i * piece_s, (i + 1) * piece_s, peak * (i + 1) / ramp.pieces});
    }
    if (ramp.hold_s > 0) od.segments.push_back({ramp_s, s.time.duration_s, peak});
    s.demand.nominal.push_back(std::move(od));
  }
  // Every bag is wanted from t = 0 to beyond the end: no early bag is parked in the EBS, none is late.
  for (network::Station& st : s.stations) {
    if (st.window) st.window = network::TimeWindow{0.0, s.time.duration_s + 1.0};
  }
  return s;
}

std::string JamExperiment::Validate() const {
  if (const std::string error = ramp.Validate(); !error.empty()) return error;
  if (!(bottleneck_speed_mps > 0)) {
    return fmt::format("bottleneck speed {} m/s must be > 0", bottleneck_speed_mps);
  }
  return "";
}

std::vector<int> BottleneckTracks(const network::Scenario& scenario) {
  // Where each unloading station's track begins (link view), or the station's junction (node view).
  std::vector<std::string> entries;
  std::vector<std::string> station_tracks;
  for (const network::Station& st : scenario.stations) {
    if (st.kind != network::StationKind::kUnloading) continue;
    const int link = st.link.empty() ? -1 : scenario.TrackIndex(st.link);
    entries.push_back(link >= 0 ? scenario.tracks[link].from : st.junction);
    if (link >= 0) station_tracks.push_back(st.link);
  }
  std::vector<int> tracks;
  for (std::size_t t = 0; t < scenario.tracks.size(); ++t) {
    const network::Track& track = scenario.tracks[t];
    if (std::find(station_tracks.begin(), station_tracks.end(), track.id) != station_tracks.end()) continue;
    if (std::find(entries.begin(), entries.end(), track.to) != entries.end()) {
      tracks.push_back(static_cast<int>(t));
    }
  }
  return tracks;
}

network::Scenario JamScenario(const network::Scenario& base, const JamExperiment& jam) {
  if (const std::string error = jam.Validate(); !error.empty())
    throw core::InputError("jam experiment", error);
  network::Scenario s = StressScenario(base, jam.ramp);
  s.name = base.name + "-jam";
  const std::vector<int> bottlenecks = BottleneckTracks(s);
  if (bottlenecks.empty()) {
    throw core::InputError(base.source_path,
                           fmt::format("scenario '{}': no track ends where an unloading station's track "
                                       "begins (nothing for the jam experiment to slow)",
                                       base.name));
  }
  for (const int t : bottlenecks) s.tracks[t].speed_limit_mps = jam.bottleneck_speed_mps;
  s.plant.gridlock_s = 0.0;  // the jam is held on purpose
  if (std::find(s.sumo.outputs.begin(), s.sumo.outputs.end(), "detectors") == s.sumo.outputs.end()) {
    s.sumo.outputs.push_back("detectors");
  }
  return s;
}

std::vector<FundamentalDiagramPoint> ReadFundamentalDiagram(const network::Scenario& scenario,
                                                            const std::string& sumo_dir) {
  const std::vector<sumo_plant::DetectorSample> samples = sumo_plant::ReadDetectorOutputs(sumo_dir);
  std::vector<FundamentalDiagramPoint> points;
  for (const network::Track& track : scenario.tracks) {
    for (const sumo_plant::DetectorSample& i : samples) {
      if (i.edge != track.id || !(i.end_s > i.begin_s)) continue;
      FundamentalDiagramPoint p;
      p.track = track.id;
      p.begin_s = i.begin_s;
      p.end_s = i.end_s;
      p.density_per_m = i.mean_vehicles / track.length_m;
      p.flow_carts_per_s = i.loop_vehicles / (i.end_s - i.begin_s);
      p.speed_mps = i.mean_speed_mps;
      points.push_back(p);
    }
  }
  return points;
}

std::string FundamentalDiagramCsv(const std::vector<FundamentalDiagramPoint>& points) {
  std::string csv = "track,begin_s,end_s,density_per_m,flow_carts_per_s,speed_mps\n";
  for (const FundamentalDiagramPoint& p : points) {
    csv += fmt::format("{},{},{},{},{},{}\n", co_sim::CsvField(p.track), co_sim::CsvNumber(p.begin_s),
                       co_sim::CsvNumber(p.end_s), co_sim::CsvNumber(p.density_per_m),
                       co_sim::CsvNumber(p.flow_carts_per_s), co_sim::CsvNumber(p.speed_mps));
  }
  return csv;
}

}  // namespace bagflow::studies
