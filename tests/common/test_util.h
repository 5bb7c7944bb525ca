#pragma once
// Helpers shared by every test suite: paths into the source tree, per-test
// output directories in the build tree, whole-file reads.

#include <string>

namespace bagflow::test {

/// scenarios/<name>.yaml in the source tree.
std::string ScenarioPath(const std::string& name);

/// A fresh, empty directory for the running test: <build>/tests/out/<suite>.<test>. Nothing is left in /tmp,
/// and the last run's files can be inspected.
std::string FreshTempDir();

/// `text` with the first `from` replaced by `to`; a test failure when `from` is not there (a bug in the
/// test).
std::string Replace(std::string text, const std::string& from, const std::string& to);

/// The whole text of a file ("" when missing).
std::string ReadFile(const std::string& path);

}  // namespace bagflow::test
