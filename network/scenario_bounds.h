#pragma once
/// \file
/// The bounds of every number in a scenario file (docs/scenario-format.md, "Bounds"): finite, physically
/// sensible ranges, wide enough for large airports (tens of kilometres of track, thousands of carts, runs
/// of days), and the derived limits on what the models hold. Validation (scenario_validation.cc) checks
/// them in floating point before any value becomes an integer step count, so that no conversion overflows
/// and no model is sized beyond memory.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace bagflow::network {

/// The closed range [min, max] of one scenario number, with its unit.
struct Bound {
  const char* entry;  ///< as docs/scenario-format.md's table names it, e.g. "time.dt_s"
  double min;
  double max;
  const char* unit;  ///< "s", "m", "m/s", "carts", … ("" for a pure number)
};

/// Every bound, in the order of docs/scenario-format.md's table (tests/network compares the two).
const std::vector<Bound>& ScenarioBounds();

/// The bound of `entry`; core::InternalError for an entry the table does not have.
const Bound& BoundOf(std::string_view entry);

/// "" when `value` is finite and within `bound`, else the rule broken, for a message after the entry and
/// the value: "must be finite" or "must be in [0.001, 3600] s".
std::string CheckBound(double value, const Bound& bound);

/// Longest run: duration / Δt steps. A run records a row of the time series per step.
inline constexpr double kMaxRunSteps = 1e6;
/// Longest delay (a track's free-flow travel time, a station time) in steps: a flow model holds every
/// delayed flow step by step.
inline constexpr double kMaxDelaySteps = 1e6;
/// Most delay slots of a model: (longest delay + 1) × max((link, destination) pairs, links). The node
/// plant's pipeline holds this many numbers (8 bytes each), the vertical and link models' delay states
/// are at most this many, and no path's length in steps can exceed it.
inline constexpr double kMaxDelaySlots = 2e7;
/// Longest id of a junction, track or station: ids name SUMO objects and file names.
inline constexpr std::size_t kMaxIdChars = 100;
/// Longest text value (a name, a description, a path).
inline constexpr std::size_t kMaxTextChars = 10000;
/// Largest scenario file read.
inline constexpr std::size_t kMaxScenarioBytes = 64u << 20;
/// Most YAML nodes visited in a scenario file (aliases counted at every use).
inline constexpr std::size_t kMaxYamlNodes = 1'000'000;

}  // namespace bagflow::network
