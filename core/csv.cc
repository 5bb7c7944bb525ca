#include "core/csv.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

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

std::vector<std::vector<std::string>> ParseCsv(std::string_view text, const std::string& where) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  std::size_t line = 1, quote_line = 0;
  bool in_quotes = false, was_quoted = false;
  auto end_field = [&] {
    record.push_back(std::move(field));
    field.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"' && field.empty() && !was_quoted) {
      in_quotes = was_quoted = true;
      quote_line = line;
    } else if (c == ',') {
      end_field();
    } else if (c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) {
      if (c == '\r') ++i;
      end_field();
      records.push_back(std::move(record));
      record.clear();
      ++line;
    } else if (was_quoted) {
      throw InputError(where, fmt::format("line {}: text after a closing quote", line));
    } else {
      field += c;
    }
  }
  if (in_quotes) throw InputError(where, fmt::format("line {}: unterminated quote", quote_line));
  if (!field.empty() || was_quoted || !record.empty()) {
    end_field();
    records.push_back(std::move(record));
  }
  return records;
}

}  // namespace bagflow::core
