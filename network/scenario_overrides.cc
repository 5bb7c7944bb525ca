#include "network/scenario_overrides.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/flight_schedule.h"
#include "network/scenario_loader.h"

namespace bagflow::network {
namespace {

std::string Where(const Scenario& s) {
  return s.source_path.empty() ? fmt::format("scenario '{}'", s.name) : s.source_path;
}

void ScaleDemand(const ScenarioOverrides& o, Scenario* s) {
  if (o.demand_factor == 1.0) return;
  FlightSchedule& schedule = s->demand.flights;
  if (!schedule.flights.empty()) {
    // A schedule's bags are its flights': each flight's count × the factor, rounded, drawn again.
    for (Flight& f : schedule.flights) {
      const double scaled = std::round(f.bags * o.demand_factor);
      f.bags = scaled < 1e9 ? static_cast<int>(scaled) : 1000000000;  // the bound check below refuses it
    }
    if (const std::string rule = CheckSchedule(schedule); !rule.empty()) {
      throw core::InputError(Where(*s), fmt::format("demand factor {}: demand: flights: {}",
                                                    core::FormatNumber(o.demand_factor), rule));
    }
    s->demand.manifest = ScheduleBags(schedule);
  } else if (!s->demand.manifest.empty()) {
    throw core::InputError(Where(*s), fmt::format("demand factor {}: a bag manifest cannot be scaled (only "
                                                  "rates and initial bags are)",
                                                  core::FormatNumber(o.demand_factor)));
  }
  for (OdDemand& od : s->demand.nominal) {
    for (RateSegment& seg : od.segments) seg.bags_per_s *= o.demand_factor;
  }
  for (InitialBags& b : s->demand.initial_bags) b.bags *= o.demand_factor;
}

void ScaleFleet(const ScenarioOverrides& o, Scenario* s) {
  if (o.fleet_factor == 1.0) return;
  const int fleet = static_cast<int>(std::lround(o.fleet_factor * s->carts.fleet));
  const std::string what = fmt::format("fleet factor {} (fleet {} -> {} carts)",
                                       core::FormatNumber(o.fleet_factor), s->carts.fleet, fleet);
  if (s->view == View::kVertical) {
    throw core::InputError(Where(*s), what + ": the vertical view has no fleet (carts appear at origins)");
  }
  if (fleet < 1) throw core::InputError(Where(*s), what + ": leaves no cart; the fleet must be >= 1");
  int room = 0;
  for (const Station& st : s->stations) room += st.capacity_carts;
  if (fleet > room) {
    throw core::InputError(
        Where(*s), fmt::format("{}: does not fit the stations' stacks ({} carts together)", what, room));
  }
  // Largest remainders over the stations' initial carts, ties in station order.
  struct Share {
    int station = -1;
    int carts = 0;
    double remainder = 0.0;
  };
  std::vector<Share> shares;
  for (int i = 0; i < static_cast<int>(s->stations.size()); ++i) {
    const auto it = s->carts.initial_by_station.find(s->stations[i].id);
    if (it == s->carts.initial_by_station.end() || it->second == 0) continue;
    const double exact = static_cast<double>(it->second) * fleet / s->carts.fleet;
    shares.push_back({i, static_cast<int>(std::floor(exact)), exact - std::floor(exact)});
  }
  int placed = 0;
  for (const Share& sh : shares) placed += sh.carts;
  std::vector<int> order(shares.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return shares[a].remainder > shares[b].remainder; });
  for (std::size_t k = 0; placed < fleet && k < order.size(); ++k, ++placed) ++shares[order[k]].carts;
  std::map<std::string, int> initial;
  int spill = fleet - placed;  // nonzero only without initial carts anywhere
  for (const Share& sh : shares) {
    const Station& st = s->stations[sh.station];
    initial[st.id] = std::min(sh.carts, st.capacity_carts);
    spill += sh.carts - initial[st.id];
  }
  // What does not fit goes to the next stations with room, in station order.
  for (const Station& st : s->stations) {
    if (spill == 0) break;
    const int take = std::min(spill, st.capacity_carts - initial[st.id]);
    if (take > 0) initial[st.id] += take, spill -= take;
  }
  BAGFLOW_ASSERT(spill == 0, "{}: {} carts left over", what, spill);
  for (auto it = initial.begin(); it != initial.end();) it = it->second == 0 ? initial.erase(it) : ++it;
  s->carts.fleet = fleet;
  s->carts.initial_by_station = std::move(initial);
}

void ScaleCapacities(const ScenarioOverrides& o, Scenario* s) {
  if (o.capacity_factor == 1.0) return;
  for (Track& t : s->tracks) {
    // A product within the step tolerance of a whole number is that number (0.5 × 48 = 24, not 23.999…).
    const double scaled = o.capacity_factor * t.capacity_carts;
    const double nearest = std::round(scaled);
    const bool whole = std::abs(scaled - nearest) <= core::kStepSnapTolerance * std::max(1.0, scaled);
    t.capacity_carts = std::max(1, static_cast<int>(whole ? nearest : std::floor(scaled)));
    t.capacity_given = true;
  }
  s->controller.u_max_carts_per_s *= o.capacity_factor;
}

}  // namespace

ScenarioSetting ParseSetting(const std::string& text, const std::string& entry) {
  const std::size_t equals = text.find('=');
  auto fail = [&](const std::string& rule) {
    throw core::InputError(entry, fmt::format("'{}': {}", core::Shortened(text), rule));
  };
  if (equals == std::string::npos) fail("must be PATH=VALUE (e.g. demand.poisson=true)");
  ScenarioSetting setting{text.substr(0, equals), text.substr(equals + 1)};
  if (setting.path.empty()) fail("the path before '=' is empty");
  if (setting.value.empty()) fail("the value after '=' is empty");
  if (setting.path.front() == '.' || setting.path.back() == '.' ||
      setting.path.find("..") != std::string::npos)
    fail(fmt::format("the path '{}' has an empty part; parts are joined by single dots", setting.path));
  return setting;
}

bool ScenarioOverrides::any() const {
  return demand_factor != 1.0 || fleet_factor != 1.0 || capacity_factor != 1.0;
}

std::string ScenarioOverrides::Validate() const {
  for (const auto& [name, value] : {std::pair<const char*, double>{"demand factor", demand_factor},
                                    {"fleet factor", fleet_factor},
                                    {"capacity factor", capacity_factor}}) {
    if (!std::isfinite(value) || !(value > 0))
      return fmt::format("{} {} must be a number > 0", name, core::FormatNumber(value));
  }
  return "";
}

std::vector<std::pair<std::string, double>> ScenarioOverrides::Changed() const {
  std::vector<std::pair<std::string, double>> changed;
  if (demand_factor != 1.0) changed.emplace_back("demand_factor", demand_factor);
  if (fleet_factor != 1.0) changed.emplace_back("fleet_factor", fleet_factor);
  if (capacity_factor != 1.0) changed.emplace_back("capacity_factor", capacity_factor);
  return changed;
}

Scenario ApplyOverrides(const Scenario& scenario, const ScenarioOverrides& overrides) {
  if (const std::string error = overrides.Validate(); !error.empty())
    throw core::InputError(Where(scenario), error);
  Scenario s = scenario;
  if (!overrides.any()) return s;
  ScaleDemand(overrides, &s);
  ScaleFleet(overrides, &s);
  ScaleCapacities(overrides, &s);
  ValidateScenario(s);
  return s;
}

}  // namespace bagflow::network
