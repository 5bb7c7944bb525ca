#include "sumo_bridge/traversal.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"

namespace bagflow::sumo_bridge {
namespace {

// ---------------------------------------------------------------------------------------------------------
// Reading traversals.csv: a column by name, and its fields.

int Column(const std::vector<std::string>& header, const std::string& name, const std::string& where) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw core::InputError(where, fmt::format("no column '{}'", name));
  return static_cast<int>(it - header.begin());
}

double ParseNumber(const std::string& field, const std::string& where, std::size_t line, const char* name) {
  try {
    std::size_t used = 0;
    const double value = std::stod(field, &used);
    if (used == field.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw core::InputError(where, fmt::format("line {}: {} '{}' is not a number", line, name, field));
}

int ParseCount(const std::string& field, const std::string& where, std::size_t line, const char* name) {
  const double value = ParseNumber(field, where, line, name);
  if (value < 0 || value != std::floor(value)) {
    throw core::InputError(where,
                           fmt::format("line {}: {} '{}' must be a whole number >= 0", line, name, field));
  }
  return static_cast<int>(value);
}

bool ParseFlag(const std::string& field, const std::string& where, std::size_t line, const char* name) {
  if (field == "0" || field == "1") return field == "1";
  throw core::InputError(where, fmt::format("line {}: {} '{}' must be 0 or 1", line, name, field));
}

// Carts on `track` after the step, and of those the halting ones.
struct LaneCount {
  int carts = 0;
  int halting = 0;
};

LaneCount CountLane(const SumoFleet& fleet, int track) {
  LaneCount lane;
  for (int i = 0; i < fleet.size(); ++i) {
    const CartState& c = fleet.cart(i);
    if (c.place != CartPlace::kOnTrack || c.track != track) continue;
    ++lane.carts;
    if (c.speed_mps < fleet.options().halting_speed_mps) ++lane.halting;
  }
  return lane;
}

}  // namespace

void TraversalRecorder::Update(const StepEvents& events, const SumoFleet& fleet) {
  if (static_cast<int>(open_.size()) < fleet.size()) open_.resize(fleet.size(), -1);
  // Exits first: a cart seen on a new track this step left its previous one in the same step.
  for (const TrackEvent& e : events.left) {
    const int cart = e.cart;
    if (cart < 0 || open_[cart] < 0) continue;  // entered before the recorder started
    Traversal& t = traversals_[open_[cart]];
    BAGFLOW_ASSERT(t.track == fleet.TrackId(e.track), "cart '{}' left track '{}' but was recorded on '{}'",
                   t.cart, fleet.TrackId(e.track), t.track);
    t.exit_s = e.time_s;
    t.to_parking = e.parking;
    open_[cart] = -1;
  }
  for (const TrackEvent& e : events.entered) {
    const int cart = e.cart;
    BAGFLOW_ASSERT(cart >= 0 && cart < fleet.size(), "entry of unknown cart {} on track '{}'", cart,
                   fleet.TrackId(e.track));
    const CartState& self = fleet.cart(cart);
    BAGFLOW_ASSERT(open_[cart] < 0, "cart '{}' entered track '{}' while still on track '{}'", self.id,
                   fleet.TrackId(e.track), traversals_[open_[cart]].track);
    const LaneCount lane = CountLane(fleet, e.track);
    Traversal t;
    t.cart = self.id;
    t.track = fleet.TrackId(e.track);
    t.entry_s = e.time_s;
    t.from_parking = e.parking;
    if (lane.carts > 0) {
      // The counts are after the step and include the entering cart itself: the others are wanted.
      const bool self_on = self.place == CartPlace::kOnTrack && self.track == e.track;
      const bool self_halting = self_on && self.speed_mps < fleet.options().halting_speed_mps;
      t.carts_on_track_at_entry = lane.carts - (self_on ? 1 : 0);
      t.halting_on_track_at_entry = lane.halting - (self_halting ? 1 : 0);
    }
    open_[cart] = static_cast<int>(traversals_.size());
    traversals_.push_back(std::move(t));
  }
  for (const TrackEvent& e : events.held) {
    const int cart = e.cart;
    if (cart >= 0 && open_[cart] >= 0 && traversals_[open_[cart]].track == fleet.TrackId(e.track))
      traversals_[open_[cart]].held = true;
  }
}

int TraversalRecorder::open_traversals() const {
  return static_cast<int>(std::count_if(open_.begin(), open_.end(), [](int i) { return i >= 0; }));
}

std::string TraversalsCsv(const std::vector<Traversal>& traversals) {
  std::string text =
      "cart,track,entry_s,exit_s,travel_s,carts_on_track,halting_on_track,from_parking,to_parking,held\n";
  for (const Traversal& t : traversals) {
    const std::optional<double> travel = t.travel_s();
    text += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", core::CsvField(t.cart), core::CsvField(t.track),
                        core::CsvNumber(t.entry_s), t.exit_s ? core::CsvNumber(*t.exit_s) : "",
                        travel ? core::CsvNumber(*travel) : "", t.carts_on_track_at_entry,
                        t.halting_on_track_at_entry, t.from_parking ? 1 : 0, t.to_parking ? 1 : 0,
                        t.held ? 1 : 0);
  }
  return text;
}

void WriteTraversalsCsv(const std::vector<Traversal>& traversals, const std::string& path) {
  core::WriteFileAtomically(path, TraversalsCsv(traversals));
}

std::vector<Traversal> ParseTraversalsCsv(const std::string& text, const std::string& where) {
  const std::vector<std::vector<std::string>> records = core::ParseCsv(text, where);
  if (records.empty()) throw core::InputError(where, "empty: no header row");
  const std::vector<std::string>& h = records.front();
  const int cart = Column(h, "cart", where), track = Column(h, "track", where);
  const int entry = Column(h, "entry_s", where), exit = Column(h, "exit_s", where);
  const int on = Column(h, "carts_on_track", where), halting = Column(h, "halting_on_track", where);
  const int from = Column(h, "from_parking", where), to = Column(h, "to_parking", where);
  const int held = Column(h, "held", where);
  std::vector<Traversal> traversals;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const std::vector<std::string>& r = records[i];
    const std::size_t line = i + 1;
    if (r.size() != h.size()) {
      throw core::InputError(where,
                             fmt::format("line {}: {} fields, the header has {}", line, r.size(), h.size()));
    }
    Traversal t;
    t.cart = r[cart];
    t.track = r[track];
    t.entry_s = ParseNumber(r[entry], where, line, "entry_s");
    if (!r[exit].empty()) t.exit_s = ParseNumber(r[exit], where, line, "exit_s");
    t.carts_on_track_at_entry = ParseCount(r[on], where, line, "carts_on_track");
    t.halting_on_track_at_entry = ParseCount(r[halting], where, line, "halting_on_track");
    t.from_parking = ParseFlag(r[from], where, line, "from_parking");
    t.to_parking = ParseFlag(r[to], where, line, "to_parking");
    t.held = ParseFlag(r[held], where, line, "held");
    traversals.push_back(std::move(t));
  }
  return traversals;
}

}  // namespace bagflow::sumo_bridge
