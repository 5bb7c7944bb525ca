// Sweeps (studies/sweep.h): the sweep file's rules and messages, product and list expansion, names that
// survive --only, the children's argument vectors, Student's t and the aggregate against hand computations.
#include "studies/sweep.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/common/test_util.h"

namespace bagflow::studies {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr char kBase[] =
    "scenarios: [../scenarios/ch2-integrated.yaml]\n"
    "plants: [flow]\n"
    "controllers: [static, soa]\n";

std::string LoadError(const std::string& text) {
  try {
    LoadSweepFromString(text, "sweeps/bad.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepFile, BadFilesAreRefusedNamingTheEntryAndTheRule) {
  EXPECT_THAT(LoadError(std::string(kBase) + "seed: [1]\n"), HasSubstr("seed: unknown key; expected one of"));
  EXPECT_THAT(LoadError("plants: [flow]\ncontrollers: [static]\n"), HasSubstr("scenarios: is required"));
  EXPECT_THAT(LoadError(std::string(kBase) + "seeds: []\n"), HasSubstr("seeds: is empty"));
  EXPECT_THAT(LoadError(std::string(kBase) + "disturbances: [nominal, IV, IV]\n"),
              HasSubstr("disturbances: 'IV' is given twice"));
  EXPECT_THAT(LoadError(std::string(kBase) + "demand_factors: [1, 1.0]\n"), HasSubstr("'1' is given twice"));
  EXPECT_THAT(LoadError("scenarios: [a.yaml]\nplants: [flow, sumoo]\ncontrollers: [static]\n"),
              HasSubstr("line 2: plants[1]: 'sumoo' must be flow or sumo"));
  EXPECT_THAT(LoadError(std::string(kBase) + "demand_factors: [0.5, -1]\n"), HasSubstr("demand_factors[1]"));
  EXPECT_THAT(LoadError(std::string(kBase) + "fleet_factors: [5000]\n"),
              HasSubstr("must be in [0.001, 1000]"));
  EXPECT_THAT(LoadError(std::string(kBase) + "horizons: [0]\n"), HasSubstr("horizons[0]: 0 must be in [1,"));
  EXPECT_THAT(LoadError(std::string(kBase) + "seeds: 5:2\n"),
              HasSubstr("the last seed 2 is below the first 5"));
  EXPECT_THAT(LoadError(std::string(kBase) + "seeds: [1.5]\n"),
              HasSubstr("seeds[0]: '1.5' is not an integer"));
  EXPECT_THAT(LoadError(std::string(kBase) + "combine: zip\n"),
              HasSubstr("combine: 'zip' must be product or list"));
  EXPECT_THAT(LoadError(std::string(kBase) + "combine: list\nseeds: [1, 2, 3]\n"),
              HasSubstr("combine: list: seed has 3 values, the lists before it 2"));
  EXPECT_THAT(LoadError(std::string(kBase) + "set: [demand.poisson]\n"), HasSubstr("set: must be a map"));
  EXPECT_THAT(LoadError(std::string(kBase) + "set:\n  demand..poisson: [true]\n"),
              HasSubstr("set.demand..poisson"));
  EXPECT_THAT(LoadError(std::string(kBase) + "seeds: 1:200000\n"), HasSubstr("more than 100000 seeds"));
  EXPECT_THAT(LoadError(std::string(kBase) + "controllers: [a, b]\n"), HasSubstr("given twice"));  // YAML key
}

TEST(SweepFile, ProductRunsEveryCombinationWithTheSeedFastest) {
  const Sweep sweep =
      LoadSweepFromString(std::string(kBase) + "disturbances: [nominal, IV]\nseeds: 1:2\n", "sweeps/s.yaml");
  EXPECT_EQ(sweep.name, "s");
  ASSERT_NE(sweep.Find("scenario"), nullptr);
  EXPECT_THAT(sweep.Find("scenario")->values, ElementsAre("scenarios/ch2-integrated.yaml"));  // from sweeps/
  const std::vector<SweepPoint> points = ExpandSweep(sweep);
  ASSERT_EQ(points.size(), 2u * 2u * 2u);
  std::vector<std::string> names;
  for (const SweepPoint& p : points) names.push_back(p.name);
  // Only the axes with more than one value name a run: disturbance, controller, seed (in the axes' order).
  EXPECT_THAT(names, ElementsAre("nominal-static-s1", "nominal-static-s2", "nominal-soa-s1", "nominal-soa-s2",
                                 "IV-static-s1", "IV-static-s2", "IV-soa-s1", "IV-soa-s2"));
}

TEST(SweepFile, ListTakesTheIthValueOfEveryAxisTogether) {
  const Sweep sweep = LoadSweepFromString(
      std::string(kBase) +
          "combine: list\ndemand_factors: [0.8, 1.2]\nset:\n  controller.horizon_steps: [4, 6]\n",
      "sweeps/l.yaml");
  const std::vector<SweepPoint> points = ExpandSweep(sweep);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].name, "static-df0.8-horizon_steps=4");
  EXPECT_EQ(points[1].name, "soa-df1.2-horizon_steps=6");
  const std::vector<std::string> argv = SweepRunArgv(sweep, points[1], "bagflow", "out/runs/x");
  EXPECT_THAT(
      argv, ElementsAre("bagflow", "run", "scenarios/ch2-integrated.yaml", "--plant", "flow", "--controller",
                        "soa", "--seed", "1", "--disturbance", "nominal", "--out", "out/runs/x", "--no-plots",
                        "--demand-factor", "1.2", "--set", "controller.horizon_steps=6"));
}

// A list's columns may repeat values (ILP-MPC under two costs, a heuristic once), its points may not.
TEST(SweepFile, AListMayRepeatAValueButNotAPoint) {
  const std::string list =
      "scenarios: [../scenarios/ch2-integrated.yaml]\nplants: [flow]\ncombine: list\n"
      "controllers: [static, ilp, ilp]\nset:\n  controller.cost: [thesis, thesis, operator]\n";
  const std::vector<SweepPoint> points = ExpandSweep(LoadSweepFromString(list, "sweeps/l.yaml"));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].name, "static-cost=thesis");
  EXPECT_EQ(points[1].name, "ilp-cost=thesis");
  EXPECT_EQ(points[2].name, "ilp-cost=operator");
  EXPECT_THAT(LoadError(test::Replace(list, "[thesis, thesis, operator]", "[thesis, operator, operator]")),
              HasSubstr("combine: list: run 3 repeats run 2 (every value the same); give each point once"));
  EXPECT_THAT(LoadError(test::Replace(list, "combine: list", "combine: product")),
              HasSubstr("controllers: 'ilp' is given twice"));
}

TEST(SweepFile, OnlyKeepsAPartUnderTheFullSweepsNames) {
  const Sweep sweep = LoadSweepFromString(
      std::string(kBase) + "disturbances: [nominal, I, IV]\nseeds: 1:20\n", "sweeps/mc.yaml");
  const std::vector<SweepPoint> all = ExpandSweep(sweep);
  const std::vector<SweepPoint> part = RestrictSweep(sweep, all, {"seeds=1:3", "disturbances=nominal,IV"});
  ASSERT_EQ(part.size(), 3u * 2u * 2u);
  EXPECT_EQ(part.front().name, "nominal-static-s1");
  EXPECT_EQ(part.back().name, "IV-soa-s3");
  EXPECT_THAT(RestrictSweep(sweep, all, {"controller=soa"}).front().name, "nominal-soa-s1");
  auto error = [&](const std::string& only) {
    try {
      RestrictSweep(sweep, all, {only});
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("seeds=21"), HasSubstr("'21' is not among the sweep's values of seed"));
  EXPECT_THAT(error("horizons=4"), HasSubstr("the sweep has no entry 'horizons'"));
  EXPECT_THAT(error("seeds"), HasSubstr("must be KEY=VALUE"));
}

TEST(SweepStats, StudentTMatchesTheTables) {
  // Two-sided 95 % values of Student's t (any statistics table).
  EXPECT_NEAR(StudentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentT975(2), 4.3027, 1e-4);
  EXPECT_NEAR(StudentT975(3), 3.1824, 1e-4);
  EXPECT_NEAR(StudentT975(10), 2.2281, 1e-4);
  EXPECT_NEAR(StudentT975(19), 2.0930, 1e-4);
  EXPECT_NEAR(StudentT975(30), 2.0423, 1e-4);
  EXPECT_NEAR(StudentT975(1000), 1.9623, 1e-4);
}

TEST(SweepStats, MeanStdAndIntervalByHand) {
  const std::optional<SampleStats> s = ComputeSampleStats({0.9, 0.8, 1.0});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->n, 3);
  EXPECT_NEAR(s->mean, 0.9, 1e-12);
  ASSERT_TRUE(s->std_dev && s->ci95_half);
  EXPECT_NEAR(*s->std_dev, 0.1, 1e-12);                               // √((0.01 + 0.01 + 0) / 2)
  EXPECT_NEAR(*s->ci95_half, 4.302653 * 0.1 / std::sqrt(3.0), 1e-6);  // t(0.975, 2) s / √n
  const std::optional<SampleStats> one = ComputeSampleStats({0.5});
  ASSERT_TRUE(one.has_value());
  EXPECT_FALSE(one->std_dev.has_value());
  EXPECT_FALSE(ComputeSampleStats({}).has_value());
}

// Rows as FinishSweep would read them: two controllers × three seeds, one run failed.
std::vector<SweepRow> Rows(const Sweep& sweep) {
  std::vector<SweepRow> rows;
  const double on_time[2][3] = {{0.9, 0.8, 1.0}, {0.5, 0.7, 0.0}};
  const std::vector<SweepPoint> points = ExpandSweep(sweep);
  for (std::size_t i = 0; i < points.size(); ++i) {
    SweepRow r;
    r.point = points[i];
    const std::size_t c = i / 3, s = i % 3;
    r.record.name = r.point.name;
    if (c == 1 && s == 2) {
      r.record.state = PoolRunState::kFailed;
      r.record.exit_code = 1;
    } else {
      r.record.state = PoolRunState::kRan;
      co_sim::RunResult result;
      result.scenario = "ch2-integrated";
      result.kpi.on_time_share = on_time[c][s];
      result.kpi.loss_share = 1.0 - on_time[c][s];
      r.record.summary = result;
      r.compare.result = result;
    }
    rows.push_back(r);
  }
  return rows;
}

TEST(SweepStats, AggregateGroupsTheSeedsOfEachCombination) {
  const Sweep sweep = LoadSweepFromString(std::string(kBase) + "seeds: 1:3\n", "sweeps/a.yaml");
  const std::string csv = AggregateCsv(sweep, Rows(sweep));
  const std::vector<std::string> header = {"scenario",
                                           "plant",
                                           "disturbance",
                                           "controller",
                                           "runs",
                                           "n",
                                           "failed",
                                           "on_time_share_mean",
                                           "on_time_share_std",
                                           "on_time_share_ci95_low",
                                           "on_time_share_ci95_high"};
  std::string expected_header;
  for (const std::string& h : header) expected_header += h + ",";
  EXPECT_THAT(csv, HasSubstr(expected_header));
  // static: 0.9 ± 4.302653 · 0.1 / √3 = 0.9 ± 0.2484138; soa: its two usable runs 0.5, 0.7: mean 0.6,
  // s = 0.1414214, t(0.975, 1) · s / √2 = 12.7062 · 0.1 = 1.27062.
  EXPECT_THAT(csv, HasSubstr("scenarios/ch2-integrated.yaml,flow,nominal,static,3,3,0,0.9,0.1,0.6515862"));
  EXPECT_THAT(csv, HasSubstr(",1.148413"));
  EXPECT_THAT(csv,
              HasSubstr("scenarios/ch2-integrated.yaml,flow,nominal,soa,3,2,1,0.6,0.1414213562,-0.67062"));
  EXPECT_THAT(AggregateTable(sweep, Rows(sweep)), HasSubstr("90.0 ± 24.8"));
}

}  // namespace
}  // namespace bagflow::studies
