#include "core/gnuplot.h"

#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::core {

std::string GnuplotString(std::string_view text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '\n') {
      quoted += "\\n";
      continue;
    }
    if (c == '\\' || c == '"') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

ProcessResult RunGnuplot(const GnuplotJob& job) {
  namespace fs = std::filesystem;
  const fs::path script = fs::absolute(job.script_path);
  // gnuplot resolves the script's path after the -e commands ran, i.e. inside the working directory: both
  // must be absolute, or a relative directory is applied twice.
  const fs::path dir = job.working_dir.empty() ? fs::current_path() : fs::absolute(job.working_dir);
  ProcessOptions process;
  process.argv = {job.program, "-e", "cd " + GnuplotString(dir.string()), script.string()};
  process.output_path = job.log_path;
  try {
    return RunProcess(process);
  } catch (const RuntimeError& e) {
    throw RuntimeError(fmt::format("cannot run gnuplot ('{}'; Debian package gnuplot-nox) on {}: {}",
                                   job.program, script.string(), e.what()));
  }
}

}  // namespace bagflow::core
