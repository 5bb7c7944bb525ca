#include "sumo_bridge/libsumo_call.h"

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "core/error.h"

namespace bagflow::sumo_bridge::internal {

SumoResult<> RunLibsumo(std::string_view what, CallRef call) {
  try {
    call();
    return {};
  } catch (const libsumo::FatalTraCIError& e) {
    throw core::RuntimeError(fmt::format("SUMO {}: fatal error: {}", what, e.what()));
  } catch (const libsumo::TraCIException& e) {
    return {SumoStatus::kRefused, {}, e.what()};
  }
}

void ThrowRefused(std::string_view what, const std::string& message) {
  throw core::RuntimeError(fmt::format("SUMO {}: {}", what, message));
}

}  // namespace bagflow::sumo_bridge::internal
