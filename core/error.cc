#include "core/error.h"

namespace bagflow::core::internal {

void AssertionFailed(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError(fmt::format("internal error at {}:{}: assertion '{}' failed{}{}", file, line, condition,
                                  message.empty() ? "" : ": ", message));
}

}  // namespace bagflow::core::internal
