#pragma once
/// \file
/// Single bags from the demand, for the SUMO plants (docs/design.md, "Demand and bags"; docs/sumo-plant.md,
/// "Bags").
///
/// The engine gives a plant the realised demand of each step as rates (bags/s per demand pair: the nominal
/// profiles, the manifest's bags averaged over the step, the disturbance). A SUMO plant needs single bags:
/// - **manifest bags** arrive at their own times with their own ids (the step's average of them is taken back
///   out of the rates); a departure schedule's bags under `demand: poisson: true` are instead a seeded draw
///   (network::DrawScheduleBags), released in place of the schedule's expected bags, whose average the rates
///   (and the controllers' forecast) hold;
/// - **the rest of the rates**, by default deterministically: per pair the integral of the rate releases a
///   bag each time it passes a whole number (within 1e-9), at the time within the step it does so, so totals
///   are exact; with the scenario's `demand: poisson: true`, as a Poisson process of that rate (per pair and
///   step a Poisson number of bags with mean rate × Δt, at uniform times within the step), seeded by the
///   run's seed.
/// - **initial bags** wait at t = 0: the whole part of each amount; the fraction counts towards the
///   deterministic integral (Poisson: one more bag with the fraction as its probability).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/demand.h"
#include "network/scenario.h"

namespace bagflow::sumo_plant {

struct ReleasedBag {
  int pair = -1;           ///< DemandIndex position (origin, destination)
  double arrival_s = 0.0;  ///< model time, rounded to 1e-6 s
  std::string label;       ///< the manifest's bag id; "" for bags from rates
};

class BagRelease {
 public:
  /// `scenario` and `demand` must outlive the release. Manifest bags whose (origin, destination) is not a
  /// demand pair of the index are left out (the scenario's validation refuses them).
  BagRelease(const network::Scenario& scenario, const model::DemandIndex& demand, double dt_s,
             std::uint64_t seed);

  /// The bags waiting at t = 0 (model::InitialBags amounts per pair), arrival 0.
  std::vector<ReleasedBag> Initial(const Eigen::VectorXd& initial_bags);
  /// The bags arriving during step `k` ([kΔt, (k+1)Δt)) for the realised demand of that step; per pair in
  /// order of arrival, pairs in index order. Steps are taken in order, each once.
  std::vector<ReleasedBag> Step(int k, const Eigen::VectorXd& demand_bags_per_s);

  bool poisson() const { return poisson_; }

 private:
  const network::Scenario& scenario_;
  const model::DemandIndex& demand_;
  double dt_s_;
  bool poisson_;
  std::mt19937_64 rng_;
  std::vector<double> integral_;  ///< per pair: bags due from the rates, in exact arithmetic
  std::vector<int> released_;     ///< per pair: bags released from the rates
  /// The bags released: the scenario's manifest, or the seeded draw of its schedule.
  std::vector<network::ManifestBag> released_manifest_;
  std::vector<int> manifest_pair_;  ///< per scenario manifest bag: its pair, -1 when none
  std::vector<int> released_pair_;  ///< per released manifest bag: its pair, -1 when none
  std::size_t next_manifest_ = 0;   ///< first scenario manifest bag not taken out of the rates yet
  std::size_t next_released_ = 0;   ///< first released manifest bag not released yet
};

}  // namespace bagflow::sumo_plant
