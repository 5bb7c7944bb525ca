#pragma once
/// \file
/// `bagflow compare` as a library (SPEC §9, C18): runs one scenario with several controllers, horizons,
/// ILP iteration counts and disturbances on the same plant and demand, each in DIR/<row name>/ via
/// RunScenario, and tabulates them as the thesis' Table 2.2 and as compare.csv.

#include <optional>
#include <string>
#include <vector>

#include "co_sim/run.h"
#include "co_sim/run_result.h"
#include "network/scenario.h"

namespace bagflow::co_sim {

struct CompareRequest {
  std::string plant = "flow";                        ///< "flow" or "sumo"
  std::vector<std::string> controllers;              ///< e.g. {"soa", "lp", "ilp"}
  std::vector<int> horizons;                         ///< N_p of the MPCs; empty = the scenario's
  std::vector<int> ilp_iterations;                   ///< ILP-MPC's LP solves per step; empty = the scenario's
  std::vector<std::string> disturbances{"nominal"};  ///< one set of rows per disturbance
  int seed = 1;
  std::string out_dir;  ///< DIR: compare.csv and one run directory per row
  bool plots = false;   ///< draw each run's plots
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// One combination and its run.
struct CompareRow {
  std::string name;  ///< e.g. "soa", "lp-np8", "ilp-np8-it6", with "-<disturbance>" when not nominal
  std::string controller;
  std::optional<int> horizon;
  std::optional<int> iterations;
  std::string disturbance;
  std::string run_dir;
  RunResult result;
};

/// The rows RunCompare would run, in order (controllers as given; per MPC, horizons then iterations), without
/// running them. `lp` is one LP solve per step; a controller without a horizon gives one row.
std::vector<CompareRow> CompareRows(const network::Scenario& scenario, const CompareRequest& request);

/// Runs every row (throws as RunScenario does; core::InputError when the request is invalid) and writes
/// DIR/compare.csv.
std::vector<CompareRow> RunCompare(const network::Scenario& scenario, const CompareRequest& request);

/// compare.csv's header: SPEC §9's columns, then on_time_share_<dest> per destination id given.
std::vector<std::string> CompareCsvHeader(const std::vector<std::string>& destinations);
/// The text of compare.csv (RFC 4180, null as an empty field).
std::string CompareCsv(const std::vector<CompareRow>& rows);
/// A table shaped like Table 2.2: N_p, scheme, iterations, min / mean / max controller ms per step,
/// closed-loop cost, on-time share per destination.
std::string CompareTable(const std::vector<CompareRow>& rows);

}  // namespace bagflow::co_sim
