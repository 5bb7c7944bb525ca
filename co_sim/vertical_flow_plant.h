#pragma once
/// \file
/// The vertical-queue model's plant (model::VerticalPlant) behind the engine's Plant interface. Carts appear
/// at the origin with their bags and leave at the destination (§3.2, A2), so there is no fleet to conserve.

#include "co_sim/plant.h"
#include "model/vertical_model.h"

namespace bagflow::co_sim {

class VerticalFlowPlant : public Plant {
 public:
  /// `model` must outlive the plant.
  explicit VerticalFlowPlant(const model::VerticalModel& model) : model_(model), plant_(model) {}

  network::View view() const override { return network::View::kVertical; }
  std::string kind() const override { return "flow"; }
  model::Observation Observe() const override { return plant_.Observe(); }
  PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) override;

  /// The vertical view has no track capacities and no stations to fault (thesis §3.2); faults are refused.
  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  void SetStationOutage(int station, bool out) override;

  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;

  double bags_arrived() const override { return plant_.Balance().arrived_bags; }
  double bags_delivered() const override { return plant_.Balance().delivered_carts; }

 private:
  const model::VerticalModel& model_;
  model::VerticalPlant plant_;
};

}  // namespace bagflow::co_sim
