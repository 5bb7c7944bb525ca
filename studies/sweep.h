#pragma once
/// \file
/// Sweeps (`bagflow sweep SWEEP.yaml --out DIR`, docs/sweeps.md): a sweep file names scenarios, plants,
/// controllers, disturbances, seeds, factors, horizons and scenario fields set by path, and whether their
/// product or a list of them is run. Each run is a `bagflow run` child of the run pool
/// (studies/run_pool.h) into DIR/runs/<name>/; the sweep reads the runs back into DIR/sweep.csv
/// (compare.csv's columns and the swept values), DIR/aggregate.csv (per group of runs that differ only in
/// their seed: mean, standard deviation and 95 % confidence interval) and the plots. Under MPI the same plan
/// is run over the ranks (apps/sweep_mpi.h); the files are the same.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "studies/compare.h"
#include "studies/run_pool.h"

namespace bagflow::studies {

/// The key prefix of an axis that sets a scenario field by path (`set:` in the sweep file, `--set` of a run).
inline constexpr char kSweepSetPrefix[] = "set:";

/// One swept entry and its values, as the text `bagflow run` is given.
struct SweepAxis {
  /// "scenario", "plant", "disturbance", "controller", "demand_factor", "fleet_factor", "capacity_factor",
  /// "horizon", "ilp_iterations", "set:<path>" or "seed".
  std::string key;
  std::vector<std::string> values;  ///< scenarios: paths resolved against the sweep file's folder
};

/// A sweep file as read and checked.
struct Sweep {
  std::string name;
  std::string source_path;
  bool product = true;          ///< false: a list, the i-th value of every axis together
  std::vector<SweepAxis> axes;  ///< in the order above (set paths in file order), every axis present
  /// The axis with `key`, or nullptr.
  const SweepAxis* Find(const std::string& key) const;
};

/// Reads a sweep file (docs/sweeps.md, "The sweep file"). Throws core::InputError naming the file, the line,
/// the entry and the rule: an unknown key, a missing required entry, an empty list, a value given twice,
/// a value out of its range, lists of different lengths under `combine: list`, more than 100000 runs.
Sweep LoadSweep(const std::string& path);
/// The same from text; `source` stands for the file in messages and resolves the scenarios' paths.
Sweep LoadSweepFromString(const std::string& text, const std::string& source);

/// One run of a sweep.
struct SweepPoint {
  std::string name;                 ///< the run's name: its directory under DIR/runs/
  std::vector<std::string> values;  ///< one per axis of the sweep, in its order
};

/// The runs of `sweep`: its product (the last axis, the seed, fastest) or its list. A run's name joins its
/// values on the axes with more than one value (`mpc-IV-s3`; "run" when there is none), so a name does not
/// change when `--only` runs a part of the sweep. Throws core::InputError when two runs get the same name.
std::vector<SweepPoint> ExpandSweep(const Sweep& sweep);

/// The points whose value on each axis named by `only` ("KEY=v1,v2", KEY an axis key or its plural as in
/// the file, e.g. "seeds=1:3", "disturbances=nominal,IV") is among the values given. Throws core::InputError
/// naming `--only` for an unknown key or a value the axis does not have.
std::vector<SweepPoint> RestrictSweep(const Sweep& sweep, const std::vector<SweepPoint>& points,
                                      const std::vector<std::string>& only);

/// The child's argument vector: `program run SCENARIO --plant … --controller … --seed … --disturbance …
/// --out run_dir --no-plots` and the point's factors, horizon, iterations and `--set PATH=VALUE`.
std::vector<std::string> SweepRunArgv(const Sweep& sweep, const SweepPoint& point, const std::string& program,
                                      const std::string& run_dir);

struct SweepRequest {
  std::string sweep_path;
  std::string out_dir;
  std::string bagflow_program;    ///< the `bagflow` executable the children run
  std::vector<std::string> only;  ///< --only KEY=VALUES, each restricting one axis
  int jobs = 2;                   ///< children at a time (per rank under MPI)
  bool resume = true;
  bool retry_failed = true;  ///< false (--no-retry): a run that failed before is kept as failed
  bool plots = true;
  bool progress = true;
  std::function<bool()> stop_requested;  ///< SIGINT/SIGTERM: no new runs, children stopped
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// What a sweep runs: the sweep, its points (after --only) and their runs, checked before any runs.
struct SweepPlan {
  Sweep sweep;
  std::vector<SweepPoint> points;
  std::vector<PoolRun> runs;  ///< one per point, run directory DIR/runs/<name>
  RunPoolOptions pool;        ///< from the request
};

/// Loads and checks the sweep and every scenario it runs: each distinct scenario file with its settings and
/// factors is loaded and overridden as the child will, its controllers must exist for its view and its
/// disturbances must be the scenario's. Throws core::InputError.
SweepPlan PlanSweep(const SweepRequest& request);

/// One run of the sweep, read back.
struct SweepRow {
  SweepPoint point;
  PoolRunRecord record;
  CompareRow compare;  ///< compare.csv's row (run_dir relative to DIR): summary and normalised columns
};

/// Mean, sample standard deviation and 95 % confidence interval of the mean (Student's t).
struct SampleStats {
  int n = 0;
  double mean = 0.0;
  std::optional<double> std_dev;    ///< n >= 2
  std::optional<double> ci95_half;  ///< t(0.975, n − 1) · s / √n; n >= 2
};
/// nullopt for no values.
std::optional<SampleStats> ComputeSampleStats(const std::vector<double>& values);
/// The 97.5 % quantile of Student's t with `dof` >= 1 degrees of freedom (the two-sided 95 % value).
double StudentT975(int dof);

/// sweep.csv's text (docs/outputs.md, "sweep.csv").
std::string SweepCsv(const Sweep& sweep, const std::vector<SweepRow>& rows);
/// aggregate.csv's text (docs/outputs.md, "aggregate.csv").
std::string AggregateCsv(const Sweep& sweep, const std::vector<SweepRow>& rows);
/// The aggregate as the command prints it: per group n, on-time share, loss and normalised cost, mean ± CI.
std::string AggregateTable(const Sweep& sweep, const std::vector<SweepRow>& rows);

struct SweepResult {
  std::vector<SweepRow> rows;
  std::vector<std::string> files;  ///< sweep.csv, aggregate.csv, runs.csv, the plots
  bool interrupted = false;        ///< some runs were stopped or never started
  int failed = 0;
};

/// Reads the records back (one per run of the plan, in its order) and writes the files into DIR.
SweepResult FinishSweep(const SweepPlan& plan, const SweepRequest& request,
                        std::vector<PoolRunRecord> records);

/// The local sweep: PlanSweep, RunPool, FinishSweep.
SweepResult RunSweep(const SweepRequest& request);

}  // namespace bagflow::studies
