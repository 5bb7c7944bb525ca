#pragma once
// What the scenario loader says about a YAML text, for the tests of its rules.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_loader.h"
#include "tests/common/test_util.h"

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

/// Checks one rule's case on `base`: refused with a message that names the file and holds `c.message`.
inline void ExpectRefused(const std::string& base, const BadCase& c) {
  const std::string message = ErrorOf(test::Replace(base, c.from, c.to));
  EXPECT_THAT(message, ::testing::HasSubstr("bad.yaml: ")) << c.name;
  EXPECT_THAT(message, ::testing::HasSubstr(c.message)) << c.name;
}

}  // namespace bagflow::network::scenario_test
