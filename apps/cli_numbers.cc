#include "apps/cli_numbers.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/scenario_bounds.h"

namespace bagflow::apps {
namespace {

std::string Where(std::string_view command) { return fmt::format("bagflow {}", command); }

// A range's ends as a reader types them (2147483647, not 2.14748e+09).
std::string Limit(double value) {
  if (std::abs(value) < 1e15 && value == std::floor(value)) return fmt::format("{:.0f}", value);
  return core::FormatNumber(value);
}

// strtod over the whole text: no leading blanks, no trailing characters.
bool ParseWhole(std::string_view text, double* value) {
  const std::string copy(text);
  if (copy.empty() || std::isspace(static_cast<unsigned char>(copy.front()))) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(copy.c_str(), &end);
  return end == copy.c_str() + copy.size();
}

std::string Quoted(std::string_view text) { return "'" + core::Shortened(text) + "'"; }

// The comma-separated items of every value given, empty ones kept: CLI11's own delimiter drops them, and
// "a,,b" or "" names an empty item the user should hear about.
std::vector<std::string> SplitItems(const std::vector<std::string>& values) {
  std::vector<std::string> items;
  for (const std::string& value : values) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = value.find(',', start);
      items.push_back(value.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return items;
}

// An option whose text is parsed by ParseNumberOption into `*value` (a double or an optional one).
template <typename T>
CLI::Option* NumberOption(CLI::App* cmd, const std::string& name, T* value, NumberRange range,
                          const std::string& description) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::string>(
          name, [=](const std::string& text) { *value = ParseNumberOption(text, command, name, range); },
          description)
      ->type_name("NUMBER");
}

}  // namespace

IntRange IntRangeOf(std::string_view scenario_entry) {
  const network::Bound& b = network::BoundOf(scenario_entry);
  return {static_cast<int>(b.min), static_cast<int>(b.max)};
}

NumberRange NumberRangeOf(std::string_view scenario_entry) {
  const network::Bound& b = network::BoundOf(scenario_entry);
  return {b.min, b.max};
}

int ParseIntOption(std::string_view text, std::string_view command, std::string_view option, IntRange range) {
  double value = 0.0;
  if (!ParseWhole(text, &value) || !std::isfinite(value) || value != std::floor(value)) {
    throw core::InputError(Where(command), fmt::format("{} {} is not an integer", option, Quoted(text)));
  }
  if (value < range.min || value > range.max) {
    throw core::InputError(Where(command), fmt::format("{} {} must be in [{}, {}]", option, Quoted(text),
                                                       Limit(range.min), Limit(range.max)));
  }
  return static_cast<int>(value);
}

double ParseNumberOption(std::string_view text, std::string_view command, std::string_view option,
                         NumberRange range) {
  double value = 0.0;
  if (!ParseWhole(text, &value)) {
    throw core::InputError(Where(command), fmt::format("{} {} is not a number", option, Quoted(text)));
  }
  if (!std::isfinite(value) || errno == ERANGE) {
    throw core::InputError(Where(command), fmt::format("{} {} must be finite", option, Quoted(text)));
  }
  if (value < range.min || value > range.max) {
    throw core::InputError(Where(command), fmt::format("{} {} must be in [{}, {}]", option, Quoted(text),
                                                       Limit(range.min), Limit(range.max)));
  }
  return value;
}

CLI::Option* AddIntOption(CLI::App* cmd, const std::string& name, int* value, IntRange range,
                          const std::string& help) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::string>(
          name, [=](const std::string& text) { *value = ParseIntOption(text, command, name, range); },
          fmt::format("{} (integer in [{}, {}]; default {})", help, Limit(range.min), Limit(range.max),
                      *value))
      ->type_name("INT");
}

CLI::Option* AddIntOption(CLI::App* cmd, const std::string& name, std::optional<int>* value, IntRange range,
                          const std::string& help) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::string>(
          name, [=](const std::string& text) { *value = ParseIntOption(text, command, name, range); },
          fmt::format("{} (integer in [{}, {}])", help, Limit(range.min), Limit(range.max)))
      ->type_name("INT");
}

CLI::Option* AddNumberOption(CLI::App* cmd, const std::string& name, double* value, NumberRange range,
                             const std::string& help) {
  return NumberOption(cmd, name, value, range,
                      fmt::format("{} (in [{}, {}]; default {})", help, Limit(range.min), Limit(range.max),
                                  core::FormatNumber(*value)));
}

CLI::Option* AddNumberOption(CLI::App* cmd, const std::string& name, std::optional<double>* value,
                             NumberRange range, const std::string& help) {
  return NumberOption(cmd, name, value, range,
                      fmt::format("{} (in [{}, {}])", help, Limit(range.min), Limit(range.max)));
}

CLI::Option* AddIntListOption(CLI::App* cmd, const std::string& name, std::vector<int>* values,
                              IntRange range, const std::string& help) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::vector<std::string>>(
          name,
          [=](const std::vector<std::string>& items) {
            values->clear();
            for (const std::string& item : SplitItems(items)) {
              values->push_back(ParseIntOption(item, command, name, range));
            }
          },
          fmt::format("{} (integers in [{}, {}])", help, Limit(range.min), Limit(range.max)))
      ->type_name("INT,…");
}

CLI::Option* AddNameListOption(CLI::App* cmd, const std::string& name, std::vector<std::string>* values,
                               const std::string& help) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::vector<std::string>>(
          name,
          [=](const std::vector<std::string>& given) {
            const std::vector<std::string> items = SplitItems(given);
            for (const std::string& item : items) {
              if (item.empty()) {
                throw core::InputError(Where(command),
                                       fmt::format("{}: an empty name in the list (give names separated by "
                                                   "commas, e.g. soa,lp)",
                                                   name));
              }
            }
            *values = items;
          },
          help)
      ->type_name("NAME,…");
}

CLI::Option* AddTextOption(CLI::App* cmd, const std::string& name, std::string* value,
                           const std::string& help) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::string>(
          name,
          [=](const std::string& text) {
            if (text.empty()) throw core::InputError(Where(command), fmt::format("{} '' is empty", name));
            *value = text;
          },
          help)
      ->type_name("TEXT");
}

CLI::Option* AddCalibrationOption(CLI::App* cmd, std::optional<std::string>* value) {
  const std::string command = cmd->get_name();
  return cmd
      ->add_option_function<std::string>(
          "--calibration",
          [=](const std::string& text) {
            if (text.empty()) throw core::InputError(Where(command), "--calibration '' is empty");
            *value = text;
          },
          "calibration file (docs/calibration.md), or none; default: the scenario's calibration:")
      ->type_name("FILE|none");
}

}  // namespace bagflow::apps
