#pragma once
/// \file
/// Loading and validating scenario files (docs/scenario-format.md; every field in docs/scenario-format.md).

#include <optional>
#include <string>

#include "network/calibration.h"
#include "network/scenario.h"
#include "network/scenario_overrides.h"

namespace bagflow::network {

/// The calibration a load takes (`--calibration FILE|none`): the scenario's own `calibration:` when absent,
/// none for "none", else the file (relative to the working directory).
using CalibrationChoice = std::optional<std::string>;
inline constexpr char kNoCalibration[] = "none";

/// Reads a YAML scenario file, resolves its bag manifest and its calibration (relative to the file), applies
/// defaults and checks every rule of docs/scenario-format.md and docs/calibration.md. Throws
/// core::InputError whose message names the file, the entry, the value and the rule, e.g.
/// "scenarios/x.yaml: track 'T12': to-junction 'J99' is not defined".
///
/// `settings` are applied to the document, in order, before it is parsed (network/scenario_overrides.h);
/// the scenario keeps them in `settings`. A path that leads through a value that is not a map or a list, or
/// to a list item that does not exist, is refused naming the setting; a key the file lacks is added, and the
/// loader's own rules then judge it (an unknown key is refused as in a file).
Scenario LoadScenario(const std::string& path, const CalibrationChoice& calibration = std::nullopt,
                      const std::vector<ScenarioSetting>& settings = {});

/// The same from YAML text; `source_name` stands for the file in messages and resolves relative paths.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const CalibrationChoice& calibration = std::nullopt,
                                const std::vector<ScenarioSetting>& settings = {});

/// Reads a calibration file (docs/calibration.md) and checks it against `scenario`
/// (network/calibration.h, ValidateCalibration). Throws core::InputError naming the file, the entry, the
/// value and the rule.
Calibration LoadCalibration(const std::string& path, const Scenario& scenario);
/// The same from YAML text; `source_name` stands for the file in messages.
Calibration LoadCalibrationFromString(const std::string& yaml_text, const std::string& source_name,
                                      const Scenario& scenario);

/// Checks every rule of docs/scenario-format.md on a scenario built in code (LoadScenario calls it). Throws
/// core::InputError.
void ValidateScenario(const Scenario& scenario);

/// Reads a bag manifest CSV (header `bag_id,arrival_s,origin,destination`). Throws core::InputError naming
/// the file, the line and the value.
std::vector<ManifestBag> LoadManifest(const std::string& path);

}  // namespace bagflow::network
