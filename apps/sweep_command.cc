// `bagflow sweep SWEEP.yaml --out DIR [--jobs N] [--only KEY=VALUES …] [--no-resume] [--no-retry]
// [--no-plots]` (docs/sweeps.md): every run a `bagflow run` child of this same executable, N at a time; under
// `mpirun -n R` (an MPI build) spread over the ranks, N at a time on each. SIGINT or SIGTERM stops the
// children cleanly; the files are written for the runs that finished (exit 130). The sweep lives in
// studies/sweep.h, the ranks in apps/sweep_mpi.h; this file maps the command line onto them.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "apps/interrupt.h"
#include "apps/sweep_mpi.h"
#include "core/error.h"
#include "studies/sweep.h"

namespace bagflow::apps {

int LauncherRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value == nullptr) continue;
    char* end = nullptr;
    const long ranks = std::strtol(value, &end, 10);
    if (end != value && *end == '\0' && ranks >= 1 && ranks < 1000000) return static_cast<int>(ranks);
  }
  return 1;
}

void RegisterSweepCommand(CLI::App& app, CommandResult& result) {
  struct Args {
    studies::SweepRequest request;
    bool no_resume = false, no_retry = false, no_plots = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "runs a sweep file (scenarios x controllers x disturbances x seeds x parameters), one bagflow run per "
      "point, N at a time, or over the ranks under mpirun; sweep.csv, aggregate.csv with confidence "
      "intervals, plots (docs/sweeps.md)");
  cmd->add_option("SWEEP", args->request.sweep_path, "sweep YAML file")->required();
  cmd->add_option("--out", args->request.out_dir, "output directory (runs in DIR/runs/)")->required();
  cmd->add_option("--jobs", args->request.jobs, "runs at a time (per rank under MPI)")->capture_default_str();
  cmd->add_option("--only", args->request.only,
                  "KEY=V1,V2: run only these values of one entry, e.g. seeds=1:3 (repeatable)")
      ->allow_extra_args(false);
  cmd->add_flag("--no-resume", args->no_resume, "run again what DIR/runs already holds");
  cmd->add_flag("--no-retry", args->no_retry, "keep the runs that failed before as failed");
  cmd->add_flag("--no-plots", args->no_plots, "do not draw the plots");
  cmd->callback([args, &result] {
    studies::SweepRequest request = args->request;
    request.resume = !args->no_resume;
    request.retry_failed = !args->no_retry;
    request.plots = !args->no_plots;
    request.bagflow_program = std::filesystem::read_symlink("/proc/self/exe").string();
    const int ranks = LauncherRanks();
    if (ranks > 1 && !HasMpi()) {
      throw core::InputError("bagflow sweep",
                             fmt::format("started as one of {} ranks (mpirun or srun), but this bagflow is "
                                         "not an MPI build (MPI was not found when it was configured): every "
                                         "rank would run the whole sweep; run it without mpirun, or rebuild "
                                         "with libopenmpi-dev installed (docs/sweeps.md, \"MPI\")",
                                         ranks));
    }
    const InterruptGuard guard;
    request.stop_requested = &InterruptGuard::Interrupted;
    const studies::SweepPlan plan = studies::PlanSweep(request);
    std::filesystem::create_directories(request.out_dir);
    std::vector<studies::PoolRunRecord> records;
    if (ranks > 1) {
      std::optional<std::vector<studies::PoolRunRecord>> gathered = RunPoolOverRanks(plan);
      if (!gathered) {  // another rank than 0: rank 0 writes the files
        result.exit_code = InterruptGuard::Interrupted() ? kInterruptedExitCode : 0;
        return;
      }
      records = std::move(*gathered);
    } else {
      records = studies::RunPool(plan.runs, plan.pool);
    }
    const studies::SweepResult sweep = studies::FinishSweep(plan, request, std::move(records));
    fmt::print("{}", studies::AggregateTable(plan.sweep, sweep.rows));
    if (sweep.failed > 0) fmt::print("{} runs failed (see {}/runs.csv)\n", sweep.failed, request.out_dir);
    for (const std::string& file : sweep.files) fmt::print("{}\n", file);
    std::fflush(stdout);
    result.exit_code = sweep.interrupted ? kInterruptedExitCode : 0;
  });
}

}  // namespace bagflow::apps
