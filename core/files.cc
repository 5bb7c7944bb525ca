#include "core/files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::core {

void WriteFileAtomically(const std::string& path, std::string_view content) {
  const std::string temporary = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw RuntimeError(fmt::format("cannot write '{}'", path));
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw RuntimeError(
        fmt::format("cannot write '{}': renaming its temporary file failed: {}", path, reason));
  }
}

std::string ReadRegularFile(const std::string& path, std::string_view what, std::size_t max_bytes) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    throw InputError(path, fmt::format("cannot open the {}: no such file", what));
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(path, fmt::format("is a directory, not a {}", what));
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path, fmt::format("is not a regular file, so not a {}", what));
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > max_bytes) {
    throw InputError(path, fmt::format("the {} holds {} bytes, more than the {} bytes bagflow reads", what,
                                       size, max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, fmt::format("cannot open the {} for reading", what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, fmt::format("cannot read the {}", what));
  return text.str();
}

}  // namespace bagflow::core
