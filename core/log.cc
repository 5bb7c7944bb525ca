#include "core/log.h"

#include <atomic>
#include <cstdio>

namespace bagflow::core {
namespace {
std::atomic<int>& Level() {
  static std::atomic<int> level{static_cast<int>(LogLevel::kWarning)};
  return level;
}
const char* Prefix(LogLevel level) {
  switch (level) {
    case LogLevel::kError:
      return "error";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kDebug:
      return "debug";
  }
  return "log";
}
}  // namespace

void SetLogLevel(LogLevel level) { Level() = static_cast<int>(level); }
LogLevel GetLogLevel() { return static_cast<LogLevel>(Level().load()); }
void LogLine(LogLevel level, std::string_view message) {
  std::fprintf(stderr, "bagflow %s: %.*s\n", Prefix(level), static_cast<int>(message.size()), message.data());
}

}  // namespace bagflow::core
