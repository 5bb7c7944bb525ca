#pragma once
/// \file
/// The provenance of a run (summary.json's `provenance`, docs/outputs.md): the build's git commit, the
/// versions of SUMO, Clp and Ipopt it runs on, and the SHA-256 of every input file.

#include <string>

#include "co_sim/run_result.h"
#include "network/scenario.h"

namespace bagflow::co_sim {

/// The provenance of a run of `scenario` on SUMO `sumo_version` (given by the run assembly, which alone sees
/// the SUMO plants); its files are the scenario's source_files, hashed as they were read.
Provenance MakeProvenance(const network::Scenario& scenario, std::string sumo_version);

}  // namespace bagflow::co_sim
