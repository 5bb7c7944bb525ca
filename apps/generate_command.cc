// `bagflow generate --preset schiphol|denver|custom --seed N --out FILE.yaml [--param k=v …]`: writes a
// generated airport scenario (network/airport_generator.h, docs/generate.md), loads it back to validate it
// and prints its summary.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/cli_numbers.h"
#include "apps/command.h"
#include "core/error.h"
#include "core/files.h"
#include "core/steps.h"
#include "network/airport_generator.h"
#include "network/scenario_loader.h"

namespace bagflow::apps {
namespace {

using network::AirportOptions;
using network::AirportParam;
using network::AirportPreset;
using network::StationKind;

constexpr char kCommand[] = "generate";
constexpr char kWhere[] = "bagflow generate";

struct GenerateArgs {
  std::string preset;
  int seed = 1;
  std::string out;
  std::vector<std::string> params;
};

AirportPreset ParsePreset(const std::string& text) {
  for (AirportPreset p : {AirportPreset::kSchiphol, AirportPreset::kDenver, AirportPreset::kCustom}) {
    if (text == network::ToString(p)) return p;
  }
  throw core::InputError(
      kWhere, fmt::format("--preset '{}' must be one of schiphol, denver, custom", core::Shortened(text)));
}

std::string Keys() {
  std::string keys;
  for (const AirportParam& p : network::AirportParams())
    keys += (keys.empty() ? "" : ", ") + std::string(p.key);
  return keys;
}

// One `--param KEY=VALUE` applied to `options`; numbers through cli_numbers.h, so that a bad one reads
// "bagflow generate: --param terminals '0' must be in [1, 20]".
void ApplyParam(const std::string& text, AirportOptions* options, std::set<std::string>* given) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw core::InputError(kWhere, fmt::format("--param '{}' must be KEY=VALUE", core::Shortened(text)));
  }
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  const AirportParam* p = network::FindAirportParam(key);
  if (p == nullptr) {
    throw core::InputError(kWhere, fmt::format("--param '{}': unknown parameter '{}'; expected one of: {}",
                                               core::Shortened(text), core::Shortened(key), Keys()));
  }
  const std::string option = "--param " + key;
  if (!p->choices.empty()) {
    if (std::find(p->choices.begin(), p->choices.end(), value) == p->choices.end()) {
      std::string choices;
      for (std::string_view c : p->choices) choices += (choices.empty() ? "" : ", ") + std::string(c);
      throw core::InputError(
          kWhere, fmt::format("{} '{}' must be one of {}", option, core::Shortened(value), choices));
    }
    p->set_word(*options, value);
  } else if (p->integer) {
    const IntRange range{static_cast<int>(p->min), static_cast<int>(p->max)};
    p->set_number(*options, ParseIntOption(value, kCommand, option, range));
  } else {
    p->set_number(*options, ParseNumberOption(value, kCommand, option, {p->min, p->max}));
  }
  given->insert(key);
}

void PrintSummary(const network::Scenario& s, const network::GeneratedAirport& g, const std::string& path) {
  double length_m = 0.0;
  for (const auto& t : s.tracks) length_m += t.length_m;
  const int steps = core::CeilSteps(s.time.duration_s, s.time.dt_s, 0).steps;
  fmt::print("generated   {} -> {} (loaded back: valid)\n", s.name, path);
  fmt::print("carts       {}\n", s.carts.fleet);
  fmt::print("tracks      {} ({:.1f} km of track), {} junctions\n", s.tracks.size(), length_m / 1000.0,
             s.junctions.size());
  fmt::print("stations    loading {}, unloading {}, storage {}, depot {}\n",
             s.StationsOfKind(StationKind::kLoading).size(), s.StationsOfKind(StationKind::kUnloading).size(),
             s.StationsOfKind(StationKind::kStorage).size(), s.StationsOfKind(StationKind::kDepot).size());
  fmt::print("demand      {} flights, {} bags; the busiest 5 minutes bring {:.3f} bags/s\n",
             s.demand.flights.flights.size(), s.demand.manifest.size(), g.peak_bags_per_s);
  fmt::print(
      "capacity    {:.3f} carts/s: check-in {:.3f}, loop {:.3f} (track '{}' at the lane flow {:.3f})\n",
      g.capacity.carts_per_s(), g.capacity.checkin_carts_per_s, g.capacity.loop_carts_per_s,
      g.capacity.busiest_track, g.capacity.lane_carts_per_s);
  fmt::print("load        {:.3f} (busiest 5 minutes / capacity)\n",
             g.peak_bags_per_s / g.capacity.carts_per_s());
  fmt::print("time        dt {} s, {} steps ({} s)\n", core::FormatNumber(s.time.dt_s), steps,
             core::FormatNumber(s.time.duration_s));
  std::fflush(stdout);
}

void Run(const GenerateArgs& a) {
  const AirportPreset preset = ParsePreset(a.preset);
  AirportOptions options = network::PresetOptions(preset);
  std::set<std::string> given;
  for (const std::string& text : a.params) ApplyParam(text, &options, &given);
  if (preset == AirportPreset::kCustom) {
    std::string missing;
    for (std::string_view key : network::CustomRequiredParams()) {
      if (given.count(std::string(key)) == 0) missing += (missing.empty() ? "" : ", ") + std::string(key);
    }
    if (!missing.empty()) {
      throw core::InputError(
          kWhere, fmt::format("--preset custom takes its sizes from --param; missing: {}", missing));
    }
  }
  const network::GeneratedAirport generated = network::GenerateAirport(preset, a.seed, options);
  const std::filesystem::path out(a.out);
  std::error_code ec;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  if (ec) {
    throw core::RuntimeError(
        fmt::format("bagflow generate: cannot create the directory of --out '{}': {}", a.out, ec.message()));
  }
  core::WriteFileAtomically(a.out, generated.yaml);
  PrintSummary(network::LoadScenario(a.out), generated, a.out);
}

}  // namespace

void RegisterGenerateCommand(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand("generate",
                                 "write a generated airport scenario (terminals, piers, a flight schedule), "
                                 "validate it and print its summary");
  auto a = std::make_shared<GenerateArgs>();
  cmd->add_option("--preset", a->preset, "schiphol, denver or custom (sizes from --param)")->required();
  AddIntOption(cmd, "--seed", &a->seed, kSeedRange, "seed of the flight schedule");
  cmd->add_option("--out", a->out, "the scenario file to write")->required();
  cmd->add_option("--param", a->params,
                  "KEY=VALUE, repeatable (docs/generate.md, \"Parameters\"): " + Keys());
  cmd->callback([a, &result] {
    Run(*a);
    result.exit_code = 0;
  });
}

}  // namespace bagflow::apps
