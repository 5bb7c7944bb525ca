// The airport generator (network/airport_generator.h, docs/generate.md): determinism, the presets' sizes read
// back from the loaded file, a small layout counted by hand, the geometry the SUMO export needs, and the
// demand against the capacity computed here from the loaded scenario, independently of the generator.
#include "network/airport_generator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"

namespace bagflow::network {
namespace {

using ::testing::HasSubstr;

AirportOptions Small() {
  AirportOptions o = PresetOptions(AirportPreset::kCustom);
  o.terminals = 1;
  o.piers = 1;
  o.checkin_per_terminal = 2;
  o.makeup_per_pier = 2;
  o.carts = 50;
  o.transfer_m = 160;
  o.sidings = false;
  return o;
}

Scenario Load(const GeneratedAirport& g) { return LoadScenarioFromString(g.yaml, g.name + ".yaml"); }

double TrackKm(const Scenario& s) {
  double m = 0.0;
  for (const Track& t : s.tracks) m += t.length_m;
  return m / 1000.0;
}

TEST(AirportGenerator, TheSameSeedGivesTheSameTextAndAnotherSeedAnother) {
  AirportOptions o = Small();
  o.terminals = 2;
  o.piers = 3;
  const std::string a = GenerateAirport(AirportPreset::kCustom, 7, o).yaml;
  EXPECT_EQ(a, GenerateAirport(AirportPreset::kCustom, 7, o).yaml);
  const std::string b = GenerateAirport(AirportPreset::kCustom, 8, o).yaml;
  EXPECT_NE(a, b);
  // The seed moves the schedule, not the layout.
  auto from = [](const std::string& t, const char* key) {
    return t.substr(t.find(key), t.find("demand:") - t.find(key));
  };
  EXPECT_EQ(from(a, "\njunctions:"), from(b, "\njunctions:"));
}

TEST(AirportGenerator, TheHeaderSaysHowTheFileWasMade) {
  const GeneratedAirport g = GenerateAirport(AirportPreset::kCustom, 3, Small());
  EXPECT_EQ(g.name, "custom-s3");
  EXPECT_THAT(g.yaml, HasSubstr("# Made by: bagflow generate --preset custom --seed 3\n"));
  EXPECT_THAT(g.yaml, HasSubstr(" terminals=1 piers=1 checkin_per_terminal=2 makeup_per_pier=2 carts=50"));
  EXPECT_THAT(g.yaml, HasSubstr(" load=0.7"));
  EXPECT_EQ(g.yaml.rfind("# ", 0), 0u);
}

// One module, one pier, two check-in and two make-up stations, 160-m chords, no sidings: by hand, rows
// x = 0…200 m (6 junctions each, 5 tracks each), chords of 2 × 80 m, a check-in and a make-up loop of
// 80 + 3 × 40 + 80 m: 24 tracks, 1 280 m, 22 junctions; the fleet 50 = 5 in the depot + 45 at check-in.
TEST(AirportGenerator, ASmallLayoutCountedByHand) {
  const Scenario s = Load(GenerateAirport(AirportPreset::kCustom, 1, Small()));
  EXPECT_EQ(s.tracks.size(), 24u);
  EXPECT_EQ(s.junctions.size(), 22u);
  EXPECT_DOUBLE_EQ(TrackKm(s), 1.28);
  EXPECT_EQ(s.StationsOfKind(StationKind::kLoading).size(), 2u);
  EXPECT_EQ(s.StationsOfKind(StationKind::kUnloading).size(), 2u);
  EXPECT_EQ(s.StationsOfKind(StationKind::kStorage).size(), 1u);
  EXPECT_EQ(s.StationsOfKind(StationKind::kDepot).size(), 1u);
  EXPECT_EQ(s.carts.fleet, 50);
  EXPECT_EQ(s.carts.initial_by_station.at("DEP1"), 5);
  EXPECT_EQ(s.carts.initial_by_station.at("T1C1"), 23);
  EXPECT_EQ(s.carts.initial_by_station.at("T1C2"), 22);
  EXPECT_DOUBLE_EQ(s.time.dt_s, 5.0);  // 40 m at 8 m/s
  EXPECT_EQ(s.demand.flights.flights.size(), 2u);
  EXPECT_EQ(s.view, View::kNode);
}

TEST(AirportGenerator, DenverHasTheSizesOfTheIssue) {
  const GeneratedAirport g =
      GenerateAirport(AirportPreset::kDenver, 1, PresetOptions(AirportPreset::kDenver));
  const Scenario s = Load(g);
  EXPECT_GE(s.carts.fleet, 4000);
  EXPECT_GE(s.tracks.size(), 400u);
  EXPECT_GE(TrackKm(s), 30.0);
  EXPECT_GE(s.StationsOfKind(StationKind::kLoading).size(), 20u);
  EXPECT_GE(s.StationsOfKind(StationKind::kUnloading).size(), 40u);
  EXPECT_GE(s.StationsOfKind(StationKind::kStorage).size(), 1u);
  EXPECT_GE(s.StationsOfKind(StationKind::kDepot).size(), 1u);
  // One flight per make-up station, every window closing within the run.
  EXPECT_EQ(s.demand.flights.flights.size(), s.StationsOfKind(StationKind::kUnloading).size());
  for (int d : s.StationsOfKind(StationKind::kUnloading)) {
    ASSERT_TRUE(s.stations[d].window.has_value()) << s.stations[d].id;
    EXPECT_LE(s.stations[d].window->close_s, s.time.duration_s) << s.stations[d].id;
  }
}

TEST(AirportGenerator, SchipholHasItsSizes) {
  const Scenario s =
      Load(GenerateAirport(AirportPreset::kSchiphol, 1, PresetOptions(AirportPreset::kSchiphol)));
  EXPECT_GE(s.carts.fleet, 1000);
  EXPECT_LE(s.carts.fleet, 1500);
  EXPECT_GE(s.tracks.size(), 150u);
  EXPECT_LE(s.tracks.size(), 250u);
  EXPECT_GE(TrackKm(s), 8.0);
  EXPECT_LE(TrackKm(s), 14.0);
  EXPECT_GE(s.StationsOfKind(StationKind::kLoading).size(), 10u);
  EXPECT_GE(s.StationsOfKind(StationKind::kUnloading).size(), 20u);
}

// The geometry the SUMO export relies on (docs/sumo-export.md, "Geometry"): every track a straight, axis-
// parallel segment whose drawn length is its length, a multiple of 40 m (whole steps: no rounding), rows of
// 40 m and connectors of 80-200 m; no two tracks overlapping; a station's junction on a straight run (one
// track in, one out, in line), so its spur points to the side, and the spur's end (10 m to the right) at
// least 10 m from every other track.
TEST(AirportGenerator, TheGeometryIsWhatSumoNeeds) {
  const Scenario s =
      Load(GenerateAirport(AirportPreset::kSchiphol, 2, PresetOptions(AirportPreset::kSchiphol)));
  const NetworkGraph g = NetworkGraph::Build(s);
  EXPECT_TRUE(g.roundings().empty() ||
              std::none_of(g.roundings().begin(), g.roundings().end(),
                           [](const Rounding& r) { return r.what.find("track") != std::string::npos; }));
  struct Segment {
    double x0, y0, x1, y1;
  };
  auto at = [&](const std::string& id) { return s.junctions[s.JunctionIndex(id)]; };
  std::vector<Segment> segments;
  for (const Track& t : s.tracks) {
    const Junction a = at(t.from), b = at(t.to);
    const double dx = *b.x_m - *a.x_m, dy = *b.y_m - *a.y_m;
    EXPECT_TRUE(dx == 0.0 || dy == 0.0) << t.id;
    EXPECT_DOUBLE_EQ(std::hypot(dx, dy), t.length_m) << t.id;
    EXPECT_EQ(std::fmod(t.length_m, 40.0), 0.0) << t.id;
    EXPECT_LE(t.length_m, 200.0) << t.id;
    segments.push_back({std::min(*a.x_m, *b.x_m), std::min(*a.y_m, *b.y_m), std::max(*a.x_m, *b.x_m),
                        std::max(*a.y_m, *b.y_m)});
  }
  for (std::size_t i = 0; i < segments.size(); ++i) {
    for (std::size_t j = i + 1; j < segments.size(); ++j) {
      const Segment& p = segments[i];
      const Segment& q = segments[j];
      const bool same_x = p.x0 == p.x1 && q.x0 == q.x1 && p.x0 == q.x0;
      const bool same_y = p.y0 == p.y1 && q.y0 == q.y1 && p.y0 == q.y0;
      const double overlap = same_x   ? std::min(p.y1, q.y1) - std::max(p.y0, q.y0)
                             : same_y ? std::min(p.x1, q.x1) - std::max(p.x0, q.x0)
                                      : 0.0;
      EXPECT_LE(overlap, 0.0) << s.tracks[i].id << " overlaps " << s.tracks[j].id;
    }
  }
  auto distance = [](const Segment& q, double x, double y) {
    return std::hypot(x - std::clamp(x, q.x0, q.x1), y - std::clamp(y, q.y0, q.y1));
  };
  for (const Station& st : s.stations) {
    std::vector<int> in, out;
    for (int t = 0; t < static_cast<int>(s.tracks.size()); ++t) {
      if (s.tracks[t].to == st.junction) in.push_back(t);
      if (s.tracks[t].from == st.junction) out.push_back(t);
    }
    ASSERT_EQ(in.size(), 1u) << st.id;
    ASSERT_EQ(out.size(), 1u) << st.id;
    const Junction j = at(st.junction), a = at(s.tracks[in[0]].from), b = at(s.tracks[out[0]].to);
    const double ux = (*b.x_m - *a.x_m), uy = (*b.y_m - *a.y_m), n = std::hypot(ux, uy);
    EXPECT_EQ(n, s.tracks[in[0]].length_m + s.tracks[out[0]].length_m) << st.id << ": not in line";
    const double sx = *j.x_m + 10.0 * uy / n, sy = *j.y_m - 10.0 * ux / n;  // turned by −90°: the right
    for (int t = 0; t < static_cast<int>(s.tracks.size()); ++t) {
      if (t == in[0] || t == out[0]) continue;
      EXPECT_GE(distance(segments[t], sx, sy), 10.0) << st.id << "'s spur near " << s.tracks[t].id;
    }
  }
}

// With an EBS in every module every bag's shortest route passes one (docs/generate.md, "Layout"): the route
// runs through a junction where an EBS attaches, so static can store an early cart there.
TEST(AirportGenerator, EveryShortestLoadedRoutePassesAnEbs) {
  const Scenario s = Load(GenerateAirport(AirportPreset::kDenver, 1, PresetOptions(AirportPreset::kDenver)));
  const NetworkGraph g = NetworkGraph::Build(s);
  std::set<std::string> ebs_junctions;
  for (int e : s.StationsOfKind(StationKind::kStorage)) ebs_junctions.insert(s.stations[e].junction);
  for (int o : s.StationsOfKind(StationKind::kLoading)) {
    for (int d : s.StationsOfKind(StationKind::kUnloading)) {
      int passed = 0;
      for (int l :
           g.ShortestRoute(g.LinkIndex(s.stations[o].id + ".out"), g.DestinationIndex(s.stations[d].id))) {
        const Link& link = g.links()[l];
        if (link.track >= 0) passed += ebs_junctions.count(s.tracks[link.track].to) > 0 ? 1 : 0;
      }
      EXPECT_EQ(passed, 1) << s.stations[o].id << " -> " << s.stations[d].id;
    }
  }
}

// The check-in rate at which the first loading station saturates: its service rate over its share of the
// manifest's bags.
double CheckinCapacity(const Scenario& s) {
  std::map<std::string, double> bags;
  for (const ManifestBag& b : s.demand.manifest) bags[b.origin] += 1.0;
  double capacity = HUGE_VAL;
  for (const auto& [id, n] : bags) {
    const Station& st = s.stations[s.StationIndex(id)];
    capacity = std::min(capacity, st.servers / st.out_time_s * s.demand.manifest.size() / n);
  }
  return capacity;
}

// The total rate at which the busiest track carries the lane flow, every bag on its shortest route and its
// cart back empty to its loading station on the shortest route.
double LoopCapacity(const Scenario& s, const NetworkGraph& g) {
  std::vector<double> carts(s.tracks.size(), 0.0);
  auto ride = [&](const std::string& from, const std::string& to) {
    for (int l : g.ShortestRoute(g.LinkIndex(from + ".out"), g.DestinationIndex(to))) {
      if (g.links()[l].track >= 0) carts[g.links()[l].track] += 1.0;
    }
  };
  for (const ManifestBag& b : s.demand.manifest) {
    ride(b.origin, b.destination);
    ride(b.destination, b.origin);
  }
  const double v = s.carts.max_speed_mps;
  const double lane = v / (s.carts.length_m + s.carts.gap_m + v * s.sumo.tau_s);
  return lane * s.demand.manifest.size() / *std::max_element(carts.begin(), carts.end());
}

// The most bags arriving within any 300 s, per second: each bag's arrival as the window's start.
double PeakBagsPerS(const Scenario& s) {
  std::vector<double> t;
  for (const ManifestBag& b : s.demand.manifest) t.push_back(b.arrival_s);
  std::sort(t.begin(), t.end());
  long best = 0;
  for (double start : t)
    best = std::max<long>(best, std::lower_bound(t.begin(), t.end(), start + 300.0) -
                                    std::lower_bound(t.begin(), t.end(), start));
  return best / 300.0;
}

TEST(AirportGenerator, ASmallSystemsCapacityIsItsCheckIn) {
  // Two check-in stations of 1 server at 5 s share the bags evenly: 2 × 0.2 = 0.4 carts/s; every cart's
  // cycle passes every track of the one loop at most once, so a track carries at most the total, and the
  // lane flow 8 / (1.3 + 0.8) is far above.
  const GeneratedAirport g = GenerateAirport(AirportPreset::kCustom, 1, Small());
  EXPECT_NEAR(g.capacity.checkin_carts_per_s, 0.4, 0.01);
  EXPECT_NEAR(g.capacity.lane_carts_per_s, 8.0 / 2.1, 1e-12);
  EXPECT_NEAR(g.capacity.loop_carts_per_s, 8.0 / 2.1, 1e-9);
  EXPECT_NEAR(g.peak_bags_per_s, 0.7 * 0.4, 0.01);
}

class AirportDemand : public ::testing::TestWithParam<std::pair<AirportPreset, double>> {};

TEST_P(AirportDemand, TheBusiestFiveMinutesAreTheLoadTimesTheCapacity) {
  const auto [preset, load] = GetParam();
  AirportOptions o = PresetOptions(preset);
  o.load = load;
  const GeneratedAirport g = GenerateAirport(preset, 4, o);
  const Scenario s = Load(g);
  const double capacity = std::min(CheckinCapacity(s), LoopCapacity(s, NetworkGraph::Build(s)));
  EXPECT_NEAR(PeakBagsPerS(s) / capacity, load, 0.01 * load);
  EXPECT_NEAR(g.capacity.carts_per_s(), capacity, 1e-9 * capacity);
  EXPECT_EQ(g.bags, static_cast<int>(s.demand.manifest.size()));
}

INSTANTIATE_TEST_SUITE_P(Presets, AirportDemand,
                         ::testing::Values(std::make_pair(AirportPreset::kSchiphol, 0.7),
                                           std::make_pair(AirportPreset::kSchiphol, 1.2),
                                           std::make_pair(AirportPreset::kDenver, 0.7)));

TEST(AirportGenerator, ALoopBoundSystemIsSizedToItsBusiestTrack) {
  // Forty check-in stations on one terminal outrun one lane (40 × 0.2 = 8 carts/s): the loop bounds.
  AirportOptions o = Small();
  o.checkin_per_terminal = 40;
  o.carts = 400;
  const GeneratedAirport g = GenerateAirport(AirportPreset::kCustom, 1, o);
  EXPECT_LT(g.capacity.loop_carts_per_s, g.capacity.checkin_carts_per_s);
  EXPECT_NEAR(g.capacity.loop_carts_per_s, 8.0 / 2.1, 1e-9);  // the up chord carries every bag
  const Scenario s = Load(g);
  EXPECT_NEAR(PeakBagsPerS(s) / LoopCapacity(s, NetworkGraph::Build(s)), 0.7, 0.007);
}

TEST(AirportGenerator, HomeShareSendsAFlightsBagsToItsOwnTerminal) {
  AirportOptions o = PresetOptions(AirportPreset::kSchiphol);
  o.home_share = 0.8;
  const Scenario s = Load(GenerateAirport(AirportPreset::kSchiphol, 1, o));
  // Pier P1 is in module 1 (terminal T1): 80 % of its flights' bags from T1's stations.
  double home = 0.0, all = 0.0;
  for (const ManifestBag& b : s.demand.manifest) {
    if (b.destination.rfind("P1M", 0) != 0) continue;
    all += 1.0;
    home += b.origin.rfind("T1C", 0) == 0 ? 1.0 : 0.0;
  }
  EXPECT_NEAR(home / all, 0.8, 0.01);
}

TEST(AirportGenerator, BadOptionsAreRefusedNamingTheParameter) {
  struct Case {
    void (*change)(AirportOptions&);
    const char* message;
  };
  const Case cases[] = {
      {[](AirportOptions& o) { o.terminals = 0; }, "terminals 0 must be an integer in [1, 20]"},
      {[](AirportOptions& o) { o.track_speed_mps = 12; }, "track_speed 12 must be a number in [5, 10]"},
      {[](AirportOptions& o) { o.load = 0; }, "load 0 must be a number in [0.01, 2]"},
      {[](AirportOptions& o) { o.transfer_m = 170; }, "transfer_m 170 must be a multiple of 40 m"},
      {[](AirportOptions& o) { o.ebs = 2; }, "ebs 2 must be at most terminals 1"},
      {[](AirportOptions& o) { o.depots = 3; }, "depots 3 must be at most terminals 1"},
      {[](AirportOptions& o) { o.carts = 1; }, "carts 1 must be at least the 2 check-in stations"},
      {[](AirportOptions& o) { o.view = View::kLink; }, "view link: the generator writes the node view only"},
  };
  for (const Case& c : cases) {
    AirportOptions o = Small();
    c.change(o);
    EXPECT_THAT(o.Validate(), HasSubstr(c.message));
    try {
      GenerateAirport(AirportPreset::kCustom, 1, o);
      ADD_FAILURE() << c.message << ": not refused";
    } catch (const core::InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("bagflow generate: ") + c.message));
    }
  }
  EXPECT_EQ(Small().Validate(), "");
  for (AirportPreset p : {AirportPreset::kSchiphol, AirportPreset::kDenver, AirportPreset::kCustom})
    EXPECT_EQ(PresetOptions(p).Validate(), "") << ToString(p);
}

TEST(AirportGenerator, EveryParameterReadsBackWhatItSets) {
  AirportOptions o;
  for (const AirportParam& p : AirportParams()) {
    if (p.choices.empty()) {
      p.set_number(o, p.max);
      EXPECT_EQ(p.get_number(o), p.max) << p.key;
      EXPECT_EQ(std::stod(p.Text(o)), p.max) << p.key;
    } else {
      for (std::string_view c : p.choices) {
        p.set_word(o, c);
        EXPECT_EQ(p.Text(o), c) << p.key;
      }
    }
    EXPECT_EQ(FindAirportParam(p.key), &p);
  }
  EXPECT_EQ(FindAirportParam("nope"), nullptr);
  for (std::string_view key : CustomRequiredParams()) EXPECT_NE(FindAirportParam(key), nullptr) << key;
}

}  // namespace
}  // namespace bagflow::network
