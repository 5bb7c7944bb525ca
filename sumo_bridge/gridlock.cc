#include "sumo_bridge/gridlock.h"

#include <map>

#include <fmt/format.h>

#include "core/error.h"

namespace bagflow::sumo_bridge {

std::string GridlockOptions::Validate() const {
  if (!(timeout_s > 0)) return fmt::format("timeout_s {} must be > 0", timeout_s);
  if (!(moving_speed_mps > 0)) return fmt::format("moving_speed_mps {} must be > 0", moving_speed_mps);
  return "";
}

GridlockDetector::GridlockDetector(const GridlockOptions& options) : options_(options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("gridlock options", problem);
  }
}

GridlockReport GridlockDetector::Update(const SumoFleet& fleet) {
  const double now_s = fleet.time_s();
  if (!started_) {
    started_ = true;
    last_move_s_ = now_s;
  }
  GridlockReport report;
  bool moving = false;
  for (int i = 0; i < fleet.size(); ++i) {
    const CartState& c = fleet.cart(i);
    if (c.place != CartPlace::kOnTrack && c.place != CartPlace::kBetween) continue;
    ++report.stuck_carts;
    if (c.speed_mps >= options_.moving_speed_mps) {
      moving = true;
      break;
    }
  }
  if (moving || report.stuck_carts == 0) {
    last_move_s_ = now_s;
    report.stuck_carts = 0;
    return report;
  }
  // Nothing moves: where do the carts stand.
  std::map<std::string, int> halting;  // sorted: ties go to the smallest id
  for (int i = 0; i < fleet.size(); ++i) {
    const CartState& c = fleet.cart(i);
    if (c.place == CartPlace::kOnTrack) ++halting[fleet.TrackId(c.track)];
  }
  report.still_for_s = now_s - last_move_s_;
  for (const auto& [track, count] : halting) {
    if (count > report.halting_on_track) report.track = track, report.halting_on_track = count;
  }
  if (report.still_for_s + 1e-9 >= options_.timeout_s) {
    report.gridlock = true;
    report.message = fmt::format(
        "gridlock at t = {:.1f} s: none of the {} carts on the network has moved for {:.1f} s; most halt on "
        "track '{}' ({} carts)",
        now_s, report.stuck_carts, report.still_for_s, report.track, report.halting_on_track);
  }
  return report;
}

}  // namespace bagflow::sumo_bridge
