#include "model/disturbance.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::model {
namespace {

const std::vector<std::string> kTableScenarios = {"I", "II", "III", "IV", "V", "VI", "VII"};

// I–VII (docs/design.md, "ch4-robust").
DisturbanceSequence TableScenario(const network::Scenario& s, const DemandIndex& index,
                                  const std::string& name, int num_steps) {
  const double dt = s.time.dt_s;
  const int number = static_cast<int>(std::find(kTableScenarios.begin(), kTableScenarios.end(), name) -
                                      kTableScenarios.begin()) +
                     1;
  std::mt19937_64 rng(number);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd bound = Eigen::VectorXd::Zero(index.size());
  for (const auto& [od, b] : s.demand.disturbance.bound_bags_per_s) {
    const int i = index.Find(s.StationIndex(od.first), s.StationIndex(od.second));
    if (i >= 0) bound[i] = b;
  }
  double nominal_total = 0.0;
  std::vector<Eigen::VectorXd> draws(num_steps, Eigen::VectorXd::Zero(index.size()));
  for (int k = 0; k < num_steps; ++k) {
    const Eigen::VectorXd q = NominalDemandAtStep(s, index, k);
    nominal_total += q.sum() * dt;
    for (int i = 0; i < index.size(); ++i) {
      if (q[i] > 0.0) draws[k][i] = unit(rng) * bound[i];  // drawn while the pair's nominal demand is on
    }
  }
  const double target = (s.demand.disturbance.normalised_demand.at(name) - 1.0) * nominal_total;
  auto total = [&](double factor) {
    double sum = 0.0;
    for (const auto& w : draws) sum += (w * factor).cwiseMin(bound).sum();
    return sum * dt;
  };
  double lo = 0.0, hi = 1.0;
  while (total(hi) < target && hi < 1e6) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < target ? lo : hi) = mid;
  }
  DisturbanceSequence seq;
  seq.name = name;
  seq.scale = 0.5 * (lo + hi);
  for (auto& w : draws) w = (w * seq.scale).cwiseMin(bound);
  seq.per_step = std::move(draws);
  return seq;
}

// "perturbed" (docs/design.md, "ch3-single-od").
DisturbanceSequence Perturbed(const network::Scenario& s, const DemandIndex& index, int num_steps) {
  const network::DisturbanceSpec& d = s.demand.disturbance;
  std::mt19937_64 rng(d.perturbation_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DisturbanceSequence seq;
  seq.name = "perturbed";
  seq.per_step.assign(num_steps, Eigen::VectorXd::Zero(index.size()));
  double energy = 0.0;
  for (int k = d.perturbation_first_step; k < std::min(d.perturbation_end_step, num_steps); ++k) {
    for (int i = 0; i < index.size(); ++i) {
      seq.per_step[k][i] = unit(rng);
      energy += seq.per_step[k][i] * seq.per_step[k][i];
    }
  }
  seq.scale = energy > 0.0 ? std::sqrt(*d.perturbation_energy / energy) : 0.0;
  for (auto& w : seq.per_step) w *= seq.scale;
  return seq;
}

}  // namespace

Eigen::VectorXd DisturbanceSequence::At(int step, int num_pairs) const {
  if (step < 0 || step >= static_cast<int>(per_step.size())) return Eigen::VectorXd::Zero(num_pairs);
  return per_step[step];
}

std::vector<std::string> AvailableDisturbances(const network::Scenario& scenario) {
  std::vector<std::string> names = {"nominal"};
  const network::DisturbanceSpec& d = scenario.demand.disturbance;
  for (const std::string& n : kTableScenarios) {
    if (d.normalised_demand.count(n) && !d.bound_bags_per_s.empty()) names.push_back(n);
  }
  if (d.perturbation_energy) names.push_back("perturbed");
  return names;
}

DisturbanceSequence MakeDisturbance(const network::Scenario& scenario, const DemandIndex& index,
                                    const std::string& name, int num_steps) {
  const std::vector<std::string> available = AvailableDisturbances(scenario);
  if (std::find(available.begin(), available.end(), name) == available.end()) {
    throw core::InputError(scenario.source_path,
                           fmt::format("disturbance '{}' is not defined for scenario '{}'; available: {}",
                                       name, scenario.name, fmt::join(available, ", ")));
  }
  if (name == "nominal") return DisturbanceSequence{};
  if (name == "perturbed") return Perturbed(scenario, index, num_steps);
  return TableScenario(scenario, index, name, num_steps);
}

}  // namespace bagflow::model
