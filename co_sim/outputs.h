#pragma once
/// \file
/// The run directory (docs/outputs.md): writing a RunResult as summary.json, timeseries.csv and
/// controller.csv, and reading them back (for `bagflow report` and for tests). The plots are made from the
/// written files by co_sim/plots.h. The CSV building blocks (RFC 4180 quoting, the number format) are public
/// so that every CSV bagflow writes (compare.csv, …) looks the same.

#include <string>
#include <string_view>
#include <vector>

#include "co_sim/run_result.h"
#include "core/csv.h"

namespace bagflow::co_sim {

/// The files of a run directory.
inline constexpr char kSummaryFile[] = "summary.json";
inline constexpr char kTimeSeriesFile[] = "timeseries.csv";
inline constexpr char kControllerFile[] = "controller.csv";

/// Writes timeseries.csv, controller.csv and, last, summary.json into `dir`, creating it (and its parents)
/// when missing and replacing files of the same names. summary.json is written last so that its presence
/// marks a complete run directory. Throws core::RuntimeError naming the path when the directory or a file
/// cannot be written. Preconditions (core::InternalError otherwise): every time-series row has one value per
/// column, destination ids are unique and non-empty, and the summary's numbers are finite (JSON has no NaN).
void WriteRunDirectory(const RunResult& result, const std::string& dir);

/// Reads a run directory written by WriteRunDirectory back into a RunResult. Throws core::InputError naming
/// the file and the entry when `dir` is not a directory, has no summary.json, or a file is missing or
/// malformed. A per-destination window that summary.json does not give reads as NaN.
RunResult ReadRunDirectory(const std::string& dir);

/// The text of summary.json: pretty-printed JSON ending in a newline, keys in the order of docs/outputs.md,
/// per_destination in the order of `result.per_destination` (scenario order), nullopt written as null.
std::string SummaryJson(const RunResult& result);
/// Parses summary.json text into the summary part of a RunResult (timeseries and controller_log stay empty).
/// `where` names the source in error messages. Unknown keys are ignored (validation is the schema's job);
/// `status` and `provenance` are read when present (else completed, and unknown provenance).
RunResult ParseSummaryJson(const std::string& text, const std::string& where);

/// The text of timeseries.csv: the header row, then one row per time step.
std::string TimeSeriesCsv(const TimeSeries& series);
TimeSeries ParseTimeSeriesCsv(const std::string& text, const std::string& where);

/// The text of controller.csv: "step,t_s,solve_ms,status,objective,iterations,fallback", fallback as 0/1.
std::string ControllerCsv(const std::vector<ControllerRecord>& log);
std::vector<ControllerRecord> ParseControllerCsv(const std::string& text, const std::string& where);

/// One row of predictions.csv as read back (docs/outputs.md).
struct PredictionRow {
  int step = 0;  ///< the plan's step
  double t_s = 0.0;
  int k = 1;            ///< steps ahead
  int target_step = 0;  ///< step + k − 1
  std::string quantity, source, entity, destination;
  double predicted = 0.0, realised = 0.0;
};

/// The text of predictions.csv:
/// "step,t_s,k,target_step,quantity,source,entity,destination,predicted,realised", one row per record, t_s =
/// step · `dt_s`.
std::string PredictionsCsv(const std::vector<PredictionSeries>& series,
                           const std::vector<PredictionRecord>& records, double dt_s);
/// Parses predictions.csv; throws core::InputError naming `where`, the line and the column on a wrong header,
/// a malformed number, or a k < 1.
std::vector<PredictionRow> ParsePredictionsCsv(const std::string& text, const std::string& where);

/// A number and a field as bagflow's CSV files write them (core/csv.h).
using core::CsvField;
using core::CsvNumber;
using core::ParseCsv;

}  // namespace bagflow::co_sim
