#pragma once
/// \file
/// The multi-run runner of the studies that run many closed loops (`bagflow stress`, a sweep): each run is
/// its own child process (`bagflow run … --out DIR`, started from an argument vector, never a shell), N at
/// a time, each into its own run directory, and the pool reads back the run's summary.json. Contract
/// (docs/stress.md, "The run pool"):
///  - a run is (name, argument vector, run directory); names are unique, directories distinct;
///  - resume: a run whose summary.json already says `completed` or `gridlock` is skipped and its summary
///    read; any other run (none, `failed`, `interrupted`, unreadable) is run again, its old summary.json
///    removed first so that a crash cannot leave a stale one; without `retry_failed`, a run that failed
///    before (its directory holds the pool's failure.txt) is kept as failed, not run again;
///  - the child's stdout and stderr go to <run dir>/run.log; a run failed when it exits non-zero, is killed
///    by a signal, or leaves no readable summary.json: the record keeps the exit code and the log's tail,
///    and the pool writes its exit code into <run dir>/failure.txt;
///  - `stop_requested` (the caller's SIGINT/SIGTERM flag) is asked between polls: once true no run starts,
///    the running children get SIGTERM (`bagflow run` then writes its outputs, status interrupted, exit
///    130) and are waited for, and the runs not started are recorded as such;
///  - runs start in the order given; records come back in that order, whatever order they finished in;
///  - progress on stderr: one line per ended run with the runs done / total, the failures and an ETA.
/// A pool can also take its runs from a PoolQueue (RunPoolFrom): a sweep under MPI hands each rank's pool
/// the runs one by one from rank 0 (apps/sweep_mpi.h).
/// One process per run because libsumo is a process-wide singleton (docs/design.md, "Dependencies"), and
/// so that a crash of one run takes no other with it.

#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "co_sim/run_result.h"

namespace bagflow::studies {

struct PoolRun {
  std::string name;               ///< unique in the pool, for progress and records
  std::vector<std::string> argv;  ///< the child's argument vector, the program first
  std::string run_dir;            ///< where the child writes summary.json (its --out)
};

enum class PoolRunState {
  kRan,          ///< exited 0 and wrote a readable summary.json
  kResumed,      ///< skipped: its summary.json already said completed or gridlock
  kFailed,       ///< non-zero exit, a signal, or no readable summary.json
  kInterrupted,  ///< stopped by the pool (stop requested while it ran)
  kNotStarted,   ///< the pool stopped before it
};
/// "ran", "resumed", "failed", "interrupted", "not started".
const char* ToString(PoolRunState state);

struct PoolRunRecord {
  std::string name;
  std::string run_dir;
  PoolRunState state = PoolRunState::kNotStarted;
  /// summary.json as read (status, KPIs, per destination) for kRan and kResumed, and for a failed or
  /// interrupted run when it left one.
  std::optional<co_sim::RunResult> summary;
  int exit_code = 0;     ///< the child's (128 + signal when killed); 0 when not run
  std::string log_tail;  ///< failed or interrupted: the end of <run dir>/run.log
  double wall_s = 0.0;   ///< wall time of the child (not reproducible)
  bool usable() const {
    return summary.has_value() && (state == PoolRunState::kRan || state == PoolRunState::kResumed);
  }
};

struct RunPoolOptions {
  int jobs = 2;                          ///< children at a time
  bool resume = true;                    ///< skip runs whose summary.json says completed or gridlock
  bool retry_failed = true;              ///< false: a run that failed before is kept as failed (resume only)
  bool progress = true;                  ///< one line per finished run on stderr
  std::function<bool()> stop_requested;  ///< null: never
  double poll_interval_s = 0.05;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// The file each run's output goes to, in its run directory.
inline constexpr char kRunLogFile[] = "run.log";
/// The file the pool leaves in the directory of a run that failed: "exit_code N".
inline constexpr char kFailureFile[] = "failure.txt";

/// Runs `runs` as described in the file comment. Throws core::InputError for invalid options, duplicate
/// names or run directories, or an empty argument vector; a run that fails is a record, not an exception.
std::vector<PoolRunRecord> RunPool(const std::vector<PoolRun>& runs, const RunPoolOptions& options);

/// The record of a run the pool does not run again (its summary.json says completed or gridlock: kResumed;
/// without options.retry_failed, its failure.txt: kFailed as it was), or nullopt when it is to run.
std::optional<PoolRunRecord> ResumedRecord(const PoolRun& run, const RunPoolOptions& options);

/// A run directory's summary.json as read, nullopt when absent, torn or foreign.
std::optional<co_sim::RunResult> ReadRunSummary(const std::string& run_dir);

/// Checks `runs` as RunPool does (throws core::InputError).
void CheckPoolRuns(const std::vector<PoolRun>& runs, const RunPoolOptions& options);

/// Where a pool's runs come from and where its records go.
class PoolQueue {
 public:
  virtual ~PoolQueue() = default;
  /// The index of the next run to start, nullopt when no more will come (asked when a child slot is free).
  virtual std::optional<std::size_t> Next() = 0;
  /// A run this pool started has ended (or could not start).
  virtual void Finished(std::size_t index, const PoolRunRecord& record) = 0;
  /// Asked at every poll, so that a queue can serve others while the pool waits for its children.
  virtual void Poll() {}
};

/// Runs what `queue` hands out, `options.jobs` at a time, until it has no more and the children ended, or
/// until stop_requested (then no run is asked for). No resume here: the queue hands out what is to run.
/// Returns one record per run (kNotStarted for those this pool never started). Throws as RunPool.
std::vector<PoolRunRecord> RunPoolFrom(const std::vector<PoolRun>& runs, const RunPoolOptions& options,
                                       PoolQueue* queue);

/// The lines on stderr: "[done/total] name: state, status, on time …; F failed, ETA 1m20s" per ended run.
class PoolProgress {
 public:
  PoolProgress(std::size_t total, bool print);
  void Add(const PoolRunRecord& record);

 private:
  std::size_t total_ = 0, done_ = 0, ran_ = 0, failed_ = 0;
  bool print_ = true;
  std::chrono::steady_clock::time_point start_;
};

/// The text of runs.csv (docs/outputs.md): name,state,exit_code,status,wall_s,run_dir,log_tail — one row per
/// record in order; status from the summary ("" without one); log_tail's last line only.
std::string PoolRecordsCsv(const std::vector<PoolRunRecord>& records);

}  // namespace bagflow::studies
