#pragma once
/// \file
/// Everything a closed-loop run produces, as data: the summary (scenario, plant, controller, seed, options,
/// KPIs, per-destination counts, how the run ended and its provenance), the per-step time series and the
/// controller log. The engine fills it; co_sim/outputs.h writes it into a run directory (summary.json,
/// timeseries.csv, controller.csv, plots). docs/outputs.md is the public contract of those files.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bagflow::co_sim {

/// Order statistics of a sample (controller time per step, bag system time).
struct Stats {
  double min = 0.0, median = 0.0, mean = 0.0, p95 = 0.0, max = 0.0;
};
/// min / median / mean / p95 / max of `values`; nullopt when empty. p95 by nearest rank.
std::optional<Stats> ComputeStats(std::vector<double> values);

struct DestinationKpi {
  std::string id;  ///< the unloading station's id as in the scenario
  double bags_total = 0.0;
  double bags_on_time = 0.0;
  double bags_early = 0.0;
  double bags_late = 0.0;
  double bags_undelivered = 0.0;
  double on_time_share = 0.0;  ///< of bags_total; 0 when no bags
  double window_open_s = 0.0;  ///< the station's window, for reports (docs/outputs.md)
  double window_close_s = 0.0;
};

/// One period of kpi.throughput_by_period: the bags delivered at t in [start_s, end_s) (the last period ends
/// with the run).
struct PeriodThroughput {
  double start_s = 0.0;
  double end_s = 0.0;
  double bags_delivered = 0.0;
  double bags_per_h = 0.0;  ///< bags_delivered / (end_s − start_s) in hours
};

/// The KPIs after the warm-up (docs/outputs.md, "KPIs after the warm-up"): only the bags delivered at
/// t ≥ warmup_s count as on time, early or late; undelivered are those left at the end of the run.
struct WarmupKpi {
  double warmup_s = 0.0;
  double period_s = 3600.0;
  /// Counts as a destination's (id "after_warmup", no window): bags_total = on time + early + late after the
  /// warm-up + undelivered; on_time_share of it, 0 when no bags.
  DestinationKpi after;
  std::vector<PeriodThroughput> throughput_by_period;
};

/// The `kpi` object of summary.json. Keys that do not apply are null (nullopt), never absent.
struct Kpi {
  double bags_total = 0.0;
  double bags_delivered = 0.0;
  double bags_on_time = 0.0;
  double bags_early = 0.0;
  double bags_late = 0.0;
  double bags_undelivered = 0.0;
  double on_time_share = 0.0;
  double loss_share = 0.0;  ///< (late + undelivered) / total
  std::optional<double> closed_loop_cost;
  double cart_km_loaded = 0.0;
  double cart_km_empty = 0.0;
  double peak_ebs = 0.0;         ///< max over time of carts stored in all EBS
  double peak_link_queue = 0.0;  ///< max over tracks and time of carts on one track
  int capacity_violations = 0;   ///< track-steps above capacity + 1e-9
  double blocked_flow = 0.0;     ///< carts held back by blocking, summed over the run
  int fleet_violations = 0;
  std::optional<int> teleports;  ///< SUMO plant only
  std::optional<int> collisions;
  std::optional<int> route_changes_refused;
  int fallbacks = 0;
  double throughput_bags_per_h = 0.0;
  std::optional<Stats> system_time_s;  ///< per delivered bag; flow plants: FIFO on cumulative curves
  std::optional<Stats> controller_ms;
  bool gridlock = false;
  std::optional<double> gridlock_t_s;
  std::optional<std::string> gridlock_where;
  /// Always computed; summary.json carries it (kpi.warmup_s, kpi.period_s, kpi.after_warmup,
  /// kpi.throughput_by_period) when the run has a KPI section (`kpi:` in the scenario, or `--warmup-s`), so
  /// that the summary of a run without one is what it always was.
  WarmupKpi by_time;
  bool by_time_written = false;
};

/// The `options` object of summary.json.
struct RunOptionsEcho {
  std::string view;
  double dt_s = 0.0;
  std::optional<int> horizon;         ///< null for controllers without a horizon
  std::optional<int> ilp_iterations;  ///< null unless the controller iterates LPs
  /// "thesis" or "operator" for the node view's LP, ILP and NLP-MPC (docs/lp-mpc.md); null otherwise.
  std::optional<std::string> controller_cost;
  std::string disturbance = "nominal";
  std::optional<double> sumo_step_s;  ///< null on the flow plant
  double duration_s = 0.0;
  int control_every_steps = 1;
  /// The scenario overrides of the run (network/scenario_overrides.h) that differ from 1, as (name, factor):
  /// summary.json's `options.scenario_overrides`, written only when not empty, so that the summary of a run
  /// without overrides is what it always was.
  std::vector<std::pair<std::string, double>> scenario_overrides;
  /// The `--set` settings of the run as "PATH=VALUE", in order: `options.scenario_settings`, written only
  /// when not empty.
  std::vector<std::string> scenario_settings;
};

/// Per-step records. Column names follow docs/outputs.md: "step", "t_s", then "bag[<loading station>]",
/// "stack[<station>]", "ebs[<station>]", "inflow[<unloading station>]" (bags/s delivered during the step),
/// "track[<track id>]" (carts on the track), "blocked", "cost".
struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

/// One predicted quantity.
struct PredictionSeries {
  std::string quantity;  ///< "delivery", "release", "outflow" (carts in the step) or "occupancy" (at its end)
  std::string source;    ///< where its error is attributed: "station:<id>", "track:<id>" or "merge:<node>"
  std::string entity;    ///< the station or track id
  std::string destination;  ///< the destination id; "" for occupancy
};

/// One row of predictions.csv.
struct PredictionRecord {
  int step = 0;    ///< the step the plan was made at
  int k = 1;       ///< steps ahead: the record is of step `step + k − 1` (flows) and its end (occupancy)
  int series = 0;  ///< index into the series
  double predicted = 0.0;
  double realised = 0.0;
};

/// One line of controller.csv.
struct ControllerRecord {
  int step = 0;
  double t_s = 0.0;
  double solve_ms = 0.0;
  std::string status;
  double objective = 0.0;  ///< NaN when none (written as an empty field)
  int iterations = 0;
  bool fallback = false;
};

/// How a run ended (summary.json's `status`).
enum class RunStatus {
  kCompleted,    ///< ran the scenario's duration
  kInterrupted,  ///< stopped on request (SIGINT, SIGTERM)
  kFailed,       ///< ended by an internal error: the outputs hold the run so far
  kGridlock,     ///< stopped on a gridlock (docs/engine.md)
};
/// "completed", "interrupted", "failed", "gridlock".
std::string_view ToString(RunStatus status);
/// The status named by `text` (as ToString writes it); nullopt for any other text.
std::optional<RunStatus> ParseRunStatus(std::string_view text);

/// Where a run came from (summary.json's `provenance`): the code, the libraries it ran on and the input
/// files, so that a result can be traced and re-run.
struct Provenance {
  std::string bagflow_commit = "unknown";  ///< git commit of the build, "-dirty" with local changes
  std::string sumo_version;                ///< libsumo's, e.g. "1.15.0"
  std::string clp_version;
  std::string ipopt_version;
  /// (path, SHA-256 in lower-case hex) of the scenario file as given, then of every file it references,
  /// by the path bagflow read it from.
  std::vector<std::pair<std::string, std::string>> files;
};

struct RunResult {
  std::string scenario;
  std::string plant;       ///< "flow" or "sumo"
  std::string controller;  ///< its name as on the command line
  int seed = 0;
  RunOptionsEcho options;
  Kpi kpi;
  std::vector<DestinationKpi> per_destination;  ///< in scenario order
  TimeSeries timeseries;
  std::vector<ControllerRecord> controller_log;
  /// predictions.csv (docs/diagnostics.md): empty series when the run recorded none.
  std::vector<PredictionSeries> prediction_series;
  std::vector<PredictionRecord> predictions;
  RunStatus status = RunStatus::kCompleted;
  Provenance provenance;
};

}  // namespace bagflow::co_sim
