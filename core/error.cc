#include "core/error.h"

namespace bagflow::core {

std::string Shortened(std::string_view text) {
  // Control characters (a newline in a YAML block scalar) would break the message's single line.
  auto printable = [](std::string_view part) {
    std::string out(part);
    for (char& c : out) {
      if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    }
    return out;
  };
  if (text.size() <= kMaxQuotedChars) return printable(text);
  constexpr std::size_t kHead = 60, kTail = 10;
  // Cut between UTF-8 characters: a continuation byte is 10xxxxxx.
  std::size_t head = kHead;
  while (head > 0 && (static_cast<unsigned char>(text[head]) & 0xC0) == 0x80) --head;
  std::size_t tail = text.size() - kTail;
  while (tail < text.size() && (static_cast<unsigned char>(text[tail]) & 0xC0) == 0x80) ++tail;
  return fmt::format("{}…{} ({} chars)", printable(text.substr(0, head)), printable(text.substr(tail)),
                     text.size());
}

}  // namespace bagflow::core

namespace bagflow::core::internal {

void AssertionFailed(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError(fmt::format("internal error at {}:{}: assertion '{}' failed{}{}", file, line, condition,
                                  message.empty() ? "" : ": ", message));
}

}  // namespace bagflow::core::internal
