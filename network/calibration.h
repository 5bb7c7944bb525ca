#pragma once
/// \file
/// A calibration: what SUMO measured a scenario's layout to achieve (docs/calibration.md) — per station
/// the in- and out-service rates, per track the saturation flow and the effective capacity, per merge the
/// capacity each incoming link gets, and the travel-time fit — with the SHA-256 of the layout and cart type
/// it was measured on. Plain data in SI units with the unit in the name; `bagflow calibrate` writes it, the
/// scenario loader reads it (network/scenario_loader.h) and refuses it when the hash does not match.

#include <optional>
#include <string>
#include <vector>

#include "network/scenario.h"

namespace bagflow::network {

/// The version of the file format `format:` names; a file of another version is refused.
inline constexpr char kCalibrationFormat[] = "bagflow-calibration-1";

/// Measured service rates of one station, in carts per second.
struct StationCalibration {
  std::string id;
  double in_rate_carts_per_s = 0.0;   ///< carts arriving into the stack (unloaded, stored) at saturation
  double out_rate_carts_per_s = 0.0;  ///< carts released from the stack onto the network at saturation
};

/// Measured figures of one track (a SUMO lane).
struct TrackCalibration {
  std::string id;
  double saturation_flow_carts_per_s = 0.0;  ///< a standing queue's discharge rate at the track's end
  int capacity_carts = 0;                    ///< carts counted on the track in a jam, straddling included
  double jam_spacing_m = 0.0;                ///< front-to-front distance of jammed carts
};

/// One link entering a merge and the flow it gets while every input of the merge is saturated.
struct MergeInput {
  std::string link;  ///< a track id, or in the node view a station's out-link `<station>.out`
  double capacity_carts_per_s = 0.0;
};

/// The minor input of a priority merge and what the major's carts take from it (docs/calibration.md,
/// "Merges"): the minor passes at most alone·(1 − block_s·q_major) carts/s, i.e.
/// q_minor + alone·block_s·q_major ≤ alone, each major cart closing the junction to it for block_s seconds.
struct MergeYield {
  std::string minor;               ///< the input that gives way
  std::string major;               ///< the input with the right of way
  double alone_carts_per_s = 0.0;  ///< what the minor passes while the major is empty
  double block_s = 0.0;            ///< minor time lost per major cart
  struct Probe {
    double major_carts_per_s = 0.0;  ///< what the major passed
    double minor_carts_per_s = 0.0;  ///< what the saturated minor passed beside it
  };
  /// The experiments' probes, for calibrate's table (docs/calibration.md); not written to the file.
  std::vector<Probe> probes = {};
};

/// A junction where two or more links enter (docs/calibration.md, "Merges"), with its capacity.
struct MergeCalibration {
  std::string junction;
  double capacity_carts_per_s = 0.0;  ///< carts leaving the merge while every input is saturated
  std::vector<MergeInput> inputs;     ///< every link entering the junction, once each
  std::optional<MergeYield> yield =
      std::nullopt;  ///< a two-input merge whose major takes (nearly) all at saturation
};

/// The travel-time fit on all network traversals (docs/travel-time.md; the keys of travel_time_fit.yaml).
struct TravelTimeCalibration {
  std::string experiment;                       ///< `jam` or `ramp`
  int traversals = 0;                           ///< network traversals fitted
  double jam_density_per_m = 0.0;               ///< ρ_jam = 1 / l_DCV
  double discharge_carts_per_s = 0.0;           ///< μ̂ of `thesis_fitted`; 0: none fitted
  double greenshields_jam_density_per_m = 0.0;  ///< ρ_G; 0: none fitted
  double triangular_wave_speed_mps = 0.0;       ///< w; 0: none fitted
  double bpr_alpha = 0.0;
  double bpr_beta = 1.0;
};

struct Calibration {
  std::string source_path;    ///< the file it was read from ("" when built in code)
  std::string scenario_name;  ///< the scenario it was measured on (informational)
  std::string layout_sha256;  ///< LayoutSha256 of that scenario
  int seed = 1;               ///< the SUMO seed of the experiments
  std::vector<StationCalibration> stations;
  std::vector<TrackCalibration> tracks;
  std::vector<MergeCalibration> merges;
  std::optional<TravelTimeCalibration> travel_time;

  /// Lookups by id; nullptr when absent.
  const StationCalibration* Station(const std::string& id) const;
  const TrackCalibration* Track(const std::string& id) const;
};

/// The canonical text of what a calibration depends on (docs/calibration.md, "Layout hash"): the view, the
/// cart type and the SUMO block, every junction, every track (ends, length, speed, successors) and every
/// station (kind, attachment, stack capacity, servers, handling times), one line each in file order. Not
/// demand, fleet, windows, controller, plant, faults or the model's track capacities.
std::string LayoutText(const Scenario& scenario);
/// SHA-256 of LayoutText, 64 lower-case hex digits.
std::string LayoutSha256(const Scenario& scenario);

/// A junction where two or more links SUMO has enter: its id and the entering links (tracks in file order,
/// then, in the node view, station out-links `<station>.out` in station order). Link view: origin links
/// are bag conveyors, not SUMO edges, and do not count.
struct MergeLayout {
  std::string junction;
  std::vector<std::string> inputs;
};
std::vector<MergeLayout> MergesOf(const Scenario& scenario);
/// The tracks a calibration covers: every track SUMO has (link view: all but the origin links).
std::vector<std::string> CalibratedTracksOf(const Scenario& scenario);

/// Checks `calibration` against its bounds and against `scenario` (docs/calibration.md, "Validation
/// rules"): the hash matches, every station and covered track appears once with every figure, every merge
/// has exactly its junction's inputs. Throws core::InputError naming the calibration file, the entry, the
/// value and the rule.
void ValidateCalibration(const Calibration& calibration, const Scenario& scenario);

/// One figure a calibration measures: what the models assume (the scenario's calibration when it has one,
/// else its own parameters: u_max, x_max, l_DCV) next to what SUMO measured.
struct ModelFigure {
  std::string what;  ///< e.g. "station L1 out", "track 2-3 saturation", "merge 3 input 2-3"
  std::string unit;  ///< "carts/s", "carts", "m"
  double model = 0.0;
  double sumo = 0.0;
};
/// Every figure of `measured`, in its order (stations, tracks, merges), with `scenario`'s model value.
std::vector<ModelFigure> ModelFigures(const Scenario& scenario, const Calibration& measured);
/// The model-vs-SUMO table: per figure the model before (`before`, the scenario's own parameters), SUMO
/// (`measured`), the relative error, the model after (`after`, the calibrated scenario) and its error.
std::string ModelVsSumoTable(const Scenario& before, const Scenario& after, const Calibration& measured);

/// The calibration file's YAML text (docs/calibration.md), numbers with up to 6 significant digits.
std::string CalibrationYaml(const Calibration& calibration);

}  // namespace bagflow::network
