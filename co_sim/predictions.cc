#include "co_sim/predictions.h"

#include <algorithm>
#include <functional>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "model/link_plant.h"
#include "model/node_occupancy.h"

namespace bagflow::co_sim {
namespace {

using network::LinkKind;
using network::LinkRole;

// How a series is predicted and measured (docs/diagnostics.md, "Predictions").
enum class SeriesKind {
  kFlow,       // carts moved by inputs during the step: Δt Σ sign · u
  kOccupancy,  // carts on a link at the end of the step: the observed count plus the planned net inflow
  kArrival,  // node view deliveries: carts already on the in-links plus planned entries, a fixed delay later
};

struct Term {
  int input = -1;
  double sign = 1.0;
  int delay = 0;  // arrival: the steps from entering the link to reaching its end
};

struct Spec {
  SeriesKind kind = SeriesKind::kFlow;
  std::vector<Term> terms;
  int link = -1;             // occupancy: the link
  std::vector<int> transit;  // arrival: the entries of Observation::in_transit that reach the destination
  int destination = -1;      // arrival: the destination delivered to
};

// Predictions that are linear in the plan's inputs, with a view's occupancy count.
class LinearPredictions : public PredictionModel {
 public:
  using Occupancy = std::function<std::vector<double>(const model::Observation&)>;

  LinearPredictions(double dt_s, Occupancy occupancy) : dt_(dt_s), occupancy_(std::move(occupancy)) {}

  // The series keyed by (quantity, entity, destination), in the order first added.
  Spec& Add(const PredictionSeries& s) {
    const auto key = std::make_tuple(s.quantity, s.entity, s.destination);
    auto [it, added] = index_.emplace(key, static_cast<int>(series_.size()));
    if (added) {
      series_.push_back(s);
      specs_.emplace_back();
    }
    return specs_[it->second];
  }

  const std::vector<PredictionSeries>& series() const override { return series_; }

  Eigen::VectorXd Predict(const model::Observation& at_plan, const model::ControlPlan& plan,
                          int offset) const override {
    BAGFLOW_ASSERT(!plan.inputs.empty(), "no plan to predict from at step {}", at_plan.step);
    const auto input = [&](int m) -> const Eigen::VectorXd& {
      return plan.inputs[std::min<std::size_t>(m, plan.inputs.size() - 1)];
    };
    const std::vector<double> occupancy = occupancy_(at_plan);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<int>(specs_.size()));
    for (int s = 0; s < v.size(); ++s) {
      const Spec& spec = specs_[s];
      switch (spec.kind) {
        case SeriesKind::kFlow:
          v[s] = Flow(spec, input(offset));
          break;
        case SeriesKind::kOccupancy:
          v[s] = occupancy[spec.link];
          for (int m = 0; m <= offset; ++m) v[s] += Flow(spec, input(m));
          break;
        case SeriesKind::kArrival:
          if (offset < static_cast<int>(at_plan.in_transit.size())) {
            for (int t : spec.transit) v[s] += at_plan.in_transit[offset][t];
          }
          for (const Term& t : spec.terms) {
            if (offset >= t.delay) v[s] += dt_ * t.sign * input(offset - t.delay)[t.input];
          }
          break;
      }
    }
    return v;
  }

  Eigen::VectorXd Realised(const model::Observation& after, const model::PlantStep& step) const override {
    const std::vector<double> occupancy = occupancy_(after);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<int>(specs_.size()));
    for (int s = 0; s < v.size(); ++s) {
      const Spec& spec = specs_[s];
      switch (spec.kind) {
        case SeriesKind::kFlow:
          v[s] = Flow(spec, step.realised_inputs);
          break;
        case SeriesKind::kOccupancy:
          v[s] = occupancy[spec.link];
          break;
        case SeriesKind::kArrival:
          v[s] = step.delivered_bags[spec.destination];
          break;
      }
    }
    return v;
  }

 private:
  double Flow(const Spec& spec, const Eigen::VectorXd& u) const {
    double carts = 0.0;
    for (const Term& t : spec.terms) carts += t.sign * u[t.input];
    return dt_ * carts;
  }

  double dt_;
  Occupancy occupancy_;
  std::vector<PredictionSeries> series_;
  std::vector<Spec> specs_;
  std::map<std::tuple<std::string, std::string, std::string>, int> index_;
};

// "merge:<node>" when the link ends where two or more links end (their outflows share the junction),
// else "track:<id>".
std::string TrackSource(const network::NetworkGraph& g, int link) {
  const int node = g.links()[link].to_node;
  const auto ending = std::count_if(g.links().begin(), g.links().end(),
                                    [&](const network::Link& l) { return l.to_node == node; });
  return ending >= 2 ? "merge:" + g.nodes()[node].id : "track:" + g.links()[link].id;
}

}  // namespace

std::unique_ptr<PredictionModel> MakeNodePredictions(const model::NodeModel& m) {
  const network::NetworkGraph& g = m.graph();
  const auto& links = g.links();
  const auto& dests = g.destinations();
  const auto& stations = m.scenario().stations;
  auto occupancy = [&m](const model::Observation& o) {
    const model::NodeOccupancy occ(m, o.state, o.in_transit);
    std::vector<double> carts(m.graph().links().size());
    for (std::size_t l = 0; l < carts.size(); ++l) carts[l] = occ.Carts(static_cast<int>(l));
    return carts;
  };
  auto p = std::make_unique<LinearPredictions>(m.dt_s(), occupancy);
  // Deliveries first, then releases, outflows and occupancies, each in model order.
  for (int pair = 0; pair < static_cast<int>(m.link_dests().size()); ++pair) {
    const model::LinkDest& ld = m.link_dests()[pair];
    const network::Link& link = links[ld.link];
    if (link.kind != LinkKind::kStationIn ||
        stations[link.station].kind != network::StationKind::kUnloading ||
        dests[ld.destination].cart_class != network::CartClass::kLoaded) {
      continue;
    }
    const std::string& id = stations[link.station].id;
    Spec& spec = p->Add({"delivery", "station:" + id, id, dests[ld.destination].id});
    spec.kind = SeriesKind::kArrival;
    spec.transit.push_back(pair);
    spec.destination = ld.destination;
    for (int i : m.InputsEntering(pair)) spec.terms.push_back({i, 1.0, link.delay_steps});
  }
  const auto& inputs = m.inputs();
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    if (inputs[i].kind != model::NodeInputKind::kDispatch) continue;
    const std::string& id = stations[inputs[i].station].id;
    p->Add({"release", "station:" + id, id, dests[inputs[i].destination].id}).terms.push_back({i, 1.0});
  }
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    const model::NodeInput& in = inputs[i];
    if (in.kind != model::NodeInputKind::kRoute || links[in.from_link].kind != LinkKind::kTrack) continue;
    p->Add({"outflow", TrackSource(g, in.from_link), links[in.from_link].id, dests[in.destination].id})
        .terms.push_back({i, 1.0});
  }
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].kind != LinkKind::kTrack) continue;
    Spec& spec = p->Add({"occupancy", "track:" + links[l].id, links[l].id, ""});
    spec.kind = SeriesKind::kOccupancy;
    spec.link = l;
    for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
      if (inputs[i].kind != model::NodeInputKind::kRoute) continue;
      if (inputs[i].to_link == l) spec.terms.push_back({i, 1.0});
      if (inputs[i].from_link == l) spec.terms.push_back({i, -1.0});
    }
  }
  return p;
}

std::unique_ptr<PredictionModel> MakeVerticalPredictions(const model::VerticalModel& m) {
  const network::NetworkGraph& g = m.graph();
  const auto& links = g.links();
  const auto& dests = g.destinations();
  const auto& stations = m.scenario().stations;
  const auto& inputs = m.inputs();
  // No occupancy series: a vertical queue sits at a node, not on a track.
  auto p = std::make_unique<LinearPredictions>(
      m.dt_s(), [](const model::Observation&) { return std::vector<double>(); });
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    if (inputs[i].to_queue >= 0) continue;
    const std::string& id = dests[inputs[i].destination].id;
    Spec& spec = p->Add({"delivery", "station:" + id, id, id});
    spec.kind = SeriesKind::kArrival;
    spec.transit.push_back(i);
    spec.destination = inputs[i].destination;
    spec.terms.push_back({i, 1.0, inputs[i].delay_steps});
  }
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    const network::Node& from = g.nodes()[links[inputs[i].link].from_node];
    const bool origin = from.station >= 0 && stations[from.station].kind == network::StationKind::kLoading;
    const std::string& dest = dests[inputs[i].destination].id;
    if (origin) {
      const std::string& id = stations[from.station].id;
      p->Add({"release", "station:" + id, id, dest}).terms.push_back({i, 1.0});
    } else {
      p->Add({"outflow", TrackSource(g, inputs[i].link), links[inputs[i].link].id, dest})
          .terms.push_back({i, 1.0});
    }
  }
  return p;
}

std::unique_ptr<PredictionModel> MakeLinkPredictions(const model::LinkModel& m) {
  const network::NetworkGraph& g = m.graph();
  const auto& links = g.links();
  const auto& dests = g.destinations();
  const auto& stations = m.scenario().stations;
  auto occupancy = [&m](const model::Observation& o) { return model::LinkOccupancyOf(m, o); };
  auto p = std::make_unique<LinearPredictions>(m.dt_s(), occupancy);
  const auto& inputs = m.inputs();
  const auto station_of = [&](int link) {
    const int s = links[link].station;
    return s >= 0 ? stations[s].id : links[link].id;
  };
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    if (inputs[i].kind != model::LinkInputKind::kUnload) continue;
    const std::string id = station_of(inputs[i].from_link);
    p->Add({"delivery", "station:" + id, id, dests[inputs[i].destination].id}).terms.push_back({i, 1.0});
  }
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    if (inputs[i].kind != model::LinkInputKind::kRoute ||
        links[inputs[i].from_link].role != LinkRole::kOrigin)
      continue;
    const std::string id = station_of(inputs[i].from_link);
    p->Add({"release", "station:" + id, id, dests[inputs[i].destination].id}).terms.push_back({i, 1.0});
  }
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    const model::LinkInput& in = inputs[i];
    if (in.kind != model::LinkInputKind::kRoute || links[in.from_link].role == LinkRole::kOrigin) continue;
    p->Add({"outflow", TrackSource(g, in.from_link), links[in.from_link].id, dests[in.destination].id})
        .terms.push_back({i, 1.0});
  }
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    const LinkRole role = links[l].role;
    if (role != LinkRole::kNetwork && role != LinkRole::kDestination && role != LinkRole::kStorage) continue;
    Spec& spec = p->Add({"occupancy", "track:" + links[l].id, links[l].id, ""});
    spec.kind = SeriesKind::kOccupancy;
    spec.link = l;
    for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
      if (inputs[i].to_link == l) spec.terms.push_back({i, 1.0});
      if (inputs[i].from_link == l) spec.terms.push_back({i, -1.0});
    }
  }
  return p;
}

}  // namespace bagflow::co_sim
