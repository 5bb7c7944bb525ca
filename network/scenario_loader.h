#pragma once
/// \file
/// Loading and validating scenario files (docs/scenario-format.md; every field in docs/scenario-format.md).

#include <string>

#include "network/scenario.h"
#include "network/scenario_overrides.h"

namespace bagflow::network {

/// Reads a YAML scenario file, resolves its bag manifest (relative to the file), applies defaults and checks
/// every rule of docs/scenario-format.md. Throws core::InputError whose message names the file, the entry,
/// the value and the rule, e.g. "scenarios/x.yaml: track 'T12': to-junction 'J99' is not defined".
Scenario LoadScenario(const std::string& path);
/// The same with `settings` applied to the document, in order, before it is parsed (network/
/// scenario_overrides.h); the scenario keeps them in `settings`. A path that leads through a value that is
/// not a map or a list, or to a list item that does not exist, is refused naming the setting; a key the file
/// lacks is added, and the loader's own rules then judge it (an unknown key is refused as in a file).
Scenario LoadScenario(const std::string& path, const std::vector<ScenarioSetting>& settings);

/// The same from YAML text; `source_name` stands for the file in messages and resolves relative paths.
Scenario LoadScenarioFromString(const std::string& yaml_text, const std::string& source_name,
                                const std::vector<ScenarioSetting>& settings = {});

/// Checks every rule of docs/scenario-format.md on a scenario built in code (LoadScenario calls it). Throws
/// core::InputError.
void ValidateScenario(const Scenario& scenario);

/// Reads a bag manifest CSV (header `bag_id,arrival_s,origin,destination`). Throws core::InputError naming
/// the file, the line and the value.
std::vector<ManifestBag> LoadManifest(const std::string& path);

}  // namespace bagflow::network
