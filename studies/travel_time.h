#pragma once
/// \file
/// Travel-time validation against SUMO (docs/travel-time.md). A scenario is run on the SUMO plant in an
/// experiment that drives its tracks from free flow to jam (the jam experiment: a stress ramp held behind
/// slowed bottleneck tracks; or the plain stress ramp); every cart's pass over every track (the run
/// directory's traversals.csv, sumo_bridge/traversal.h) is compared with seven predictions:
///  - free flow: s_l / v;
///  - the thesis' queue-dependent travel time (2.15): k_l·Δt, k_l = ⌈(s_l − x_l·l_DCV)/(v·Δt)⌉, at least 1,
///    with x_l the carts queued (halting) on the track when the cart entered it;
///  - the thesis with queue discharge: k_l·Δt + x_l / u_max, the time to reach the queue's tail plus the time
///    the queue ahead needs to leave at the model's discharge limit (what the node model's x_{l,z} does);
///  - the same with the discharge rate fitted (least squares): the fitted queue model;
///  - Greenshields, a triangular fundamental diagram and BPR in the density at entry (density_models.h).
/// The fitted models are fitted on one half of the tracks and evaluated on the other (jam) or in sample
/// (ramp). Errors (mean absolute, RMSE, bias) are reported by the track's occupancy at entry, in bins.

#include <optional>
#include <string>
#include <vector>

#include "network/scenario.h"
#include "studies/density_models.h"

namespace bagflow::studies {

inline constexpr char kTraversalsFile[] = "traversals.csv";
inline constexpr char kTravelTimeFile[] = "travel_time.csv";

/// The stress demand: every demand pair of the scenario is active over the whole ramp, its rate rising
/// linearly (in `pieces` piecewise-constant segments, segment i at (i + 1) / pieces of the peak) from near 0
/// to `peak_factor` × the pair's highest rate in the scenario over [0, ramp_s), then held at the peak for
/// `hold_s`. The run lasts ramp_s + hold_s; the time windows are widened to the whole run (every bag is
/// wanted at once, so the controller sends it straight) and the scenario's faults are dropped.
struct StressRamp {
  double ramp_s = 0.0;  ///< 0 = the scenario's duration
  double hold_s = 0.0;
  double peak_factor = 2.0;
  int pieces = 10;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// The scenario under the stress ramp (named "<name>-stress"). Throws core::InputError when the scenario
/// has no demand rates to ramp or `ramp` is invalid.
network::Scenario StressScenario(const network::Scenario& base, const StressRamp& ramp);

/// The jam experiment (the default of `bagflow travel-time`): the stress ramp, held at its peak, with every
/// track that ends where an unloading station's track begins (its bottleneck tracks) slowed to
/// `bottleneck_speed_mps`, SUMO's detectors on, and the gridlock stop off (the jam is held on purpose).
/// The slowed tracks discharge fewer carts than the ramp sends, so the queue behind them grows back over
/// the network and every upstream track passes from free flow through every density to jam.
struct JamExperiment {
  StressRamp ramp{0.0, 3600.0, 3.0, 10};
  double bottleneck_speed_mps = 0.3;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};
/// The tracks JamScenario slows (indices into scenario.tracks, scenario order).
std::vector<int> BottleneckTracks(const network::Scenario& scenario);
/// The scenario of the jam experiment (named "<name>-jam"). Throws core::InputError when the scenario has
/// no bottleneck track, no demand rates or `jam` is invalid.
network::Scenario JamScenario(const network::Scenario& base, const JamExperiment& jam);

/// One row of traversals.csv as the study reads it.
struct TraversalSample {
  std::string cart;
  std::string track;
  double entry_s = 0.0;
  std::optional<double> travel_s;  ///< nullopt: still on the track at the end of the run (censored)
  int carts_on_track = 0;          ///< other carts on the track at entry
  int halting_on_track = 0;        ///< of those, halting (queued)
  bool from_parking = false;
  bool to_parking = false;
  bool held = false;  ///< the plant held the cart at the track's end (admission, a decision)
};
/// Parses the text of a traversals.csv (docs/outputs.md; columns looked up by name). Throws
/// core::InputError naming `where` and the line for a missing column or a bad number.
std::vector<TraversalSample> ParseTraversalsCsv(const std::string& text, const std::string& where);

enum class TravelTimeModel {
  kFreeFlow,
  kThesis,
  kThesisDischarge,
  kThesisFitted,
  kGreenshields,
  kTriangular,
  kBpr
};
inline constexpr TravelTimeModel kTravelTimeModels[] = {
    TravelTimeModel::kFreeFlow,     TravelTimeModel::kThesis,       TravelTimeModel::kThesisDischarge,
    TravelTimeModel::kThesisFitted, TravelTimeModel::kGreenshields, TravelTimeModel::kTriangular,
    TravelTimeModel::kBpr};
inline constexpr int kTravelTimeModelCount = 7;
/// "free_flow", "thesis", "thesis_discharge", "thesis_fitted", "greenshields", "triangular", "bpr" (the
/// names in travel_time.csv).
const char* ToString(TravelTimeModel model);

/// What a prediction needs of one track and the scenario.
struct TrackPhysics {
  double length_m = 0.0;               ///< s_l
  double speed_mps = 0.0;              ///< v: min(speed limit, carts' max speed)
  double space_m = 0.0;                ///< l_DCV = cart length + gap
  double dt_s = 0.0;                   ///< Δt of the model
  double discharge_carts_per_s = 0.0;  ///< u_max: the queue's discharge limit
  /// kThesisFitted's discharge rate (FitDischargeRate); 0: none fitted, no discharge term.
  double fitted_discharge_carts_per_s = 0.0;
  GreenshieldsParams greenshields;  ///< kGreenshields' fit
  TriangularParams triangular;      ///< kTriangular's fit
  BprParams bpr;                    ///< kBpr's fit
};
/// The physics of scenario track `track` (an index into scenario.tracks).
TrackPhysics PhysicsOf(const network::Scenario& scenario, int track);

/// k_l of (2.15) in steps: ⌈(s_l − x_l·l_DCV)/(v·Δt)⌉ after the step snapping of docs/scenario-format.md, at
/// least 1 (also when the queue fills the track).
int ThesisTravelSteps(const TrackPhysics& track, int queued_carts);
/// The predicted traversal time in s of a cart entering `track` with `queued_carts` halting on it and
/// `carts_on_track` carts on it in all (the density models' ρ = carts_on_track / s_l).
double PredictTravelS(TravelTimeModel model, const TrackPhysics& track, int queued_carts,
                      int carts_on_track = 0);

/// The parameters of the fitted models, fitted together on one set of traversals.
struct FittedModels {
  double discharge_carts_per_s = 0.0;  ///< FitDischargeRate
  GreenshieldsParams greenshields;
  TriangularParams triangular;
  BprParams bpr;
  int traversals = 0;  ///< the network traversals the fit used
};
/// Fits every model with parameters on the closed network traversals (scenario tracks, neither from nor to
/// parking) of `samples`.
FittedModels FitModels(const network::Scenario& scenario, const std::vector<TraversalSample>& samples);

/// A track's class: "<length>m_<speed>mps_merge" when another track ends at its end junction (a cart
/// leaving it merges), "..._nomerge" otherwise.
std::string TrackClass(const network::Scenario& scenario, int track);
/// Each track's half (0 or 1) for the out-of-sample split: within each TrackClass alternately 0 and 1 in
/// scenario order, so that both halves hold every class of two or more tracks.
std::vector<int> TrackHalves(const network::Scenario& scenario);

/// The discharge rate μ̂ that fits t = k_l·Δt + x_l / μ̂ best (least squares in 1/μ̂, through the origin) on
/// the closed traversals of scenario tracks neither from nor to parking; 0 when no cart met a queue or the
/// fit is not positive.
double FitDischargeRate(const network::Scenario& scenario, const std::vector<TraversalSample>& samples);

/// Errors of predictions against measurements, error = predicted − measured.
struct ErrorStats {
  int count = 0;
  double measured_mean_s = 0.0;
  double predicted_mean_s = 0.0;
  double mae_s = 0.0;   ///< mean |error|
  double rmse_s = 0.0;  ///< √(mean error²)
  double bias_s = 0.0;  ///< mean error: > 0 the model is too slow, < 0 too fast
};
/// Precondition: equal sizes. All zero for empty inputs.
ErrorStats ComputeErrors(const std::vector<double>& measured, const std::vector<double>& predicted);

/// Occupancy at entry: other carts on the track × l_DCV / s_l (the link model's density ρ = x / s_l as a
/// share of the jam density 1 / l_DCV), clamped to [0, 1]; bins of equal width on [0, 1], the last one
/// closed.
double Occupancy(const TrackPhysics& track, int carts_on_track);
int OccupancyBin(double occupancy, int bins);

/// One line of travel_time.csv: one model's errors on one group of traversals.
struct TravelTimeRow {
  std::string group;        ///< "network" (neither from nor to parking) or "parking"
  std::string track;        ///< a track id, or "" for all tracks
  std::string track_class;  ///< a TrackClass, or "" for all classes
  int bin = -1;             ///< occupancy bin, or -1 for all occupancies
  double occupancy_lo = 0.0, occupancy_hi = 1.0;
  double density_lo_per_m = 0.0, density_hi_per_m = 0.0;  ///< occupancy / l_DCV
  int held = 0;  ///< traversals in the group the plant held at the track's end
  TravelTimeModel model = TravelTimeModel::kFreeFlow;
  ErrorStats errors;
};

struct TravelTimeAnalysis {
  int bins = 0;
  int traversals = 0;                         ///< rows of traversals.csv
  int off_tracks = 0;                         ///< on no scenario track (node view: stations' spurs), left out
  int censored = 0;                           ///< still on a track at the end of the run, left out
  int network = 0;                            ///< used, neither from nor to parking
  int parking = 0;                            ///< used, from or to parking (reported apart)
  double u_max_carts_per_s = 0.0;             ///< the discharge rate of kThesisDischarge
  double fitted_discharge_carts_per_s = 0.0;  ///< FitDischargeRate's μ̂ (kThesisFitted) on all traversals
  /// The fits on all traversals (what the calibration reads), and on each half of a split.
  FittedModels fit_all;
  FittedModels fit_half[2];
  /// True: each traversal was predicted with the fit on the other half (out of sample); false: with
  /// fit_all (in sample, no split given).
  bool out_of_sample = false;
  std::string split;  ///< how the halves were made, for the table's title
  /// Groups "network" then "parking"; in each, all tracks by bin (bin order, empty bins left out), all
  /// tracks and occupancies, then each track (scenario order) over all occupancies, then each track class
  /// (name order) by bin; the models in kTravelTimeModels order within each.
  std::vector<TravelTimeRow> rows;
  /// The network traversals as (occupancy, measured s, per-model predictions in s), for the scatter plot.
  struct Point {
    double occupancy = 0.0;
    double measured_s = 0.0;
    double predicted_s[kTravelTimeModelCount] = {};
  };
  std::vector<Point> points;
};
/// Compares `samples` with the models on `scenario`'s tracks. Without `half` the fitted models are fitted on
/// all samples (in sample); with it (0 or 1 per sample, the same size) each half's samples are predicted with
/// the fit on the other half.
TravelTimeAnalysis AnalyseTraversals(const network::Scenario& scenario,
                                     const std::vector<TraversalSample>& samples, int bins,
                                     const std::vector<int>* half = nullptr);

/// The text of travel_time_fit.yaml (docs/outputs.md): the fitted parameters on all traversals and on each
/// half, with the scenario's fixed physics they assume.
std::string TravelTimeFitYaml(const network::Scenario& scenario, const TravelTimeAnalysis& analysis,
                              const std::string& experiment);

/// The error table printed by `bagflow travel-time`.
std::string TravelTimeTable(const TravelTimeAnalysis& analysis, const std::string& title);
/// The text of travel_time.csv (docs/outputs.md).
std::string TravelTimeCsv(const TravelTimeAnalysis& analysis);

/// One point of the fundamental diagram as SUMO's detectors measure it: one track, one aggregation
/// interval; density = the lane-area detector's mean vehicle number / s_l, flow = the induction loop's
/// vehicles at the lane's end / interval length.
struct FundamentalDiagramPoint {
  std::string track;
  double begin_s = 0.0, end_s = 0.0;
  double density_per_m = 0.0;
  double flow_carts_per_s = 0.0;
  double speed_mps = -1.0;  ///< the lane-area detector's mean speed; -1 when no cart was seen
};
/// The points of the scenario tracks' detectors read from a SUMO run's `sumo/` directory (e2.xml, e1.xml),
/// tracks in scenario order, intervals in time order; intervals an induction loop lacks are left out.
/// Throws core::InputError when a file is missing or does not parse.
std::vector<FundamentalDiagramPoint> ReadFundamentalDiagram(const network::Scenario& scenario,
                                                            const std::string& sumo_dir);
/// The text of fundamental_diagram.csv (docs/outputs.md).
std::string FundamentalDiagramCsv(const std::vector<FundamentalDiagramPoint>& points);

/// `bagflow travel-time` as data.
struct TravelTimeRequest {
  /// "jam" (JamExperiment, fits out of sample by TrackHalves) or "ramp" (StressRamp, fits in sample)
  std::string experiment = "jam";
  std::string controller = "static";  ///< on the SUMO plant; static: shortest routes, deterministic, no LP
  std::string out_dir;                ///< "" = runs/<scenario>-travel-time
  int seed = 1;
  int bins = 5;
  StressRamp ramp;  ///< the ramp experiment's
  JamExperiment jam;
  bool plots = true;
  bool progress = false;
  std::string gnuplot = "gnuplot";
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct TravelTimeResult {
  std::string out_dir;
  std::string run_dir;                ///< the SUMO run's directory (out_dir/run)
  std::vector<std::string> run_dirs;  ///< every SUMO run's (one today)
  TravelTimeAnalysis analysis;
  std::string table;
  std::vector<std::string> files;  ///< travel_time.csv and the PNGs written
};

/// Runs `scenario` under the experiment on the SUMO plant (co_sim::RunScenario into out_dir/run; ramp: fits
/// in sample; jam: each half of the tracks predicted with the fit on the other, TrackHalves), reads the
/// traversals.csv, analyses them and writes travel_time.csv, travel_time_fit.yaml, the jam's
/// fundamental_diagram.csv (SUMO's detectors) and, with plots, travel_time.png (mean measured and predicted
/// time by occupancy), travel_time_scatter.png (measured against predicted) and the jam's
/// fundamental_diagram.png into out_dir.
/// Throws core::InputError for an invalid request, a controller the view lacks or a view the SUMO plant
/// lacks, and core::RuntimeError when the run writes no traversals.csv or a file cannot be written.
TravelTimeResult RunTravelTimeStudy(const network::Scenario& scenario, const TravelTimeRequest& request);

}  // namespace bagflow::studies
