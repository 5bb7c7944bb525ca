#pragma once
/// \file
/// The offline ingredients of the link-view MPCs, computed by LP on the positive system of
/// mpc/link_positive_system.h (the loaded states of (4.52), the empty-cart queues dropped) and returned in
/// model units (carts, bags, carts/s) over the augmented state ξ = [x; u(t−1); …; u(t−d)]:
///  - the terminal box X_f = {‖P_f⁻¹ξ‖∞ ≤ 1} and the terminal cost V_f = r‖P_f⁻¹ξ‖∞ of Prop 4.5/4.6 over the
///    demand-free tail (docs/design.md, "Positive systems and tube MPC"), positive/terminal.h;
///  - the tube of TB-MPC: Thm 4.2's feedback K ≥ 0 and its robustly positively invariant box 0 ≤ e ≤ p of the
///    error system (4.17), positive/invariance.h, with U = 10 carts/min (docs/design.md, "Feedback synthesis
///    on ch4-robust"), M = I, Y₂ = 0.
/// docs/tube-mpc.md gives the figures for ch4-robust.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "model/link_model.h"

namespace bagflow::mpc {

struct LinkTerminalOptions {
  double lambda = 0.99;  ///< contraction factor of (4.24c)
  /// ‖q_z‖ of (4.24h) as a weight per cart (w_z before a window opens, 1: docs/design.md, "Link-view
  /// reference weights"); the LP sees it per carts/m, i.e. times the link length.
  double state_weight_max = 1.0;
  /// ‖q_u‖ of (4.24h) as the w_u of docs/design.md, "Link-view reference weights", per carts/s before the
  /// factor 12 (0.02: a loaded flow).
  double input_weight_max = 0.02;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct LinkTerminalDesign {
  bool feasible = false;
  std::string status;           ///< the LP's status
  Eigen::VectorXd box;          ///< p_f over ξ (n + n_d), model units; 0 on states outside the box
  Eigen::VectorXd inverse_box;  ///< 1 / p_f, 0 outside the box
  double cost_weight = 0.0;     ///< r, in the stage cost's units
  double box_scale = 0.0;       ///< s: p_f ≥ s·1 in the thesis' units (carts, carts/min)
  double min_queue_box_carts = 0.0, max_queue_box_carts = 0.0;
};

/// Prop 4.6 with ū = 0 (no nominal demand), G the outflow rows (4.43)–(4.45), p_f ≤ x_max. Infeasible is a
/// value (feasible false; the box is then empty: no terminal ingredients). Throws core::InputError for
/// invalid options.
LinkTerminalDesign DesignLinkTerminal(const model::LinkModel& model, const LinkTerminalOptions& options);

struct LinkTubeOptions {
  double control_budget_per_min = 10.0;  ///< U per input (docs/design.md, "ch4-robust"), carts/min
  std::string Validate() const;
};

struct LinkTubeDesign {
  bool feasible = false;
  std::string status;
  Eigen::SparseMatrix<double> k;  ///< n_u × (n + n_d), carts/s per unit of ξ, ≥ 0; zero on dropped states
  Eigen::VectorXd p;              ///< the box over ξ (n + n_d), model units; 0 on dropped states
  std::vector<bool> in_tube;      ///< per ξ entry: in the error system (the loaded states and every delay)
  double gamma = 0.0;             ///< ‖z_e‖ bound, carts/m
  Eigen::VectorXd kp;             ///< K p per input, carts/s: the feedback's largest effort
};

/// Thm 4.2 (row-sum form, Y₂ = 0, M = I) on the loaded states. Infeasible is a value.
LinkTubeDesign DesignLinkTube(const model::LinkModel& model, const LinkTubeOptions& options);

}  // namespace bagflow::mpc
