#pragma once
/// \file
/// How bagflow's CSV files write numbers and fields (docs/outputs.md): one definition for every layer that
/// writes one (co_sim's timeseries.csv, the SUMO plants' bags.csv, sumo_bridge's traversals.csv).

#include <string>
#include <string_view>

namespace bagflow::core {

/// A number as bagflow's CSV files write it: 10 significant digits, shortest form, "C" locale always
/// (fmt "{:.10g}": 0.1 → "0.1", 1e-12 → "1e-12", 12 → "12"); NaN as "" (an empty field).
std::string CsvNumber(double value);
/// `field` as a CSV field (RFC 4180): verbatim, or in double quotes with inner quotes doubled when it holds a
/// comma, a double quote, CR or LF.
std::string CsvField(std::string_view field);

}  // namespace bagflow::core
