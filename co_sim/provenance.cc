#include "co_sim/provenance.h"

#include <utility>

#include "core/build_info.h"
#include "solvers/lp_backend.h"
#include "solvers/nlp_backend.h"

namespace bagflow::co_sim {

Provenance MakeProvenance(const network::Scenario& scenario, std::string sumo_version) {
  Provenance p;
  p.bagflow_commit = std::string(core::GitCommit());
  p.sumo_version = std::move(sumo_version);
  p.clp_version = solvers::ClpVersion();
  p.ipopt_version = solvers::IpoptVersion();
  for (const network::SourceFile& file : scenario.source_files) p.files.emplace_back(file.path, file.sha256);
  return p;
}

}  // namespace bagflow::co_sim
