#pragma once
/// \file
/// The one vocabulary for "libsumo refused" (docs/sumo-bridge.md, "libsumo's exceptions"): a recoverable
/// libsumo call returns a SumoResult whose status says whether libsumo did it, with libsumo's own words when
/// it did not. A failure SUMO cannot go on from is a core::RuntimeError instead. No libsumo type appears
/// here.

#include <string>
#include <variant>

namespace bagflow::sumo_bridge {

/// Did a recoverable libsumo call work.
enum class SumoStatus {
  kOk,
  kRefused,  ///< libsumo refused the call (libsumo::TraCIException): an unknown id, an impossible command
};

/// A call's answer, or why there is none. `SumoResult<>` for a call without an answer.
template <typename T = std::monostate>
struct SumoResult {
  SumoStatus status = SumoStatus::kOk;
  T value{};
  std::string message;  ///< libsumo's message when refused
  bool ok() const { return status == SumoStatus::kOk; }
};

}  // namespace bagflow::sumo_bridge
