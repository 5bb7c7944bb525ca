#include "core/process.h"

#include <csignal>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/common/test_util.h"

namespace bagflow::core {
namespace {

using bagflow::test::FreshTempDir;
using bagflow::test::ReadFile;
using ::testing::HasSubstr;

ProcessOptions Command(std::vector<std::string> argv, std::string output_path = "",
                       std::vector<std::pair<std::string, std::string>> environment = {}) {
  ProcessOptions options;
  options.argv = std::move(argv);
  options.output_path = std::move(output_path);
  options.environment = std::move(environment);
  return options;
}

TEST(RunProcess, ReturnsTheExitCode) {
  const std::string dir = FreshTempDir();
  EXPECT_EQ(RunProcess(Command({"true"})).exit_code, 0);
  EXPECT_EQ(RunProcess(Command({"false"})).exit_code, 1);
  const std::string log = dir + "/ls.log";
  const ProcessResult ls = RunProcess(Command({"ls", dir + "/does-not-exist"}, log));
  EXPECT_EQ(ls.exit_code, 2);  // ls: "serious trouble"
  EXPECT_FALSE(ls.ok());
  EXPECT_EQ(ls.signal, 0);
  EXPECT_THAT(ReadFile(log), HasSubstr("does-not-exist"));  // stderr went to the file
}

TEST(RunProcess, PassesArgumentsVerbatimWithoutAShell) {
  const std::string log = FreshTempDir() + "/echo.log";
  // A shell would run "exit 7", expand $HOME and * and make a pipe; echo must print them as they are.
  const ProcessResult r = RunProcess(Command({"echo", "a; exit 7", "$HOME", "*", "|", "`id`"}, log));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(ReadFile(log), "a; exit 7 $HOME * | `id`\n");
}

TEST(RunProcess, SetsTheChildEnvironmentAndInheritsTheRest) {
  const std::string log = FreshTempDir() + "/env.log";
  setenv("BAGFLOW_INHERITED", "kept", 1);
  const ProcessResult r =
      RunProcess(Command({"printenv", "BAGFLOW_SET", "BAGFLOW_INHERITED", "SUMO_HOME"}, log,
                         {{"BAGFLOW_SET", "hello"}, {"SUMO_HOME", "/usr/share/sumo"}}));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(ReadFile(log), "hello\nkept\n/usr/share/sumo\n");
  EXPECT_EQ(getenv("BAGFLOW_SET"), nullptr);  // the parent's environment is untouched
}

TEST(RunProcess, UnknownProgramIsARuntimeError) {
  try {
    RunProcess(Command({"/nonexistent/bagflow-no-such-program"}));
    FAIL() << "no throw";
  } catch (const core::RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot start '/nonexistent/bagflow-no-such-program'"));
    EXPECT_THAT(e.what(), HasSubstr("No such file"));
  }
}

TEST(RunProcess, UnwritableOutputIsARuntimeError) {
  EXPECT_THROW(RunProcess(Command({"true"}, "/nonexistent-dir/x.log")), core::RuntimeError);
}

TEST(RunProcess, RunsInTheWorkingDirectoryGiven) {
  const std::string dir = FreshTempDir();
  ProcessOptions options = Command({"pwd"}, dir + "/pwd.log");
  options.working_dir = dir;
  EXPECT_EQ(RunProcess(options).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/pwd.log"), std::filesystem::canonical(dir).string() + "\n");
  options.working_dir = dir + "/missing";
  EXPECT_THROW(RunProcess(options), core::RuntimeError);
}

TEST(SpawnProcess, ReturnsAtOnceAndIsPolledAndWaitedFor) {
  ChildProcess sleeping = SpawnProcess(Command({"sleep", "30"}));
  EXPECT_GT(sleeping.pid(), 0);
  EXPECT_FALSE(sleeping.Poll().has_value());  // 30 s: still running
  ChildProcess quick = SpawnProcess(Command({"false"}));
  EXPECT_EQ(quick.Wait().exit_code, 1);
  ASSERT_TRUE(quick.Poll().has_value());  // reaped; the same result again
  EXPECT_EQ(quick.Poll()->exit_code, 1);
  EXPECT_FALSE(sleeping.Poll().has_value());
}  // the sleeping child is killed and reaped here

TEST(SpawnProcess, ASignalEndsTheChildAndIsReported) {
  ChildProcess child = SpawnProcess(Command({"sleep", "30"}));
  child.Signal(SIGTERM);
  const ProcessResult r = child.Wait();
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM);
  child.Signal(SIGTERM);  // after the end: nothing happens
}

TEST(SpawnProcess, SeveralChildrenRunAtOnce) {
  std::vector<ChildProcess> children;
  for (int i = 0; i < 3; ++i) children.push_back(SpawnProcess(Command({"sleep", "30"})));
  for (ChildProcess& c : children) EXPECT_FALSE(c.Poll().has_value());
  for (ChildProcess& c : children) c.Signal(SIGTERM);
  for (ChildProcess& c : children) EXPECT_EQ(c.Wait().signal, SIGTERM);
}

TEST(ProcessOptions, Validate) {
  EXPECT_EQ(Command({"true"}).Validate(), "");
  EXPECT_THAT(ProcessOptions{}.Validate(), HasSubstr("argv"));
  EXPECT_THAT(Command({"true"}, "", {{"A=B", "x"}}).Validate(), HasSubstr("'A=B'"));
  EXPECT_THROW(RunProcess(ProcessOptions{}), core::InputError);
}

TEST(FileTail, KeepsTheLastWholeLines) {
  const std::string path = FreshTempDir() + "/lines.txt";
  {
    std::ofstream out(path);
    for (int i = 0; i < 100; ++i) out << "line " << i << "\n";
  }
  const std::string tail = FileTail(path, 20);
  EXPECT_EQ(tail, "line 98\nline 99\n");
  EXPECT_EQ(FileTail(path + ".missing"), "");
  EXPECT_EQ(FileTail(path, 100000).size(), ReadFile(path).size());
}

}  // namespace
}  // namespace bagflow::core
