#include "sumo_bridge/detectors.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"
#include "sumo_bridge/xml.h"

namespace bagflow::sumo_bridge {
namespace {

constexpr char kLaneAreaPrefix[] = "e2_";
constexpr char kLoopPrefix[] = "e1_";

// One interval's attributes, each required and numeric.
class IntervalReader {
 public:
  IntervalReader(const internal::XmlElement& e, std::size_t index, const std::string& where)
      : e_(e), index_(index), where_(where) {}

  double Number(const char* key) const {
    const std::string text = e_.Attribute(key);
    if (text.empty()) Fail(key, "is missing");
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
      Fail(key, fmt::format("'{}' is not a number", text));
    return value;
  }
  int Count(const char* key) const {
    const double value = Number(key);
    if (value < 0 || value != std::floor(value)) Fail(key, fmt::format("{} is not a count", value));
    return static_cast<int>(value);
  }
  std::string Id() const {
    const std::string id = e_.Attribute("id");
    if (id.empty()) Fail("id", "is missing");
    return id;
  }

 private:
  [[noreturn]] void Fail(const char* key, const std::string& rule) const {
    throw core::InputError(
        where_, fmt::format("interval {} (detector '{}'): {} {}", index_, e_.Attribute("id"), key, rule));
  }
  const internal::XmlElement& e_;
  std::size_t index_;
  const std::string& where_;
};

}  // namespace

std::string LaneAreaDetectorId(const std::string& edge) { return kLaneAreaPrefix + edge; }
std::string InductionLoopId(const std::string& edge) { return kLoopPrefix + edge; }

std::string DetectorEdge(const std::string& id) {
  for (const std::string_view prefix : {std::string_view(kLaneAreaPrefix), std::string_view(kLoopPrefix)}) {
    if (id.size() > prefix.size() && id.starts_with(prefix)) return id.substr(prefix.size());
  }
  return "";
}

std::vector<LaneAreaInterval> ParseLaneAreaOutput(std::string_view xml, const std::string& where) {
  std::vector<LaneAreaInterval> intervals;
  const std::vector<internal::XmlElement> elements = internal::ScanElements(xml, {"interval"});
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const IntervalReader r(elements[i], i, where);
    LaneAreaInterval v;
    v.id = r.Id();
    v.edge = DetectorEdge(v.id);
    v.begin_s = r.Number("begin");
    v.end_s = r.Number("end");
    v.sampled_s = r.Number("sampledSeconds");
    v.entered = r.Count("nVehEntered");
    v.left = r.Count("nVehLeft");
    v.seen = r.Count("nVehSeen");
    v.mean_speed_mps = r.Number("meanSpeed");
    v.mean_occupancy_pct = r.Number("meanOccupancy");
    v.max_occupancy_pct = r.Number("maxOccupancy");
    v.mean_vehicles = r.Number("meanVehicleNumber");
    v.max_vehicles = r.Count("maxVehicleNumber");
    v.started_halts = static_cast<int>(std::lround(r.Number("startedHalts")));
    intervals.push_back(std::move(v));
  }
  return intervals;
}

std::vector<InductionLoopInterval> ParseInductionLoopOutput(std::string_view xml, const std::string& where) {
  std::vector<InductionLoopInterval> intervals;
  const std::vector<internal::XmlElement> elements = internal::ScanElements(xml, {"interval"});
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const IntervalReader r(elements[i], i, where);
    InductionLoopInterval v;
    v.id = r.Id();
    v.edge = DetectorEdge(v.id);
    v.begin_s = r.Number("begin");
    v.end_s = r.Number("end");
    v.vehicles = r.Count("nVehContrib");
    v.flow_per_h = r.Number("flow");
    v.occupancy_pct = r.Number("occupancy");
    v.speed_mps = r.Number("speed");
    v.vehicle_length_m = r.Number("length");
    v.entered = r.Count("nVehEntered");
    intervals.push_back(std::move(v));
  }
  return intervals;
}

std::string DetectorEntriesXml(const std::string& edge, double length_m, double period_s) {
  const std::string lane = internal::XmlEscape(edge + "_0");
  return fmt::format(
      "    <laneAreaDetector id=\"{}\" lane=\"{}\" pos=\"0\" endPos=\"{}\" period=\"{}\" file=\"{}\" "
      "friendlyPos=\"true\"/>\n"
      "    <inductionLoop id=\"{}\" lane=\"{}\" pos=\"{}\" period=\"{}\" file=\"{}\" "
      "friendlyPos=\"true\"/>\n",
      internal::XmlEscape(LaneAreaDetectorId(edge)), lane, length_m, period_s, kLaneAreaOutputFile,
      internal::XmlEscape(InductionLoopId(edge)), lane, std::max(0.0, length_m - kLoopBeforeEndM), period_s,
      kInductionLoopOutputFile);
}

}  // namespace bagflow::sumo_bridge
