#pragma once
/// \file
/// Writing and reading whole files the way every bagflow output is written (docs/outputs.md, "Conventions"):
/// a file is written to a temporary name in its own directory and renamed over the target when complete,
/// so that a reader — or a run that is interrupted, killed or fails while writing — finds either the old
/// file or the new one, never a part of one.

#include <limits>
#include <string>
#include <string_view>

namespace bagflow::core {

/// Writes `content` to `path` atomically: into `<path>.tmp.<pid>` next to it, then renamed over `path`
/// (POSIX rename within one directory is atomic). The directory must exist. Throws core::RuntimeError
/// naming the path when the file cannot be written or renamed; the temporary file is removed then.
void WriteFileAtomically(const std::string& path, std::string_view content);

/// The bytes of a regular file. Throws core::InputError naming the path when it is missing, is not a
/// regular file (a directory, a device) or cannot be read, or is larger than `max_bytes` (the message gives
/// both sizes).
std::string ReadRegularFile(const std::string& path, std::string_view what, std::size_t max_bytes);

/// No size limit: for files bagflow or SUMO wrote during the run (a run log, a detector output).
inline constexpr std::size_t kAnySize = std::numeric_limits<std::size_t>::max();

}  // namespace bagflow::core
