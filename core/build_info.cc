#include "core/build_info.h"

#include "bagflow_git_commit.h"  // generated at build time by cmake/GitCommit.cmake

namespace bagflow::core {

std::string_view GitCommit() { return BAGFLOW_GIT_COMMIT; }

}  // namespace bagflow::core
