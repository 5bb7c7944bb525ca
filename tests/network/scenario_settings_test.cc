// `--set PATH=VALUE` (network/scenario_overrides.h, LoadScenario with settings): a field set by key, by a
// list item's id and by its index, a key the file lacks added, every rule of the file applying to the value,
// and the settings' own errors naming the setting.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_loader.h"
#include "network/scenario_overrides.h"
#include "tests/common/test_util.h"

namespace bagflow::network {
namespace {

using ::testing::HasSubstr;

std::vector<ScenarioSetting> Settings(const std::vector<std::string>& texts) {
  std::vector<ScenarioSetting> settings;
  for (const std::string& t : texts) settings.push_back(ParseSetting(t, "--set"));
  return settings;
}

std::string Error(const std::vector<std::string>& texts) {
  try {
    LoadScenario(test::ScenarioPath("ch4-robust"), std::nullopt, Settings(texts));
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioSettings, SetAFieldByKeyByIdAndByIndex) {
  const Scenario plain = LoadScenario(test::ScenarioPath("ch4-robust"));
  ASSERT_FALSE(plain.demand.poisson);
  const Scenario s = LoadScenario(test::ScenarioPath("ch4-robust"), std::nullopt,
                                  Settings({"demand.poisson=true", "tracks.2.capacity_carts=7",
                                            "stations.0.capacity_carts=33", "controller.horizon_steps=5"}));
  EXPECT_TRUE(s.demand.poisson);  // a key the file lacks, added
  EXPECT_EQ(s.tracks[1].id, "2");
  EXPECT_EQ(s.tracks[1].capacity_carts, 7);     // by id: track "2", the second
  EXPECT_EQ(s.stations[0].capacity_carts, 33);  // by index: no station has the id "0"
  EXPECT_EQ(s.controller.horizon_steps, 5);
  EXPECT_EQ(s.settings.size(), 4u);
  EXPECT_EQ(s.settings[0].Text(), "demand.poisson=true");
  EXPECT_EQ(s.source_files.front().sha256, plain.source_files.front().sha256);  // the file's hash
  // A later setting of the same path wins.
  EXPECT_EQ(LoadScenario(test::ScenarioPath("ch4-robust"), std::nullopt,
                         Settings({"controller.horizon_steps=5", "controller.horizon_steps=6"}))
                .controller.horizon_steps,
            6);
}

TEST(ScenarioSettings, TheFilesRulesJudgeTheValue) {
  EXPECT_THAT(Error({"demand.poison=true"}), HasSubstr("poison: unknown key"));
  EXPECT_THAT(Error({"time.duration_s=-1"}), HasSubstr("duration_s"));
  EXPECT_THAT(Error({"demand.poisson=maybe"}), HasSubstr("'maybe' is not true or false"));
}

TEST(ScenarioSettings, BadSettingsNameTheSetting) {
  EXPECT_THAT(Error({"tracks.T99.length_m=3"}),
              HasSubstr("--set 'tracks.T99.length_m=3': 'tracks' has no item 'T99'"));
  EXPECT_THAT(Error({"tracks.99.length_m=3"}), HasSubstr("has no item '99'"));
  EXPECT_THAT(Error({"name.x=3"}), HasSubstr("'name' is a value, not a map or a list"));
  EXPECT_THAT(Error({"demand.poisson=[1"}), HasSubstr("the value is not valid YAML"));
  auto parse = [](const std::string& text) {
    try {
      ParseSetting(text, "--set");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(parse("demand.poisson"), HasSubstr("--set: 'demand.poisson': must be PATH=VALUE"));
  EXPECT_THAT(parse("=true"), HasSubstr("the path before '=' is empty"));
  EXPECT_THAT(parse("demand.poisson="), HasSubstr("the value after '=' is empty"));
  EXPECT_THAT(parse("demand..poisson=1"), HasSubstr("has an empty part"));
  EXPECT_EQ(parse("a.b=c=d"), "no error");  // the first '=' ends the path
}

}  // namespace
}  // namespace bagflow::network
