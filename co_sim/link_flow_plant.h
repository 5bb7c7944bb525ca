#pragma once
/// \file
/// The link-density model's plant (model::LinkPlant) behind the engine's Plant interface.

#include "co_sim/plant.h"
#include "model/link_model.h"
#include "model/link_plant.h"

namespace bagflow::co_sim {

class LinkFlowPlant : public Plant {
 public:
  /// `model` must outlive the plant.
  explicit LinkFlowPlant(const model::LinkModel& model) : model_(model), plant_(model) {}

  network::View view() const override { return network::View::kLink; }
  std::string kind() const override { return "flow"; }
  model::Observation Observe() const override { return plant_.Observe(); }
  PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand_bags_per_s) override;

  // In the link view every track is a link with the same index.
  void SetTrackCapacityFactor(int track, double factor) override {
    plant_.SetLinkCapacityFactor(track, factor);
  }
  void SetTrackClosed(int track, bool closed) override { plant_.SetLinkClosed(track, closed); }
  void SetStationOutage(int station, bool out) override { plant_.SetStationOutage(station, out); }

  std::vector<std::string> RecordColumns() const override;
  PlantSnapshot Snapshot() const override;

  double bags_arrived() const override { return plant_.Balance().arrived_bags; }
  double bags_delivered() const override { return plant_.Balance().delivered_bags; }

 private:
  const model::LinkModel& model_;
  model::LinkPlant plant_;
};

/// The link view's timeseries.csv columns (both link-view plants): bag[LS], stack[LS], stack[CDS], ebs[EBS],
/// track[id].
std::vector<std::string> LinkRecordColumns(const network::Scenario& scenario);
/// Their values from the queues x, the bags held before the origin links (per demand pair; may be empty) and
/// the carts on each link queued and in transit (model::LinkOccupancyOf). carts_total and carts_to_move
/// are the caller's.
PlantSnapshot LinkViewSnapshot(const model::LinkModel& model, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& waiting_bags, const std::vector<double>& occupancy);

}  // namespace bagflow::co_sim
