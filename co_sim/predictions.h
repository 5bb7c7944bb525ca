#pragma once
/// \file
/// Prediction records (docs/diagnostics.md): what the plan in force predicted for a step next to what the
/// plant realised, per quantity and entity — deliveries per destination, releases per station and
/// destination, outflows at the end of each track per destination, and track occupancy. The predictions
/// are the view's flow model run forward on the plan's inputs from the state the plan was made at; the
/// engine records them for k = 1 (the next step) and k = N (the horizon) into predictions.csv
/// (docs/outputs.md). Recording reads the plan and the observations only: it changes no decision.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "co_sim/run_result.h"
#include "model/controller.h"
#include "model/link_model.h"
#include "model/node_model.h"
#include "model/plant.h"
#include "model/vertical_model.h"

namespace bagflow::co_sim {

/// The file of a run directory.
inline constexpr char kPredictionsFile[] = "predictions.csv";

/// A view's predictions (MakeNodePredictions, MakeLinkPredictions).
class PredictionModel {
 public:
  virtual ~PredictionModel() = default;
  virtual const std::vector<PredictionSeries>& series() const = 0;
  /// Every series' value for the step `offset` steps after the plan's first step (0: that step) as the plan
  /// predicts it from `at_plan`, the observation the plan was made from. Inputs past the plan's end are its
  /// last, as the engine applies them.
  virtual Eigen::VectorXd Predict(const model::Observation& at_plan, const model::ControlPlan& plan,
                                  int offset) const = 0;
  /// Every series' value as realised by the plant's step `step`; `after` is the observation after it.
  virtual Eigen::VectorXd Realised(const model::Observation& after, const model::PlantStep& step) const = 0;
};

std::unique_ptr<PredictionModel> MakeNodePredictions(const model::NodeModel& model);
std::unique_ptr<PredictionModel> MakeLinkPredictions(const model::LinkModel& model);
std::unique_ptr<PredictionModel> MakeVerticalPredictions(const model::VerticalModel& model);

}  // namespace bagflow::co_sim
