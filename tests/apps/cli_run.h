#pragma once
// The bagflow binary run from a test, in a directory of the test's (cli_test's files; BAGFLOW_CLI is the
// binary's path, set by tests/apps/CMakeLists.txt).
#include <string>
#include <vector>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow::test {

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// bagflow with `args`, run in `dir` (so that relative paths are taken from there); its output in dir/cli.log.
inline CliRun CliIn(const std::string& dir, const std::vector<std::string>& args) {
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.output_path = dir + "/cli.log";
  options.working_dir = dir;
  const core::ProcessResult r = core::RunProcess(options);
  return {r.exit_code, ReadFile(options.output_path)};
}

}  // namespace bagflow::test
