#include "fuzz/scenario_check.h"

#include <stdexcept>
#include <string_view>

#include <Eigen/Core>

#include "core/error.h"
#include "model/demand.h"
#include "model/link_model.h"
#include "model/link_plant.h"
#include "model/node_model.h"
#include "model/node_plant.h"
#include "model/vertical_model.h"
#include "model/vertical_plant.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/export.h"

namespace bagflow::fuzz {
namespace {

// A few steps with zero flows and the nominal demand: the plant's own assertions (finite demand, sizes)
// and the delay pipeline's indices.
constexpr int kPlantSteps = 3;

void StepPlant(model::Plant& plant, int num_inputs, const network::Scenario& s, const model::DemandIndex& d) {
  for (int k = 0; k < kPlantSteps; ++k) {
    plant.Step(Eigen::VectorXd::Zero(num_inputs), model::NominalDemandAtStep(s, d, k));
    plant.Snapshot();
    plant.Observe();
  }
}

void CheckAccepted(const network::Scenario& s) {
  const network::NetworkGraph g = network::NetworkGraph::Build(s);
  const model::DemandIndex demand = model::DemandIndex::Build(s, g);
  switch (s.view) {
    case network::View::kNode: {
      const model::NodeModel m = model::NodeModel::Build(s, g);
      model::NodePlant plant(m);
      StepPlant(plant, static_cast<int>(m.inputs().size()), s, demand);
      break;
    }
    case network::View::kLink: {
      const model::LinkModel m = model::LinkModel::Build(s, g);
      model::LinkPlant plant(m);
      StepPlant(plant, m.num_inputs(), s, demand);
      break;
    }
    case network::View::kVertical: {
      const model::VerticalModel m = model::VerticalModel::Build(s, g);
      model::VerticalPlant plant(m);
      StepPlant(plant, m.num_inputs(), s, demand);
      break;
    }
  }
  if (s.view != network::View::kVertical) sumo_bridge::PlanSumoExport(s, g);
}

}  // namespace

CheckOutcome CheckScenarioText(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  network::Scenario scenario;
  try {
    scenario = network::LoadScenarioFromString(text, kFuzzSource);
  } catch (const core::InputError& e) {
    const std::string_view message = e.what();
    if (!message.starts_with(kFuzzSource)) throw std::logic_error("a refusal without the file's name");
    if (message.size() > 2000) throw std::logic_error("a refusal longer than 2000 bytes");
    if (message.find('\n') != std::string_view::npos) throw std::logic_error("a refusal of several lines");
    return {false, std::string(message)};
  }
  CheckAccepted(scenario);
  return {true, ""};
}

}  // namespace bagflow::fuzz
