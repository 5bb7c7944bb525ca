#pragma once
/// \file
/// `bagflow synth-feedback` as a library: Thm 4.2's L∞-optimal constrained feedback and robustly positively
/// invariant box and, on request, Prop 4.6's terminal box and cost, on the augmented link-density model
/// (4.52) of a link-view scenario. The LPs live in positive/; this is the scenario glue: it builds the
/// generic matrices from the link model in the thesis' units (z in carts/m, ω and u per minute) and chooses
/// the states the synthesis sees (docs/positive-lps.md).

#include <limits>
#include <string>

#include "network/scenario.h"

namespace bagflow::studies {

struct SynthFeedbackRequest {
  double control_budget_per_min = 10.0;  ///< U, the bound on |K x| per input
  bool y2_zero = false;                  ///< Y2 = 0 (K ≥ 0)
  bool terminal = false;                 ///< also Prop 4.6's terminal box p_f and cost r
  std::string form = "rowsum";           ///< rowsum, column, soft-column, vertex, soft-vertex
  std::string states = "loaded";         ///< loaded: without the empty-cart queues; all: every state
  double lambda = 0.99;                  ///< the terminal contraction factor
  double qz_max = 1.0;                   ///< terminal: |q_z|∞, per carts/m
  double qu_max = 1.0;                   ///< terminal: |q_u|∞, per carts/min
  /// Terminal: hold p_f ≥ S·1 and minimise r; NaN: the largest S, then the least r.
  double terminal_scale = std::numeric_limits<double>::quiet_NaN();
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct SynthFeedbackReport {
  std::string json;  ///< `--json`'s object
  std::string text;  ///< the report printed without --json
};

/// Synthesises the feedback (and the terminal set) for `scenario`. Throws core::InputError for an invalid
/// request or a scenario not in the link view. An infeasible LP is a result, not an error.
SynthFeedbackReport RunSynthFeedback(const network::Scenario& scenario, const SynthFeedbackRequest& request);

}  // namespace bagflow::studies
