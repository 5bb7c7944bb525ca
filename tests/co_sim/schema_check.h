#pragma once
// Validates a summary.json document against docs/summary.schema.json with Debian's python3-jsonschema.
#include <fstream>
#include <string>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow::co_sim {

inline std::string SchemaPath() { return std::string(BAGFLOW_SOURCE_DIR) + "/docs/summary.schema.json"; }

struct Validation {
  int exit_code = -1;
  std::string output;
};

/// Writes `document` to dir/name.json and runs the validator on it.
inline Validation ValidateAgainstSchema(const std::string& document, const std::string& dir,
                                        const std::string& name) {
  const std::string path = dir + "/" + name + ".json";
  std::ofstream(path) << document;
  core::ProcessOptions options;
  options.argv = {"/usr/bin/python3", std::string(BAGFLOW_SOURCE_DIR) + "/tests/co_sim/validate_schema.py",
                  SchemaPath(), path};
  options.output_path = dir + "/" + name + ".log";
  const core::ProcessResult result = core::RunProcess(options);
  return {result.exit_code, test::ReadFile(options.output_path)};
}

}  // namespace bagflow::co_sim
