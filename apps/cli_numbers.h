#pragma once
/// \file
/// Numbers on the command line, parsed by bagflow rather than by CLI11, so that a bad value gets bagflow's
/// own message and exit code 2 ("bagflow run: --seed 'abc' is not an integer", "bagflow run: --horizon 0
/// must be in [1, 1000]") and every number has a range. Each Add*Option binds an option whose text is
/// parsed and checked when the command line is processed; the Parse* functions do the work and are tested
/// on their own.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace bagflow::apps {

/// An inclusive range of an option's values.
struct IntRange {
  int min;
  int max;
};
struct NumberRange {
  double min;
  double max;
};

/// Seeds of random draws: any non-negative int.
inline constexpr IntRange kSeedRange{0, 2147483647};

/// The range of a scenario entry (network/scenario_bounds.h), for an option that overrides it.
IntRange IntRangeOf(std::string_view scenario_entry);
NumberRange NumberRangeOf(std::string_view scenario_entry);

/// `text` as an int within `range`. Throws core::InputError("bagflow <command>", "<option> '<text>' is not
/// an integer" or "<option> <value> must be in [min, max]").
int ParseIntOption(std::string_view text, std::string_view command, std::string_view option, IntRange range);
/// `text` as a finite number within `range`; throws like ParseIntOption ("… is not a number", "… must be
/// finite", "… must be in […]").
double ParseNumberOption(std::string_view text, std::string_view command, std::string_view option,
                         NumberRange range);

/// Options whose values are checked by the functions above. The command's name (for messages) is taken
/// from `cmd`.
CLI::Option* AddIntOption(CLI::App* cmd, const std::string& name, int* value, IntRange range,
                          const std::string& help);
CLI::Option* AddIntOption(CLI::App* cmd, const std::string& name, std::optional<int>* value, IntRange range,
                          const std::string& help);
CLI::Option* AddNumberOption(CLI::App* cmd, const std::string& name, double* value, NumberRange range,
                             const std::string& help);
CLI::Option* AddNumberOption(CLI::App* cmd, const std::string& name, std::optional<double>* value,
                             NumberRange range, const std::string& help);
/// A comma-separated list of ints ("2,4,8"); an empty item is refused like a non-number.
CLI::Option* AddIntListOption(CLI::App* cmd, const std::string& name, std::vector<int>* values,
                              IntRange range, const std::string& help);
/// A comma-separated list of names; an empty item ("--controllers ''", "a,,b") is refused.
CLI::Option* AddNameListOption(CLI::App* cmd, const std::string& name, std::vector<std::string>* values,
                               const std::string& help);
/// A text option that, when given, must not be empty ("--out ''" names no directory).
CLI::Option* AddTextOption(CLI::App* cmd, const std::string& name, std::string* value,
                           const std::string& help);

/// `--calibration FILE|none` (docs/calibration.md): the calibration the command loads its scenario with
/// (network::CalibrationChoice); left empty when not given (the scenario's own `calibration:`).
CLI::Option* AddCalibrationOption(CLI::App* cmd, std::optional<std::string>* value);

}  // namespace bagflow::apps
