#include "co_sim/provenance.h"

#include "core/build_info.h"
#include "solvers/lp_backend.h"
#include "solvers/nlp_backend.h"
#include "sumo_bridge/version.h"

namespace bagflow::co_sim {

Provenance MakeProvenance(const network::Scenario& scenario) {
  Provenance p;
  p.bagflow_commit = std::string(core::GitCommit());
  p.sumo_version = sumo_bridge::SumoVersion();
  p.clp_version = solvers::ClpVersion();
  p.ipopt_version = solvers::IpoptVersion();
  for (const network::SourceFile& file : scenario.source_files) p.files.emplace_back(file.path, file.sha256);
  return p;
}

}  // namespace bagflow::co_sim
