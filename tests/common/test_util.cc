#include "tests/common/test_util.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace bagflow::test {

std::string ScenarioPath(const std::string& name) {
  return std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

std::string FreshTempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';  // parameterised tests
  }
  const std::filesystem::path dir = std::filesystem::path(BAGFLOW_BINARY_DIR) / "tests" / "out" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' is not in the text";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace bagflow::test
