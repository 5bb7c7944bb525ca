#pragma once
/// \file
/// What this build of bagflow is, for the provenance of a run (docs/outputs.md).

#include <string_view>

namespace bagflow::core {

/// The git commit the build was made from ("-dirty" when tracked files had changes), or "unknown" when the
/// source tree is not a git checkout. Taken at build time (cmake/GitCommit.cmake).
std::string_view GitCommit();

}  // namespace bagflow::core
