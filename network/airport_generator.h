#pragma once
/// \file
/// The parametric airport generator behind `bagflow generate` (docs/generate.md): a DCV baggage system of
/// terminals and piers on a one-way main loop, with its flight schedule, written as a scenario's YAML text.
/// Pure and deterministic: the same preset, seed and options give byte-identical text. The flight schedule
/// goes into the file as `demand.flights`, so that network/flight_schedule.h turns it into bags when the
/// file is loaded, as it does for the hand-made `terminal`.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "network/scenario.h"

namespace bagflow::network {

/// A named starting point for the options (docs/generate.md, "Presets"); `kCustom` takes the sizes from
/// the caller.
enum class AirportPreset { kSchiphol, kDenver, kCustom };

const char* ToString(AirportPreset preset);

/// What the generator builds (docs/generate.md, "Parameters"). Lengths in metres, speeds in m/s, times in
/// seconds; `load` is the busiest 5 minutes' bag arrival rate over the system's capacity.
struct AirportOptions {
  int terminals = 1;             ///< terminal modules, each with its check-in row, up chord and down chord
  int piers = 2;                 ///< piers, each a make-up row, spread over the modules in order
  int checkin_per_terminal = 4;  ///< loading stations per terminal
  int makeup_per_pier = 4;       ///< unloading stations per pier; each serves one flight
  int carts = 300;               ///< the fleet
  double track_speed_mps = 8.0;  ///< every track's speed and the carts' max speed
  double load = 0.7;             ///< busiest 5-minute demand / capacity
  double duration_s = 3600.0;    ///< the run; departures are spread so that every window closes within it
  int transfer_m = 400;          ///< length of a chord between the south (check-in) and north (pier) rows
  int ebs = 1;                   ///< EBS stations, on the up chords of evenly spread modules
  int depots = 1;                ///< depots, on the down chords of evenly spread modules
  bool sidings = true;           ///< a passing siding beside each chord of at least 4 pieces
  double home_share = 0.8;       ///< share of a flight's bags checked in at its pier's own terminal
  View view = View::kNode;       ///< only the node view is generated
  EarlyUnloading early_unloading = EarlyUnloading::kAccept;

  /// "" when valid, else the first rule broken, naming the parameter and the value.
  std::string Validate() const;
};

/// The preset's options; kCustom gives the generic defaults above, which a caller overrides.
AirportOptions PresetOptions(AirportPreset preset);

/// One `--param` key of `bagflow generate`: a number with its range, or a word with its choices, with the
/// functions that store a checked value and read it back.
struct AirportParam {
  std::string_view key;
  std::string_view meaning;
  double min = 0.0;  ///< numbers: the closed range
  double max = 0.0;
  bool integer = false;
  std::vector<std::string_view> choices;  ///< words: the values allowed; empty for numbers
  std::function<void(AirportOptions&, double)> set_number;
  std::function<double(const AirportOptions&)> get_number;
  std::function<void(AirportOptions&, std::string_view)> set_word;
  std::function<std::string(const AirportOptions&)> get_word;

  /// The value in `options` as `--param` takes it ("5", "0.7", "node").
  std::string Text(const AirportOptions& options) const;
};

/// Every parameter, in the order docs/generate.md lists them.
const std::vector<AirportParam>& AirportParams();
/// The parameter named `key`, or nullptr.
const AirportParam* FindAirportParam(std::string_view key);
/// The sizes `--preset custom` must be given: terminals, piers, checkin_per_terminal, makeup_per_pier, carts.
const std::vector<std::string_view>& CustomRequiredParams();

/// The capacity the demand is sized against (docs/generate.md, "Demand"), in carts/s: the total rate at
/// which the first loading station saturates (its service rate over its share of the bags), and the total
/// rate at which the busiest track reaches the lane flow (the Krauss bound v / (length + gap + v·τ)) when
/// every bag rides its shortest route and its cart returns empty to the same loading station by its
/// shortest route.
struct AirportCapacity {
  double checkin_carts_per_s = 0.0;
  double loop_carts_per_s = 0.0;
  double lane_carts_per_s = 0.0;
  std::string busiest_track;  ///< the track that bounds loop_carts_per_s
  double carts_per_s() const {
    return checkin_carts_per_s < loop_carts_per_s ? checkin_carts_per_s : loop_carts_per_s;
  }
};

/// A generated scenario: its YAML text and the figures its header states.
struct GeneratedAirport {
  std::string name;
  std::string yaml;
  AirportCapacity capacity;
  double peak_bags_per_s = 0.0;  ///< the busiest 5 minutes' arrivals / 300 s
  int flights = 0;
  int bags = 0;
};

/// The window over which the demand's peak is measured.
inline constexpr double kPeakWindowS = 300.0;

/// Builds the scenario. Throws core::InputError("bagflow generate", rule) when `options` is not valid
/// (AirportOptions::Validate). The text is loaded back (LoadScenarioFromString) while it is sized, so what
/// this returns validates.
GeneratedAirport GenerateAirport(AirportPreset preset, int seed, const AirportOptions& options);

}  // namespace bagflow::network
