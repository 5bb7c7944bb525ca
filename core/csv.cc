#include "core/csv.h"

#include <cmath>

#include <fmt/format.h>

namespace bagflow::core {

std::string CsvNumber(double value) {
  if (std::isnan(value)) return "";
  return fmt::format("{:.10g}", value);  // fmt never consults the locale without an 'L' specifier
}

std::string CsvField(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string quoted = "\"";
  for (const char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

}  // namespace bagflow::core
