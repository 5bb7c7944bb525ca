#include "sumo_bridge/measurement.h"

#include <algorithm>

#include "core/error.h"

namespace bagflow::sumo_bridge {

const TrackMeasurement* Measurement::Track(const std::string& id) const {
  const auto it =
      std::find_if(tracks.begin(), tracks.end(), [&](const TrackMeasurement& t) { return t.track == id; });
  return it == tracks.end() ? nullptr : &*it;
}

const StackMeasurement* Measurement::Stack(const std::string& station) const {
  const auto it = std::find_if(stacks.begin(), stacks.end(),
                               [&](const StackMeasurement& s) { return s.station == station; });
  return it == stacks.end() ? nullptr : &*it;
}

FleetMeter::FleetMeter(const network::Scenario& scenario, const ExportResult& exported) {
  for (const ExportedEdge& e : exported.edges) {
    if (e.link >= static_cast<int>(measured_.size())) measured_.resize(e.link + 1, -1);
    measured_[e.link] = static_cast<int>(tracks_.size());
    tracks_.push_back(e.id);
  }
  for (const ExportedParkingArea& a : exported.parking_areas) {
    stacks_.push_back({a.station, scenario.stations[a.station].id, a.capacity_carts});
  }
  entered_.assign(tracks_.size(), 0);
  entered_by_tag_.assign(tracks_.size(), {});
}

int FleetMeter::Measured(int track) const {
  const int t = track >= 0 && track < static_cast<int>(measured_.size()) ? measured_[track] : -1;
  BAGFLOW_ASSERT(t >= 0, "track {}, which the export does not have", track);
  return t;
}

void FleetMeter::Record(const SumoFleet& fleet, const StepEvents& events) {
  for (const TrackEvent& e : events.entered) {
    const int t = Measured(e.track);
    ++entered_[t];
    ++entered_by_tag_[t][fleet.cart(e.cart).destination_tag];
  }
}

Measurement FleetMeter::Peek(const SumoFleet& fleet) const {
  Measurement m;
  m.time_s = fleet.time_s();
  m.window_s = m.time_s - window_start_s_;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    m.tracks.push_back({tracks_[t], 0, 0, entered_[t], {}, {}, entered_by_tag_[t]});
  }
  for (const Stack& s : stacks_) m.stacks.push_back({s.id, 0, s.capacity_carts, {}});
  const double halting_mps = fleet.options().halting_speed_mps;
  for (int i = 0; i < fleet.size(); ++i) {
    const CartState& c = fleet.cart(i);
    if (c.place == CartPlace::kPending) ++m.pending;
    if (c.place == CartPlace::kBetween) ++m.between;
    if (c.place == CartPlace::kOnTrack) {
      TrackMeasurement& track = m.tracks[Measured(c.track)];
      ++track.carts;
      ++track.carts_by_tag[c.destination_tag];
      if (c.speed_mps < halting_mps) {
        ++track.halting;
        ++track.halting_by_tag[c.destination_tag];
      }
    }
    if (c.place == CartPlace::kParked) {
      const auto it = std::find_if(stacks_.begin(), stacks_.end(),
                                   [&](const Stack& s) { return s.station == c.station; });
      BAGFLOW_ASSERT(it != stacks_.end(), "cart '{}' parked at unknown station {}", c.id, c.station);
      StackMeasurement& stack = m.stacks[it - stacks_.begin()];
      ++stack.parked;
      ++stack.parked_by_tag[c.destination_tag];
    }
  }
  return m;
}

Measurement FleetMeter::Take(const SumoFleet& fleet) {
  Measurement m = Peek(fleet);
  std::fill(entered_.begin(), entered_.end(), 0);
  for (TagCounts& counts : entered_by_tag_) counts.clear();
  window_start_s_ = m.time_s;
  return m;
}

}  // namespace bagflow::sumo_bridge
