#pragma once
/// \file
/// Identification experiments on SUMO (docs/calibration.md, "Experiments"): what a scenario's tracks,
/// stations and merges achieve with its cart type and SUMO options, for `bagflow calibrate`.
///
/// - **Tracks and stations**, one SUMO run on a synthetic network, one straight chain per distinct track
///   (length, speed) and per distinct station (geometry, capacity, servers, handling times):
///   - a track: feeder → track → exit; a standing queue behind a leader stopped at the track's end is
///     counted on the track's lane (capacity, jam spacing), then released; its discharge past the track's
///     end is the saturation flow;
///   - a station: feeder → station edge (its parking area, as the export writes it) → exit; carts inserted
///     back to back park one after another and are handled on `servers` servers for the in-time (the in
///     rate), then released as the SUMO plant releases them — handled for the out-time, the farthest along
///     first, at most `servers` leaving at once — and counted past the station edge's end (the out rate).
/// - **Merges**, one SUMO run each on the exported network: every input fed as fast as SUMO inserts carts,
///   all to one output; the carts each input passes into the junction per second over a window. Where one
///   of two inputs takes (nearly) everything, more runs measure the other's flow beside a major fed at a
///   few rates (the yield).
///
/// libsumo is a process-wide singleton: each run opens one SumoSession and closes it before the next (no
/// other session may be open). No libsumo type appears here.

#include <optional>
#include <string>
#include <vector>

#include "network/calibration.h"
#include "network/scenario.h"
#include "sumo_bridge/export.h"

namespace bagflow::sumo_bridge {

struct IdentificationOptions {
  std::string work_dir;         ///< the experiments' files go here (created when missing)
  std::string netconvert_path;  ///< "" = the one CMake found at build time
  std::string sumo_home = "/usr/share/sumo";
  int seed = 1;                  ///< SUMO's --seed
  int counted_carts = 30;        ///< carts a rate is measured over (fewer where a stack holds fewer)
  int skip_first = 4;            ///< carts not counted at the start of a discharge (start-up)
  double lane_width_m = 0.5;     ///< as ExportOptions::lane_width_m
  double spur_length_m = 10.0;   ///< node view: as ExportOptions::spur_length_m
  double merge_warmup_s = 20.0;  ///< merges: SUMO time before the counting window
  double merge_window_s = 60.0;  ///< merges: the counting window

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct TrackMeasurement {
  std::string track_id;
  double saturation_flow_carts_per_s = 0.0;
  int capacity_carts = 0;      ///< carts with their fronts on the lane in the jam
  double jam_spacing_m = 0.0;  ///< mean front-to-front distance in the jam
  int counted = 0;             ///< discharges the flow is measured over
};

struct StationMeasurement {
  std::string station_id;
  double in_rate_carts_per_s = 0.0;
  double out_rate_carts_per_s = 0.0;
  int counted = 0;  ///< carts each rate is measured over
};

struct MergeInputMeasurement {
  std::string link;
  double carts_per_s = 0.0;
};

struct MergeMeasurement {
  std::string junction;
  std::string output;  ///< the edge every input was routed to
  std::vector<MergeInputMeasurement> inputs;
  double capacity_carts_per_s = 0.0;  ///< the inputs' sum
  /// When one of two inputs takes ≥ 90 % at saturation: the other's yield to it, with the probes.
  std::optional<network::MergeYield> yield;
};

struct Identification {
  std::vector<TrackMeasurement> tracks;      ///< network::CalibratedTracksOf order
  std::vector<StationMeasurement> stations;  ///< scenario order
  std::vector<MergeMeasurement> merges;      ///< network::MergesOf order
};

/// Runs every experiment on `scenario` (node or link view) with `exported`'s vType and network. Throws
/// core::InputError for invalid options or the vertical view, core::RuntimeError when netconvert or SUMO
/// fails, another SumoSession is open, a queue does not form or too few carts pass to measure.
Identification Identify(const network::Scenario& scenario, const ExportResult& exported,
                        const IdentificationOptions& options);

/// The tracks and stations only (one SUMO run on the synthetic network).
Identification IdentifyTracksAndStations(const network::Scenario& scenario, const ExportResult& exported,
                                         const IdentificationOptions& options);

/// The calibration of `scenario` from `measured` (network/calibration.h): its layout hash, the seed, every
/// figure; no travel-time fit (the caller adds one).
network::Calibration CalibrationFrom(const network::Scenario& scenario, const Identification& measured,
                                     int seed);

}  // namespace bagflow::sumo_bridge
