#pragma once
/// \file
/// Human-readable and JSON renderings of a reachability analysis (the output of `bagflow reach`). Every
/// tolerance used is part of both renderings.

#include <optional>
#include <string>

#include "positive/reachability.h"
#include "positive/targets.h"

namespace bagflow::positive {

/// Plain-text report: tolerances, structure, spectrum and partition, the verdicts on Reachset_f and
/// Reachset_∞ with the deciding condition, vertex numbers, the positive recursion, warnings, and per target:
/// reachable or not, in how many steps, the input sequence.
std::string FormatReport(const ReachabilityReport& report, const std::optional<TargetReport>& targets);

/// The same content as a JSON document (complex numbers as [re, im]).
std::string ReportToJson(const ReachabilityReport& report, const std::optional<TargetReport>& targets);

}  // namespace bagflow::positive
