#pragma once
/// \file
/// `bagflow sweep` over the ranks of an MPI job (docs/sweeps.md, "MPI"). Every rank builds the same plan
/// from the sweep file; rank 0 decides what is done already (resume) and hands out the rest one run at a
/// time — to its own pool and to each other rank's pool as soon as that one has a free slot (a dynamic work
/// queue) — and gathers their records; only rank 0 writes the files. Each rank starts its runs as `bagflow
/// run` children on its own node (posix_spawn, like every run of the pool), so the children are plain
/// processes that never start MPI. MPI itself is started here, by the sweep only, and ended before it
/// returns. The run directories must be on a file system every rank sees (rank 0 reads the summaries).

#include <optional>
#include <vector>

#include "studies/run_pool.h"
#include "studies/sweep.h"

namespace bagflow::apps {

/// Whether this build has the MPI work queue (MPI was found when it was configured).
bool HasMpi();

/// How many ranks the launcher that started this process says the job has (OpenMPI's
/// OMPI_COMM_WORLD_SIZE, PMI_SIZE of srun and MPICH); 1 when no launcher started it.
int LauncherRanks();

/// Runs the plan over the ranks as the file comment says. Returns the records, in the plan's order, on rank
/// 0 and nullopt on the other ranks. Throws core::RuntimeError when MPI fails; only in an MPI build.
std::optional<std::vector<studies::PoolRunRecord>> RunPoolOverRanks(const studies::SweepPlan& plan);

}  // namespace bagflow::apps
