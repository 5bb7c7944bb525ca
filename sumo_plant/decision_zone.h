#pragma once
/// \file
/// Where a moving cart gets its next link (docs/sumo-plant.md, "Actuation"): within what it covers
/// in a look-ahead time plus its braking distance plus a margin of the end of its link. Both plants decide
/// there; the link plant also asks whether a cart can still stop before the end (no look-ahead).

namespace bagflow::sumo_plant {

/// The zone's margin beyond the braking distance, m.
inline constexpr double kDecisionMarginM = 1.0;

/// v·t + v²/(2b) + kDecisionMarginM: the distance before a link's end within which a cart at `speed_mps`
/// (decelerating at `decel_mps2` > 0) gets its next link; `lookahead_s` is a model step Δt, or 0 for the
/// distance it needs to stop there.
inline double DecisionZoneM(double speed_mps, double decel_mps2, double lookahead_s) {
  return speed_mps * lookahead_s + speed_mps * speed_mps / (2.0 * decel_mps2) + kDecisionMarginM;
}

}  // namespace bagflow::sumo_plant
