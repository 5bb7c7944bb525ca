#pragma once
/// \file
/// The disturbance part of the demand (never forecast): a realised sequence ω(k) in bags/s per demand pair.
///  - "nominal": none.
///  - "I" … "VII" (docs/design.md, "ch4-robust"; Table 4.61): per pair and step while the pair's nominal
///    demand is on, ω drawn uniform in [0, ω_M]; a factor s found by bisection so that Σ min(s·ω, ω_M)·Δt is
///    the scenario's target (normalised demand − 1) × nominal total; the seed is the scenario number (I = 1 …
///    VII = 7).
///  - "perturbed" (docs/design.md, "ch3-single-od"): d̃ ~ U(0, 1) per step on the perturbation's steps, at
///    the origin of every
///  pair,
///    scaled so that Σ d̃² equals the stated energy; its seed is the scenario's.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/demand.h"
#include "network/scenario.h"

namespace bagflow::model {

struct DisturbanceSequence {
  std::string name = "nominal";
  std::vector<Eigen::VectorXd> per_step;  ///< ω(k), bags/s, one per step of the run (empty for nominal)
  double scale = 1.0;                     ///< the factor s found (I–VII) or applied (perturbed)
  /// ω at step k (zero beyond the sequence).
  Eigen::VectorXd At(int step, int num_pairs) const;
};

/// The names the scenario supports: "nominal", plus I–VII when it has bounds and targets, plus "perturbed"
/// when it has a perturbation.
std::vector<std::string> AvailableDisturbances(const network::Scenario& scenario);

/// Builds the named sequence over `num_steps` steps. Throws core::InputError naming the scenario, the value
/// and the names available when `name` is not one of them.
DisturbanceSequence MakeDisturbance(const network::Scenario& scenario, const DemandIndex& index,
                                    const std::string& name, int num_steps);

}  // namespace bagflow::model
