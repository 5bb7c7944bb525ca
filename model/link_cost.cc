#include "model/link_cost.h"

#include <algorithm>

namespace bagflow::model {

using network::LinkRole;

LinkCost::LinkCost(const LinkModel& model) : model_(model) {
  const auto& links = model.graph().links();
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].role == LinkRole::kStorage) ebs_links_.push_back(l);
  }
}

double LinkCost::QueueWeight(int k, int i) const {
  const LinkState& st = model_.states()[i];
  if (st.kind == LinkStateKind::kEmpty) return 0.0;
  const auto& graph = model_.graph();
  const auto& dest = graph.destinations()[st.destination];
  const auto& window = *model_.scenario().stations[dest.station].window;
  const double dt = model_.dt_s();
  const double tau = k * dt + graph.NominalStepsFromLink(st.link, st.destination) * dt;
  if (tau < window.open_s) {
    const bool ebs = std::find(ebs_links_.begin(), ebs_links_.end(), st.link) != ebs_links_.end();
    return ebs ? 0.05 : 1.0;
  }
  if (tau < window.close_s) return 1.0 + (tau - window.open_s) / 30.0;
  return 1.0 + (window.close_s - window.open_s) / 30.0 + 2.0 * (tau - window.close_s) / 30.0;
}

Eigen::VectorXd LinkCost::StateWeights(int k) const {
  Eigen::VectorXd w(model_.num_queue_states());
  for (int i = 0; i < w.size(); ++i) w[i] = QueueWeight(k, i);
  return w;
}

Eigen::VectorXd LinkCost::InputWeights(int k) const {
  const auto& graph = model_.graph();
  const double dt = model_.dt_s();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(model_.num_inputs());
  for (int i = 0; i < w.size(); ++i) {
    const LinkInput& in = model_.inputs()[i];
    switch (in.kind) {
      case LinkInputKind::kUnload:
        break;
      case LinkInputKind::kDispatch:
        w[i] = 0.01;
        break;
      case LinkInputKind::kRoute: {
        if (graph.links()[in.to_link].role != LinkRole::kDestination) {
          w[i] = 0.02;
          break;
        }
        const auto& dest = graph.destinations()[in.destination];
        const double open_s = model_.scenario().stations[dest.station].window->open_s;
        w[i] = k * dt + in.delay_steps * dt < open_s ? 50.0 : 0.0;  // too early
        break;
      }
    }
  }
  return kInputScale * w;
}

}  // namespace bagflow::model
