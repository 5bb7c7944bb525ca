#pragma once
/// \file
/// `bagflow compare` as a library: runs one scenario with several controllers, horizons,
/// ILP iteration counts and disturbances on the same plant and demand, each in DIR/<row name>/ via
/// RunScenario, and tabulates them as the thesis' Table 2.2 (or, for the link view with several
/// disturbances, Table 4.61) and as compare.csv; for the link view it draws Fig. 4.65's unloading flows.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "co_sim/run.h"
#include "co_sim/run_result.h"
#include "network/scenario.h"

namespace bagflow::studies {

struct CompareRequest {
  std::string plant = "flow";                        ///< "flow" or "sumo"
  std::vector<std::string> controllers;              ///< e.g. {"soa", "lp", "ilp"}
  std::vector<int> horizons;                         ///< N_p of the MPCs; empty = the scenario's
  std::vector<int> ilp_iterations;                   ///< ILP-MPC's LP solves per step; empty = the scenario's
  std::vector<std::string> disturbances{"nominal"};  ///< one set of rows per disturbance
  int seed = 1;
  std::string out_dir;  ///< DIR: compare.csv and one run directory per row
  bool plots = false;   ///< draw each run's plots
  /// Asked after every step of every run and between runs; true ends the comparison there: the run in
  /// progress is written with status interrupted, the rows not run are left out of compare.csv.
  std::function<bool()> interrupted;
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
  co_sim::RunResult result;
  /// Table 4.61's columns, filled by FillNormalisedColumns: (bags of the run) / (nominal bags), and the
  /// closed-loop cost over the reference controller's for the same disturbance (and horizon).
  std::optional<double> normalised_demand;
  std::optional<double> cost_normalised;
};

/// The rows RunCompare would run, in order (controllers as given; per MPC, horizons then iterations), without
/// running them. `lp` is one LP solve per step; a controller without a horizon gives one row.
std::vector<CompareRow> CompareRows(const network::Scenario& scenario, const CompareRequest& request);

/// Runs every row (throws as RunScenario does; core::InputError when the request is invalid or names a
/// controller the scenario's view does not have, before any row runs) and writes DIR/compare.csv. When
/// `request.interrupted` answers true, returns the rows run so far (the last one interrupted).
std::vector<CompareRow> RunCompare(const network::Scenario& scenario, const CompareRequest& request);

/// Whether RunCompare stopped on request.interrupted.
bool Interrupted(const std::vector<CompareRow>& rows);

/// The controller the costs are normalised by: `mpc` when it is among the rows, else the first row's.
std::string ReferenceController(const std::vector<CompareRow>& rows);
/// Fills normalised_demand (bags_total over the scenario's nominal bags: initial + nominal demand over the
/// run) and cost_normalised (over ReferenceController's cost for the same disturbance, and the same horizon
/// when the reference has a row with it).
void FillNormalisedColumns(const network::Scenario& scenario, std::vector<CompareRow>* rows);

/// compare.csv's header: the fixed columns of docs/outputs.md, then on_time_share_<dest> per destination id
/// given, then the extension normalised_demand, closed_loop_cost_normalised (docs/outputs.md).
std::vector<std::string> CompareCsvHeader(const std::vector<std::string>& destinations);
/// One row of compare.csv, its on_time_share_<dest> fields for `destinations` (empty where the row's run has
/// no such destination), unquoted.
std::vector<std::string> CompareCsvRecord(const CompareRow& row,
                                          const std::vector<std::string>& destinations);
/// The text of compare.csv (RFC 4180, null as an empty field).
std::string CompareCsv(const std::vector<CompareRow>& rows);
/// A table shaped like Table 2.2: N_p, scheme, iterations, min / mean / max controller ms per step,
/// closed-loop cost, on-time share per destination.
std::string CompareTable(const std::vector<CompareRow>& rows);
/// A table shaped like Table 4.61: per disturbance its normalised demand, then loss [%], closed-loop cost
/// normalised by the reference controller's, and fallbacks, one column per controller (the first horizon
/// of each).
std::string RobustnessTable(const std::vector<CompareRow>& rows);
/// Table 4.61's layout applies: link view and more than one disturbance.
bool UsesRobustnessTable(const network::Scenario& scenario, const CompareRequest& request);

}  // namespace bagflow::studies
