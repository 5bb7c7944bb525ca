#pragma once
/// \file
/// The two-level controller of thesis §3.5 (Fig. 3.1; docs/l2-two-level.md), `two-level`: the vertical-queue
/// LP-MPC (`vlp`) plans on the base demand d* along its own nominal trajectory x*, and an L2-gain-optimal
/// feedback rejects the unpredicted part: u = u* + K (y − y*), with y the measured queues (with the carts
/// arriving during the step) and y* the nominal ones, realised within the MPC's bounds [0, u_max]. K comes
/// from SynthesizeL2 (mpc/l2_synthesis.h) on the queue deviation model built here. docs/l2-two-level.md has
/// the model and the decisions.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/vertical_model.h"
#include "mpc/l2_synthesis.h"
#include "mpc/vertical_lp_mpc.h"

namespace bagflow::mpc {

/// The deviation model the feedback is designed on: the vertical model's queues without the transport
/// delays, and one input per queue, its shortest-route flow (the MPC keeps the routing split):
///   x̃(k+1) = x̃(k) + Δt (B₁ d̃(k) + B₂ ũ(k)),  z = x̃ (all queues),
/// where column i of B₂ takes carts out of queue i and puts them into the queue its shortest-route track
/// leads to (none at the destination). With a diagonal (decentralised) K and a single demand pair, the
/// delays are all-pass factors on the path from d̃ to every queue, so the L2 gain is the same with and
/// without them (docs/l2-two-level.md).
struct QueueDeviationModel {
  L2System system;  ///< A = I, B₁ (n_x × n_pairs), B₂ (n_x × n_x), C₁ = I, D₁ = 0, D₂ = 0
  std::vector<int> primary_input;  ///< per queue: the model input the feedback acts on
};

/// Throws core::InputError when some queue has no outgoing input (cannot happen on a valid vertical model).
QueueDeviationModel BuildQueueDeviationModel(const model::VerticalModel& model, const VerticalCost& cost);

struct TwoLevelOptions {
  static L2SynthesisOptions DefaultSynthesis() {
    L2SynthesisOptions o;
    o.form = L2ConstraintForm::kSoft;
    o.c_gamma = 40.0;
    o.diagonal = true;
    return o;
  }
  VerticalLpMpcOptions mpc;  ///< the top level
  /// Soft form (3.33), c_γ = 40 (Table 3.1), diagonal Q and Y (a decentralised K, see QueueDeviationModel).
  L2SynthesisOptions synthesis = DefaultSynthesis();
  /// The MPC re-solves every this many steps and its plan is followed in between, while the feedback acts
  /// every step (thesis §3.5: with a slowly varying d*, u* may be updated every mΔt only). 1 = every step.
  int mpc_every_steps = 1;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// `two-level`: vlp on the nominal trajectory plus the L2 feedback.
class TwoLevelController : public model::Controller {
 public:
  /// Builds the MPC and synthesises K. `model` must outlive the controller. Throws core::InputError on bad
  /// options. An infeasible synthesis is not an error: the feedback is then off (K = 0) and every step's
  /// status says so.
  TwoLevelController(const model::VerticalModel& model, const TwoLevelOptions& options);
  ~TwoLevelController() override;

  std::string name() const override { return "two-level"; }
  network::View view() const override { return network::View::kVertical; }
  /// The MPC plans from the nominal state x*(k) (on the first call, the observed state) with the base
  /// demand; the plan's first input gets the feedback on the queue deviations; x* then advances by (3.4a)
  /// with u*(k) and the forecast's d*(k).
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;
  /// The engine's plan becomes the nominal u* (x* advances along it, the MPC takes it as the plan in force)
  /// and its first input gets the feedback, as the MPC's own plan would.
  void OnFallback(const model::Observation& observation, model::FallbackKind kind,
                  model::ControlPlan* plan) override;

  const L2SynthesisResult& synthesis() const { return synthesis_; }
  const QueueDeviationModel& deviation_model() const { return deviation_; }
  /// K in model terms: n_u × n_x (rows of non-primary inputs are zero).
  const Eigen::MatrixXd& gain() const { return gain_; }
  /// The nominal queues y*(k) of the last planned step.
  Eigen::VectorXd NominalQueues() const { return nominal_.head(model_.num_queues()); }

 private:
  Eigen::VectorXd StateFromObservation(const model::Observation& observation) const;
  model::Observation NominalObservation(const model::Observation& observation);
  Eigen::VectorXd MeasuredQueues(const model::Observation& observation) const;
  Eigen::VectorXd ApplyFeedback(const Eigen::VectorXd& nominal_input, const Eigen::VectorXd& deviation) const;
  void AdvanceNominal(int to_step);

  const model::VerticalModel& model_;
  TwoLevelOptions options_;
  std::unique_ptr<VerticalLpMpc> mpc_;
  QueueDeviationModel deviation_;
  L2SynthesisResult synthesis_;
  Eigen::MatrixXd gain_;
  std::vector<std::vector<int>> spill_order_;  ///< per queue: its inputs, primary first, then by detour
  Eigen::VectorXd nominal_;                    ///< x*(nominal_step_), the full model state
  int nominal_step_ = -1;                      ///< -1 until the first call
  int last_mpc_step_ = -1;                     ///< the step of the last MPC solve
  model::ControlPlan nominal_plan_;
  model::Forecast nominal_forecast_;
};

}  // namespace bagflow::mpc
