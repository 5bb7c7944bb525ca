#pragma once
/// \file
/// Running a child process (netconvert, sumo, gnuplot, a `bagflow run` of a multi-run study) from an
/// argument vector. No shell is ever involved: every entry of the vector reaches the program verbatim, so
/// file names with spaces or shell characters are safe. The child's stdout and stderr go to a file so that a
/// failure can be reported with the program's own message. RunProcess blocks; SpawnProcess returns a
/// ChildProcess to poll, signal or wait for, so that several children can run at once.

#include <cstddef>
#include <optional>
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
  /// The child's working directory; "" = the parent's.
  std::string working_dir;

  /// "" when valid, else the first rule broken.
  std::string Validate() const;
};

/// How the child ended.
struct ProcessResult {
  int exit_code = -1;  ///< the exit status; 128 + the signal number when a signal killed the child
  int signal = 0;      ///< the signal that killed the child, or 0
  bool ok() const { return exit_code == 0; }
};

/// A running (or finished, not yet reaped) child. Movable, not copyable. Destroying a child that still
/// runs kills it (SIGKILL) and reaps it, so that no child outlives its owner unnoticed: a caller that wants
/// a clean stop signals it first (SIGTERM) and waits.
class ChildProcess {
 public:
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  int pid() const { return pid_; }
  /// How the child ended, once it has (it is reaped then); nullopt while it runs. Never blocks.
  std::optional<ProcessResult> Poll();
  /// Blocks until the child ends; returns how (the same again on later calls).
  ProcessResult Wait();
  /// Sends `signal` to the child while it runs (nothing once it ended).
  void Signal(int signal) const;

 private:
  friend ChildProcess SpawnProcess(const ProcessOptions& options);
  ChildProcess(int pid, std::string program) : pid_(pid), program_(std::move(program)) {}
  void KillAndReap();  ///< SIGKILL and reap a child that still runs
  int pid_ = -1;
  std::string program_;
  std::optional<ProcessResult> result_;
};

/// Starts the program and returns at once. Throws as RunProcess.
ChildProcess SpawnProcess(const ProcessOptions& options);

/// Runs the program to completion and returns how it ended (a non-zero exit is a value, not an exception).
/// Throws core::InputError when `options` are invalid and core::RuntimeError when the program cannot be
/// started (e.g. not found), the working directory does not exist or the output file cannot be created.
ProcessResult RunProcess(const ProcessOptions& options);

/// The last `max_bytes` of a text file, starting at a line boundary where possible; "" when it cannot be
/// read. For error messages that quote a child's output.
std::string FileTail(const std::string& path, std::size_t max_bytes = 2000);

}  // namespace bagflow::core
