#pragma once
/// \file
/// The geometry of a generated airport (network/airport_generator.h; docs/generate.md, "Layout"): junctions
/// on a 40-m grid, tracks, stations and the fleet's places, and their YAML. Private to network/.

#include <string>
#include <vector>

#include "network/airport_generator.h"
#include "network/scenario.h"

namespace bagflow::network::airport_internal {

inline constexpr long kRowM = 40;        ///< a row track, and the grid every length is a multiple of
inline constexpr long kLoopDepthM = 80;  ///< a check-in or make-up row's distance from its main row
inline constexpr long kMaxPieceM = 200;  ///< the longest chord or siding piece

/// The carts (terminal's: docs/design.md, "terminal").
inline constexpr double kCartLengthM = 1.2;
inline constexpr double kCartGapM = 0.1;
inline constexpr double kTauS = 0.1;  ///< the SUMO block's reaction time

struct LayoutJunction {
  std::string id;
  long x_m = 0;
  long y_m = 0;
};

struct LayoutTrack {
  std::string from;
  std::string to;
  long length_m = 0;
  std::string Id() const { return from + "-" + to; }
};

struct LayoutStation {
  std::string id;
  StationKind kind = StationKind::kLoading;
  std::string junction;
  int module = -1;  ///< the terminal module it belongs to
  int pier = -1;    ///< make-up stations: index into Layout::piers
  int capacity_carts = 0;
  int initial_carts = 0;
};

struct LayoutPier {
  int module = -1;
};

struct Layout {
  std::vector<LayoutJunction> junctions;
  std::vector<LayoutTrack> tracks;
  std::vector<LayoutStation> stations;  ///< check-in, make-up, EBS, depots, in that order
  std::vector<LayoutPier> piers;

  double TotalLengthM() const;
  /// SUMO's Krauss bound v / (length + gap + v·τ) for the carts at `speed_mps`: what a lane discharges.
  static double LaneFlowCartsPerS(double speed_mps);

  std::string CartsYaml(const AirportOptions& options) const;
  std::string JunctionsYaml() const;
  std::string TracksYaml() const;
  std::string StationsYaml() const;
};

/// The width the file's wrapped lines stay within.
inline constexpr std::size_t kYamlColumns = 108;

/// `line` followed by `items` separated by ", ", wrapped before an item that would pass kYamlColumns onto a
/// new line starting with `indent`; `end` closes the last item; ends with a newline.
std::string WrappedItems(std::string line, const std::vector<std::string>& items, const std::string& indent,
                         const std::string& end);

/// The layout of valid `options` (AirportOptions::Validate).
Layout BuildLayout(const AirportOptions& options);

}  // namespace bagflow::network::airport_internal
