#pragma once
/// \file
/// How bagflow's CSV files write numbers and fields (docs/outputs.md): one definition for every layer that
/// writes one (co_sim's timeseries.csv, the SUMO plants' bags.csv, sumo_bridge's traversals.csv).

#include <string>
#include <string_view>
#include <vector>

namespace bagflow::core {

/// A number as bagflow's CSV files write it: 10 significant digits, shortest form, "C" locale always
/// (fmt "{:.10g}": 0.1 → "0.1", 1e-12 → "1e-12", 12 → "12"); NaN as "" (an empty field).
std::string CsvNumber(double value);
/// `field` as a CSV field (RFC 4180): verbatim, or in double quotes with inner quotes doubled when it holds a
/// comma, a double quote, CR or LF.
std::string CsvField(std::string_view field);

/// The records of an RFC 4180 text as fields. Quoted fields may hold commas, doubled quotes and line breaks;
/// lines may end in LF or CRLF; a final line break is optional. Throws core::InputError naming `where` and
/// the line on an unterminated quote or text after a closing quote.
std::vector<std::vector<std::string>> ParseCsv(std::string_view text, const std::string& where);

}  // namespace bagflow::core
