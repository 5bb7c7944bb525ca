#include "sumo_bridge/sumo_session.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sumo_bridge/export.h"
#include "tests/sumo_bridge/test_util.h"

namespace bagflow::sumo_bridge {
namespace {

using testing::ExportToTemp;
using testing::FreshTempDir;
using ::testing::HasSubstr;
using testing::Load;

SumoSession StartOn(const ExportResult& exported) {
  SumoSessionOptions options;
  options.config_path = exported.config_path;
  options.seed = 1;
  return SumoSession::Start(options);
}

std::set<std::pair<std::string, std::string>> Pairs(const std::vector<SumoConnection>& connections) {
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& c : connections) pairs.insert({c.from_edge, c.to_edge});
  return pairs;
}

std::set<std::pair<std::string, std::string>> Pairs(const std::vector<ExportedConnection>& connections) {
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& c : connections) pairs.insert({c.from_edge, c.to_edge});
  return pairs;
}

TEST(SumoSession, Ch2IntegratedLoadsWithTracksAndSpurs) {
  const ExportResult exported = ExportToTemp(Load("ch2-integrated"));
  SumoSession session = StartOn(exported);
  EXPECT_DOUBLE_EQ(session.step_length_s(), 0.1);
  for (int i = 0; i < 5; ++i) session.Step();
  EXPECT_NEAR(session.time_s(), 0.5, 1e-9);
  // 10 tracks + 2 spurs × 5 stations; internal (junction) edges only on request.
  EXPECT_EQ(session.EdgeIds().size(), 20u);
  EXPECT_GT(session.EdgeIds(/*include_internal=*/true).size(), 20u);
  EXPECT_EQ(Pairs(session.Connections()), Pairs(exported.connections));
  EXPECT_EQ(session.VehicleCount(), 0);

  const SumoResult<double> length = session.EdgeLength("2-3");
  ASSERT_TRUE(length.ok()) << length.message;
  EXPECT_DOUBLE_EQ(length.value, 15.0);  // the scenario's length, not the drawing's
  const SumoResult<double> unknown = session.EdgeLength("no-such-edge");
  EXPECT_EQ(unknown.status, SumoStatus::kRefused);
  EXPECT_THAT(unknown.message, HasSubstr("no-such-edge"));

  EXPECT_EQ(session.ParkingAreaIds(),
            (std::vector<std::string>{"pa_EBS", "pa_L1", "pa_L2", "pa_U1", "pa_U2"}));
  EXPECT_EQ(session.ParkingAreaCapacity("pa_EBS").value, 120);
  EXPECT_EQ(session.ParkingAreaCapacity("pa_U2").value, 100);
  EXPECT_FALSE(session.ParkingAreaCapacity("pa_nope").ok());
}

TEST(SumoSession, Ch4RobustHasOnlyTheListedTransitions) {
  const ExportResult exported = ExportToTemp(Load("ch4-robust"));
  SumoSession session = StartOn(exported);
  session.StepTo(1.0);
  EXPECT_NEAR(session.time_s(), 1.0, 1e-9);
  const std::vector<std::string> edges = session.EdgeIds();
  EXPECT_EQ(edges.size(), 26u);
  EXPECT_EQ(std::count(edges.begin(), edges.end(), "1"), 0);
  EXPECT_EQ(std::count(edges.begin(), edges.end(), "11"), 0);
  // What SUMO loaded, read through the lanes' links: exactly the export's connections (successor list without
  // the origin links, plus 27→2 and 28→12; the hand-written list is checked in export_test.cc).
  const auto loaded = Pairs(session.Connections());
  EXPECT_EQ(loaded, Pairs(exported.connections));
  EXPECT_EQ(loaded.size(), 32u);
  EXPECT_TRUE(loaded.contains({"27", "2"}));
  EXPECT_TRUE(loaded.contains({"28", "12"}));
  EXPECT_EQ(session.ParkingAreaCapacity("pa_CDS").value, 300);
  EXPECT_EQ(session.ParkingAreaCapacity("pa_EBS").value, 150);
}

TEST(SumoSession, OnlyOneSessionAtATime) {
  const ExportResult exported = ExportToTemp(Load("ch4-robust"));
  SumoSession first = StartOn(exported);
  EXPECT_TRUE(SumoSession::AnyOpen());
  try {
    StartOn(exported);
    FAIL() << "second session started";
  } catch (const core::RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("already open"));
  }
  EXPECT_TRUE(first.is_open());  // the refused start left the open one alone
  first.Step();
  first.Close();
  first.Close();  // idempotent
  EXPECT_FALSE(first.is_open());
  EXPECT_FALSE(SumoSession::AnyOpen());
  EXPECT_THROW(first.Step(), core::RuntimeError);

  SumoSession second = StartOn(exported);  // allowed once the first is closed
  SumoSession moved = std::move(second);
  EXPECT_FALSE(second.is_open());  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_TRUE(moved.is_open());
  moved.Step();
}

TEST(SumoSession, DestructorCloses) {
  const ExportResult exported = ExportToTemp(Load("ch2-integrated"));
  {
    SumoSession session = StartOn(exported);
    EXPECT_TRUE(SumoSession::AnyOpen());
  }
  EXPECT_FALSE(SumoSession::AnyOpen());
}

TEST(SumoSession, MissingConfigIsARuntimeErrorWithSumosMessage) {
  SumoSessionOptions options;
  options.config_path = FreshTempDir() + "/missing.sumocfg";
  try {
    SumoSession::Start(options);
    FAIL() << "no throw";
  } catch (const core::RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SUMO failed to start"));
    EXPECT_THAT(e.what(), HasSubstr("Could not access configuration"));
    EXPECT_THAT(e.what(), HasSubstr("missing.sumocfg"));
  }
  EXPECT_FALSE(SumoSession::AnyOpen());
}

TEST(SumoSession, BrokenNetworkIsARuntimeErrorWithSumosOwnError) {
  ExportResult exported = ExportToTemp(Load("ch2-integrated"));
  std::filesystem::remove(exported.net_path);
  try {
    StartOn(exported);
    FAIL() << "no throw";
  } catch (const core::RuntimeError& e) {
    // libsumo only says "Process Error"; the reason is what SUMO printed, captured during the start.
    EXPECT_THAT(e.what(), HasSubstr("ch2-integrated.net.xml' is not accessible"));
  }
  EXPECT_FALSE(SumoSession::AnyOpen());
  SumoSession recovered =
      StartOn(ExportToTemp(Load("ch2-integrated")));  // libsumo starts again after a failure
  EXPECT_TRUE(recovered.is_open());
}

TEST(SumoSessionOptions, Validate) {
  SumoSessionOptions options;
  EXPECT_THAT(options.Validate(), HasSubstr("config_path"));
  options.config_path = "x.sumocfg";
  EXPECT_EQ(options.Validate(), "");
  EXPECT_THROW(SumoSession::Start(SumoSessionOptions{}), core::InputError);
}

}  // namespace
}  // namespace bagflow::sumo_bridge
