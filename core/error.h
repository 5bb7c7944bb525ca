#pragma once
/// \file
/// bagflow's three kinds of failure (STYLE.md "Errors"):
///  1. our own bug: BAGFLOW_ASSERT throws InternalError (always active; the checks are cheap);
///  2. bad input at a public entry: InputError, whose message names the file, the entry, the value and the
///  rule;
///     the CLI maps it to exit code 2;
///  3. runtime failures that are not the input's fault (a child process that fails, an output directory that
///     cannot be written): RuntimeError, exit code 1.
/// Expected numerical outcomes (an infeasible LP, a refused route) are values, never exceptions.

#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace bagflow::core {

/// Bad input. `what()` is "<where>: <detail>", e.g.
/// "scenarios/x.yaml: track 'T12': length -3 m must be > 0".
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, std::string detail)
      : std::runtime_error(where.empty() ? detail : where + ": " + detail),
        where_(std::move(where)),
        detail_(std::move(detail)) {}
  const std::string& where() const { return where_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string where_;
  std::string detail_;
};

/// Longest value a message quotes whole (characters).
inline constexpr std::size_t kMaxQuotedChars = 80;

/// `text` as a message quotes it: whole when at most kMaxQuotedChars long, else its first and last characters
/// around "…" and the full length, so that a one-line message stays one line ("abcdef…xyz (100000 chars)").
std::string Shortened(std::string_view text);

/// A failure at run time that is not the input's fault.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant: a bug in bagflow.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
inline std::string AssertMessage() { return {}; }
template <typename... Args>
std::string AssertMessage(fmt::format_string<Args...> format, Args&&... args) {
  return fmt::format(format, std::forward<Args>(args)...);
}
[[noreturn]] void AssertionFailed(const char* condition, const char* file, int line,
                                  const std::string& message);
}  // namespace internal

}  // namespace bagflow::core

/// Checks an internal invariant; on failure throws core::InternalError naming the condition and the place.
#define BAGFLOW_ASSERT(condition, ...)                                                                   \
  do {                                                                                                   \
    if (!(condition)) {                                                                                  \
      ::bagflow::core::internal::AssertionFailed(#condition, __FILE__, __LINE__,                         \
                                                 ::bagflow::core::internal::AssertMessage(__VA_ARGS__)); \
    }                                                                                                    \
  } while (false)
