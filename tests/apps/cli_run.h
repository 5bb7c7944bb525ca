#pragma once
// The bagflow binary (or another program) run from a test, its output read back (BAGFLOW_CLI is the
// binary's path, set by the tests' CMakeLists.txt).
#include <string>
#include <vector>

#include "core/process.h"
#include "tests/common/test_util.h"

namespace bagflow::test {

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `options` run to its end; its output, which it wrote to options.output_path, read back.
inline CliRun RunLogged(const core::ProcessOptions& options) {
  const core::ProcessResult r = core::RunProcess(options);
  return {r.exit_code, ReadFile(options.output_path)};
}

// bagflow with `args`, its output in `log`; run in `dir` when given (so that relative paths are taken from
// there).
inline CliRun Bagflow(const std::vector<std::string>& args, const std::string& log,
                      const std::string& dir = "") {
  core::ProcessOptions options;
  options.argv = {BAGFLOW_CLI};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.output_path = log;
  options.working_dir = dir;
  return RunLogged(options);
}

// bagflow with `args`, run in `dir`; its output in dir/cli.log.
inline CliRun CliIn(const std::string& dir, const std::vector<std::string>& args) {
  return Bagflow(args, dir + "/cli.log", dir);
}

}  // namespace bagflow::test
