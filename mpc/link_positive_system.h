#pragma once
/// \file
/// The link-density model (4.52) as a generic positive system for the LPs of positive/ (Thm 4.2, Prop 4.6),
/// in the thesis' units (docs/design.md, "Positive systems and tube MPC"): outputs z as densities in carts/m,
/// ω and u in per-minute units, delay states in carts/min. Optionally without the empty-cart queues (source
/// links, CDS), which the feedback cannot regulate: (4.34) ties a loaded cart leaving an origin link to an
/// empty cart leaving its source link, and carts are conserved, so no box that contains them is invariant for
/// λ < 1 (docs/positive-lps.md). Used by `bagflow synth-feedback`, its bench and the tube MPCs.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/link_model.h"
#include "positive/invariance.h"

namespace bagflow::mpc {

struct LinkPositiveSystem {
  positive::PositiveSystem system;
  Eigen::VectorXd omega_max_per_min;     ///< ω_M per disturbance, bags/min
  std::vector<int> kept_states;          ///< augmented state index of each state of `system`
  std::vector<std::string> state_names;  ///< names of the kept states
  Eigen::VectorXd x_max;                 ///< per kept state: carts (queues) or carts/min (delay states)
  positive::SparseMatrix g_rows;         ///< (4.43)–(4.45) outflow rows over the inputs
  Eigen::VectorXd u_max_per_min;         ///< their bounds, carts/min
  int dropped_states = 0;
};

inline constexpr double kSecondsPerMinute = 60.0;

/// Builds the system from the model and the scenario's disturbance bounds; `loaded_only` drops the empty-cart
/// queue states.
LinkPositiveSystem BuildLinkPositiveSystem(const model::LinkModel& model, bool loaded_only);

}  // namespace bagflow::mpc
