#pragma once
/// \file
/// The node view's discharge limits, shared by the node plant and the node MPCs' LPs so that both keep the
/// same (docs/calibration.md, "What the models take"): every track's end discharges at most u_max
/// (docs/lp-mpc.md); with a calibration at most its saturation flow, and groups of inputs share a bound — a
/// station's dispatches its out-rate, the flows into a station's in-link its in-rate, the flows through a
/// merge its capacity; and a priority merge's minor input what its major leaves it.

#include <string>
#include <vector>

#include "model/node_model.h"

namespace bagflow::model {

/// Inputs whose flows together stay within a bound.
struct NodeInputGroup {
  std::string name;         ///< "out[L1]", "in[U1]", "merge[3]"
  std::vector<int> inputs;  ///< indices into NodeModel::inputs()
  double limit_carts_per_s = 0.0;
};

/// The minor input of a priority merge (network::MergeYield): Σ minor + alone·block_s·Σ major ≤ alone, in
/// carts/s. The routes leaving the minor link are `minor`, those leaving the major link `major`.
struct NodeYieldRow {
  std::string name;  ///< "yield[A4]"
  std::vector<int> minor, major;
  double alone_carts_per_s = 0.0;
  double block_s = 0.0;
  /// What the minor may pass while the major passes `major_carts_per_s`: alone·(1 − block_s·major), ≥ 0.
  double MinorLimit(double major_carts_per_s) const;
};

struct NodeLimits {
  /// Per graph link: the bound of the routes leaving its end together (tracks; u_max without a calibration).
  std::vector<double> discharge_carts_per_s;
  std::vector<NodeInputGroup> groups;  ///< empty without a calibration
  std::vector<NodeYieldRow> yields;    ///< the calibration's merge yields
};

NodeLimits NodeLimitsOf(const NodeModel& model);

}  // namespace bagflow::model
