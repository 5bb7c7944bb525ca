#include "core/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <fmt/format.h>

#include "core/error.h"

extern char** environ;

namespace bagflow::core {
namespace {

// The parent's environment with `overrides` replacing (or adding) their variables, as "NAME=value" strings.
std::vector<std::string> ChildEnvironment(const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::set<std::string> overridden;
  for (const auto& [name, value] : overrides) overridden.insert(name);
  std::vector<std::string> entries;
  for (char** entry = environ; entry != nullptr && *entry != nullptr; ++entry) {
    const std::string text(*entry);
    const std::string name = text.substr(0, text.find('='));
    if (!overridden.contains(name)) entries.push_back(text);
  }
  for (const auto& [name, value] : overrides) entries.push_back(name + "=" + value);
  return entries;
}

// Null-terminated pointer array over `strings` (which must outlive it).
std::vector<char*> CStringArray(std::vector<std::string>& strings) {
  std::vector<char*> pointers;
  pointers.reserve(strings.size() + 1);
  for (std::string& s : strings) pointers.push_back(s.data());
  pointers.push_back(nullptr);
  return pointers;
}

// Owns a file descriptor.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

// Owns posix_spawn file actions.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

// Opens the file the child writes to (or /dev/null) in the parent, so that a bad path is reported here.
int OpenOutput(const std::string& output_path) {
  const std::string path = output_path.empty() ? "/dev/null" : output_path;
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw core::RuntimeError(
        fmt::format("cannot create '{}' for a child's output: {}", path, std::strerror(errno)));
  }
  return fd;
}

// How a reaped child ended, from waitpid's status.
ProcessResult ResultOf(int status) {
  ProcessResult result;
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
    result.exit_code = 128 + result.signal;
  }
  return result;
}

// waitpid, retried on EINTR; `options` 0 blocks, WNOHANG polls. The pid (reaped), 0 (still running).
pid_t Reap(pid_t pid, int options, int* status, const std::string& program) {
  for (;;) {
    const pid_t done = waitpid(pid, status, options);
    if (done >= 0) return done;
    if (errno != EINTR) {
      throw core::RuntimeError(fmt::format("waiting for '{}' failed: {}", program, std::strerror(errno)));
    }
  }
}

}  // namespace

std::string ProcessOptions::Validate() const {
  if (argv.empty()) return "argv must name the program (it is empty)";
  if (argv.front().empty()) return "argv[0] (the program) must not be empty";
  for (const auto& [name, value] : environment) {
    if (name.empty() || name.find('=') != std::string::npos) {
      return fmt::format("environment variable name '{}' must be non-empty and contain no '='", name);
    }
  }
  return "";
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(other.pid_), program_(std::move(other.program_)), result_(other.result_) {
  other.pid_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    KillAndReap();
    pid_ = other.pid_;
    program_ = std::move(other.program_);
    result_ = other.result_;
    other.pid_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() { KillAndReap(); }

void ChildProcess::KillAndReap() {
  if (pid_ < 0 || result_) return;
  kill(pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

std::optional<ProcessResult> ChildProcess::Poll() {
  if (!result_ && pid_ >= 0) {
    int status = 0;
    if (Reap(pid_, WNOHANG, &status, program_) == pid_) result_ = ResultOf(status);
  }
  return result_;
}

ProcessResult ChildProcess::Wait() {
  if (!result_ && pid_ >= 0) {
    int status = 0;
    Reap(pid_, 0, &status, program_);
    result_ = ResultOf(status);
  }
  BAGFLOW_ASSERT(result_.has_value(), "waiting for a child that was moved from");
  return *result_;
}

void ChildProcess::Signal(int signal) const {
  if (pid_ >= 0 && !result_) kill(pid_, signal);
}

ChildProcess SpawnProcess(const ProcessOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("RunProcess", problem);
  }
  if (!options.working_dir.empty() && !std::filesystem::is_directory(options.working_dir)) {
    throw core::RuntimeError(fmt::format("cannot start '{}': working directory '{}' does not exist",
                                         options.argv.front(), options.working_dir));
  }
  const Fd output(OpenOutput(options.output_path));
  const Fd input(open("/dev/null", O_RDONLY | O_CLOEXEC));
  FileActions actions;
  if (input.get() >= 0) posix_spawn_file_actions_adddup2(actions.get(), input.get(), STDIN_FILENO);
  posix_spawn_file_actions_adddup2(actions.get(), output.get(), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(actions.get(), output.get(), STDERR_FILENO);
  if (!options.working_dir.empty()) {
    posix_spawn_file_actions_addchdir_np(actions.get(), options.working_dir.c_str());
  }

  std::vector<std::string> args = options.argv;
  std::vector<std::string> env = ChildEnvironment(options.environment);
  std::vector<char*> arg_pointers = CStringArray(args);
  std::vector<char*> env_pointers = CStringArray(env);
  pid_t pid = 0;
  // posix_spawnp searches PATH for a bare name; it execs the program directly (no shell).
  const int error = posix_spawnp(&pid, args.front().c_str(), actions.get(), nullptr, arg_pointers.data(),
                                 env_pointers.data());
  if (error != 0) {
    throw core::RuntimeError(fmt::format("cannot start '{}': {}", args.front(), std::strerror(error)));
  }
  return ChildProcess(pid, args.front());
}

ProcessResult RunProcess(const ProcessOptions& options) { return SpawnProcess(options).Wait(); }

std::string FileTail(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() <= max_bytes) return text;
  std::size_t start = text.size() - max_bytes;
  const std::size_t line_start = text.find('\n', start);
  if (line_start != std::string::npos && line_start + 1 < text.size()) start = line_start + 1;
  return text.substr(start);
}

}  // namespace bagflow::core
