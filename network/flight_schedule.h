#pragma once
/// \file
/// A departure schedule (FlightSchedule, network/scenario.h) turned into make-up windows and a bag manifest
/// (docs/scenario-format.md,
/// "`demand.flights`"). Pure functions on plain data: bag i of a flight of n bags arrives at the quantile
/// (i + ½) / n of the flight's check-in curve, and takes the loading station a smooth weighted round robin of
/// the shares picks; the one random function, DrawScheduleBags, is the seeded draw the SUMO plant releases
/// under `demand.poisson`. A scenario section (`demand.flights`) and the airport generator both build on it.

#include <cstdint>
#include <string>
#include <vector>

#include "network/scenario.h"

namespace bagflow::network {

/// Most bags a departure schedule draws (docs/scenario-format.md, "Bounds"): every bag is a manifest record.
inline constexpr double kMaxScheduleBags = 1e7;

/// A flight's make-up window: [departure − open_before, departure − close_before), its opening clamped to
/// t = 0 (a make-up that opened before the run is open from its start).
TimeWindow MakeupWindow(const Flight& flight, const MakeupRules& rules);

/// The quantile p ∈ [0, 1] of the triangular distribution on [lo, hi] with mode `mode` (lo ≤ mode ≤ hi,
/// lo < hi): lo + √(p (hi − lo)(mode − lo)) below the mode's mass (mode − lo) / (hi − lo), else
/// hi − √((1 − p)(hi − lo)(hi − mode)).
double TriangularQuantile(double p, double lo, double mode, double hi);

/// The index into `weights` each of `n` items takes, by smooth weighted round robin: before each item every
/// entry gains its weight over the sum, the largest credit takes the item (ties: the first) and loses 1.
/// Every prefix of the result is within one item of its exact shares. Precondition: the weights are ≥ 0 with
/// a positive sum.
std::vector<int> SmoothRoundRobin(const std::vector<double>& weights, int n);

/// A flight's bags: bag i (0-based) with id "<flight>-<i + 1>" arrives at departure − close_before plus the
/// triangular quantile (i + ½) / n, clamped to t = 0 (bags checked in before the run wait at their loading
/// station when it starts), at the loading station the round robin of the flight's shares picks; its
/// destination is the flight's station. In arrival order.
std::vector<ManifestBag> FlightBags(const Flight& flight, const CheckinRules& rules);

/// Every flight's bags (FlightBags), in arrival order (ties: the flights' order).
std::vector<ManifestBag> ScheduleBags(const FlightSchedule& schedule);

/// A seeded draw of the schedule's bags, which the SUMO plant releases instead of ScheduleBags' under
/// `demand.poisson: true` (docs/scenario-format.md, "`demand.flights`"): per flight a Poisson number of bags
/// with mean its `bags`, each at an independent draw of the check-in curve (clamped to t = 0) and at a
/// loading station drawn with the shares' probabilities; ids "<flight>-<i + 1>" in arrival order within the
/// flight, all bags in arrival order (ties: the flights' order). The same seed gives the same bags.
std::vector<ManifestBag> DrawScheduleBags(const FlightSchedule& schedule, std::uint64_t seed);

/// The rule a schedule breaks on its own (not against a scenario), "" when none: offsets within their
/// bounds, check-in open > peak ≥ … ≥ close, make-up open > close, check-in closing before the make-up
/// closes, flight ids unique and each flight's departure, bag count and weights within their bounds with a
/// positive sum. The message names the entry and the value ("checkin: peak_before_s 3000 s must be within
/// [close_before_s 600 s, open_before_s 2400 s]").
std::string CheckSchedule(const FlightSchedule& schedule);

}  // namespace bagflow::network
