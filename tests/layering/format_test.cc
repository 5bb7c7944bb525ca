// The source tree is formatted by the committed .clang-format (110 columns): a change that is not formatted
// fails here, so the tree never drifts from the formatter and reviews see only real changes.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/process.h"

namespace bagflow {
namespace {

namespace fs = std::filesystem;

constexpr int kColumns = 110;

// Every .h and .cc of the project (build directories and run outputs left out), sorted.
std::vector<fs::path> ProjectSources() {
  std::vector<fs::path> files;
  const fs::path root(BAGFLOW_SOURCE_DIR);
  for (const char* dir : {"core", "network", "solvers", "model", "positive", "sumo_bridge", "sumo_plant",
                          "mpc", "co_sim", "studies", "apps", "fuzz", "bench", "tests"}) {
    if (!fs::exists(root / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (entry.is_regular_file() && (ext == ".h" || ext == ".cc")) files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Columns as the formatter counts them: UTF-8 code points.
int Columns(const std::string& line) {
  int n = 0;
  for (unsigned char c : line) n += (c & 0xC0) != 0x80;
  return n;
}

TEST(Format, EverySourceFileIsClangFormatted) {
  const std::vector<fs::path> files = ProjectSources();
  ASSERT_FALSE(files.empty());
  core::ProcessOptions options;
  options.argv = {"clang-format", "--dry-run", "--Werror", "--style=file"};
  for (const fs::path& f : files) options.argv.push_back(f.string());
  options.output_path = (fs::path(BAGFLOW_BINARY_DIR) / "clang-format-check.log").string();
  const core::ProcessResult result = core::RunProcess(options);
  EXPECT_EQ(result.exit_code, 0) << "clang-format would change these files (run clang-format -i on them):\n"
                                 << core::FileTail(options.output_path, 4000);
}

TEST(Format, NoSourceLineIsWiderThanTheColumnLimit) {
  for (const fs::path& f : ProjectSources()) {
    std::ifstream in(f);
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      EXPECT_LE(Columns(line), kColumns) << f.string() << ":" << number;
    }
  }
}

}  // namespace
}  // namespace bagflow
