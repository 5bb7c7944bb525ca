#pragma once
#include <string>

namespace bagflow::testing {
inline std::string ScenarioPath(const std::string& name) {
  return std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}
}  // namespace bagflow::testing
