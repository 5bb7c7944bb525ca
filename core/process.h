#pragma once
/// \file
/// Running a child process (netconvert, sumo) from an argument vector. No shell is ever involved: every entry
/// of the vector reaches the program verbatim, so file names with spaces or shell characters are safe. The
/// child's stdout and stderr go to a file so that a failure can be reported with the program's own message.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace bagflow::core {

/// What to run and where its output goes.
struct ProcessOptions {
  /// The program and its arguments. argv[0] is a path, or a bare name looked up in PATH.
  std::vector<std::string> argv;
  /// Variables set or overridden in the child's environment; everything else is inherited.
  std::vector<std::pair<std::string, std::string>> environment;
  /// File receiving the child's stdout and stderr (created or truncated); "" discards both.
  std::string output_path;

  /// "" when valid, else the first rule broken.
  std::string Validate() const;
};

/// How the child ended.
struct ProcessResult {
  int exit_code = -1;  ///< the exit status; 128 + the signal number when a signal killed the child
  int signal = 0;      ///< the signal that killed the child, or 0
  bool ok() const { return exit_code == 0; }
};

/// Runs the program to completion and returns how it ended (a non-zero exit is a value, not an exception).
/// Throws core::InputError when `options` are invalid and core::RuntimeError when the program cannot be
/// started (e.g. not found) or the output file cannot be created.
ProcessResult RunProcess(const ProcessOptions& options);

/// The last `max_bytes` of a text file, starting at a line boundary where possible; "" when it cannot be
/// read. For error messages that quote a child's output.
std::string FileTail(const std::string& path, std::size_t max_bytes = 2000);

}  // namespace bagflow::core
