#pragma once
/// \file
/// Per-cart track traversals for travel-time validation (docs/travel-time.md): for every cart
/// and track, the entry and exit times and the carts on / queued (halting) on the track at entry. Fed with
/// every SumoFleet::Step()'s events by the SUMO plants; in network terms, no libsumo type.

#include <optional>
#include <string>
#include <vector>

#include "sumo_bridge/fleet.h"

namespace bagflow::sumo_bridge {

/// One cart's pass over one track. A cart that re-enters its lane from a parking area (leaving a stack) or
/// leaves it by parking does not make a free traversal: `from_parking` / `to_parking` say so.
struct Traversal {
  std::string cart;
  std::string track;
  double entry_s = 0.0;               ///< SUMO time of the step the cart was first seen on the track
  std::optional<double> exit_s;       ///< SUMO time of the step it was first seen off it; nullopt: still on
  int carts_on_track_at_entry = 0;    ///< other carts on the lane when it entered (after the entry step)
  int halting_on_track_at_entry = 0;  ///< of those, halting (slower than the fleet's halting speed)
  bool from_parking = false;
  bool to_parking = false;
  /// The cart held at the end of the track (a stop commanded by SumoFleet::Hold or a hold at its route's
  /// end) in some step of the traversal: its time includes waiting for a decision, not only for traffic.
  bool held = false;

  /// exit − entry in s; nullopt while the cart is still on the track.
  std::optional<double> travel_s() const {
    return exit_s ? std::optional<double>(*exit_s - entry_s) : std::nullopt;
  }
};

class TraversalRecorder {
 public:
  /// Call after every SumoFleet::Step() with its events (and with the same fleet every time). A cart that
  /// leaves one track and enters the next in one step closes the first traversal before opening the second.
  void Update(const StepEvents& events, const SumoFleet& fleet);
  /// Every traversal seen, in order of entry (ties: fleet order, cart0 first).
  const std::vector<Traversal>& traversals() const { return traversals_; }
  /// Entry events seen (each opened one traversal).
  int entries_seen() const { return static_cast<int>(traversals_.size()); }
  /// Traversals still open (carts on a track now).
  int open_traversals() const;

 private:
  std::vector<Traversal> traversals_;
  std::vector<int> open_;  ///< per cart index: its open traversal, or -1
};

/// traversals.csv (docs/outputs.md): cart,track,entry_s,exit_s,travel_s,carts_on_track,halting_on_track,
/// from_parking,to_parking,held — times in s (exit_s and travel_s empty while open), flags 0/1, numbers as
/// bagflow's CSV files write them. Throws core::RuntimeError when it cannot be written.
void WriteTraversalsCsv(const std::vector<Traversal>& traversals, const std::string& path);
/// The text of traversals.csv (header row, then one row per traversal).
std::string TraversalsCsv(const std::vector<Traversal>& traversals);
/// Parses the text of a traversals.csv (columns looked up by name; travel_s is not read, it is exit − entry).
/// Throws core::InputError naming `where` and the line for a missing column, a bad number or flag.
std::vector<Traversal> ParseTraversalsCsv(const std::string& text, const std::string& where);

}  // namespace bagflow::sumo_bridge
