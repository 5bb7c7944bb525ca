// The travel-time study's pieces (studies/travel_time.h) on hand-made data: the thesis' k_l, the error
// statistics, the occupancy bins, the analysis of a small traversals table, the stress ramp and reading
// traversals.csv as the SUMO bridge writes it; one short SUMO run end to end (ch2, a 20 s ramp).

#include "studies/travel_time.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/traversal.h"
#include "tests/common/test_util.h"

namespace bagflow::studies {
namespace {

using ::testing::HasSubstr;

network::Scenario Ch2() { return network::LoadScenario(test::ScenarioPath("ch2-integrated")); }

// ch2: carts 1.5 m + 0.1 m gap (l_DCV = 1.6 m), v = 10 m/s, Δt = 0.5 s (v·Δt = 5 m), u_max = 6 carts/s.
TEST(TravelTimeModels, ThesisStepsByHandOnCh2) {
  const network::Scenario s = Ch2();
  const TrackPhysics t23 = PhysicsOf(s, s.TrackIndex("2-3"));  // 15 m
  EXPECT_DOUBLE_EQ(t23.length_m, 15.0);
  EXPECT_DOUBLE_EQ(t23.space_m, 1.6);
  EXPECT_EQ(ThesisTravelSteps(t23, 0), 3);                     // 15 / 5 = 3 exactly
  EXPECT_EQ(ThesisTravelSteps(t23, 2), 3);                     // (15 − 3.2) / 5 = 2.36
  EXPECT_EQ(ThesisTravelSteps(t23, 4), 2);                     // (15 − 6.4) / 5 = 1.72
  EXPECT_EQ(ThesisTravelSteps(t23, 9), 1);                     // (15 − 14.4) / 5 = 0.12
  EXPECT_EQ(ThesisTravelSteps(t23, 12), 1);                    // the queue fills the track: at least 1
  const TrackPhysics t46 = PhysicsOf(s, s.TrackIndex("4-6"));  // 10 m
  EXPECT_EQ(ThesisTravelSteps(t46, 0), 2);
  EXPECT_EQ(ThesisTravelSteps(t46, 3), 2);  // (10 − 4.8) / 5 = 1.04
  EXPECT_EQ(ThesisTravelSteps(t46, 5), 1);  // (10 − 8) / 5 = 0.4

  EXPECT_DOUBLE_EQ(PredictTravelS(TravelTimeModel::kFreeFlow, t23, 4), 1.5);
  EXPECT_DOUBLE_EQ(PredictTravelS(TravelTimeModel::kThesis, t23, 4), 1.0);
  EXPECT_DOUBLE_EQ(PredictTravelS(TravelTimeModel::kThesisDischarge, t23, 4), 1.0 + 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(PredictTravelS(TravelTimeModel::kThesisDischarge, t23, 0), 1.5);
}

TEST(TravelTimeModels, ThesisStepsSnapAsSpecSection3) {
  // ch3's 40 m at √2 m/s with Δt = √2 s: 20 steps, not 21, although 40 / 2.0000000 is not exact in doubles.
  TrackPhysics t;
  t.length_m = 40.0;
  t.speed_mps = 1.41421356;
  t.dt_s = 1.41421356;
  t.space_m = 1.6;
  t.discharge_carts_per_s = 4.0;
  EXPECT_EQ(ThesisTravelSteps(t, 0), 20);
  EXPECT_EQ(ThesisTravelSteps(t, 5), 16);  // (40 − 8) / 1.99999999… = 16.00000005: snaps to 16, not 17
}

TEST(TravelTimeModels, DischargeRateFitByHand) {
  const network::Scenario s = Ch2();
  // On 2-3 (k_l·Δt = 1.5 s for 1–2 halting, 1.0 s for 4): rests t − k_l·Δt of 1.5 (x = 1), 2.5 (x = 2) and
  // 3.0 (x = 4): c = (1.5 + 5 + 12) / (1 + 4 + 16) = 18.5 / 21, μ̂ = 21 / 18.5 carts/s.
  auto sample = [](int halting, double travel_s) {
    TraversalSample t;
    t.track = "2-3";
    t.travel_s = travel_s;
    t.carts_on_track = halting;
    t.halting_on_track = halting;
    return t;
  };
  std::vector<TraversalSample> samples = {sample(1, 3.0), sample(2, 4.0), sample(4, 4.0), sample(0, 9.0)};
  EXPECT_DOUBLE_EQ(FitDischargeRate(s, samples), 21.0 / 18.5);
  samples.push_back(sample(3, 9.0));
  samples.back().to_parking = true;  // left out of the fit
  EXPECT_DOUBLE_EQ(FitDischargeRate(s, samples), 21.0 / 18.5);
  EXPECT_EQ(FitDischargeRate(s, {sample(0, 2.0)}), 0.0);  // no queue met
  TrackPhysics t23 = PhysicsOf(s, s.TrackIndex("2-3"));
  EXPECT_DOUBLE_EQ(PredictTravelS(TravelTimeModel::kThesisFitted, t23, 4), 1.0);  // none fitted: the thesis
  t23.fitted_discharge_carts_per_s = 0.5;
  EXPECT_DOUBLE_EQ(PredictTravelS(TravelTimeModel::kThesisFitted, t23, 4), 1.0 + 8.0);
}

TEST(TravelTimeErrors, MaeRmseAndBiasByHand) {
  // errors (predicted − measured): +1, −2, +4 → MAE 7/3, bias 1, RMSE √(21/3) = √7.
  const ErrorStats e = ComputeErrors({1.0, 4.0, 2.0}, {2.0, 2.0, 6.0});
  EXPECT_EQ(e.count, 3);
  EXPECT_DOUBLE_EQ(e.measured_mean_s, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.predicted_mean_s, 10.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.mae_s, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.bias_s, 1.0);
  EXPECT_DOUBLE_EQ(e.rmse_s, std::sqrt(7.0));
  const ErrorStats none = ComputeErrors({}, {});
  EXPECT_EQ(none.count, 0);
  EXPECT_EQ(none.rmse_s, 0.0);
}

TEST(TravelTimeErrors, OccupancyAndBins) {
  const network::Scenario s = Ch2();
  const TrackPhysics t23 = PhysicsOf(s, s.TrackIndex("2-3"));
  EXPECT_DOUBLE_EQ(Occupancy(t23, 0), 0.0);
  EXPECT_DOUBLE_EQ(Occupancy(t23, 5), 8.0 / 15.0);
  EXPECT_DOUBLE_EQ(Occupancy(t23, 20), 1.0);  // clamped
  EXPECT_EQ(OccupancyBin(0.0, 5), 0);
  EXPECT_EQ(OccupancyBin(0.1999, 5), 0);
  EXPECT_EQ(OccupancyBin(0.2, 5), 1);
  EXPECT_EQ(OccupancyBin(8.0 / 15.0, 5), 2);
  EXPECT_EQ(OccupancyBin(1.0, 5), 4);  // the last bin is closed
  EXPECT_EQ(OccupancyBin(0.7, 1), 0);
}

// The row of `group`, `track`, `bin` and `model`; fails the test when absent.
const TravelTimeRow& Row(const TravelTimeAnalysis& a, const std::string& group, const std::string& track,
                         int bin, TravelTimeModel model) {
  for (const TravelTimeRow& r : a.rows) {
    if (r.group == group && r.track == track && r.bin == bin && r.model == model) return r;
  }
  ADD_FAILURE() << "no row " << group << "/" << track << "/" << bin << "/" << ToString(model);
  static const TravelTimeRow none;
  return none;
}

std::vector<TraversalSample> HandMadeSamples() {
  auto sample = [](std::string track, std::optional<double> travel_s, int on, int halting) {
    TraversalSample t;
    t.cart = "cart0";
    t.track = std::move(track);
    t.travel_s = travel_s;
    t.carts_on_track = on;
    t.halting_on_track = halting;
    return t;
  };
  std::vector<TraversalSample> samples = {
      sample("2-3", 1.6, 0, 0),           // occupancy 0, bin 0; every model 1.5 s: error −0.1
      sample("2-3", 2.0, 1, 0),           // occupancy 0.107, bin 0; 1.5 s: −0.5
      sample("2-3", 5.0, 5, 4),           // occupancy 0.533, bin 2; free 1.5, thesis 1.0, discharge 1.0 + 4/6
      sample("4-6", 1.2, 0, 0),           // occupancy 0, bin 0; 1.0 s: −0.2
      sample("L1.in", 0.9, 0, 0),         // a station spur: no scenario track
      sample("3-4", std::nullopt, 2, 1),  // still on the track: censored
      sample("3-4", 3.0, 0, 0),           // from parking: reported apart
  };
  samples.back().from_parking = true;
  samples[2].held = true;
  return samples;
}

TEST(TravelTimeAnalysis, BinsAndErrorsByHand) {
  const network::Scenario s = Ch2();
  const TravelTimeAnalysis a = AnalyseTraversals(s, HandMadeSamples(), 5);
  EXPECT_EQ(a.traversals, 7);
  EXPECT_EQ(a.network, 4);
  EXPECT_EQ(a.parking, 1);
  EXPECT_EQ(a.censored, 1);
  EXPECT_EQ(a.off_tracks, 1);
  EXPECT_EQ(a.points.size(), 4u);
  // network: bins 0 and 2, all, tracks 2-3 and 4-6; parking: bin 0, all, track 3-4; seven models each;
  // then the track classes by bin, which hold every used traversal once.
  const auto not_class = std::count_if(a.rows.begin(), a.rows.end(),
                                       [](const TravelTimeRow& r) { return r.track_class.empty(); });
  EXPECT_EQ(not_class, (5 + 3) * kTravelTimeModelCount);
  int in_classes[2] = {0, 0};
  for (const TravelTimeRow& r : a.rows) {
    if (!r.track_class.empty() && r.model == TravelTimeModel::kFreeFlow) {
      in_classes[r.group == "parking" ? 1 : 0] += r.errors.count;
    }
  }
  EXPECT_EQ(in_classes[0], a.network);
  EXPECT_EQ(in_classes[1], a.parking);
  // One cart met a queue: 4 halting, 5.0 s measured, k_l·Δt = 1.0 s → 4 s for 4 carts, μ̂ = 1 cart/s.
  EXPECT_DOUBLE_EQ(a.fitted_discharge_carts_per_s, 1.0);
  EXPECT_DOUBLE_EQ(a.u_max_carts_per_s, 6.0);
  EXPECT_NEAR(Row(a, "network", "", 2, TravelTimeModel::kThesisFitted).errors.rmse_s, 0.0, 1e-12);

  const TravelTimeRow& free0 = Row(a, "network", "", 0, TravelTimeModel::kFreeFlow);
  EXPECT_EQ(free0.errors.count, 3);
  EXPECT_DOUBLE_EQ(free0.errors.measured_mean_s, (1.6 + 2.0 + 1.2) / 3.0);
  EXPECT_NEAR(free0.errors.bias_s, -0.8 / 3.0, 1e-12);
  EXPECT_NEAR(free0.errors.mae_s, 0.8 / 3.0, 1e-12);
  EXPECT_NEAR(free0.errors.rmse_s, std::sqrt((0.01 + 0.25 + 0.04) / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(free0.occupancy_hi, 0.2);
  EXPECT_DOUBLE_EQ(free0.density_hi_per_m, 0.2 / 1.6);
  EXPECT_EQ(free0.held, 0);

  const TravelTimeRow& thesis2 = Row(a, "network", "", 2, TravelTimeModel::kThesis);
  EXPECT_EQ(thesis2.errors.count, 1);
  EXPECT_EQ(thesis2.held, 1);
  EXPECT_NEAR(thesis2.errors.bias_s, -4.0, 1e-12);
  EXPECT_NEAR(thesis2.errors.rmse_s, 4.0, 1e-12);
  const TravelTimeRow& discharge2 = Row(a, "network", "", 2, TravelTimeModel::kThesisDischarge);
  EXPECT_NEAR(discharge2.errors.bias_s, 1.0 + 4.0 / 6.0 - 5.0, 1e-12);

  const TravelTimeRow& thesis_all = Row(a, "network", "", -1, TravelTimeModel::kThesis);
  EXPECT_EQ(thesis_all.errors.count, 4);
  EXPECT_NEAR(thesis_all.errors.bias_s, (-0.1 - 0.5 - 4.0 - 0.2) / 4.0, 1e-12);
  EXPECT_NEAR(thesis_all.errors.rmse_s, std::sqrt((0.01 + 0.25 + 16.0 + 0.04) / 4.0), 1e-12);
  const TravelTimeRow& track46 = Row(a, "network", "4-6", -1, TravelTimeModel::kFreeFlow);
  EXPECT_EQ(track46.errors.count, 1);
  EXPECT_NEAR(track46.errors.bias_s, -0.2, 1e-12);

  const TravelTimeRow& parking = Row(a, "parking", "", -1, TravelTimeModel::kFreeFlow);
  EXPECT_EQ(parking.errors.count, 1);
  EXPECT_NEAR(parking.errors.bias_s, 1.5 - 3.0, 1e-12);

  const std::string csv = TravelTimeCsv(a);
  EXPECT_THAT(csv, ::testing::StartsWith("group,track,bin,occupancy_lo,occupancy_hi,density_lo_per_m,"
                                         "density_hi_per_m,traversals,held,model,measured_mean_s,"
                                         "predicted_mean_s,mae_s,rmse_s,bias_s,track_class\n"));
  EXPECT_THAT(csv, HasSubstr("\nnetwork,,2,0.4,0.6,0.25,0.375,1,1,thesis,5,1,4,4,-4,\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<long>(a.rows.size()));
  const std::string table = TravelTimeTable(a, "hand-made");
  EXPECT_THAT(table, HasSubstr("7 traversals: 4 on network tracks, 1 from/to parking"));
  EXPECT_THAT(table, HasSubstr("[0.40, 0.60)"));
}

TEST(TravelTimeStress, RampsEveryPairAndWidensTheWindows) {
  const network::Scenario s = Ch2();
  StressRamp ramp;  // over the scenario's 75 s, to 2 × each pair's rate, 10 pieces
  const network::Scenario stress = StressScenario(s, ramp);
  EXPECT_EQ(stress.name, "ch2-integrated-stress");
  EXPECT_DOUBLE_EQ(stress.time.duration_s, 75.0);
  ASSERT_EQ(stress.demand.nominal.size(), 4u);
  // Σ over pieces of peak·(i + 1)/10 · 7.5 s = peak · 41.25; peaks 2 × (1.0, 1.0, 0.8, 1.2).
  double bags = 0.0;
  for (const network::OdDemand& od : stress.demand.nominal) {
    ASSERT_EQ(od.segments.size(), 10u);
    EXPECT_DOUBLE_EQ(od.segments.front().start_s, 0.0);
    EXPECT_DOUBLE_EQ(od.segments.back().end_s, 75.0);
    bags += od.TotalBags();
  }
  EXPECT_NEAR(bags, 2.0 * 4.0 * 41.25, 1e-9);
  EXPECT_NEAR(stress.demand.nominal[2].segments.back().bags_per_s, 1.6, 1e-12);  // L2→U1: 2 × 0.8
  for (const network::Station& st : stress.stations) {
    if (!st.window) continue;
    EXPECT_DOUBLE_EQ(st.window->open_s, 0.0);
    EXPECT_GT(st.window->close_s, stress.time.duration_s);
  }
  EXPECT_NO_THROW(network::ValidateScenario(stress));

  ramp.ramp_s = 100.0;
  ramp.hold_s = 50.0;
  const network::Scenario held = StressScenario(s, ramp);
  EXPECT_DOUBLE_EQ(held.time.duration_s, 150.0);
  EXPECT_EQ(held.demand.nominal.front().segments.size(), 11u);
  EXPECT_DOUBLE_EQ(held.demand.nominal.front().segments.back().bags_per_s, 2.0);

  ramp.peak_factor = 0.0;
  EXPECT_THAT(ramp.Validate(), HasSubstr("peak_factor 0 must be > 0"));
  EXPECT_THROW(StressScenario(s, ramp), core::InputError);
  network::Scenario no_demand = s;
  no_demand.demand.nominal.clear();
  try {
    StressScenario(no_demand, StressRamp{});
    ADD_FAILURE() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no demand rates to ramp up"));
  }
}

TEST(TravelTimeCsvIo, ReadsWhatTheBridgeWrites) {
  sumo_bridge::Traversal done;
  done.cart = "cart3";
  done.track = "2-3";
  done.entry_s = 100.5;
  done.exit_s = 102.25;
  done.carts_on_track_at_entry = 4;
  done.halting_on_track_at_entry = 2;
  done.held = true;
  sumo_bridge::Traversal open;
  open.cart = "cart4";
  open.track = "3-4";
  open.entry_s = 103.0;
  open.from_parking = true;
  const std::vector<TraversalSample> read =
      ParseTraversalsCsv(sumo_bridge::TraversalsCsv({done, open}), "traversals.csv");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].cart, "cart3");
  EXPECT_EQ(read[0].track, "2-3");
  EXPECT_DOUBLE_EQ(read[0].entry_s, 100.5);
  ASSERT_TRUE(read[0].travel_s.has_value());
  EXPECT_DOUBLE_EQ(*read[0].travel_s, 1.75);
  EXPECT_EQ(read[0].carts_on_track, 4);
  EXPECT_EQ(read[0].halting_on_track, 2);
  EXPECT_TRUE(read[0].held);
  EXPECT_FALSE(read[0].from_parking);
  EXPECT_FALSE(read[1].travel_s.has_value());
  EXPECT_TRUE(read[1].from_parking);

  try {
    ParseTraversalsCsv("cart,track\ncart0,2-3\n", "t.csv");
    ADD_FAILURE() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t.csv: no column 'entry_s'"));
  }
  const std::string header =
      "cart,track,entry_s,exit_s,travel_s,carts_on_track,halting_on_track,from_parking,to_parking,held\n";
  try {
    ParseTraversalsCsv(header + "cart0,2-3,1,x,1,0,0,0,0,0\n", "t.csv");
    ADD_FAILURE() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t.csv: line 2: exit_s 'x' is not a number"));
  }
  EXPECT_THROW(ParseTraversalsCsv(header + "cart0,2-3,1,2,1,0,0,2,0,0\n", "t.csv"), core::InputError);
}

TEST(TravelTimeRequest, DefaultsValidateAndBadValuesAreNamed) {
  TravelTimeRequest request;
  EXPECT_EQ(request.Validate(), "");
  EXPECT_EQ(request.controller, "static");
  request.bins = 0;
  EXPECT_THAT(request.Validate(), HasSubstr("--bins 0 must be in [1, 100]"));
  request.bins = 5;
  request.ramp.ramp_s = -1.0;
  EXPECT_THAT(request.Validate(), HasSubstr("ramp_s -1 must be >= 0"));
  EXPECT_THROW(RunTravelTimeStudy(Ch2(), request), core::InputError);
}

// End to end on ch2: a 20 s ramp on the SUMO plant writes traversals.csv in the run and travel_time.csv
// next to it; every used traversal is on a scenario track and the rows' counts add up.
TEST(TravelTimeStudy, Ch2ShortRampEndToEnd) {
  TravelTimeRequest request;
  request.out_dir = test::FreshTempDir();
  request.experiment = "ramp";
  request.ramp.ramp_s = 20.0;
  request.plots = false;
  const TravelTimeResult r = RunTravelTimeStudy(Ch2(), request);
  EXPECT_EQ(r.run_dir, request.out_dir + "/run");
  EXPECT_FALSE(test::ReadFile(r.run_dir + "/traversals.csv").empty());
  ASSERT_EQ(r.files.size(), 2u);  // travel_time.csv, travel_time_fit.yaml
  EXPECT_EQ(test::ReadFile(r.files.front()), TravelTimeCsv(r.analysis));
  const TravelTimeAnalysis& a = r.analysis;
  EXPECT_GT(a.network, 10);
  EXPECT_EQ(a.network + a.parking + a.censored + a.off_tracks, a.traversals);
  int in_bins = 0;
  for (const TravelTimeRow& row : a.rows) {
    if (row.group == "network" && row.track.empty() && row.track_class.empty() && row.bin >= 0 &&
        row.model == TravelTimeModel::kFreeFlow)
      in_bins += row.errors.count;
  }
  EXPECT_EQ(in_bins, a.network);
  EXPECT_THAT(r.table, HasSubstr("ch2-integrated on SUMO, static controller"));
}

network::Scenario Ch4() { return network::LoadScenario(test::ScenarioPath("ch4-robust")); }

// ch4-robust: tracks 6 and 17 end where the unloading stations' tracks 18 and 23 begin.
TEST(TravelTimeJam, SlowsTheBottlenecksHoldsTheJamAndAsksForDetectors) {
  const network::Scenario base = Ch4();
  const std::vector<int> bottlenecks = BottleneckTracks(base);
  ASSERT_EQ(bottlenecks.size(), 2u);
  EXPECT_EQ(base.tracks[bottlenecks[0]].id, "6");
  EXPECT_EQ(base.tracks[bottlenecks[1]].id, "17");
  JamExperiment jam;
  EXPECT_EQ(jam.Validate(), "");
  jam.bottleneck_speed_mps = 0.5;
  const network::Scenario s = JamScenario(base, jam);
  EXPECT_EQ(s.name, "ch4-robust-jam");
  EXPECT_DOUBLE_EQ(s.TrackSpeedMps(s.tracks[s.TrackIndex("6")]), 0.5);
  EXPECT_DOUBLE_EQ(s.TrackSpeedMps(s.tracks[s.TrackIndex("5")]), 8.0);
  EXPECT_EQ(s.plant.gridlock_s, 0.0);
  EXPECT_THAT(s.sumo.outputs, ::testing::Contains("detectors"));
  EXPECT_DOUBLE_EQ(s.time.duration_s, 1200.0 + 3600.0);
  jam.bottleneck_speed_mps = 0.0;
  EXPECT_THAT(jam.Validate(), HasSubstr("bottleneck speed 0 m/s must be > 0"));
}

TEST(TravelTimeJam, TrackClassesAndHalves) {
  const network::Scenario s = Ch4();
  EXPECT_EQ(TrackClass(s, s.TrackIndex("5")), "64m_8mps_merge");    // 21 also ends at J6
  EXPECT_EQ(TrackClass(s, s.TrackIndex("3")), "64m_8mps_nomerge");  // alone at J4
  const std::vector<int> half = TrackHalves(s);
  ASSERT_EQ(half.size(), s.tracks.size());
  // Within a class the halves alternate, so they differ in size by at most one per class.
  int count[2] = {0, 0};
  for (std::size_t t = 0; t < s.tracks.size(); ++t) {
    if (TrackClass(s, t) == "64m_8mps_nomerge") ++count[half[t]];
  }
  EXPECT_LE(std::abs(count[0] - count[1]), 1);
  EXPECT_GT(count[1], 0);
}

// Out of sample: each half is predicted with the fit on the other; the fits file names every parameter.
TEST(TravelTimeJam, OutOfSampleFitsAndTheFitFile) {
  const network::Scenario s = Ch2();
  std::vector<TraversalSample> samples = HandMadeSamples();
  std::vector<int> half(samples.size(), 0);
  half.back() = 1;
  const TravelTimeAnalysis a = AnalyseTraversals(s, samples, 5, &half);
  EXPECT_TRUE(a.out_of_sample);
  EXPECT_EQ(a.fit_half[0].traversals + a.fit_half[1].traversals, a.fit_all.traversals);
  const std::string yaml = TravelTimeFitYaml(s, a, "jam");
  for (const char* key : {"scenario: ch2-integrated", "experiment: jam", "jam_density_per_m: 0.625", "all:",
                          "half_0:", "half_1:", "discharge_carts_per_s:", "greenshields_jam_density_per_m:",
                          "triangular_wave_speed_mps:", "bpr_alpha:", "bpr_beta:"}) {
    EXPECT_THAT(yaml, HasSubstr(key));
  }
}

// End to end on ch4-robust: a short jam (200 s ramp, 100 s hold) on SUMO writes the tables, the fits and
// SUMO's fundamental diagram; the detectors see every track.
TEST(TravelTimeStudy, Ch4ShortJamEndToEnd) {
  TravelTimeRequest request;
  request.out_dir = test::FreshTempDir();
  request.jam.ramp.ramp_s = 200.0;
  request.jam.ramp.hold_s = 100.0;
  request.plots = false;
  const TravelTimeResult r = RunTravelTimeStudy(Ch4(), request);
  ASSERT_EQ(r.files.size(), 3u);
  EXPECT_EQ(test::ReadFile(r.files[0]), TravelTimeCsv(r.analysis));
  EXPECT_THAT(test::ReadFile(r.files[1]), HasSubstr("experiment: jam"));
  const std::string fd = test::ReadFile(r.files[2]);
  EXPECT_THAT(fd, ::testing::StartsWith("track,begin_s,end_s,density_per_m,flow_carts_per_s,speed_mps\n"));
  EXPECT_THAT(fd, HasSubstr("\n6,0,60,"));
  EXPECT_TRUE(r.analysis.out_of_sample);
  EXPECT_GT(r.analysis.network, 100);
  EXPECT_THAT(r.table, HasSubstr("bottleneck tracks at 0.3 m/s"));
  EXPECT_THAT(r.table, HasSubstr("greenshields"));
}

}  // namespace
}  // namespace bagflow::studies
