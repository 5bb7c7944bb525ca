#pragma once
/// \file
/// The node model's plant (model::NodePlant) behind the engine's Plant interface.

#include "co_sim/plant.h"
#include "model/node_model.h"
#include "model/node_plant.h"

namespace bagflow::co_sim {

class NodeFlowPlant : public Plant {
 public:
  /// `model` must outlive the plant.
  explicit NodeFlowPlant(const model::NodeModel& model);

  network::View view() const override { return network::View::kNode; }
  std::string kind() const override { return "flow"; }
  model::Observation Observe() const override { return plant_.Observe(); }
  PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) override;

  void SetTrackCapacityFactor(int track, double factor) override;
  void SetTrackClosed(int track, bool closed) override;
  void SetStationOutage(int station, bool out) override { plant_.SetStationOutage(station, out); }

  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;

  double bags_arrived() const override { return plant_.bags_arrived(); }
  double bags_delivered() const override { return plant_.bags_delivered(); }
  const model::NodePlant& plant() const { return plant_; }

 private:
  int LinkOfTrack(int track) const;

  const model::NodeModel& model_;
  model::NodePlant plant_;
};

}  // namespace bagflow::co_sim
