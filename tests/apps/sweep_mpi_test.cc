// `bagflow sweep` under `mpirun --oversubscribe -n 2` (built and registered only when MPI is found): the same
// sweep.csv as the local sweep, byte for byte apart from the controller's solve times, and the same
// aggregate.csv. As root, OpenMPI needs OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (set
// here for every user: they change nothing for others).
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_run.h"
#include "tests/common/test_util.h"

namespace bagflow {
namespace {

using ::testing::HasSubstr;

using test::CliRun;

CliRun In(const std::string& dir, std::vector<std::string> argv, const std::string& log) {
  core::ProcessOptions options;
  options.argv = std::move(argv);
  options.output_path = dir + "/" + log;
  options.working_dir = dir;
  options.environment = {{"OMPI_ALLOW_RUN_AS_ROOT", "1"}, {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"}};
  // Under scripts/sanitize.sh: OpenMPI's libraries have no frame pointers, so LeakSanitizer's fast unwinder
  // ends their allocations' stacks in "<unknown module>"; the slow one lets scripts/lsan.supp see libmpi.
  if (const char* asan = std::getenv("ASAN_OPTIONS"); asan != nullptr)
    options.environment.emplace_back("ASAN_OPTIONS", std::string(asan) + ":fast_unwind_on_malloc=0");
  return test::RunLogged(options);
}

// The CSV without the columns whose names start with `prefix` (no quoted commas in these files).
std::string WithoutColumns(const std::string& csv, const std::string& prefix) {
  std::stringstream in(csv);
  std::vector<bool> keep;
  std::string out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    if (keep.empty()) {
      for (const std::string& f : fields) keep.push_back(!f.starts_with(prefix));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i < keep.size() && keep[i]) out += fields[i] + ",";
    }
    out += "\n";
  }
  return out;
}

TEST(SweepMpi, TwoRanksGiveTheFilesOfTheLocalSweep) {
  const std::string dir = test::FreshTempDir();
  std::ofstream(dir + "/mpi.yaml") << "scenarios: [" << test::ScenarioPath("ch2-integrated")
                                   << "]\nplants: [flow]\ncontrollers: [static, soa, lp]\n"
                                      "demand_factors: [0.8, 1.2]\n";
  const CliRun local =
      In(dir, {BAGFLOW_CLI, "sweep", "mpi.yaml", "--out", "local", "--jobs", "2"}, "local.log");
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const CliRun mpi = In(dir,
                        {BAGFLOW_MPIRUN, "--oversubscribe", "-n", "2", BAGFLOW_CLI, "sweep", "mpi.yaml",
                         "--out", "mpi", "--jobs", "1"},
                        "mpi.log");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.output;
  EXPECT_THAT(mpi.output, HasSubstr("MPI: 2 ranks, 1 runs at a time each"));
  EXPECT_THAT(mpi.output, HasSubstr("[6/6]"));
  EXPECT_THAT(mpi.output, testing::Not(HasSubstr("fork()")));  // OpenMPI's fork warning
  const std::string a = test::ReadFile(dir + "/local/sweep.csv"), b = test::ReadFile(dir + "/mpi/sweep.csv");
  EXPECT_EQ(std::count(b.begin(), b.end(), '\n'), 7);
  EXPECT_EQ(WithoutColumns(a, "controller_ms_"), WithoutColumns(b, "controller_ms_"));
  EXPECT_EQ(test::ReadFile(dir + "/local/aggregate.csv"), test::ReadFile(dir + "/mpi/aggregate.csv"));
  // A second start resumes everything, over the ranks as well.
  const CliRun again = In(dir,
                          {BAGFLOW_MPIRUN, "--oversubscribe", "-n", "2", BAGFLOW_CLI, "sweep", "mpi.yaml",
                           "--out", "mpi", "--jobs", "1", "--no-plots"},
                          "again.log");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(test::ReadFile(dir + "/mpi/runs.csv"), testing::Not(HasSubstr(",ran,")));
}

}  // namespace
}  // namespace bagflow
