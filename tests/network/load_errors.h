#pragma once
// What the scenario loader says about a YAML text, for the tests of its rules.

#include <string>

#include "core/error.h"
#include "network/scenario_loader.h"

namespace bagflow::network::scenario_test {

/// The loader's message for `yaml` (loaded as "bad.yaml"), or "(no error)".
inline std::string ErrorOf(const std::string& yaml) {
  try {
    LoadScenarioFromString(yaml, "bad.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

/// A rule's case: the base text with `from` replaced by `to` is refused with a message holding `message`.
struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* message;
};

}  // namespace bagflow::network::scenario_test
