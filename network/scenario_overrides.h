#pragma once
/// \file
/// A scenario with its demand, fleet or capacities scaled by one factor each: what a multi-run study
/// (`bagflow stress`, a sweep) varies from run to run, given to `bagflow run` as `--demand-factor`,
/// `--fleet-factor` and `--capacity-factor` (docs/stress.md, "Overriding a scenario per run"). The
/// overridden scenario is built in one place, here, from the scenario file as loaded; the file itself is
/// never rewritten, so a run is its file, its hash in the provenance and these factors.
///
/// Any other field is set by its path (`bagflow run --set PATH=VALUE`, docs/scenario-format.md, "Setting a
/// field from the command line"): the setting is applied to the YAML document as read, before it is parsed,
/// so that the value meets every rule a value written in the file meets.

#include <string>
#include <utility>
#include <vector>

#include "network/scenario.h"

namespace bagflow::network {

/// "PATH=VALUE" as a setting. Throws core::InputError naming `entry` and the text when there is no '=', the
/// path is empty or has an empty part, or the value is empty.
ScenarioSetting ParseSetting(const std::string& text, const std::string& entry);

struct ScenarioOverrides {
  /// Every nominal demand rate, every initial bag count and every flight's bags (`demand.flights`, rounded)
  /// × this. A bag manifest file cannot be scaled.
  double demand_factor = 1.0;
  /// The fleet × this, rounded to whole carts, shared over the stations' initial carts in proportion
  /// (largest remainders, ties in station order) and within the stations' capacities (what does not fit
  /// goes to the next stations with room, in station order).
  double fleet_factor = 1.0;
  /// Every track's capacity × this (⌊f·x_max⌋, at least 1) and u_max × this.
  double capacity_factor = 1.0;

  /// True when any factor differs from 1.
  bool any() const;
  /// "" when valid, else the first rule broken, with the value (each factor finite and > 0).
  std::string Validate() const;
  /// The factors that differ from 1, as (name, value) with the names of summary.json ("demand_factor", …).
  std::vector<std::pair<std::string, double>> Changed() const;
};

/// `scenario` with `overrides` applied, validated again (network/scenario_loader.h's ValidateScenario).
/// Throws core::InputError naming the scenario, the factor, its value and the rule: an invalid factor, a
/// demand factor on a scenario with a bag manifest file (or that makes a flight's bags leave their bound), a
/// fleet that would be empty or would not fit the stations' stacks.
Scenario ApplyOverrides(const Scenario& scenario, const ScenarioOverrides& overrides);

}  // namespace bagflow::network
