// A build without MPI (it was not found when bagflow was configured): `bagflow sweep` runs locally only.
#include "apps/sweep_mpi.h"

#include "core/error.h"

namespace bagflow::apps {

bool HasMpi() { return false; }

std::optional<std::vector<studies::PoolRunRecord>> RunPoolOverRanks(const studies::SweepPlan&) {
  throw core::RuntimeError("this bagflow is not an MPI build (MPI was not found when it was configured)");
}

}  // namespace bagflow::apps
