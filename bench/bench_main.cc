// bagflow-bench [--json] [--filter PREFIX]: runs the benchmarks and prints their figures (docs/outputs.md).
#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "bench/bench.h"
#include "bench/benches.h"

int main(int argc, char** argv) {
  using namespace bagflow::bench;
  CLI::App app{"bagflow-bench: timing figures of bagflow's controllers and plants"};
  bool json = false;
  std::string filter;
  app.add_flag("--json", json, "one JSON object a line");
  app.add_option("--filter", filter, "only benches whose name starts with PREFIX");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  BenchList benches;
  RegisterAll(benches);
  const nlohmann::json machine = MachineInfo();
  int failures = 0;
  for (const Bench& bench : benches) {
    if (!filter.empty() && bench.name.rfind(filter, 0) != 0 && filter.rfind(bench.name, 0) != 0) continue;
    std::vector<BenchResult> results;
    try {
      results = bench.run();
    } catch (const std::exception& e) {
      results = {{bench.name, 0.0, "", {}, std::string("failed: ") + e.what()}};
      ++failures;
    }
    for (BenchResult& r : results) {
      if (!filter.empty() && r.name.rfind(filter, 0) != 0) continue;
      if (json) {
        nlohmann::json line = {{"bench", r.name}};
        if (!r.skipped.empty()) {
          line["skipped"] = r.skipped;
        } else {
          line["value"] = r.value;
          line["unit"] = r.unit;
          r.details["machine"] = machine;
          line["details"] = r.details;
        }
        fmt::print("{}\n", line.dump());
      } else if (!r.skipped.empty()) {
        fmt::print("{:<48} skipped: {}\n", r.name, r.skipped);
      } else {
        fmt::print("{:<48} {:>12.4g} {}\n", r.name, r.value, r.unit);
      }
      std::fflush(stdout);
    }
  }
  return failures == 0 ? 0 : 1;
}
