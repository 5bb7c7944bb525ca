#include "sumo_bridge/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "sumo_bridge/xml.h"

namespace bagflow::sumo_bridge {
namespace {

namespace fs = std::filesystem;
using internal::XmlEscape;

// A departure seen at `seen_s` was commanded one step before; never before the arrival.
double UntilFor(double seen_s, double step_s, std::optional<double> arrival_s) {
  return std::max(seen_s - step_s, arrival_s.value_or(0.0));
}

ReplayVehicle PlanVehicle(const InitialStay& stay, const std::vector<const Traversal*>& passes,
                          const std::map<std::string, std::string>& parking, double step_s,
                          const std::string& where) {
  ReplayVehicle v;
  v.id = stay.cart;
  if (passes.empty()) {  // parked in its stack all run
    v.edges.push_back(stay.edge);
    v.stops.push_back({ReplayStopKind::kStart, stay.parking_area, stay.edge, std::nullopt, std::nullopt});
    return v;
  }
  const Traversal& first = *passes.front();
  if (!first.from_parking || first.track != stay.edge) {
    throw core::InputError(
        where, fmt::format("cart '{}' starts parked on '{}' but first enters track '{}'{}", stay.cart,
                           stay.edge, first.track, first.from_parking ? "" : " not from parking"));
  }
  v.stops.push_back({ReplayStopKind::kStart, stay.parking_area, stay.edge, std::nullopt,
                     UntilFor(first.entry_s, step_s, std::nullopt)});
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const Traversal& t = *passes[i];
    const bool continues_stay =
        i > 0 && passes[i - 1]->to_parking && t.from_parking && passes[i - 1]->track == t.track;
    if (!continues_stay) v.edges.push_back(t.track);
    if (t.to_parking) {
      const auto area = parking.find(t.track);
      if (area == parking.end()) {
        throw core::InputError(where, fmt::format("cart '{}' parks on track '{}', which has no parking area",
                                                  stay.cart, t.track));
      }
      const Traversal* next = i + 1 < passes.size() ? passes[i + 1] : nullptr;
      const bool leaves = next && next->from_parking && next->track == t.track;
      v.stops.push_back(
          {ReplayStopKind::kStay, area->second, t.track, t.exit_s,
           leaves ? std::optional<double>(UntilFor(next->entry_s, step_s, t.exit_s)) : std::nullopt});
    } else if (t.held && t.exit_s) {
      // Held at the end of the track and released: the cart moved on one step before it was seen off it.
      v.stops.push_back({ReplayStopKind::kHold, "", t.track, std::nullopt, UntilFor(*t.exit_s, step_s, {})});
    }
  }
  if (!passes.back()->to_parking) {
    v.stops.push_back({ReplayStopKind::kEnd, "", passes.back()->track, std::nullopt, std::nullopt});
  }
  return v;
}

std::string StopXml(const ReplayStop& stop) {
  const std::string leave = stop.until_s ? fmt::format("until=\"{}\"", core::CsvNumber(*stop.until_s))
                                         : std::string("duration=\"1e7\"");
  if (stop.kind == ReplayStopKind::kStart || stop.kind == ReplayStopKind::kStay) {
    return fmt::format("        <stop parkingArea=\"{}\" parking=\"true\" {}/>\n",
                       XmlEscape(stop.parking_area), leave);
  }
  return fmt::format("        <stop lane=\"{}_0\" {}/>\n", XmlEscape(stop.edge), leave);
}

// The attribute `key` of the first element `name` of a SUMO configuration; "" when absent.
std::string ConfigValue(std::string_view config, const std::string& name) {
  const std::vector<internal::XmlElement> found = internal::ScanElements(config, {name});
  return found.empty() ? "" : found.front().Attribute("value");
}

double ParseTime(const std::string& text, const std::string& where, const std::string& what) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
    throw core::InputError(where, fmt::format("{} '{}' is not a number", what, text));
  }
  return value;
}

// The only file in `dir` that ends in `suffix`.
fs::path OnlyFile(const fs::path& dir, const std::string& suffix, const std::string& run_dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      found.push_back(entry.path());
    }
  }
  if (found.size() != 1) {
    throw core::InputError(run_dir, fmt::format("{} files '*{}' in {}: a SUMO run's export has exactly one",
                                                found.size(), suffix, dir.string()));
  }
  return found.front();
}

}  // namespace

const char* ToString(ReplayStopKind kind) {
  switch (kind) {
    case ReplayStopKind::kStart:
      return "start";
    case ReplayStopKind::kStay:
      return "stay";
    case ReplayStopKind::kHold:
      return "hold";
    case ReplayStopKind::kEnd:
      return "end";
  }
  return "?";
}

std::string FleetCsv(const std::vector<InitialStay>& stays) {
  std::string text = "cart,initial_station,initial_parking_area,edge\n";
  for (const InitialStay& s : stays) {
    text += fmt::format("{},{},{},{}\n", core::CsvField(s.cart), core::CsvField(s.station),
                        core::CsvField(s.parking_area), core::CsvField(s.edge));
  }
  return text;
}

std::vector<InitialStay> ParseFleetCsv(const std::string& text, const std::string& where) {
  const std::vector<std::vector<std::string>> records = core::ParseCsv(text, where);
  if (records.empty()) throw core::InputError(where, "empty: no header row");
  const std::vector<std::string>& h = records.front();
  const auto column = [&](const char* name) {
    const auto it = std::find(h.begin(), h.end(), name);
    if (it == h.end()) throw core::InputError(where, fmt::format("no column '{}'", name));
    return static_cast<std::size_t>(it - h.begin());
  };
  const std::size_t cart = column("cart"), station = column("initial_station");
  const std::size_t area = column("initial_parking_area"), edge = column("edge");
  std::vector<InitialStay> stays;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const std::vector<std::string>& r = records[i];
    if (r.size() != h.size()) {
      throw core::InputError(where,
                             fmt::format("line {}: {} fields, the header has {}", i + 1, r.size(), h.size()));
    }
    stays.push_back({r[cart], r[station], r[area], r[edge]});
  }
  return stays;
}

ReplayPlan PlanReplay(const std::vector<InitialStay>& fleet, const std::vector<Traversal>& traversals,
                      const std::map<std::string, std::string>& parking_area_by_edge, double step_s,
                      const std::string& where) {
  if (!(step_s > 0.0)) throw core::InputError(where, fmt::format("step length {} s must be > 0", step_s));
  std::map<std::string, std::vector<const Traversal*>> by_cart;
  for (const InitialStay& stay : fleet) by_cart[stay.cart];
  ReplayPlan plan;
  plan.step_s = step_s;
  for (const Traversal& t : traversals) {
    const auto passes = by_cart.find(t.cart);
    if (passes == by_cart.end()) {
      throw core::InputError(where, fmt::format("cart '{}' is not in the run's fleet", t.cart));
    }
    passes->second.push_back(&t);
    plan.end_s = std::max({plan.end_s, t.entry_s, t.exit_s.value_or(0.0)});
  }
  for (const InitialStay& stay : fleet) {
    plan.vehicles.push_back(PlanVehicle(stay, by_cart[stay.cart], parking_area_by_edge, step_s, where));
  }
  return plan;
}

std::string ReplayRoutesXml(const ReplayPlan& plan, const std::string& vtype_id) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<routes>\n";
  for (const ReplayVehicle& v : plan.vehicles) {
    std::string route;
    for (const std::string& e : v.edges) route += (route.empty() ? "" : " ") + XmlEscape(e);
    xml += fmt::format(
        "    <vehicle id=\"{}\" type=\"{}\" depart=\"0\" departPos=\"stop\">\n        <route "
        "edges=\"{}\"/>\n",
        XmlEscape(v.id), XmlEscape(vtype_id), route);
    for (const ReplayStop& stop : v.stops) xml += StopXml(stop);
    xml += "    </vehicle>\n";
  }
  return xml + "</routes>\n";
}

std::vector<StopRecord> ParseStopOutput(std::string_view xml, const std::string& where) {
  std::vector<StopRecord> stops;
  for (const internal::XmlElement& e : internal::ScanElements(xml, {"stopinfo"})) {
    StopRecord r;
    r.vehicle = e.Attribute("id");
    if (r.vehicle.empty()) throw core::InputError(where, "a <stopinfo> without an id");
    r.place = e.Attribute("parkingArea");
    if (r.place.empty()) r.place = e.Attribute("lane");
    r.started_s = ParseTime(e.Attribute("started"), where, "stopinfo started");
    r.ended_s = ParseTime(e.Attribute("ended"), where, "stopinfo ended");
    stops.push_back(std::move(r));
  }
  return stops;
}

int CountCollisions(std::string_view xml) {
  return static_cast<int>(internal::ScanElements(xml, {"collision"}).size());
}

ReplayCheck CheckReplay(const ReplayPlan& plan, const std::vector<StopRecord>& stops, int collisions,
                        double tolerance_s) {
  std::map<std::string, std::vector<const StopRecord*>> by_vehicle;
  for (const StopRecord& r : stops) by_vehicle[r.vehicle].push_back(&r);
  ReplayCheck check;
  check.vehicles = static_cast<int>(plan.vehicles.size());
  check.collisions = collisions;
  check.tolerance_s = tolerance_s;
  struct Off {
    double error_s;
    std::string text;
  };
  std::vector<Off> off;
  double error_sum = 0.0;
  for (const ReplayVehicle& v : plan.vehicles) {
    const std::vector<const StopRecord*>& seen = by_vehicle[v.id];
    // SUMO reports the stops a vehicle ended, in its route's order; the final stops (no until) never end.
    std::size_t next = 0;
    for (const ReplayStop& stop : v.stops) {
      if (!stop.until_s) continue;
      ++check.stops_timed;
      const bool has_arrival = stop.kind == ReplayStopKind::kStay && stop.run_arrival_s.has_value();
      if (has_arrival) ++check.arrivals;
      const std::string place = stop.parking_area.empty() ? stop.edge + "_0" : stop.parking_area;
      if (next >= seen.size() || seen[next]->place != place) {
        off.push_back(
            {1e300, fmt::format("{} at {} ({}): never stopped there", v.id, place, ToString(stop.kind))});
        continue;
      }
      const StopRecord& r = *seen[next++];
      ++check.stops_ended;
      check.max_departure_error_s =
          std::max(check.max_departure_error_s, std::abs(r.ended_s - *stop.until_s));
      if (!has_arrival) continue;
      ++check.arrivals_seen;
      // The run sees a cart parked after the step in which SUMO parks it.
      const double error = std::abs(r.started_s + plan.step_s - *stop.run_arrival_s);
      error_sum += error;
      check.max_arrival_error_s = std::max(check.max_arrival_error_s, error);
      if (error <= tolerance_s) ++check.arrivals_within_tolerance;
      off.push_back({error, fmt::format("{} at {}: parked {} s, run {} s", v.id, place,
                                        core::CsvNumber(r.started_s + plan.step_s),
                                        core::CsvNumber(*stop.run_arrival_s))});
    }
  }
  if (check.arrivals_seen > 0) check.mean_arrival_error_s = error_sum / check.arrivals_seen;
  std::stable_sort(off.begin(), off.end(), [](const Off& a, const Off& b) { return a.error_s > b.error_s; });
  for (std::size_t i = 0; i < off.size() && i < 5; ++i) {
    if (off[i].error_s > tolerance_s) check.worst.push_back(off[i].text);
  }
  return check;
}

ReplayFiles WriteReplay(const std::string& run_dir, const std::string& out_dir) {
  const fs::path run(run_dir);
  if (!fs::is_directory(run)) {
    throw core::InputError(run_dir, "not a directory (give the --out DIR of a `bagflow run --plant sumo`)");
  }
  const fs::path sumo = run / "sumo";
  const fs::path traversals = run / "traversals.csv";
  if (!fs::is_directory(sumo) || !fs::is_regular_file(traversals)) {
    throw core::InputError(run_dir, "no sumo/ or no traversals.csv: not the run directory of a SUMO run");
  }
  const fs::path config = OnlyFile(sumo, ".sumocfg", run_dir);
  const std::string config_text =
      core::ReadRegularFile(config.string(), "SUMO configuration", core::kAnySize);
  const double step_s = ParseTime(ConfigValue(config_text, "step-length"), config.string(), "step-length");
  const fs::path net = sumo / ConfigValue(config_text, "net-file");
  const fs::path routes = sumo / ConfigValue(config_text, "route-files");
  const fs::path additional = sumo / ConfigValue(config_text, "additional-files");
  for (const fs::path& p : {net, routes, additional}) {
    if (!fs::is_regular_file(p)) {
      throw core::InputError(config.string(), fmt::format("names '{}', which is not a file", p.string()));
    }
  }
  // The parking areas only: the run's detectors would write over the run's own detector outputs.
  const std::string additional_text =
      core::ReadRegularFile(additional.string(), "SUMO additional file", core::kAnySize);
  std::map<std::string, std::string> area_by_edge;
  std::string areas_xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<additional>\n";
  for (const internal::XmlElement& e : internal::ScanElements(additional_text, {"parkingArea"})) {
    const std::string lane = e.Attribute("lane");
    area_by_edge[lane.substr(0, lane.rfind('_'))] = e.Attribute("id");
    areas_xml += "    <parkingArea";
    for (const auto& [key, value] : e.attributes)
      areas_xml += fmt::format(" {}=\"{}\"", key, XmlEscape(value));
    areas_xml += "/>\n";
  }
  areas_xml += "</additional>\n";
  const std::string routes_text = core::ReadRegularFile(routes.string(), "SUMO route file", core::kAnySize);
  const std::vector<internal::XmlElement> vtypes = internal::ScanElements(routes_text, {"vType"});
  if (vtypes.size() != 1) {
    throw core::InputError(routes.string(),
                           fmt::format("{} vTypes: the export writes exactly one", vtypes.size()));
  }

  ReplayFiles files;
  const fs::path fleet = run / "fleet.csv";
  if (!fs::is_regular_file(fleet)) {
    throw core::InputError(run_dir,
                           "no fleet.csv: not the run directory of a SUMO run (or of an older bagflow)");
  }
  files.plan = PlanReplay(
      ParseFleetCsv(core::ReadRegularFile(fleet.string(), "fleet file", core::kAnySize), fleet.string()),
      ParseTraversalsCsv(core::ReadRegularFile(traversals.string(), "traversal log", core::kAnySize),
                         traversals.string()),
      area_by_edge, step_s, traversals.string());
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw core::RuntimeError(fmt::format("{}: cannot create the directory: {}", out_dir, ec.message()));
  files.config_path = (out / "replay.sumocfg").string();
  files.routes_path = (out / "replay.rou.xml").string();
  files.stop_output_path = (out / "stops.xml").string();
  files.collision_output_path = (out / "collisions.xml").string();
  const auto relative = [&](const fs::path& p) {
    return XmlEscape(fs::relative(fs::absolute(p), fs::absolute(out)).string());
  };
  core::WriteFileAtomically(files.routes_path, ReplayRoutesXml(files.plan, vtypes.front().Attribute("id")));
  core::WriteFileAtomically((out / "replay.add.xml").string(), areas_xml);
  core::WriteFileAtomically(
      files.config_path,
      fmt::format(
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<configuration>\n    <input>\n"
          "        <net-file value=\"{}\"/>\n        <route-files value=\"{},replay.rou.xml\"/>\n"
          "        <additional-files value=\"replay.add.xml\"/>\n    </input>\n"
          "    <output>\n        <stop-output value=\"stops.xml\"/>\n"
          "        <collision-output value=\"collisions.xml\"/>\n    </output>\n"
          "    <time>\n        <step-length value=\"{}\"/>\n        <end value=\"{}\"/>\n    </time>\n"
          "    <processing>\n        <time-to-teleport value=\"-1\"/>\n"
          "        <collision.action value=\"warn\"/>\n    </processing>\n</configuration>\n",
          relative(net), relative(routes), core::CsvNumber(step_s),
          core::CsvNumber(files.plan.end_s + step_s)));
  return files;
}

}  // namespace bagflow::sumo_bridge
