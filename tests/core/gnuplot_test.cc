// core/gnuplot.h: a script naming its files relative to a working directory that is itself given relative
// to this process's directory (a relative --out) writes where it should.
#include "core/gnuplot.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/common/test_util.h"

namespace bagflow::core {
namespace {

namespace fs = std::filesystem;

// Changes this process's directory for the scope of the object.
class InDirectory {
 public:
  explicit InDirectory(const fs::path& dir) : previous_(fs::current_path()) { fs::current_path(dir); }
  ~InDirectory() { fs::current_path(previous_); }

 private:
  fs::path previous_;
};

TEST(GnuplotString, EscapesQuotesBackslashesAndLineBreaks) {
  EXPECT_EQ(GnuplotString("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
}

TEST(RunGnuplot, RelativeWorkingDirectoryAndScript) {
  const fs::path base = test::FreshTempDir();
  fs::create_directories(base / "runs" / "out");
  // The script names its output relative to the working directory, as every bagflow script does.
  std::ofstream(base / "runs" / "out" / "plot.gp") << "set print 'written.txt'\nprint 42\n";
  const InDirectory in(base);
  const ProcessResult r = RunGnuplot({"gnuplot", "runs/out/plot.gp", "runs/out", "runs/out/plot.log"});
  EXPECT_EQ(r.exit_code, 0) << test::ReadFile((base / "runs/out/plot.log").string());
  EXPECT_EQ(test::ReadFile((base / "runs" / "out" / "written.txt").string()), "42\n");
  EXPECT_FALSE(fs::exists(base / "runs" / "out" / "runs"));  // the relative directory not applied twice
}

TEST(RunGnuplot, AMissingProgramIsARuntimeErrorNamingThePackage) {
  const fs::path base = test::FreshTempDir();
  std::ofstream(base / "p.gp") << "print 1\n";
  try {
    RunGnuplot({(base / "no-gnuplot").string(), (base / "p.gp").string(), base.string(), ""});
    FAIL() << "no exception";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bagflow::core
