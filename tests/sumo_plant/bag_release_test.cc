// Single bags from rates, manifests and Poisson arrivals (sumo_plant/bag_release.h), without SUMO.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "model/demand.h"
#include "model/node_model.h"
#include "network/flight_schedule.h"
#include "sumo_plant/bag_release.h"
#include "tests/common/loaded_scenario.h"
#include "tests/common/test_util.h"

namespace bagflow::sumo_plant {
namespace {

struct Ch2 : test::LoadedScenario<model::NodeModel> {
  Ch2() : LoadedScenario("ch2-integrated", test::ReadFile(test::ScenarioPath("ch2-integrated"))) {}
  model::DemandIndex demand = model::DemandIndex::Build(scenario, graph);
  int steps() const { return static_cast<int>(std::lround(scenario.time.duration_s / scenario.time.dt_s)); }
  int Pair(const std::string& origin, const std::string& destination) const {
    return demand.Find(scenario.StationIndex(origin), scenario.StationIndex(destination));
  }
};

// Every bag of a run: the initial ones, then each step's for the nominal demand.
std::vector<ReleasedBag> ReleaseAll(const Ch2& ch2, std::uint64_t seed) {
  BagRelease release(ch2.scenario, ch2.demand, ch2.scenario.time.dt_s, seed);
  std::vector<ReleasedBag> all = release.Initial(model::InitialBags(ch2.scenario, ch2.demand));
  for (int k = 0; k < ch2.steps(); ++k) {
    const std::vector<ReleasedBag> step =
        release.Step(k, model::NominalDemandAtStep(ch2.scenario, ch2.demand, k));
    all.insert(all.end(), step.begin(), step.end());
  }
  return all;
}

std::vector<int> CountByPair(const Ch2& ch2, const std::vector<ReleasedBag>& bags) {
  std::vector<int> n(ch2.demand.size(), 0);
  for (const ReleasedBag& b : bags) ++n[b.pair];
  return n;
}

TEST(BagRelease, RatesGiveTheirWholeTotalsAtTheTimesTheIntegralPassesAWholeNumber) {
  const Ch2 ch2;
  const std::vector<ReleasedBag> bags = ReleaseAll(ch2, 1);
  // The exact totals: the integral of each pair's profile over the run, plus its initial bags.
  const Eigen::VectorXd initial = model::InitialBags(ch2.scenario, ch2.demand);
  std::vector<double> due(ch2.demand.size(), 0.0);
  for (int i = 0; i < ch2.demand.size(); ++i) due[i] = initial[i];
  for (const network::OdDemand& od : ch2.scenario.demand.nominal) {
    due[ch2.Pair(od.origin, od.destination)] +=
        model::IntegrateSegments(od.segments, 0.0, ch2.scenario.time.duration_s);
  }
  const std::vector<int> n = CountByPair(ch2, bags);
  for (int i = 0; i < ch2.demand.size(); ++i) EXPECT_EQ(n[i], static_cast<int>(std::floor(due[i] + 1e-9)));
  // A constant rate q from t = 0 releases its n-th bag at n / q.
  const network::OdDemand& first = ch2.scenario.demand.nominal.front();
  const double q = first.segments.front().bags_per_s;
  ASSERT_GT(q, 0.0);
  ASSERT_EQ(first.segments.front().start_s, 0.0);
  const int pair = ch2.Pair(first.origin, first.destination);
  int seen = 0;
  for (const ReleasedBag& b : bags) {
    if (b.pair != pair || b.arrival_s == 0.0 || b.arrival_s > first.segments.front().end_s) continue;
    ++seen;
    EXPECT_NEAR(b.arrival_s, (seen + (std::floor(initial[pair] + 1e-9) - initial[pair])) / q, 1e-6) << seen;
  }
  EXPECT_GT(seen, 5);
}

TEST(BagRelease, ManifestBagsArriveAtTheirTimesWithTheirIds) {
  Ch2 ch2;
  ch2.scenario.demand.nominal.clear();
  ch2.scenario.demand.initial_bags.clear();
  ch2.scenario.demand.manifest = {{"tag-1", 0.0, "L1", "U1"},
                                  {"tag-2", 3.25, "L1", "U2"},
                                  {"tag-3", 3.4, "L1", "U2"},
                                  {"tag-4", 41.7, "L2", "U1"}};
  const std::vector<ReleasedBag> bags = ReleaseAll(ch2, 1);
  ASSERT_EQ(bags.size(), 4u);  // the rates given to Step include the manifest's average: no bag twice
  for (std::size_t b = 0; b < bags.size(); ++b) {
    const network::ManifestBag& m = ch2.scenario.demand.manifest[b];
    EXPECT_EQ(bags[b].label, m.id);
    EXPECT_DOUBLE_EQ(bags[b].arrival_s, m.arrival_s);
    EXPECT_EQ(bags[b].pair, ch2.Pair(m.origin, m.destination));
  }
}

TEST(BagRelease, PoissonArrivalsHaveTheRateOnAverageAndFollowTheSeed) {
  Ch2 ch2;
  ch2.scenario.demand.poisson = true;
  ch2.scenario.demand.initial_bags.clear();
  double due = 0.0;
  for (const network::OdDemand& od : ch2.scenario.demand.nominal)
    due += model::IntegrateSegments(od.segments, 0.0, ch2.scenario.time.duration_s);
  // Over 40 seeds the mean total is the deterministic total within 4 standard errors of a Poisson count.
  double sum = 0.0;
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) sum += static_cast<double>(ReleaseAll(ch2, seed).size());
  EXPECT_NEAR(sum / seeds, due, 4.0 * std::sqrt(due / seeds));
  // One seed, one sequence; another seed, another.
  const std::vector<ReleasedBag> a = ReleaseAll(ch2, 7), b = ReleaseAll(ch2, 7), c = ReleaseAll(ch2, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pair, b[i].pair);
    EXPECT_EQ(a[i].arrival_s, b[i].arrival_s);
  }
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].arrival_s != c[i].arrival_s;
  EXPECT_TRUE(differs);
  // Within a step each pair's bags come in order of arrival, inside the step.
  BagRelease release(ch2.scenario, ch2.demand, ch2.scenario.time.dt_s, 3);
  for (int k = 0; k < ch2.steps(); ++k) {
    const std::vector<ReleasedBag> step =
        release.Step(k, model::NominalDemandAtStep(ch2.scenario, ch2.demand, k));
    for (std::size_t i = 0; i < step.size(); ++i) {
      EXPECT_GE(step[i].arrival_s, k * ch2.scenario.time.dt_s - 1e-9);
      EXPECT_LE(step[i].arrival_s, (k + 1) * ch2.scenario.time.dt_s + 1e-9);
      if (i > 0 && step[i].pair == step[i - 1].pair) {
        EXPECT_GE(step[i].arrival_s, step[i - 1].arrival_s);
      }
    }
  }
}

TEST(BagRelease, UnderPoissonAScheduleReleasesTheSeedsDrawInsteadOfItsExpectedBags) {
  Ch2 ch2;
  ch2.scenario.demand.nominal.clear();
  ch2.scenario.demand.initial_bags.clear();
  network::FlightSchedule& schedule = ch2.scenario.demand.flights;
  schedule = {{60, 5}, {70, 40, 10, {{"L1", 1}, {"L2", 1}}}, {{"F", "U1", 75, 30, {}}}};
  ch2.scenario.demand.manifest = network::ScheduleBags(schedule);  // what the loader puts there
  // Deterministic: the expected bags, at their times.
  const std::vector<ReleasedBag> expected = ReleaseAll(ch2, 5);
  ASSERT_EQ(expected.size(), 30u);
  for (std::size_t b = 0; b < expected.size(); ++b)
    EXPECT_EQ(expected[b].label, ch2.scenario.demand.manifest[b].id);
  // Poisson: the seed's draw, and no bag besides it (the rates hold the expected bags' average, taken out).
  ch2.scenario.demand.poisson = true;
  for (std::uint64_t seed : {5u, 6u}) {
    std::map<std::string, network::ManifestBag> drawn;  // by id (a step releases pair by pair)
    for (const network::ManifestBag& bag : network::DrawScheduleBags(schedule, seed)) drawn[bag.id] = bag;
    const std::vector<ReleasedBag> bags = ReleaseAll(ch2, seed);
    ASSERT_EQ(bags.size(), drawn.size()) << seed;
    for (const ReleasedBag& bag : bags) {
      ASSERT_EQ(drawn.count(bag.label), 1u) << bag.label;
      const network::ManifestBag& d = drawn.at(bag.label);
      EXPECT_NEAR(bag.arrival_s, d.arrival_s, 1e-6);
      EXPECT_EQ(bag.pair, ch2.Pair(d.origin, d.destination));
    }
  }
}

TEST(BagRelease, InitialBagsWaitAtTimeZero) {
  Ch2 ch2;
  ch2.scenario.demand.initial_bags = {{"L1", "U1", 2.6}};
  BagRelease release(ch2.scenario, ch2.demand, ch2.scenario.time.dt_s, 1);
  const std::vector<ReleasedBag> bags = release.Initial(model::InitialBags(ch2.scenario, ch2.demand));
  ASSERT_EQ(bags.size(), 2u);  // the whole part; 0.6 counts towards the rate's integral
  for (const ReleasedBag& b : bags) {
    EXPECT_EQ(b.arrival_s, 0.0);
    EXPECT_EQ(b.pair, ch2.Pair("L1", "U1"));
  }
}

}  // namespace
}  // namespace bagflow::sumo_plant
