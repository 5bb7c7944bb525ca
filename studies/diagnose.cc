#include "studies/diagnose.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "co_sim/predictions.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/gnuplot.h"

namespace bagflow::studies {
namespace {

enum Kind { kRate = 0, kCapacity = 1, kOrder = 2, kTravelTime = 3 };

// Parts this small are rounding and the LP's tolerance, not carts: they are summed but not counted as
// records.
constexpr double kNoise = 1e-9;

// Which kinds a quantity's error has (docs/diagnostics.md, "Decomposition").
struct Split {
  bool windowed = false;  // the entity's error averaged over the window is rate, the rest travel time
  bool capacity = false;  // all of it is capacity
};

Split SplitOf(const std::string& quantity) {
  if (quantity == "release") return {};
  if (quantity == "outflow" || quantity == "delivery") return {true, false};
  if (quantity == "occupancy") return {false, true};
  throw core::InputError(
      co_sim::kPredictionsFile,
      fmt::format("quantity '{}' is not one of delivery, release, outflow, occupancy", quantity));
}

// The records of one entity at one step, for one k and quantity: its per-destination rows.
struct Group {
  std::vector<int> rows;
  double predicted = 0.0, realised = 0.0;
  double error() const { return realised - predicted; }
};

}  // namespace

std::string DiagnoseOptions::Validate() const {
  if (window_steps < 0) return fmt::format("window_steps {} must be >= 0", window_steps);
  return "";
}

Diagnosis Diagnose(const std::vector<co_sim::PredictionRow>& rows, const DiagnoseOptions& options) {
  if (const std::string error = options.Validate(); !error.empty()) throw core::InputError("diagnose", error);
  Diagnosis d;
  int max_k = 1;
  for (const co_sim::PredictionRow& r : rows) max_k = std::max(max_k, r.k);
  d.window_steps = options.window_steps > 0 ? options.window_steps : max_k;

  // Groups by (k, quantity, entity) and target step.
  using SeriesKey = std::tuple<int, std::string, std::string>;
  std::map<SeriesKey, std::map<int, Group>> groups;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const co_sim::PredictionRow& r = rows[i];
    SplitOf(r.quantity);
    Group& g = groups[{r.k, r.quantity, r.entity}][r.target_step];
    g.rows.push_back(i);
    g.predicted += r.predicted;
    g.realised += r.realised;
  }

  std::map<std::tuple<int, std::string, std::string, int>, Contribution> contributions;
  std::map<std::pair<int, std::string>, QuantityTotal> totals;
  std::map<std::pair<int, int>, ErrorAtStep> over_time;
  for (const auto& [key, by_step] : groups) {
    const auto& [k, quantity, entity] = key;
    const Split split = SplitOf(quantity);
    for (const auto& [step, g] : by_step) {
      // The entity's error averaged over the steps of the window it has records for.
      double mean = g.error();
      if (split.windowed) {
        double sum = 0.0;
        int n = 0;
        for (auto it = by_step.lower_bound(step - d.window_steps);
             it != by_step.end() && it->first <= step + d.window_steps; ++it, ++n) {
          sum += it->second.error();
        }
        mean = sum / n;
      }
      ErrorAtStep& at = over_time[{k, step}];
      at.k = k;
      at.step = step;
      for (int i : g.rows) {
        const co_sim::PredictionRow& r = rows[i];
        // The row's share of its entity: of the predicted carts, else of the realised ones, else equal.
        const double n = static_cast<double>(g.rows.size());
        const double share = std::abs(g.predicted) > 1e-9  ? r.predicted / g.predicted
                             : std::abs(g.realised) > 1e-9 ? r.realised / g.realised
                                                           : 1.0 / n;
        const double e = r.realised - r.predicted;
        std::array<double, kErrorKinds.size()> part{};
        if (split.capacity) {
          part[kCapacity] = e;
        } else {
          part[kOrder] = e - share * g.error();
          part[kRate] = share * mean;
          part[kTravelTime] = share * (g.error() - mean);
        }
        for (int kind = 0; kind < static_cast<int>(part.size()); ++kind) {
          if (part[kind] == 0.0) continue;
          Contribution& c = contributions[{k, r.source, quantity, kind}];
          c.k = k;
          c.quantity = quantity;
          c.source = r.source;
          c.kind = kErrorKinds[kind];
          if (std::abs(part[kind]) > kNoise) ++c.records;
          c.signed_error += part[kind];
          c.abs_error += std::abs(part[kind]);
          at.abs_error[kind] += std::abs(part[kind]);
        }
        QuantityTotal& t = totals[{k, quantity}];
        t.k = k;
        t.quantity = quantity;
        t.predicted += r.predicted;
        t.realised += r.realised;
        for (double p : part) t.contributions += p;
      }
    }
  }
  for (auto& [key, c] : contributions) d.contributions.push_back(c);
  std::sort(d.contributions.begin(), d.contributions.end(), [](const Contribution& a, const Contribution& b) {
    if (a.k != b.k) return a.k < b.k;
    if (a.abs_error != b.abs_error) return a.abs_error > b.abs_error;
    return std::tie(a.source, a.quantity, a.kind) < std::tie(b.source, b.quantity, b.kind);
  });
  for (auto& [key, t] : totals) d.totals.push_back(t);
  for (auto& [key, e] : over_time) {
    d.over_time.push_back(e);
    if (d.ks.empty() || d.ks.back() != e.k) d.ks.push_back(e.k);
  }
  return d;
}

std::string DiagnosisTable(const Diagnosis& d, int top) {
  std::string t;
  for (int k : d.ks) {
    double all = 0.0;
    for (const Contribution& c : d.contributions) all += c.k == k ? c.abs_error : 0.0;
    t += fmt::format("prediction error, k = {} ({}): sum of |error| {:.4g} carts (window ±{} steps)\n", k,
                     k == 1 ? "the next step" : "the horizon", all, d.window_steps);
    t += fmt::format("  {:>3}  {:<24} {:<10} {:<12} {:>8} {:>12} {:>12} {:>7}\n", "#", "source", "quantity",
                     "kind", "records", "|error|", "error", "share");
    int rank = 0;
    for (const Contribution& c : d.contributions) {
      if (c.k != k || rank >= top) continue;
      ++rank;
      t += fmt::format("  {:>3}  {:<24} {:<10} {:<12} {:>8} {:>12.4g} {:>12.4g} {:>6.1f}%\n", rank, c.source,
                       c.quantity, c.kind, c.records, c.abs_error, c.signed_error,
                       all > 0.0 ? 100.0 * c.abs_error / all : 0.0);
    }
    t += fmt::format("  totals: {:<10} {:>14} {:>14} {:>14}\n", "quantity", "predicted", "+ errors",
                     "realised");
    for (const QuantityTotal& q : d.totals) {
      if (q.k != k) continue;
      t += fmt::format("          {:<10} {:>14.6g} {:>14.6g} {:>14.6g}\n", q.quantity, q.predicted,
                       q.contributions, q.realised);
    }
  }
  return t;
}

std::string DiagnosisCsv(const Diagnosis& d) {
  std::string text = "k,quantity,source,kind,records,abs_error,signed_error\n";
  for (const Contribution& c : d.contributions) {
    text += fmt::format("{},{},{},{},{},{},{}\n", c.k, c.quantity, core::CsvField(c.source), c.kind,
                        c.records, core::CsvNumber(c.abs_error), core::CsvNumber(c.signed_error));
  }
  return text;
}

std::string DiagnosisTotalsCsv(const Diagnosis& d) {
  std::string text = "k,quantity,predicted,contributions,realised\n";
  for (const QuantityTotal& q : d.totals) {
    text += fmt::format("{},{},{},{},{}\n", q.k, q.quantity, core::CsvNumber(q.predicted),
                        core::CsvNumber(q.contributions), core::CsvNumber(q.realised));
  }
  return text;
}

std::string DiagnosisTimeCsv(const Diagnosis& d, double dt_s) {
  std::string text = "k,step,t_s,rate,capacity,order,travel_time\n";
  for (const ErrorAtStep& e : d.over_time) {
    text += fmt::format("{},{},{}", e.k, e.step, core::CsvNumber(e.step * dt_s));
    for (double v : e.abs_error) text += "," + core::CsvNumber(v);
    text += "\n";
  }
  return text;
}

namespace {

// diagnose.gp: one panel per k, |error| per kind over time, from diagnose_time.csv.
std::string PlotScript(const Diagnosis& d) {
  std::string s = fmt::format(
      "set terminal pngcairo size 1100,{} noenhanced\nset output 'diagnose.png'\nset datafile separator ','\n"
      "set multiplot layout {},1\nset xlabel 't (s)'\nset ylabel '|error| (carts)'\nset key outside right\n",
      300 * std::max<std::size_t>(1, d.ks.size()), std::max<std::size_t>(1, d.ks.size()));
  for (int k : d.ks) {
    s += fmt::format("set title 'prediction error by kind, k = {}'\nplot", k);
    for (std::size_t kind = 0; kind < kErrorKinds.size(); ++kind) {
      s +=
          fmt::format("{} 'diagnose_time.csv' every ::1 using ($1 == {} ? $3 : 1/0):{} with lines title '{}'",
                      kind == 0 ? "" : ",", k, kind + 4, kErrorKinds[kind]);
    }
    s += "\n";
  }
  return s + "unset multiplot\n";
}

}  // namespace

Diagnosis DiagnoseRunDirectory(const std::string& run_dir, const std::string& out_dir,
                               const DiagnoseOptions& options, const std::string& gnuplot) {
  const std::filesystem::path dir(run_dir);
  if (!std::filesystem::is_directory(dir)) throw core::InputError(run_dir, "not a directory");
  const std::string summary_path = (dir / co_sim::kSummaryFile).string();
  const co_sim::RunResult summary = co_sim::ParseSummaryJson(
      core::ReadRegularFile(summary_path, "a run's summary", core::kAnySize), summary_path);
  const std::string predictions_path = (dir / co_sim::kPredictionsFile).string();
  if (!std::filesystem::is_regular_file(predictions_path)) {
    throw core::InputError(
        predictions_path,
        fmt::format("missing: the run's controller '{}' records no predictions (only the MPCs "
                    "do: a plan is what they predict)",
                    summary.controller));
  }
  const std::vector<co_sim::PredictionRow> rows = co_sim::ParsePredictionsCsv(
      core::ReadRegularFile(predictions_path, "a run's predictions", core::kAnySize), predictions_path);
  Diagnosis d = Diagnose(rows, options);

  const std::filesystem::path out(out_dir.empty() ? run_dir : out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw core::RuntimeError(fmt::format("cannot create '{}': {}", out.string(), ec.message()));
  core::WriteFileAtomically((out / "diagnose.csv").string(), DiagnosisCsv(d));
  core::WriteFileAtomically((out / "diagnose_totals.csv").string(), DiagnosisTotalsCsv(d));
  core::WriteFileAtomically((out / "diagnose_time.csv").string(), DiagnosisTimeCsv(d, summary.options.dt_s));
  if (!gnuplot.empty() && !d.ks.empty()) {
    core::WriteFileAtomically((out / "diagnose.gp").string(), PlotScript(d));
    const std::string log = (out / "diagnose.log").string();
    const core::ProcessResult result =
        core::RunGnuplot({gnuplot, (out / "diagnose.gp").string(), out.string(), log});
    if (!result.ok()) {
      throw core::RuntimeError(fmt::format("gnuplot failed (exit code {}) on {}; see {}", result.exit_code,
                                           (out / "diagnose.gp").string(), log));
    }
  }
  return d;
}

}  // namespace bagflow::studies
