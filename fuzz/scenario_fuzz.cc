// libFuzzer entry point: every input goes through fuzz::CheckScenarioText; an exception it lets through is
// a crash (docs/testing.md, "Fuzzing"). Built with -DBAGFLOW_FUZZ=ON and clang (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>

#include "fuzz/scenario_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bagflow::fuzz::CheckScenarioText(data, size);
  return 0;
}
