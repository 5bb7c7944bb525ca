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
  // The routes leaving the end of link `id` (a track, or a station's out-link).
  const auto leaving = [&](const std::string& id) {
    std::vector<int> routes;
    for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
      if (inputs[i].kind == NodeInputKind::kRoute && links[inputs[i].from_link].id == id) routes.push_back(i);
    }
    return routes;
  };
  for (const network::MergeCalibration& m : c->merges) {
    NodeInputGroup merge{fmt::format("merge[{}]", m.junction), {}, m.capacity_carts_per_s};
    for (const network::MergeInput& input : m.inputs) {
      for (int i : leaving(input.link)) merge.inputs.push_back(i);
    }
    std::sort(merge.inputs.begin(), merge.inputs.end());
    limits.groups.push_back(std::move(merge));
    if (m.yield) {
      limits.yields.push_back({fmt::format("yield[{}]", m.junction), leaving(m.yield->minor),
                               leaving(m.yield->major), m.yield->alone_carts_per_s, m.yield->block_s});
    }
  }
  return limits;
}

double NodeYieldRow::MinorLimit(double major_carts_per_s) const {
  return std::max(0.0, alone_carts_per_s * (1.0 - block_s * major_carts_per_s));
}

}  // namespace bagflow::model
