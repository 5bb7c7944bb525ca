#pragma once
/// \file
/// What the scenario fuzz target checks on one input (docs/testing.md, "Fuzzing"): the text is loaded and
/// validated as a scenario file; a refusal must be a core::InputError naming the file, in one short line; an
/// accepted scenario must be taken by every later stage without a refusal or an internal error — the
/// network graph, the view's flow model and flow plant (stepped a few times with its demand) and, in the
/// node and link views, the SUMO export's plan. Anything else escapes as an exception, which the fuzzer
/// reports as a crash. Shared by the libFuzzer target (scenario_fuzz.cc) and the corpus test in the normal
/// suite.

#include <cstddef>
#include <cstdint>
#include <string>

namespace bagflow::fuzz {

/// The name under which inputs are loaded; every refusal's message starts with it.
inline constexpr char kFuzzSource[] = "fuzz-input.yaml";

/// How an input ended: refused with a message, or accepted and taken by every stage.
struct CheckOutcome {
  bool accepted = false;
  std::string message;  ///< the refusal (core::InputError's what()), "" when accepted
};

/// Checks one input as described above. Throws whatever a stage throws after the scenario was accepted, and
/// std::logic_error when a refusal's message breaks the rules (no file name, longer than 2 000 bytes, more
/// than one line).
CheckOutcome CheckScenarioText(const std::uint8_t* data, std::size_t size);

}  // namespace bagflow::fuzz
