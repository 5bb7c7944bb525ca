#pragma once
/// \file
/// bagflow-bench: machine-readable timing figures (docs/outputs.md). Each bench file exposes one Register
/// function; bench_main.cc calls them all. A bench returns one or more results; one that cannot run returns a
/// result with `skipped` set. Output with --json: one object a line,
///   {"bench": "<dotted.name>", "value": <number>, "unit": "ms"|"ratio"|…, "details": {…, "machine": {…}}}
///   {"bench": "<dotted.name>", "skipped": "<reason>"}

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bagflow::bench {

struct BenchResult {
  std::string name;  ///< dotted name as the issues give it, e.g. "ch2.lp_mpc.np8.step_ms_median"
  double value = 0.0;
  std::string unit;  ///< "ms", "ratio", "x", …
  nlohmann::json details = nlohmann::json::object();
  std::string skipped;  ///< non-empty: the bench could not run, and why
};

struct Bench {
  std::string name;  ///< the prefix of the results' names it produces (for --filter)
  std::function<std::vector<BenchResult>()> run;
};

using BenchList = std::vector<Bench>;

/// {"nproc": …, "cpu": "<model name>"} of this machine.
nlohmann::json MachineInfo();

/// Median of a sample (0 when empty).
double Median(std::vector<double> values);

}  // namespace bagflow::bench
