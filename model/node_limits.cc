#include "model/node_limits.h"

#include <algorithm>

#include <fmt/format.h>

#include "network/calibration.h"

namespace bagflow::model {

NodeLimits NodeLimitsOf(const NodeModel& model) {
  const auto& links = model.graph().links();
  const double u_max = model.u_max_carts_per_s();
  NodeLimits limits;
  limits.discharge_carts_per_s.assign(links.size(), u_max);
  const network::Calibration* c = model.scenario().calibration.get();
  if (c == nullptr) return limits;
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (const network::TrackCalibration* t = c->Track(links[l].id))
      limits.discharge_carts_per_s[l] = std::min(u_max, t->saturation_flow_carts_per_s);
  }
  const auto& inputs = model.inputs();
  for (const network::StationCalibration& st : c->stations) {
    const int station = model.scenario().StationIndex(st.id);
    NodeInputGroup out{fmt::format("out[{}]", st.id), {}, st.out_rate_carts_per_s};
    NodeInputGroup in{fmt::format("in[{}]", st.id), {}, st.in_rate_carts_per_s};
    for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
      if (inputs[i].kind == NodeInputKind::kDispatch && inputs[i].station == station) out.inputs.push_back(i);
      const network::Link& to = links[inputs[i].to_link];
      if (to.kind == network::LinkKind::kStationIn && to.station == station) in.inputs.push_back(i);
    }
    limits.groups.push_back(std::move(out));
    limits.groups.push_back(std::move(in));
  }
  for (const network::MergeCalibration& m : c->merges) {
    NodeInputGroup merge{fmt::format("merge[{}]", m.junction), {}, m.capacity_carts_per_s};
    for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
      if (inputs[i].kind != NodeInputKind::kRoute) continue;
      const std::string& from = links[inputs[i].from_link].id;
      for (const network::MergeInput& input : m.inputs) {
        if (input.link == from) merge.inputs.push_back(i);
      }
    }
    limits.groups.push_back(std::move(merge));
  }
  return limits;
}

}  // namespace bagflow::model
