#include "sumo_plant/bag_release.h"

#include <algorithm>
#include <cmath>

#include "network/flight_schedule.h"

namespace bagflow::sumo_plant {
namespace {

constexpr double kWhole = 1e-9;  // an integral this close below a whole number has passed it

double Rounded(double t_s) { return std::round(t_s * 1e6) / 1e6; }

}  // namespace

BagRelease::BagRelease(const network::Scenario& scenario, const model::DemandIndex& demand, double dt_s,
                       std::uint64_t seed)
    : scenario_(scenario),
      demand_(demand),
      dt_s_(dt_s),
      poisson_(scenario.demand.poisson),
      rng_(seed * 0x9E3779B97F4A7C15ULL + 0x5BD1E995ULL),
      integral_(demand.size(), 0.0),
      released_(demand.size(), 0),
      released_manifest_(poisson_ && !scenario.demand.flights.flights.empty()
                             ? network::DrawScheduleBags(scenario.demand.flights, seed)
                             : scenario.demand.manifest) {
  const auto pair_of = [&](const network::ManifestBag& bag) {
    return demand.Find(scenario.StationIndex(bag.origin), scenario.StationIndex(bag.destination));
  };
  for (const network::ManifestBag& bag : scenario.demand.manifest) manifest_pair_.push_back(pair_of(bag));
  for (const network::ManifestBag& bag : released_manifest_) released_pair_.push_back(pair_of(bag));
}

std::vector<ReleasedBag> BagRelease::Initial(const Eigen::VectorXd& initial_bags) {
  std::vector<ReleasedBag> bags;
  for (int i = 0; i < initial_bags.size(); ++i) {
    const double amount = std::max(0.0, initial_bags[i] / dt_s_) * dt_s_;
    int whole = static_cast<int>(std::floor(amount + kWhole));
    if (poisson_) {
      const double fraction = std::max(0.0, amount - whole);
      if (fraction > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < fraction) ++whole;
    } else {
      integral_[i] += amount;
      released_[i] += whole;
    }
    for (int n = 0; n < whole; ++n) bags.push_back({i, 0.0, ""});
  }
  return bags;
}

std::vector<ReleasedBag> BagRelease::Step(int k, const Eigen::VectorXd& demand_bags_per_s) {
  const double t_k = k * dt_s_;
  const double t_end = (k + 1) * dt_s_;
  const auto in_index = [&](int pair) { return pair >= 0 && pair < demand_bags_per_s.size(); };
  // The scenario manifest's part of the rates (both lists are sorted by arrival).
  Eigen::VectorXd manifest_rate = Eigen::VectorXd::Zero(demand_bags_per_s.size());
  const auto& manifest = scenario_.demand.manifest;
  for (; next_manifest_ < manifest.size() && manifest[next_manifest_].arrival_s < t_end; ++next_manifest_) {
    if (const int pair = manifest_pair_[next_manifest_]; in_index(pair)) manifest_rate[pair] += 1.0 / dt_s_;
  }
  // The released manifest's bags of this step.
  std::vector<std::vector<ReleasedBag>> by_pair(demand_bags_per_s.size());
  for (; next_released_ < released_manifest_.size() && released_manifest_[next_released_].arrival_s < t_end;
       ++next_released_) {
    const network::ManifestBag& bag = released_manifest_[next_released_];
    if (const int pair = released_pair_[next_released_]; in_index(pair))
      by_pair[pair].push_back({pair, Rounded(std::max(bag.arrival_s, t_k)), bag.id});
  }
  for (int i = 0; i < demand_bags_per_s.size(); ++i) {
    std::vector<ReleasedBag>& bags = by_pair[i];
    const double q = std::max(0.0, demand_bags_per_s[i] - manifest_rate[i]);
    if (poisson_) {
      const double mean = q * dt_s_;
      const long n = mean > 0.0 ? std::poisson_distribution<long>(mean)(rng_) : 0;
      std::uniform_real_distribution<double> within(t_k, t_end);
      for (long j = 0; j < n; ++j) bags.push_back({i, Rounded(std::min(within(rng_), t_end)), ""});
    } else {
      const double before = integral_[i];
      integral_[i] += q * dt_s_;
      while (released_[i] + 1 <= integral_[i] + kWhole) {
        const int n = ++released_[i];
        const double at = q > 0.0 ? std::clamp(t_k + (n - before) / q, t_k, t_end) : t_k;
        bags.push_back({i, Rounded(at), ""});
      }
    }
    std::stable_sort(bags.begin(), bags.end(),
                     [](const ReleasedBag& a, const ReleasedBag& b) { return a.arrival_s < b.arrival_s; });
  }
  std::vector<ReleasedBag> all;
  for (std::vector<ReleasedBag>& bags : by_pair) all.insert(all.end(), bags.begin(), bags.end());
  return all;
}

}  // namespace bagflow::sumo_plant
