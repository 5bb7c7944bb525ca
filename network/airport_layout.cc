#include <algorithm>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/airport_layout_internal.h"

namespace bagflow::network::airport_internal {
namespace {

using core::FormatNumber;

// Station parameters, terminal's (docs/design.md, "terminal"): check-in loads in 5 s on one server, make-up
// unloads in 4 s on two, EBS and depot store and release in 1-2 s on two.
struct StationTimes {
  const char* in_key;
  double in_s;
  const char* out_key;
  double out_s;
  int servers;
};
StationTimes TimesOf(StationKind kind) {
  switch (kind) {
    case StationKind::kLoading:
      return {"store_empty_time_s", 1, "load_time_s", 5, 1};
    case StationKind::kUnloading:
      return {"unload_time_s", 4, "release_time_s", 1, 2};
    case StationKind::kStorage:
      return {"store_time_s", 2, "release_time_s", 2, 2};
    case StationKind::kDepot:
      return {"store_time_s", 1, "release_time_s", 1, 2};
  }
  return {"", 0, "", 0, 1};
}

constexpr int kMakeupStackCarts = 60;
constexpr int kEbsCarts = 100;
constexpr double kDepotFleetShare = 0.1;  // the rest of the fleet waits at check-in

int RoundUp10(int carts) { return (carts + 9) / 10 * 10; }

// `length_m` (a multiple of kRowM) in at least `min_pieces` pieces of at most kMaxPieceM, as equal as the
// grid allows, the longer ones first.
std::vector<long> Pieces(long length_m, int min_pieces) {
  const long units = length_m / kRowM;
  const long n = std::max<long>(min_pieces, (units * kRowM + kMaxPieceM - 1) / kMaxPieceM);
  std::vector<long> pieces;
  for (long i = 0; i < n; ++i) pieces.push_back((units / n + (i < units % n ? 1 : 0)) * kRowM);
  return pieces;
}

// `count` of `modules` spread evenly: the module of the i-th is ⌊(2i + 1)·modules / (2·count)⌋.
std::vector<bool> Spread(int count, int modules) {
  std::vector<bool> chosen(modules, false);
  for (int i = 0; i < count; ++i) chosen[(2 * i + 1) * modules / (2 * count)] = true;
  return chosen;
}

class Builder {
 public:
  explicit Builder(Layout* layout) : layout_(layout) {}

  // The junction at (x, y), made with `id` when there is none yet.
  std::string At(long x, long y, const std::string& id) {
    const auto [it, inserted] = at_.emplace(std::make_pair(x, y), id);
    if (inserted) layout_->junctions.push_back({id, x, y});
    return it->second;
  }
  void Track(const std::string& from, const std::string& to, long length_m) {
    layout_->tracks.push_back({from, to, length_m});
  }
  // A straight chain from `from` to `to` (both exist) through new junctions `<prefix><i>` (i = 1, 2, …) at
  // x, the pieces' lengths along y in `direction` (+1 north, −1 south); returns every junction in order.
  std::vector<std::string> Chain(const std::string& from, const std::string& to, long x, long y0,
                                 int direction, const std::vector<long>& pieces, const std::string& prefix) {
    std::vector<std::string> ids = {from};
    long y = y0;
    for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
      y += direction * pieces[i];
      ids.push_back(At(x, y, fmt::format("{}{}", prefix, i + 1)));
    }
    ids.push_back(to);
    for (std::size_t i = 0; i < pieces.size(); ++i) Track(ids[i], ids[i + 1], pieces[i]);
    return ids;
  }
  void Station(LayoutStation station) { layout_->stations.push_back(std::move(station)); }

 private:
  Layout* layout_;
  std::map<std::pair<long, long>, std::string> at_;
};

// A passing siding beside chord junctions `chord` (as Chain returned them, `ys` their y): from junction 2 to
// junction n − 1, `offset` to the side, on the chord's own pieces, with a kRowM stub at each end. Only for
// chords of at least 4 pieces, so that it meets no row and not the chord's station at junction 1.
void Siding(Builder& b, const std::vector<std::string>& chord, const std::vector<long>& ys, long x,
            long offset, const std::string& prefix) {
  const std::size_t n = chord.size() - 1;  // pieces
  if (n < 4) return;
  std::vector<std::string> side;
  for (std::size_t i = 2; i <= n - 1; ++i)
    side.push_back(b.At(x + offset, ys[i], fmt::format("{}{}", prefix, i)));
  b.Track(chord[2], side.front(), kRowM);
  for (std::size_t i = 0; i + 1 < side.size(); ++i)
    b.Track(side[i], side[i + 1], std::abs(ys[i + 3] - ys[i + 2]));
  b.Track(side.back(), chord[n - 1], kRowM);
}

std::vector<long> Ys(long y0, int direction, const std::vector<long>& pieces) {
  std::vector<long> ys = {y0};
  for (long p : pieces) ys.push_back(ys.back() + direction * p);
  return ys;
}

std::string RowId(char row, long x) { return fmt::format("{}{}", row, x / kRowM); }

struct Module {
  long x0 = 0;  // up chord
  long xd = 0;  // down chord
  int first_pier = 0, piers = 0;
};

std::vector<Module> PlaceModules(const AirportOptions& o) {
  const long checkin_w = (o.checkin_per_terminal + 1) * kRowM, pier_w = (o.makeup_per_pier + 1) * kRowM;
  const long gap = o.sidings ? 3 * kRowM : kRowM;  // room for both chords' sidings between two modules
  std::vector<Module> modules;
  long x = 0;
  for (int k = 0; k < o.terminals; ++k) {
    Module m;
    m.x0 = x;
    m.first_pier = o.piers * k / o.terminals;
    m.piers = o.piers * (k + 1) / o.terminals - m.first_pier;
    const long inner = std::max(m.piers > 0 ? m.piers * (pier_w + kRowM) - kRowM : 0L, checkin_w);
    m.xd = x + kRowM + inner + kRowM;
    modules.push_back(m);
    x = m.xd + gap;
  }
  return modules;
}

// A terminal's check-in row below the south row, from its diverge at x_e west to its merge at x_x: stations
// at the row's inner junctions, to the right (north) of the westbound row, inside the loop.
// The fleet's check-in share is spread evenly, the first `extra` stations (in file order) taking one more.
void CheckinLoop(Builder& b, const AirportOptions& o, const Module& m, int k, int per_station, int extra) {
  const long xx = m.x0 + kRowM, xe = xx + (o.checkin_per_terminal + 1) * kRowM;
  std::vector<std::string> row;
  for (int i = 0; i <= o.checkin_per_terminal + 1; ++i)
    row.push_back(b.At(xe - i * kRowM, -kLoopDepthM, fmt::format("T{}_{}", k + 1, i)));
  b.Track(RowId('S', xe), row.front(), kLoopDepthM);
  for (std::size_t i = 0; i + 1 < row.size(); ++i) b.Track(row[i], row[i + 1], kRowM);
  b.Track(row.back(), RowId('S', xx), kLoopDepthM);
  for (int i = 1; i <= o.checkin_per_terminal; ++i) {
    const int initial = per_station + (k * o.checkin_per_terminal + i - 1 < extra ? 1 : 0);
    b.Station({fmt::format("T{}C{}", k + 1, i), StationKind::kLoading, row[i], k, -1, 0, initial});
  }
}

// A pier's make-up row above the north row, from its diverge at x_a east to its merge at x_b: stations at
// the row's inner junctions, to the right (south) of the eastbound row, inside the loop.
void MakeupLoop(Builder& b, const AirportOptions& o, long xa, int pier, int k) {
  const long xb = xa + (o.makeup_per_pier + 1) * kRowM, y = o.transfer_m + kLoopDepthM;
  std::vector<std::string> row;
  for (int i = 0; i <= o.makeup_per_pier + 1; ++i)
    row.push_back(b.At(xa + i * kRowM, y, fmt::format("P{}_{}", pier + 1, i)));
  b.Track(RowId('N', xa), row.front(), kLoopDepthM);
  for (std::size_t i = 0; i + 1 < row.size(); ++i) b.Track(row[i], row[i + 1], kRowM);
  b.Track(row.back(), RowId('N', xb), kLoopDepthM);
  for (int i = 1; i <= o.makeup_per_pier; ++i) {
    b.Station(
        {fmt::format("P{}M{}", pier + 1, i), StationKind::kUnloading, row[i], k, pier, kMakeupStackCarts, 0});
  }
}

}  // namespace

Layout BuildLayout(const AirportOptions& o) {
  Layout layout;
  Builder b(&layout);
  const std::vector<Module> modules = PlaceModules(o);
  const long east = modules.back().xd, north = o.transfer_m;
  for (long x = 0; x <= east; x += kRowM) b.At(x, 0, RowId('S', x));
  for (long x = 0; x <= east; x += kRowM) b.At(x, north, RowId('N', x));
  for (long x = east; x > 0; x -= kRowM) b.Track(RowId('S', x), RowId('S', x - kRowM), kRowM);  // westbound
  for (long x = 0; x < east; x += kRowM) b.Track(RowId('N', x), RowId('N', x + kRowM), kRowM);  // eastbound

  // The fleet: kDepotFleetShare in the depots, the rest spread over the check-in stations.
  const int checkin = o.terminals * o.checkin_per_terminal;
  const int per_depot = static_cast<int>(kDepotFleetShare * o.carts / o.depots);
  const int at_checkin = o.carts - per_depot * o.depots;
  const std::vector<bool> has_ebs = Spread(o.ebs, o.terminals), has_depot = Spread(o.depots, o.terminals);
  const std::vector<long> chord = Pieces(o.transfer_m, 2);
  std::vector<LayoutStation> ebs_and_depots;
  for (int k = 0; k < o.terminals; ++k) {
    const Module& m = modules[k];
    const auto up =
        b.Chain(RowId('S', m.x0), RowId('N', m.x0), m.x0, 0, +1, chord, fmt::format("U{}_", k + 1));
    if (o.sidings) Siding(b, up, Ys(0, +1, chord), m.x0, -kRowM, fmt::format("U{}s", k + 1));
    // Stations on chords sit at junction 1, to the right of the chord: east of an up chord, west of a down
    // one.
    if (has_ebs[k])
      ebs_and_depots.push_back(
          {fmt::format("EBS{}", k + 1), StationKind::kStorage, up[1], k, -1, kEbsCarts, 0});
    CheckinLoop(b, o, m, k, at_checkin / checkin, at_checkin % checkin);
    for (int p = 0; p < m.piers; ++p) {
      layout.piers.push_back({k});
      MakeupLoop(b, o, m.x0 + kRowM + p * ((o.makeup_per_pier + 2) * kRowM), m.first_pier + p, k);
    }
    const auto down =
        b.Chain(RowId('N', m.xd), RowId('S', m.xd), m.xd, north, -1, chord, fmt::format("D{}_", k + 1));
    if (o.sidings) Siding(b, down, Ys(north, -1, chord), m.xd, +kRowM, fmt::format("D{}s", k + 1));
    if (has_depot[k]) {
      ebs_and_depots.push_back({fmt::format("DEP{}", k + 1), StationKind::kDepot, down[1], k, -1,
                                std::max(100, RoundUp10(2 * per_depot)), per_depot});
    }
  }
  // Check-in stacks hold their share of the fleet with a quarter (at least 10 carts) to spare.
  for (LayoutStation& st : layout.stations) {
    if (st.kind == StationKind::kLoading)
      st.capacity_carts = std::max(30, RoundUp10(st.initial_carts + std::max(10, st.initial_carts / 4)));
  }
  std::stable_partition(layout.stations.begin(), layout.stations.end(),
                        [](const LayoutStation& st) { return st.kind == StationKind::kLoading; });
  for (StationKind kind : {StationKind::kStorage, StationKind::kDepot}) {
    for (const LayoutStation& st : ebs_and_depots) {
      if (st.kind == kind) layout.stations.push_back(st);
    }
  }
  return layout;
}

double Layout::TotalLengthM() const {
  double total = 0.0;
  for (const LayoutTrack& t : tracks) total += static_cast<double>(t.length_m);
  return total;
}

double Layout::LaneFlowCartsPerS(double speed_mps) {
  return speed_mps / (kCartLengthM + kCartGapM + speed_mps * kTauS);
}

std::string WrappedItems(std::string line, const std::vector<std::string>& items, const std::string& indent,
                         const std::string& end) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string item = items[i] + (i + 1 < items.size() ? "," : end);
    if (i > 0 && line.size() + 1 + item.size() > kYamlColumns) {
      out += line + "\n";
      line = indent + item;
    } else {
      line += (i > 0 ? " " : "") + item;
    }
  }
  return out + line + "\n";
}

std::string Layout::CartsYaml(const AirportOptions& o) const {
  std::vector<std::string> initial;
  for (const LayoutStation& st : stations) {
    if (st.initial_carts > 0) initial.push_back(fmt::format("{}: {}", st.id, st.initial_carts));
  }
  std::string out = fmt::format("carts:\n  fleet: {}\n", o.carts);
  out += WrappedItems("  initial: {", initial, "            ", "}");
  out += fmt::format("  length_m: {}\n  gap_m: {}\n  max_speed_mps: {}\n", FormatNumber(kCartLengthM),
                     FormatNumber(kCartGapM), FormatNumber(o.track_speed_mps));
  out += "  accel_mps2: 2.5\n  decel_mps2: 4.5\n  emergency_decel_mps2: 9\n";
  return out;
}

std::string Layout::JunctionsYaml() const {
  std::string out = "junctions:\n";
  for (const LayoutJunction& j : junctions)
    out += fmt::format("  - {{id: {}, x_m: {}, y_m: {}}}\n", j.id, j.x_m, j.y_m);
  return out;
}

std::string Layout::TracksYaml() const {
  std::string out = "tracks:\n";
  for (const LayoutTrack& t : tracks) {
    out += fmt::format("  - {{id: {}, from: {}, to: {}, length_m: {}}}\n", t.Id(), t.from, t.to, t.length_m);
  }
  return out;
}

std::string Layout::StationsYaml() const {
  std::string out = "stations:\n";
  for (const LayoutStation& st : stations) {
    const StationTimes t = TimesOf(st.kind);
    out += fmt::format(
        "  - {{id: {}, kind: {}, junction: {}, capacity_carts: {}, {}: {}, {}: {}, servers: {}}}\n", st.id,
        ToString(st.kind), st.junction, st.capacity_carts, t.in_key, FormatNumber(t.in_s), t.out_key,
        FormatNumber(t.out_s), t.servers);
  }
  return out;
}

}  // namespace bagflow::network::airport_internal
