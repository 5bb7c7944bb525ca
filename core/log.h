#pragma once
/// \file
/// Minimal levelled logging to stderr (fmt). The level is process-wide state set once by the CLI.

#include <string_view>

#include <fmt/format.h>

namespace bagflow::core {

enum class LogLevel { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
void LogLine(LogLevel level, std::string_view message);

template <typename... Args>
void Log(LogLevel level, fmt::format_string<Args...> format, Args&&... args) {
  if (level <= GetLogLevel()) LogLine(level, fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace bagflow::core
