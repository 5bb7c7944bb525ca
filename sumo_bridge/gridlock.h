#pragma once
/// \file
/// Gridlock detection on the SUMO fleet (docs/engine.md): when no cart that has somewhere to go — on a track
/// or between tracks, i.e. not parked in a stack and not being spawned — has moved for `timeout_s`, the
/// network is in gridlock; the report says where (the track with the most halting carts). Carts holding at
/// the end of their route (waiting for SetNextTrack) count as having somewhere to go.

#include <string>

#include "sumo_bridge/fleet.h"

namespace bagflow::sumo_bridge {

struct GridlockOptions {
  double timeout_s = 60.0;        ///< docs/engine.md's default (the scenario's plant.gridlock_s)
  double moving_speed_mps = 0.1;  ///< a cart at least this fast is moving

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

struct GridlockReport {
  bool gridlock = false;
  double still_for_s = 0.0;  ///< how long no cart with somewhere to go has moved (0 while one moves)
  int stuck_carts = 0;       ///< carts with somewhere to go (all standing when still_for_s > 0)
  std::string track;         ///< the track with the most halting carts ("" when none); ties: the smallest id
  int halting_on_track = 0;
  std::string message;  ///< when gridlock: "gridlock at t = … s: …"
};

class GridlockDetector {
 public:
  /// Throws core::InputError for invalid options.
  explicit GridlockDetector(const GridlockOptions& options = {});
  /// Call after every SumoFleet::Step.
  GridlockReport Update(const SumoFleet& fleet);

 private:
  GridlockOptions options_;
  bool started_ = false;
  double last_move_s_ = 0.0;  ///< the last time some cart with somewhere to go moved (or none had any)
};

}  // namespace bagflow::sumo_bridge
