#pragma once
/// \file
/// A bagflow scenario as loaded from its YAML file (docs/scenario-format.md): the layout in one of
/// three model views, the carts, time, destinations' windows, demand, and the controller / plant / SUMO /
/// fault sections as plain data. Everything here is in SI units with the unit in the name (s, m, m/s, carts,
/// bags); demand rates are stored in bags/s whatever unit the file used.
///
/// Loading and validation: network/scenario_loader.h. Derived sets and travel times: network/network_graph.h.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bagflow::network {

struct Calibration;  // network/calibration.h

/// The model view a scenario is written for (docs/design.md, "Model views").
enum class View {
  kNode,      ///< stations attached to a junction by a virtual in- and out-link (§2.2.1)
  kVertical,  ///< stations are graph nodes; origins create loaded carts, destinations absorb them (§3.2)
  kLink,  ///< everything is a link: origin/source/destination/EBS/CDS links with explicit successors (§4.5)
};

enum class StationKind { kLoading, kUnloading, kStorage, kDepot };

const char* ToString(View view);
const char* ToString(StationKind kind);

struct Junction {
  std::string id;
  std::optional<double> x_m;  ///< drawing / SUMO geometry; laid out automatically when absent
  std::optional<double> y_m;
};

/// A one-way track (a link of the network).
struct Track {
  std::string id;
  std::string from;  ///< junction id
  std::string to;    ///< junction id
  double length_m = 0.0;
  std::optional<double> speed_limit_mps;  ///< the carts' max speed when absent
  int capacity_carts = 0;                 ///< given, or ⌊length / (cart length + gap)⌋
  bool capacity_given = false;
  std::vector<std::string>
      successors;  ///< link view only: the tracks a cart may take next (only these exist)
};

/// The [open, close) time window of an unloading station, in seconds.
struct TimeWindow {
  double open_s = 0.0;
  double close_s = 0.0;
};

/// A station. Which fields apply depends on the kind and the view:
///  - node view: `junction` is where the station attaches (spur in, spur out);
///  - vertical view: `junction` is the graph node the station is;
///  - link view: loading stations have an `origin_link` (bags) and a `source_link` (empties from the CDS);
///    unloading stations, the EBS and the CDS have `link`.
/// The virtual-link times (docs/design.md, "Plants enforce capacity"): loading: in = store-empty time, out =
/// load time; unloading: in = unload-and-store time, out = release time; storage and depot: in = store time,
/// out = release time.
struct Station {
  std::string id;
  StationKind kind = StationKind::kLoading;
  std::string junction;
  std::string link;
  std::string origin_link;
  std::string source_link;
  int capacity_carts = 0;            ///< stack (x_o,max, x_d,max), EBS (x_v*,max) or depot capacity
  double in_time_s = 0.0;            ///< see above
  double out_time_s = 0.0;           ///< see above
  int servers = 1;                   ///< carts handled at a time (SUMO plant)
  std::optional<TimeWindow> window;  ///< unloading stations only
};

/// The DCV fleet and the physics of one cart.
struct Carts {
  int fleet = 0;
  std::map<std::string, int> initial_by_station;  ///< empty carts per station stack at t = 0
  double length_m = 1.5;
  double gap_m = 0.1;  ///< standstill gap (SUMO minGap)
  double max_speed_mps = 10.0;
  double accel_mps2 = 2.5;
  double decel_mps2 = 4.5;
  double emergency_decel_mps2 = 9.0;
  /// The space a queued cart takes, l_DCV in (2.15): length + gap.
  double SpaceM() const { return length_m + gap_m; }
};

struct TimeSpec {
  double dt_s = 0.0;        ///< model and controller step Δt
  double duration_s = 0.0;  ///< simulated time
};

/// The SUMO block (docs/sumo-export.md); defaults as there.
struct SumoSpec {
  double step_s = 0.1;  ///< never above tau_s
  double tau_s = 0.1;
  std::string car_following = "Krauss";
  double sigma = 0.0;
  /// SUMO's own output files written into a SUMO run's directory (docs/sumo-export.md, "SUMO's own
  /// outputs"): any of "tripinfo", "fcd", "summary", "stops", "detectors"; none by default.
  std::vector<std::string> outputs;
};

/// A piecewise-constant segment of a demand rate: `bags_per_s` on [start_s, end_s).
struct RateSegment {
  double start_s = 0.0;
  double end_s = 0.0;
  double bags_per_s = 0.0;
};

/// The nominal demand of one (loading station, unloading station) pair.
struct OdDemand {
  std::string origin;       ///< loading station id
  std::string destination;  ///< unloading station id
  std::vector<RateSegment> segments;
  double TotalBags() const;
};

/// One bag of a manifest.
struct ManifestBag {
  std::string id;
  double arrival_s = 0.0;
  std::string origin;
  std::string destination;
};

/// When a flight's make-up station accepts its bags, relative to the departure: [departure − open_before_s,
/// departure − close_before_s).
struct MakeupRules {
  double open_before_s = 0.0;
  double close_before_s = 0.0;
};

/// When a flight's bags arrive at check-in: a triangular density on [departure − open_before_s,
/// departure − close_before_s] with its mode at departure − peak_before_s; and which loading stations take
/// them, by weight (a station's share of the bags is its weight over the sum), in the order given.
struct CheckinRules {
  double open_before_s = 0.0;
  double peak_before_s = 0.0;
  double close_before_s = 0.0;
  std::vector<std::pair<std::string, double>> shares;  ///< (loading station id, weight ≥ 0)
};

/// One departing flight: its make-up (unloading) station, departure time and bag count; `shares`, when not
/// empty, replaces the check-in rules' shares for this flight.
struct Flight {
  std::string id;
  std::string station;
  double departure_s = 0.0;
  int bags = 0;
  std::vector<std::pair<std::string, double>> shares;
};

/// A departure schedule (`demand.flights`): the rules every flight follows and the flights; turned into
/// windows and manifest bags by network/flight_schedule.h.
struct FlightSchedule {
  MakeupRules makeup;
  CheckinRules checkin;
  std::vector<Flight> flights;
};

/// Bags already waiting at a loading station at t = 0.
struct InitialBags {
  std::string origin;
  std::string destination;
  double bags = 0.0;
};

/// The disturbance part of the demand (never forecast to controllers).
struct DisturbanceSpec {
  /// ω_M per (origin, destination) in bags/s: the bound of the disturbance.
  std::map<std::pair<std::string, std::string>, double> bound_bags_per_s;
  /// Target normalised demands (nominal + disturbance total) / nominal total, by scenario name ("I" … "VII").
  std::map<std::string, double> normalised_demand;
  /// For the vertical view's perturbation (docs/design.md, "ch3-single-od"): Σ d̃² over the perturbed steps,
  /// the steps, the seed.
  std::optional<double> perturbation_energy;
  int perturbation_first_step = 0;
  int perturbation_end_step = 0;
  int perturbation_seed = 1;
};

struct DemandSpec {
  std::vector<OdDemand> nominal;      ///< rate profiles
  std::string manifest_path;          ///< a bag manifest CSV (resolved relative to the scenario file), or ""
  std::vector<ManifestBag> manifest;  ///< sorted by arrival time; a schedule's bags included
  /// `demand.flights`: a departure schedule, whose windows and bags the loader has put into the stations'
  /// windows and `manifest`; empty when the file has none.
  FlightSchedule flights;
  std::vector<InitialBags> initial_bags;
  bool poisson = false;  ///< SUMO plant: Poisson arrivals instead of the deterministic release
  DisturbanceSpec disturbance;
};

/// Cost weights of the node view, Table 2.1 and the decisions of docs/lp-mpc.md.
struct NodeCostWeights {
  double alpha1 = 1.0, alpha2 = 1.0;
  double s0 = 1.0, s1 = 1.0, n1 = 1.0, n2 = 2.0;
  double r0 = 0.5, m1 = 1.0, m2 = 2.0;
  double t1 = 1.0;
};

/// What the node-view LP-MPCs minimise (docs/lp-mpc.md, "Operator cost"): the thesis' J of (2.27), or the
/// operator's cost, which charges every bag until it is delivered.
enum class NodeCostKind { kThesis, kOperator };
const char* ToString(NodeCostKind kind);

/// Weights of the operator cost, per bag (or cart) and step (docs/lp-mpc.md, "Operator cost").
struct OperatorCostWeights {
  double on_time = 1.0;   ///< an undelivered bag inside its window
  double late = 5.0;      ///< an undelivered bag after its window closed
  double early = 5.0;     ///< a bag delivered before its window opens, per step early
  double waiting = 1.0;   ///< a bag still in its check-in queue
  double moving = 0.05;   ///< a cart on a track (loaded or empty): energy and wear
  double blocking = 0.1;  ///< an empty cart in an unloading station's stack
};

/// Cost weights of the vertical view, Table 3.1.
struct VerticalCostWeights {
  double alpha1 = 1.0, alpha2 = 125.0, alpha3 = 1.0;
  double c1_flow = 100.0, c2_flow = 0.2, c_tw = 1.0;
  double c_gamma = 40.0;
};

/// The controller section, as data; the controllers (mpc/) turn it into their own options.
struct ControllerSpec {
  std::string name =
      "ilp";               ///< the default controller (docs/design.md, "Controllers: common rules"): ILP-MPC
  int horizon_steps = 8;   ///< N_p
  int ilp_iterations = 3;  ///< LP solves per step
  double time_limit_s = 10.0;  ///< per control step
  bool warm_start_from_previous = false;
  int control_every_steps = 1;  ///< the controller runs every this many model steps
  int mpc_every_steps = 1;  ///< two-level: its MPC re-solves every this many steps (the feedback every step)
  double u_max_carts_per_s = 6.0;  ///< flow bound (node view: per flow and per track; link view: per link)
  NodeCostWeights node;
  NodeCostKind node_cost = NodeCostKind::kThesis;  ///< node view: what lp, ilp and nlp minimise
  OperatorCostWeights operator_weights;
  VerticalCostWeights vertical;
};

struct PlantSpec {
  std::string kind = "sumo";  ///< "sumo" or "flow"
  /// docs/engine.md, "Gridlock": no cart that could move moves for this long → gridlock; 0 (`none` in the
  /// file) = never (a jam held on purpose).
  double gridlock_s = 60.0;
};

/// What an unloading station does with its own loaded carts before its window opens (docs/design.md,
/// "Early unloading"): accept them, or refuse them until the window opens (make-up laterals open at their
/// window). Node view only.
enum class EarlyUnloading { kAccept, kRefuse };
const char* ToString(EarlyUnloading mode);

/// The KPI section (docs/outputs.md, "KPIs after the warm-up"): deliveries before `warmup_s` are left out of
/// the after-warm-up KPIs; throughput is counted per period of `period_s`.
struct KpiSpec {
  double warmup_s = 0.0;
  double period_s = 3600.0;
  bool given = false;  ///< the file (or a setting) has a `kpi` section: summary.json then reports it
};

enum class FaultKind { kTrackClosure, kCapacityDrop, kStationOutage, kDemandSurge, kControllerBudget };
const char* ToString(FaultKind kind);

struct FaultSpec {
  FaultKind kind = FaultKind::kTrackClosure;
  std::string target;  ///< track or station id ("" for demand surges over all pairs, controller budget)
  double start_s = 0.0;
  double end_s = 0.0;
  double factor = 1.0;  ///< capacity drop and demand surge multiplier; controller budget in s
};

/// One `--set PATH=VALUE` (network/scenario_overrides.h): PATH is map keys joined by '.', a list item by its
/// `id`, else by its 0-based index (`tracks.T12.capacity_carts`); VALUE is YAML (`true`, `8`, `[1, 2]`).
struct ScenarioSetting {
  std::string path;
  std::string value;
  std::string Text() const { return path + "=" + value; }  ///< "PATH=VALUE"
};

/// A file a scenario was read from, with the SHA-256 of its bytes (the provenance of a run).
struct SourceFile {
  std::string path;    ///< as given (the scenario) or as resolved (the files it references)
  std::string sha256;  ///< 64 lower-case hex digits
};

/// A whole scenario.
struct Scenario {
  std::string name;
  std::string description;
  std::string source_path;  ///< the file it was loaded from ("" when built in code)
  /// The scenario's text (under source_path), then every file it references (demand.manifest_path), as
  /// read; empty when built in code.
  std::vector<SourceFile> source_files;
  /// The `--set` settings applied to the file as loaded (network/scenario_overrides.h), in order.
  std::vector<ScenarioSetting> settings;
  View view = View::kNode;
  std::vector<Junction> junctions;
  std::vector<Track> tracks;
  std::vector<Station> stations;
  Carts carts;
  TimeSpec time;
  SumoSpec sumo;
  DemandSpec demand;
  ControllerSpec controller;
  PlantSpec plant;
  std::vector<FaultSpec> faults;
  EarlyUnloading early_unloading = EarlyUnloading::kAccept;
  KpiSpec kpi;
  /// The calibration file as resolved (`calibration:` relative to the scenario file, or `--calibration`);
  /// "" for none.
  std::string calibration_path;
  /// What SUMO measured the layout to achieve (docs/calibration.md); nullptr: none, the models use the
  /// scenario's own parameters.
  std::shared_ptr<const Calibration> calibration;

  /// Index lookups; -1 when absent.
  int JunctionIndex(const std::string& id) const;
  int TrackIndex(const std::string& id) const;
  int StationIndex(const std::string& id) const;
  /// Station indices of one kind, in file order.
  std::vector<int> StationsOfKind(StationKind kind) const;
  /// Speed on a track: min(speed limit, cart max speed).
  double TrackSpeedMps(const Track& track) const;
};

}  // namespace bagflow::network
