#include "studies/travel_time.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "co_sim/outputs.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "core/files.h"
#include "core/gnuplot.h"
#include "core/steps.h"
#include "sumo_bridge/traversal.h"
#include "sumo_plant/detector_outputs.h"

namespace bagflow::studies {

using co_sim::CsvField;
using co_sim::CsvNumber;

namespace {

constexpr int kModels = kTravelTimeModelCount;
constexpr char kScriptFile[] = "travel_time.gp";
constexpr char kPlotLogFile[] = "travel_time_plots.log";
constexpr char kMeansPng[] = "travel_time.png";
constexpr char kScatterPng[] = "travel_time_scatter.png";

int ModelIndex(TravelTimeModel model) { return static_cast<int>(model); }

// ---------------------------------------------------------------------------------------------------------
// The analysis.

// The traversals of one group, gathered before the errors are computed.
struct Bucket {
  std::vector<double> measured;
  std::vector<double> predicted[kModels];
  int held = 0;
};

void AddToBucket(Bucket& b, double measured_s, const double (&predicted)[kModels], bool held) {
  b.measured.push_back(measured_s);
  for (int m = 0; m < kModels; ++m) b.predicted[m].push_back(predicted[m]);
  if (held) ++b.held;
}

// One row per model for a bucket.
void AppendRows(const Bucket& b, TravelTimeRow base, std::vector<TravelTimeRow>* rows) {
  if (b.measured.empty()) return;
  base.held = b.held;
  for (TravelTimeModel model : kTravelTimeModels) {
    TravelTimeRow row = base;
    row.model = model;
    row.errors = ComputeErrors(b.measured, b.predicted[ModelIndex(model)]);
    rows->push_back(row);
  }
}

// The buckets of one group: by bin, all, by track.
struct Group {
  std::vector<Bucket> by_bin;
  Bucket all;
  std::vector<Bucket> by_track;
};

// One row set per occupancy bin of `g`, on top of `base` (its group and class set).
void AppendBinRows(const network::Scenario& s, const Group& g, int bins, TravelTimeRow base,
                   std::vector<TravelTimeRow>* rows) {
  const double jam_density_per_m = 1.0 / s.carts.SpaceM();
  for (int bin = 0; bin < bins; ++bin) {
    base.bin = bin;
    base.occupancy_lo = static_cast<double>(bin) / bins;
    base.occupancy_hi = static_cast<double>(bin + 1) / bins;
    base.density_lo_per_m = base.occupancy_lo * jam_density_per_m;
    base.density_hi_per_m = base.occupancy_hi * jam_density_per_m;
    AppendRows(g.by_bin[bin], base, rows);
  }
}

void AppendGroupRows(const network::Scenario& s, const std::string& name, const Group& g, int bins,
                     std::vector<TravelTimeRow>* rows) {
  const double jam_density_per_m = 1.0 / s.carts.SpaceM();
  TravelTimeRow base;
  base.group = name;
  AppendBinRows(s, g, bins, base, rows);
  base.bin = -1;
  base.occupancy_lo = 0.0;
  base.occupancy_hi = 1.0;
  base.density_lo_per_m = 0.0;
  base.density_hi_per_m = jam_density_per_m;
  AppendRows(g.all, base, rows);
  for (std::size_t t = 0; t < s.tracks.size(); ++t) {
    base.track = s.tracks[t].id;
    AppendRows(g.by_track[t], base, rows);
  }
}

// The by-bin rows of one track class.
void AppendClassRows(const network::Scenario& s, const std::string& name, const std::string& track_class,
                     const Group& g, int bins, std::vector<TravelTimeRow>* rows) {
  TravelTimeRow base;
  base.group = name;
  base.track_class = track_class;
  AppendBinRows(s, g, bins, base, rows);
}

// ---------------------------------------------------------------------------------------------------------
// The table and the plots.

std::string Cell(const ErrorStats& e) {
  return fmt::format("{:5.2f} {:5.2f} {:+6.2f}", e.mae_s, e.rmse_s, e.bias_s);
}

// The rows of `group` with `track` "" (all tracks), keyed by bin, models in order.
std::map<int, std::vector<const TravelTimeRow*>> RowsByBin(const TravelTimeAnalysis& a,
                                                           const std::string& group) {
  std::map<int, std::vector<const TravelTimeRow*>> by_bin;
  for (const TravelTimeRow& r : a.rows) {
    if (r.group == group && r.track.empty() && r.track_class.empty()) by_bin[r.bin].push_back(&r);
  }
  return by_bin;
}

using core::GnuplotString;

// Each model's title and colour in the plots, in kTravelTimeModels order.
constexpr const char* kModelTitles[kModels] = {"free flow s/v",
                                               "thesis k_l Dt",
                                               "thesis + x_l/u_max",
                                               "thesis + x_l/mu (fitted)",
                                               "Greenshields",
                                               "triangular FD",
                                               "BPR"};
constexpr const char* kModelColours[kModels] = {"#1565c0", "#c62828", "#2e7d32", "#ef6c00",
                                                "#6a1b9a", "#00838f", "#795548"};

std::string ModelColumns() {
  std::string columns;
  for (TravelTimeModel m : kTravelTimeModels) columns += fmt::format(" {}", ToString(m));
  return columns;
}

// The gnuplot script: data blocks for the bin means and the single traversals, then the two figures.
std::string PlotScript(const TravelTimeAnalysis& a, const std::string& title) {
  std::string gp;
  gp += "$bins << EOD\n# occupancy_mid measured" + ModelColumns() + " count\n";
  for (const auto& [bin, rows] : RowsByBin(a, "network")) {
    if (bin < 0) continue;
    const TravelTimeRow& r = *rows.front();
    gp += fmt::format("{} {}", CsvNumber(0.5 * (r.occupancy_lo + r.occupancy_hi)),
                      CsvNumber(r.errors.measured_mean_s));
    for (const TravelTimeRow* m : rows) gp += fmt::format(" {}", CsvNumber(m->errors.predicted_mean_s));
    gp += fmt::format(" {}\n", r.errors.count);
  }
  gp += "EOD\n$points << EOD\n# occupancy measured" + ModelColumns() + "\n";
  for (const TravelTimeAnalysis::Point& p : a.points) {
    gp += fmt::format("{} {}", CsvNumber(p.occupancy), CsvNumber(p.measured_s));
    for (const double predicted : p.predicted_s) gp += fmt::format(" {}", CsvNumber(predicted));
    gp += "\n";
  }
  gp += "EOD\n";
  gp += "set terminal pngcairo size 1100,600 noenhanced font 'sans,10'\nset grid\nset key top left\n";
  gp += fmt::format("set output '{}'\n", kMeansPng);
  gp +=
      "set title " + GnuplotString(title + ": traversal time by occupancy at entry (network tracks)") + "\n";
  gp += "set xlabel 'occupancy at entry: other carts on the track x l_DCV / s_l'\n";
  gp += "set ylabel 'traversal time [s] (log scale)'\nset xrange [0:1]\nset logscale y\nset yrange [*:*]\n";
  gp +=
      "plot $points using 1:2 with points pt 7 ps 0.3 lc rgb '#bdbdbd' title 'measured (each traversal)', "
      "\\\n"
      "     $bins using 1:2 with linespoints lw 2 pt 7 lc rgb 'black' title 'measured (bin mean)'";
  for (int m = 0; m < kModels; ++m) {
    gp += fmt::format(", \\\n     $bins using 1:{} with linespoints lw 2 lc rgb '{}' title '{}'", m + 3,
                      kModelColours[m], kModelTitles[m]);
  }
  gp += "\n";
  gp += fmt::format("set output '{}'\n", kScatterPng);
  gp += "set title " + GnuplotString(title + ": predicted against measured traversal time (network tracks)") +
        "\n";
  gp +=
      "set xlabel 'measured [s] (log scale)'\nset ylabel 'predicted [s] (log scale)'\nset logscale xy\n"
      "set xrange [*:*]\nset yrange [*:*]\nplot ";
  for (int m = 0; m < kModels; ++m) {
    gp += fmt::format("$points using 2:{} with points pt 7 ps 0.4 lc rgb '{}' title '{}', \\\n     ", m + 3,
                      kModelColours[m], kModelTitles[m]);
  }
  gp += "x with lines lc rgb 'black' title 'predicted = measured'\n";
  return gp;
}

std::vector<std::string> DrawPlots(const TravelTimeAnalysis& a, const std::string& title,
                                   const std::string& dir, const std::string& gnuplot) {
  if (a.points.empty()) return {};
  const std::filesystem::path d(dir);
  core::WriteFileAtomically((d / kScriptFile).string(), PlotScript(a, title));
  const std::string log = (d / kPlotLogFile).string();
  const core::ProcessResult result = core::RunGnuplot({gnuplot, (d / kScriptFile).string(), dir, log});
  if (!result.ok()) {
    throw core::RuntimeError(fmt::format("gnuplot failed (exit code {}) on {}; see {}", result.exit_code,
                                         (d / kScriptFile).string(), log));
  }
  std::vector<std::string> pngs;
  for (const char* png : {kMeansPng, kScatterPng}) {
    if (!std::filesystem::is_regular_file(d / png)) {
      throw core::RuntimeError(fmt::format("gnuplot wrote no {}; see {}", (d / png).string(), log));
    }
    pngs.push_back((d / png).string());
  }
  return pngs;
}

void WriteText(const std::string& path, const std::string& text) { core::WriteFileAtomically(path, text); }

}  // namespace

// ---------------------------------------------------------------------------------------------------------

std::vector<TraversalSample> ParseTraversalsCsv(const std::string& text, const std::string& where) {
  std::vector<TraversalSample> samples;
  for (sumo_bridge::Traversal& t : sumo_bridge::ParseTraversalsCsv(text, where)) {
    samples.push_back({std::move(t.cart), std::move(t.track), t.entry_s, t.travel_s(),
                       t.carts_on_track_at_entry, t.halting_on_track_at_entry, t.from_parking, t.to_parking,
                       t.held});
  }
  return samples;
}

const char* ToString(TravelTimeModel model) {
  switch (model) {
    case TravelTimeModel::kFreeFlow:
      return "free_flow";
    case TravelTimeModel::kThesis:
      return "thesis";
    case TravelTimeModel::kThesisDischarge:
      return "thesis_discharge";
    case TravelTimeModel::kThesisFitted:
      return "thesis_fitted";
    case TravelTimeModel::kGreenshields:
      return "greenshields";
    case TravelTimeModel::kTriangular:
      return "triangular";
    case TravelTimeModel::kBpr:
      return "bpr";
  }
  return "?";
}

TrackPhysics PhysicsOf(const network::Scenario& scenario, int track) {
  BAGFLOW_ASSERT(track >= 0 && track < static_cast<int>(scenario.tracks.size()), "track index {}", track);
  const network::Track& t = scenario.tracks[track];
  TrackPhysics p;
  p.length_m = t.length_m;
  p.speed_mps = scenario.TrackSpeedMps(t);
  p.space_m = scenario.carts.SpaceM();
  p.dt_s = scenario.time.dt_s;
  p.discharge_carts_per_s = scenario.controller.u_max_carts_per_s;
  return p;
}

int ThesisTravelSteps(const TrackPhysics& track, int queued_carts) {
  // (2.15): the free part of the track, s_l − x_l·l_DCV, covered at v; a queue filling the track leaves none.
  const double free_m = std::max(0.0, track.length_m - queued_carts * track.space_m);
  return core::CeilSteps(free_m / track.speed_mps, track.dt_s, 1).steps;
}

double PredictTravelS(TravelTimeModel model, const TrackPhysics& track, int queued_carts,
                      int carts_on_track) {
  const double density_per_m = carts_on_track / track.length_m;
  const double jam_density_per_m = 1.0 / track.space_m;
  switch (model) {
    case TravelTimeModel::kFreeFlow:
      return track.length_m / track.speed_mps;
    case TravelTimeModel::kThesis:
      return ThesisTravelSteps(track, queued_carts) * track.dt_s;
    case TravelTimeModel::kThesisDischarge:
      return ThesisTravelSteps(track, queued_carts) * track.dt_s + queued_carts / track.discharge_carts_per_s;
    case TravelTimeModel::kThesisFitted:
      return ThesisTravelSteps(track, queued_carts) * track.dt_s +
             (track.fitted_discharge_carts_per_s > 0 ? queued_carts / track.fitted_discharge_carts_per_s
                                                     : 0.0);
    case TravelTimeModel::kGreenshields:
      return GreenshieldsTravelS(track.greenshields, track.length_m, track.speed_mps, density_per_m);
    case TravelTimeModel::kTriangular:
      return TriangularTravelS(track.triangular, track.length_m, track.speed_mps, density_per_m,
                               jam_density_per_m);
    case TravelTimeModel::kBpr:
      return BprTravelS(track.bpr, track.length_m, track.speed_mps, density_per_m, jam_density_per_m);
  }
  return 0.0;
}

FittedModels FitModels(const network::Scenario& scenario, const std::vector<TraversalSample>& samples) {
  FittedModels f;
  f.discharge_carts_per_s = FitDischargeRate(scenario, samples);
  std::vector<DensityObservation> obs;
  for (const TraversalSample& t : samples) {
    const int track = scenario.TrackIndex(t.track);
    if (track < 0 || !t.travel_s || *t.travel_s <= 0 || t.from_parking || t.to_parking) continue;
    const TrackPhysics p = PhysicsOf(scenario, track);
    obs.push_back({p.length_m, p.speed_mps, t.carts_on_track / p.length_m, 1.0 / p.space_m, *t.travel_s});
  }
  f.traversals = static_cast<int>(obs.size());
  f.greenshields = FitGreenshields(obs);
  f.triangular = FitTriangular(obs);
  f.bpr = FitBpr(obs);
  return f;
}

std::vector<int> TrackHalves(const network::Scenario& scenario) {
  std::map<std::string, int> seen;
  std::vector<int> half(scenario.tracks.size());
  for (std::size_t t = 0; t < scenario.tracks.size(); ++t) half[t] = seen[TrackClass(scenario, t)]++ % 2;
  return half;
}

std::string TrackClass(const network::Scenario& scenario, int track) {
  BAGFLOW_ASSERT(track >= 0 && track < static_cast<int>(scenario.tracks.size()), "track index {}", track);
  const network::Track& t = scenario.tracks[track];
  const bool merge = std::any_of(scenario.tracks.begin(), scenario.tracks.end(),
                                 [&](const network::Track& o) { return o.id != t.id && o.to == t.to; });
  return fmt::format("{}m_{}mps_{}", core::FormatNumber(t.length_m),
                     core::FormatNumber(scenario.TrackSpeedMps(t)), merge ? "merge" : "nomerge");
}

double FitDischargeRate(const network::Scenario& scenario, const std::vector<TraversalSample>& samples) {
  // min over c of Σ (t − k_l·Δt − c·x)²: c = Σ x·(t − k_l·Δt) / Σ x², μ̂ = 1 / c.
  double xr = 0.0, xx = 0.0;
  for (const TraversalSample& t : samples) {
    const int track = scenario.TrackIndex(t.track);
    if (track < 0 || !t.travel_s || t.from_parking || t.to_parking || t.halting_on_track == 0) continue;
    const TrackPhysics physics = PhysicsOf(scenario, track);
    const double rest_s = *t.travel_s - ThesisTravelSteps(physics, t.halting_on_track) * physics.dt_s;
    xr += t.halting_on_track * rest_s;
    xx += static_cast<double>(t.halting_on_track) * t.halting_on_track;
  }
  return xx > 0 && xr > 0 ? xx / xr : 0.0;
}

ErrorStats ComputeErrors(const std::vector<double>& measured, const std::vector<double>& predicted) {
  BAGFLOW_ASSERT(measured.size() == predicted.size(), "{} measured, {} predicted", measured.size(),
                 predicted.size());
  ErrorStats e;
  e.count = static_cast<int>(measured.size());
  if (e.count == 0) return e;
  double squares = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double error = predicted[i] - measured[i];
    e.measured_mean_s += measured[i];
    e.predicted_mean_s += predicted[i];
    e.mae_s += std::abs(error);
    e.bias_s += error;
    squares += error * error;
  }
  e.measured_mean_s /= e.count;
  e.predicted_mean_s /= e.count;
  e.mae_s /= e.count;
  e.bias_s /= e.count;
  e.rmse_s = std::sqrt(squares / e.count);
  return e;
}

double Occupancy(const TrackPhysics& track, int carts_on_track) {
  return std::clamp(carts_on_track * track.space_m / track.length_m, 0.0, 1.0);
}

int OccupancyBin(double occupancy, int bins) {
  BAGFLOW_ASSERT(bins >= 1, "bins {}", bins);
  return std::clamp(static_cast<int>(std::floor(occupancy * bins)), 0, bins - 1);
}

TravelTimeAnalysis AnalyseTraversals(const network::Scenario& scenario,
                                     const std::vector<TraversalSample>& samples, int bins,
                                     const std::vector<int>* half) {
  BAGFLOW_ASSERT(bins >= 1, "bins {}", bins);
  BAGFLOW_ASSERT(!half || half->size() == samples.size(), "{} halves for {} samples", half->size(),
                 samples.size());
  TravelTimeAnalysis a;
  a.bins = bins;
  a.traversals = static_cast<int>(samples.size());
  a.u_max_carts_per_s = scenario.controller.u_max_carts_per_s;
  a.fit_all = FitModels(scenario, samples);
  a.fitted_discharge_carts_per_s = a.fit_all.discharge_carts_per_s;
  if (half) {
    a.out_of_sample = true;
    for (int h = 0; h < 2; ++h) {
      std::vector<TraversalSample> part;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        if ((*half)[i] == h) part.push_back(samples[i]);
      }
      a.fit_half[h] = FitModels(scenario, part);
    }
  }
  Group groups[2];  // network, parking
  std::map<std::string, Group> classes[2];
  std::vector<std::string> class_of(scenario.tracks.size());
  for (std::size_t t = 0; t < scenario.tracks.size(); ++t) class_of[t] = TrackClass(scenario, t);
  for (Group& g : groups) {
    g.by_bin.resize(bins);
    g.by_track.resize(scenario.tracks.size());
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const TraversalSample& t = samples[i];
    const int track = scenario.TrackIndex(t.track);
    if (track < 0) {
      ++a.off_tracks;
      continue;
    }
    if (!t.travel_s) {
      ++a.censored;
      continue;
    }
    TrackPhysics physics = PhysicsOf(scenario, track);
    // Out of sample: a traversal of one half is predicted with the other half's fit.
    const FittedModels& fit = half ? a.fit_half[1 - (*half)[i]] : a.fit_all;
    physics.fitted_discharge_carts_per_s = fit.discharge_carts_per_s;
    physics.greenshields = fit.greenshields;
    physics.triangular = fit.triangular;
    physics.bpr = fit.bpr;
    double predicted[kModels];
    for (TravelTimeModel m : kTravelTimeModels)
      predicted[ModelIndex(m)] = PredictTravelS(m, physics, t.halting_on_track, t.carts_on_track);
    const double occupancy = Occupancy(physics, t.carts_on_track);
    const bool parking = t.from_parking || t.to_parking;
    Group& g = groups[parking ? 1 : 0];
    ++(parking ? a.parking : a.network);
    AddToBucket(g.by_bin[OccupancyBin(occupancy, bins)], *t.travel_s, predicted, t.held);
    AddToBucket(g.all, *t.travel_s, predicted, t.held);
    AddToBucket(g.by_track[track], *t.travel_s, predicted, t.held);
    Group& c = classes[parking ? 1 : 0][class_of[track]];
    if (c.by_bin.empty()) c.by_bin.resize(bins);
    AddToBucket(c.by_bin[OccupancyBin(occupancy, bins)], *t.travel_s, predicted, t.held);
    if (!parking) {
      TravelTimeAnalysis::Point p;
      p.occupancy = occupancy;
      p.measured_s = *t.travel_s;
      std::copy(std::begin(predicted), std::end(predicted), std::begin(p.predicted_s));
      a.points.push_back(p);
    }
  }
  for (int g = 0; g < 2; ++g) {
    const char* name = g == 0 ? "network" : "parking";
    AppendGroupRows(scenario, name, groups[g], bins, &a.rows);
    for (const auto& [track_class, c] : classes[g])
      AppendClassRows(scenario, name, track_class, c, bins, &a.rows);
  }
  return a;
}

namespace {

std::string FitLine(const FittedModels& f) {
  return fmt::format(
      "mu {:.3g} carts/s, Greenshields rho_G {:.3g} carts/m, triangular w {:.3g} m/s, BPR alpha {:.3g} "
      "beta {:.3g} ({} traversals)",
      f.discharge_carts_per_s, f.greenshields.jam_density_per_m, f.triangular.wave_speed_mps, f.bpr.alpha,
      f.bpr.beta, f.traversals);
}

// Traversals per class and bin of the network group: does every class reach every density?
std::string ClassCounts(const TravelTimeAnalysis& a) {
  std::map<std::string, std::vector<int>> counts;
  for (const TravelTimeRow& r : a.rows) {
    if (r.group != "network" || r.track_class.empty() || r.model != TravelTimeModel::kFreeFlow) continue;
    std::vector<int>& c = counts[r.track_class];
    c.resize(a.bins, 0);
    c[r.bin] = r.errors.count;
  }
  if (counts.empty()) return "";
  std::string t = fmt::format("\nnetwork traversals per track class and occupancy bin\n{:<24}", "class");
  for (int bin = 0; bin < a.bins; ++bin) {
    t += fmt::format(" {:>11}",
                     fmt::format("[{:.2f},{:.2f}{}", static_cast<double>(bin) / a.bins,
                                 static_cast<double>(bin + 1) / a.bins, bin == a.bins - 1 ? "]" : ")"));
  }
  t += "\n";
  for (const auto& [track_class, c] : counts) {
    t += fmt::format("{:<24}", track_class);
    for (const int n : c) t += fmt::format(" {:>11}", n);
    t += "\n";
  }
  return t;
}

}  // namespace

std::string TravelTimeTable(const TravelTimeAnalysis& a, const std::string& title) {
  std::string t = fmt::format(
      "{}\n{} traversals: {} on network tracks, {} from/to parking (apart), {} censored (still on a track at "
      "the end), {} on stations' spurs (left out)\n",
      title, a.traversals, a.network, a.parking, a.censored, a.off_tracks);
  t += fmt::format(
      "models: free flow s/v; thesis k_l*dt (x_l = carts halting at entry); thesis + x_l / u_max (u_max = {} "
      "carts/s); thesis + x_l / mu fitted; Greenshields, triangular FD and BPR in the density at entry\n",
      core::FormatNumber(a.u_max_carts_per_s));
  if (a.out_of_sample) {
    t += fmt::format("fits out of sample ({}): each half predicted with the other half's fit\n", a.split);
    for (int h = 0; h < 2; ++h) t += fmt::format("  fit on half {}: {}\n", h, FitLine(a.fit_half[h]));
  } else {
    t += "fits in sample (on these traversals)\n";
  }
  t += fmt::format("  fit on all: {}\n", FitLine(a.fit_all));
  t += "error = predicted - measured [s]; per model: MAE RMSE bias\n";
  std::string header =
      fmt::format("{:<13} {:>11} {:>5} {:>4} {:>6}", "occupancy", "carts/m", "n", "held", "meas s");
  for (TravelTimeModel m : kTravelTimeModels) header += fmt::format(" | {:^18}", ToString(m));
  header += "\n";
  for (const char* group : {"network", "parking"}) {
    const auto by_bin = RowsByBin(a, group);
    if (by_bin.empty()) continue;
    t += fmt::format("\n{} tracks{}\n", group,
                     std::string(group) == "parking" ? " (entered from or left into a parking area)" : "");
    t += header;
    std::vector<int> order;  // the bins, then all occupancies (bin -1) last
    for (const auto& entry : by_bin) {
      if (entry.first >= 0) order.push_back(entry.first);
    }
    if (by_bin.count(-1)) order.push_back(-1);
    for (const int bin : order) {
      const std::vector<const TravelTimeRow*>& rows = by_bin.at(bin);
      const TravelTimeRow& r = *rows.front();
      const std::string occupancy = bin < 0 ? std::string("all")
                                            : fmt::format("[{:.2f}, {:.2f}{}", r.occupancy_lo, r.occupancy_hi,
                                                          bin == a.bins - 1 ? "]" : ")");
      const std::string density = fmt::format("{:.3f}-{:.3f}", r.density_lo_per_m, r.density_hi_per_m);
      t += fmt::format("{:<13} {:>11} {:>5} {:>4} {:>6.2f}", occupancy, density, r.errors.count, r.held,
                       r.errors.measured_mean_s);
      for (const TravelTimeRow* m : rows) t += " | " + Cell(m->errors);
      t += "\n";
    }
  }
  t += ClassCounts(a);
  return t;
}

std::string TravelTimeCsv(const TravelTimeAnalysis& a) {
  std::string csv =
      "group,track,bin,occupancy_lo,occupancy_hi,density_lo_per_m,density_hi_per_m,traversals,held,model,"
      "measured_mean_s,predicted_mean_s,mae_s,rmse_s,bias_s,track_class\n";
  for (const TravelTimeRow& r : a.rows) {
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.group, CsvField(r.track),
                    r.bin < 0 ? std::string() : std::to_string(r.bin), CsvNumber(r.occupancy_lo),
                    CsvNumber(r.occupancy_hi), CsvNumber(r.density_lo_per_m), CsvNumber(r.density_hi_per_m),
                    r.errors.count, r.held, ToString(r.model), CsvNumber(r.errors.measured_mean_s),
                    CsvNumber(r.errors.predicted_mean_s), CsvNumber(r.errors.mae_s),
                    CsvNumber(r.errors.rmse_s), CsvNumber(r.errors.bias_s), CsvField(r.track_class));
  }
  return csv;
}

std::string TravelTimeFitYaml(const network::Scenario& scenario, const TravelTimeAnalysis& a,
                              const std::string& experiment) {
  const auto fit = [](const std::string& indent, const FittedModels& f) {
    std::string y;
    y += fmt::format("{}traversals: {}\n", indent, f.traversals);
    y += fmt::format("{}discharge_carts_per_s: {}\n", indent, CsvNumber(f.discharge_carts_per_s));
    y += fmt::format("{}greenshields_jam_density_per_m: {}\n", indent,
                     CsvNumber(f.greenshields.jam_density_per_m));
    y += fmt::format("{}triangular_wave_speed_mps: {}\n", indent, CsvNumber(f.triangular.wave_speed_mps));
    y += fmt::format("{}bpr_alpha: {}\n", indent, CsvNumber(f.bpr.alpha));
    y += fmt::format("{}bpr_beta: {}\n", indent, CsvNumber(f.bpr.beta));
    return y;
  };
  std::string y = "# Travel-time models fitted to SUMO traversals (docs/travel-time.md, docs/outputs.md).\n";
  y += fmt::format("scenario: {}\nexperiment: {}\n", scenario.name, experiment);
  y += fmt::format("jam_density_per_m: {}\n", CsvNumber(1.0 / scenario.carts.SpaceM()));
  y += fmt::format("u_max_carts_per_s: {}\n", CsvNumber(a.u_max_carts_per_s));
  y += "all:\n" + fit("  ", a.fit_all);
  if (a.out_of_sample) {
    y += fmt::format("split: \"{}\"\n", a.split);
    for (int h = 0; h < 2; ++h) y += fmt::format("half_{}:\n", h) + fit("  ", a.fit_half[h]);
  }
  return y;
}

std::string TravelTimeRequest::Validate() const {
  if (controller.empty()) return "--controller must not be empty";
  if (bins < 1 || bins > 100) return fmt::format("--bins {} must be in [1, 100]", bins);
  if (seed < 0) return fmt::format("--seed {} must be >= 0", seed);
  if (experiment != "jam" && experiment != "ramp") {
    return fmt::format("--experiment '{}' must be jam or ramp", experiment);
  }
  if (const std::string error = ramp.Validate(); !error.empty()) return error;
  if (const std::string error = jam.Validate(); !error.empty()) return error;
  return "";
}

namespace {

constexpr char kFitFile[] = "travel_time_fit.yaml";
constexpr char kFdFile[] = "fundamental_diagram.csv";
constexpr char kFdScript[] = "fundamental_diagram.gp";
constexpr char kFdPng[] = "fundamental_diagram.png";

struct OneRun {
  std::string run_dir;
  std::vector<TraversalSample> samples;
  std::string gridlock;  // "" or the table's note
};

OneRun RunOnce(const network::Scenario& s, const TravelTimeRequest& request, int seed,
               const std::string& out_dir) {
  co_sim::RunRequest run;
  run.plant = "sumo";
  run.controller = request.controller;
  run.out_dir = out_dir;
  run.seed = seed;
  run.plots = request.plots;
  run.progress = request.progress;
  OneRun one;
  const co_sim::RunResult ran = co_sim::RunScenario(s, run, &one.run_dir);
  const std::filesystem::path traversals = std::filesystem::path(one.run_dir) / kTraversalsFile;
  if (!std::filesystem::is_regular_file(traversals)) {
    throw core::RuntimeError(
        fmt::format("the SUMO run wrote no {} (expected {})", kTraversalsFile, traversals.string()));
  }
  one.samples = ParseTraversalsCsv(
      core::ReadRegularFile(traversals.string(), "traversal log", core::kAnySize), traversals.string());
  if (ran.kpi.gridlock) {
    one.gridlock = fmt::format("the run of seed {} ended in gridlock at t = {} s ({})\n", seed,
                               core::FormatNumber(ran.kpi.gridlock_t_s.value_or(0.0)),
                               ran.kpi.gridlock_where.value_or(""));
  }
  return one;
}

// Flow against density from SUMO's detectors, with the fitted triangular and Greenshields diagrams.
std::string FdScript(const network::Scenario& s, const std::vector<FundamentalDiagramPoint>& points,
                     const FittedModels& fit, const std::string& title) {
  double v_f = 0.0;
  for (const network::Track& t : s.tracks) v_f = std::max(v_f, s.TrackSpeedMps(t));
  const double rho_jam = 1.0 / s.carts.SpaceM();
  std::string gp = "$fd << EOD\n# density_per_m flow_carts_per_s\n";
  for (const FundamentalDiagramPoint& p : points) {
    gp += fmt::format("{} {}\n", CsvNumber(p.density_per_m), CsvNumber(p.flow_carts_per_s));
  }
  gp += "EOD\n";
  gp += "set terminal pngcairo size 1000,600 noenhanced font 'sans,10'\nset grid\nset key top right\n";
  gp += fmt::format("set output '{}'\n", kFdPng);
  gp += "set title " + GnuplotString(title + ": fundamental diagram from SUMO's detectors") + "\n";
  gp += "set xlabel 'density [carts/m] (lane-area detector)'\n";
  gp += "set ylabel 'flow [carts/s] (induction loop at the lane end)'\n";
  gp += fmt::format("set xrange [0:{}]\nset yrange [0:*]\nset samples 400\n", CsvNumber(rho_jam * 1.05));
  gp += fmt::format("vf = {}\nrj = {}\nw = {}\nrg = {}\n", CsvNumber(v_f), CsvNumber(rho_jam),
                    CsvNumber(fit.triangular.wave_speed_mps), CsvNumber(fit.greenshields.jam_density_per_m));
  gp +=
      "tri(x) = (w > 0) ? ((vf*x < w*(rj-x)) ? vf*x : ((x < rj) ? w*(rj-x) : 0)) : vf*x\n"
      "gs(x) = (rg > 0 && x < rg) ? vf*x*(1-x/rg) : 0\n"
      "plot $fd using 1:2 with points pt 7 ps 0.4 lc rgb '#616161' title 'SUMO (track x interval)', \\\n"
      "     tri(x) with lines lw 2 lc rgb '#00838f' title 'triangular (fitted w)', \\\n"
      "     gs(x) with lines lw 2 lc rgb '#6a1b9a' title 'Greenshields (fitted rho_G)'\n";
  return gp;
}

std::string DrawFd(const std::string& script, const std::string& dir, const std::string& gnuplot) {
  const std::filesystem::path d(dir);
  WriteText((d / kFdScript).string(), script);
  const std::string log = (d / kPlotLogFile).string();
  const core::ProcessResult result = core::RunGnuplot({gnuplot, (d / kFdScript).string(), dir, log});
  if (!result.ok() || !std::filesystem::is_regular_file(d / kFdPng)) {
    throw core::RuntimeError(fmt::format("gnuplot failed (exit code {}) on {}; see {}", result.exit_code,
                                         (d / kFdScript).string(), log));
  }
  return (d / kFdPng).string();
}

}  // namespace

TravelTimeResult RunTravelTimeStudy(const network::Scenario& scenario, const TravelTimeRequest& request) {
  if (const std::string error = request.Validate(); !error.empty()) {
    throw core::InputError("bagflow travel-time", error);
  }
  TravelTimeResult result;
  result.out_dir =
      request.out_dir.empty() ? fmt::format("runs/{}-travel-time", scenario.name) : request.out_dir;
  const std::filesystem::path out(result.out_dir);
  const bool jam = request.experiment == "jam";
  const network::Scenario study =
      jam ? JamScenario(scenario, request.jam) : StressScenario(scenario, request.ramp);
  std::string notes, title;
  std::vector<FundamentalDiagramPoint> fd;
  if (jam) {
    OneRun one = RunOnce(study, request, request.seed, (out / "run").string());
    result.run_dirs.push_back(one.run_dir);
    notes += one.gridlock;
    // The tracks split in two halves: every fitted model is evaluated on the tracks it was not fitted on.
    const std::vector<int> track_half = TrackHalves(study);
    std::vector<int> half;
    for (const TraversalSample& t : one.samples) {
      const int track = study.TrackIndex(t.track);
      half.push_back(track < 0 ? 0 : track_half[track]);
    }
    result.analysis = AnalyseTraversals(study, one.samples, request.bins, &half);
    result.analysis.split = "tracks alternately in halves 0 and 1 within each track class";
    fd = ReadFundamentalDiagram(study, (std::filesystem::path(one.run_dir) / "sumo").string());
    title = fmt::format(
        "{} on SUMO, {} controller, seed {}, demand ramped to {} x peak over {} s and held {} s, "
        "bottleneck tracks at {} m/s",
        scenario.name, request.controller, request.seed, core::FormatNumber(request.jam.ramp.peak_factor),
        core::FormatNumber(study.time.duration_s - request.jam.ramp.hold_s),
        core::FormatNumber(request.jam.ramp.hold_s), core::FormatNumber(request.jam.bottleneck_speed_mps));
  } else {
    OneRun one = RunOnce(study, request, request.seed, (out / "run").string());
    result.run_dirs.push_back(one.run_dir);
    notes += one.gridlock;
    result.analysis = AnalyseTraversals(study, one.samples, request.bins);
    title =
        fmt::format("{} on SUMO, {} controller, seed {}, demand ramped to {} x peak over {} s", scenario.name,
                    request.controller, request.seed, core::FormatNumber(request.ramp.peak_factor),
                    core::FormatNumber(study.time.duration_s - request.ramp.hold_s));
  }
  result.run_dir = result.run_dirs.front();
  result.table = TravelTimeTable(result.analysis, title);
  if (!notes.empty()) result.table += "\n" + notes;
  const std::string csv = (out / kTravelTimeFile).string();
  WriteText(csv, TravelTimeCsv(result.analysis));
  result.files.push_back(csv);
  const std::string fit = (out / kFitFile).string();
  WriteText(fit, TravelTimeFitYaml(study, result.analysis, request.experiment));
  result.files.push_back(fit);
  if (jam) {
    const std::string fd_csv = (out / kFdFile).string();
    WriteText(fd_csv, FundamentalDiagramCsv(fd));
    result.files.push_back(fd_csv);
  }
  if (request.plots) {
    for (const std::string& png : DrawPlots(result.analysis, title, result.out_dir, request.gnuplot)) {
      result.files.push_back(png);
    }
    if (jam && !fd.empty()) {
      result.files.push_back(DrawFd(FdScript(study, fd, result.analysis.fit_all, scenario.name),
                                    result.out_dir, request.gnuplot));
    }
  }
  return result;
}

}  // namespace bagflow::studies
