#pragma once
/// \file
/// `bagflow diagnose`: where a run's prediction error comes from (docs/diagnostics.md). Every record of
/// predictions.csv — what the plan in force predicted for a step next to what the plant realised — is split
/// into signed parts of four kinds (rate, capacity, order, travel time) that sum exactly to its error
/// (realised − predicted), so that per quantity the predicted total plus every contribution is the realised
/// total. The parts are summed by source (a station, a merge, a track) and kind, and over time.

#include <array>
#include <string>
#include <vector>

#include "co_sim/outputs.h"

namespace bagflow::studies {

/// The kinds of error, in the order of the columns of diagnose_time.csv.
inline constexpr std::array<const char*, 4> kErrorKinds = {"rate", "capacity", "order", "travel time"};

struct DiagnoseOptions {
  /// Half-width of the window (steps) over which an entity's error is averaged into its rate part; the
  /// rest is travel time. 0: the largest k of the records (the horizon).
  int window_steps = 0;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// The error of one source and kind, at one k.
struct Contribution {
  int k = 1;
  std::string quantity, source, kind;
  int records = 0;            ///< records with a part of this kind above 1e-9 carts (solver noise)
  double signed_error = 0.0;  ///< Σ parts (realised − predicted), carts
  double abs_error = 0.0;     ///< Σ |parts|, carts: the ranking
};

/// Per k and quantity: predicted + contributions = realised.
struct QuantityTotal {
  int k = 1;
  std::string quantity;
  double predicted = 0.0, contributions = 0.0, realised = 0.0;
};

/// Σ |parts| of each kind for the records of one step.
struct ErrorAtStep {
  int k = 1;
  int step = 0;  ///< the target step
  std::array<double, kErrorKinds.size()> abs_error{};
};

struct Diagnosis {
  int window_steps = 0;  ///< the window used
  std::vector<int> ks;   ///< the k of the records, ascending
  /// Per k (ascending), by abs_error descending, then source, quantity and kind.
  std::vector<Contribution> contributions;
  std::vector<QuantityTotal> totals;   ///< per k, in quantity order
  std::vector<ErrorAtStep> over_time;  ///< per k, by step
};

/// Splits the records (docs/diagnostics.md, "Decomposition"). Throws core::InputError on an unknown quantity
/// or invalid options.
Diagnosis Diagnose(const std::vector<co_sim::PredictionRow>& rows, const DiagnoseOptions& options = {});

/// The table `bagflow diagnose` prints: per k the `top` largest contributions, then the totals.
std::string DiagnosisTable(const Diagnosis& d, int top);
/// diagnose.csv: "k,quantity,source,kind,records,abs_error,signed_error"; then diagnose_totals.csv
/// "k,quantity,predicted,contributions,realised" and diagnose_time.csv "k,step,t_s,rate,capacity,order,
/// travel_time" (t_s = step · dt_s).
std::string DiagnosisCsv(const Diagnosis& d);
std::string DiagnosisTotalsCsv(const Diagnosis& d);
std::string DiagnosisTimeCsv(const Diagnosis& d, double dt_s);

/// Reads `run_dir` (summary.json, predictions.csv), writes diagnose.csv, diagnose_totals.csv,
/// diagnose_time.csv and, through gnuplot (`gnuplot` the program; "" draws nothing), diagnose.png with its
/// script diagnose.gp into `out_dir`, and returns the diagnosis. Throws core::InputError naming the file when
/// `run_dir` has no summary.json or no predictions.csv (a controller without a plan), core::RuntimeError when
/// a file cannot be written or gnuplot fails.
Diagnosis DiagnoseRunDirectory(const std::string& run_dir, const std::string& out_dir,
                               const DiagnoseOptions& options, const std::string& gnuplot);

}  // namespace bagflow::studies
