#include "network/flight_schedule.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/steps.h"
#include "network/scenario_bounds.h"

namespace bagflow::network {
namespace {

using core::FormatNumber;

// "entry value unit rule", or "" when the value is within its bound.
std::string OutOfBound(double value, const char* bound, const std::string& entry) {
  const Bound& b = BoundOf(bound);
  const std::string rule = CheckBound(value, b);
  if (rule.empty()) return "";
  return fmt::format("{} {}{}{} {}", entry, FormatNumber(value), *b.unit != '\0' ? " " : "", b.unit, rule);
}

std::string CheckShares(const std::vector<std::pair<std::string, double>>& shares, const std::string& entry) {
  if (shares.empty()) return entry + ": is required: the loading stations' weights, at least one > 0";
  double sum = 0.0;
  for (const auto& [station, weight] : shares) {
    if (std::string rule = OutOfBound(weight, "demand.flights.share",
                                      fmt::format("{}: '{}'", entry, core::Shortened(station)));
        !rule.empty()) {
      return rule;
    }
    sum += weight;
  }
  if (!(sum > 0.0)) return entry + ": every weight is 0; at least one must be > 0";
  return "";
}

std::string CheckRules(const FlightSchedule& schedule) {
  const MakeupRules& m = schedule.makeup;
  const CheckinRules& c = schedule.checkin;
  const std::vector<std::pair<double, std::string>> offsets = {{m.open_before_s, "makeup: open_before_s"},
                                                               {m.close_before_s, "makeup: close_before_s"},
                                                               {c.open_before_s, "checkin: open_before_s"},
                                                               {c.peak_before_s, "checkin: peak_before_s"},
                                                               {c.close_before_s, "checkin: close_before_s"}};
  for (const auto& [value, entry] : offsets) {
    if (std::string rule = OutOfBound(value, "demand.flights.before_s", entry); !rule.empty()) return rule;
  }
  if (!(m.open_before_s > m.close_before_s)) {
    return fmt::format(
        "makeup: open_before_s {} s must be > close_before_s {} s (the window opens before it "
        "closes)",
        FormatNumber(m.open_before_s), FormatNumber(m.close_before_s));
  }
  if (!(c.open_before_s > c.close_before_s)) {
    return fmt::format(
        "checkin: open_before_s {} s must be > close_before_s {} s (check-in opens before it "
        "closes)",
        FormatNumber(c.open_before_s), FormatNumber(c.close_before_s));
  }
  if (c.peak_before_s < c.close_before_s || c.peak_before_s > c.open_before_s) {
    return fmt::format("checkin: peak_before_s {} s must be within [close_before_s {} s, open_before_s {} s]",
                       FormatNumber(c.peak_before_s), FormatNumber(c.close_before_s),
                       FormatNumber(c.open_before_s));
  }
  if (!(c.close_before_s > m.close_before_s)) {
    return fmt::format(
        "checkin: close_before_s {} s must be > makeup: close_before_s {} s (a bag checked in "
        "after the make-up closed could never be on time)",
        FormatNumber(c.close_before_s), FormatNumber(m.close_before_s));
  }
  return "";
}

std::string CheckFlight(const Flight& f, const FlightSchedule& schedule) {
  const std::string entry = fmt::format("list: flight '{}'", core::Shortened(f.id));
  if (f.id.empty() || f.id.size() > kMaxIdChars ||
      std::any_of(f.id.begin(), f.id.end(), [](char ch) { return ch == ',' || (ch >= 0 && ch < 0x20); })) {
    return fmt::format(
        "{}: a flight id is 1 to {} characters without ',' or control characters (it "
        "names its bags in bags.csv)",
        entry, kMaxIdChars);
  }
  if (std::string rule = OutOfBound(f.departure_s, "demand.flights.departure_s", entry + ": departure_s");
      !rule.empty()) {
    return rule;
  }
  if (std::string rule = OutOfBound(f.bags, "demand.flights.bags", entry + ": bags"); !rule.empty())
    return rule;
  if (f.departure_s - schedule.makeup.close_before_s <= 0.0) {
    return fmt::format("{}: departure_s {} s: its make-up closes at {} s, not after the run starts (t = 0)",
                       entry, FormatNumber(f.departure_s),
                       FormatNumber(f.departure_s - schedule.makeup.close_before_s));
  }
  if (!f.shares.empty()) return CheckShares(f.shares, entry + ": shares");
  return "";
}

}  // namespace

TimeWindow MakeupWindow(const Flight& flight, const MakeupRules& rules) {
  return {std::max(0.0, flight.departure_s - rules.open_before_s), flight.departure_s - rules.close_before_s};
}

double TriangularQuantile(double p, double lo, double mode, double hi) {
  BAGFLOW_ASSERT(lo <= mode && mode <= hi && lo < hi && p >= 0.0 && p <= 1.0,
                 "triangular quantile {} on [{}, {}] with mode {}", p, lo, hi, mode);
  const double width = hi - lo;
  if (p * width < mode - lo) return lo + std::sqrt(p * width * (mode - lo));
  return hi - std::sqrt((1.0 - p) * width * (hi - mode));
}

std::vector<int> SmoothRoundRobin(const std::vector<double>& weights, int n) {
  double sum = 0.0;
  for (double w : weights) sum += w;
  BAGFLOW_ASSERT(sum > 0.0, "round robin over weights summing to {}", sum);
  std::vector<double> credit(weights.size(), 0.0);
  std::vector<int> picks;
  picks.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < weights.size(); ++k) credit[k] += weights[k] / sum;
    const auto best = std::max_element(credit.begin(), credit.end());  // the first of equal credits
    *best -= 1.0;
    picks.push_back(static_cast<int>(best - credit.begin()));
  }
  return picks;
}

namespace {

const std::vector<std::pair<std::string, double>>& SharesOf(const Flight& flight, const CheckinRules& rules) {
  return flight.shares.empty() ? rules.shares : flight.shares;
}

std::vector<double> WeightsOf(const std::vector<std::pair<std::string, double>>& shares) {
  std::vector<double> weights;
  for (const auto& share : shares) weights.push_back(share.second);
  return weights;
}

// A flight's check-in curve: the triangular distribution on [lo, hi] with mode `mode`.
struct CheckinCurve {
  double lo, mode, hi;
  CheckinCurve(const Flight& f, const CheckinRules& rules)
      : lo(f.departure_s - rules.open_before_s),
        mode(f.departure_s - rules.peak_before_s),
        hi(f.departure_s - rules.close_before_s) {}
  double ArrivalAt(double p) const { return std::max(0.0, TriangularQuantile(p, lo, mode, hi)); }
};

void SortByArrival(std::vector<ManifestBag>* bags) {
  std::stable_sort(bags->begin(), bags->end(),
                   [](const ManifestBag& a, const ManifestBag& b) { return a.arrival_s < b.arrival_s; });
}

}  // namespace

std::vector<ManifestBag> FlightBags(const Flight& flight, const CheckinRules& rules) {
  const auto& shares = SharesOf(flight, rules);
  const std::vector<int> station = SmoothRoundRobin(WeightsOf(shares), flight.bags);
  const CheckinCurve curve(flight, rules);
  std::vector<ManifestBag> bags;
  for (int i = 0; i < flight.bags; ++i) {
    bags.push_back({fmt::format("{}-{}", flight.id, i + 1), curve.ArrivalAt((i + 0.5) / flight.bags),
                    shares[static_cast<std::size_t>(station[static_cast<std::size_t>(i)])].first,
                    flight.station});
  }
  return bags;
}

std::vector<ManifestBag> ScheduleBags(const FlightSchedule& schedule) {
  std::vector<ManifestBag> bags;
  for (const Flight& f : schedule.flights) {
    for (ManifestBag& bag : FlightBags(f, schedule.checkin)) bags.push_back(std::move(bag));
  }
  SortByArrival(&bags);
  return bags;
}

std::vector<ManifestBag> DrawScheduleBags(const FlightSchedule& schedule, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  std::vector<ManifestBag> bags;
  for (const Flight& f : schedule.flights) {
    const auto& shares = SharesOf(f, schedule.checkin);
    const std::vector<double> weights = WeightsOf(shares);
    std::discrete_distribution<std::size_t> station(weights.begin(), weights.end());
    std::uniform_real_distribution<double> quantile(0.0, 1.0);
    const CheckinCurve curve(f, schedule.checkin);
    const long n = f.bags > 0 ? std::poisson_distribution<long>(f.bags)(rng) : 0;
    std::vector<ManifestBag> flight;
    for (long i = 0; i < n; ++i) {
      const double at = curve.ArrivalAt(quantile(rng));
      flight.push_back({"", at, shares[station(rng)].first, f.station});
    }
    SortByArrival(&flight);
    for (std::size_t i = 0; i < flight.size(); ++i) {
      flight[i].id = fmt::format("{}-{}", f.id, i + 1);
      bags.push_back(std::move(flight[i]));
    }
  }
  SortByArrival(&bags);
  return bags;
}

std::string CheckSchedule(const FlightSchedule& schedule) {
  if (std::string rule = CheckRules(schedule); !rule.empty()) return rule;
  std::set<std::string> ids;
  bool every_flight_has_shares = true;
  double bags = 0.0;
  for (const Flight& f : schedule.flights) {
    if (std::string rule = CheckFlight(f, schedule); !rule.empty()) return rule;
    if (!ids.insert(f.id).second) return fmt::format("list: flight '{}' is given twice", f.id);
    every_flight_has_shares = every_flight_has_shares && !f.shares.empty();
    bags += f.bags;
  }
  if (bags > kMaxScheduleBags) {
    return fmt::format("list: the flights hold {} bags; a schedule draws at most {}",
                       static_cast<long long>(bags), static_cast<long long>(kMaxScheduleBags));
  }
  if (!schedule.checkin.shares.empty() || !every_flight_has_shares)
    return CheckShares(schedule.checkin.shares, "checkin: shares");
  return "";
}

}  // namespace bagflow::network
