#pragma once
/// \file
/// The case study of thesis §3.6 (Fig. 3.7, Table 3.1) on a vertical-view scenario (ch3-single-od),
/// `bagflow two-level-study`: the nominal trajectory (vlp, no disturbance), vlp and two-level under
/// `perturbed`, the L2 and L∞ norms of the origin queues' deviation from the nominal trajectory, and the γ
/// achieved (closed-loop deviation energy over disturbance energy) next to the γ the synthesis promised;
/// optionally §3.5's variant with the MPC updated every m steps. Runs go through co_sim::RunScenario, each
/// into its own directory under the study's (docs/l2-two-level.md, docs/outputs.md).

#include <string>

#include "network/scenario.h"

namespace bagflow::studies {

struct TwoLevelStudyRequest {
  std::string out_dir;      ///< "" = runs/<scenario>-two-level-study
  bool plots = true;        ///< origin_queue.png (Fig. 3.7) and each run's plots
  int mpc_every_steps = 4;  ///< also §3.5's variant with the MPC every this many steps; 1: skip it
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct TwoLevelStudyResult {
  std::string out_dir;
  std::string json;   ///< study.json's text (docs/outputs.md)
  std::string table;  ///< the tables `bagflow two-level-study` prints
};

/// Runs the study and writes study.json (and the plot) into the output directory. Throws core::InputError
/// for an invalid request or a scenario not in the vertical view, core::RuntimeError when gnuplot fails.
TwoLevelStudyResult RunTwoLevelStudy(const network::Scenario& scenario, const TwoLevelStudyRequest& request);

}  // namespace bagflow::studies
