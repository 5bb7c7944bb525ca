#pragma once
/// \file
/// The one wrapper around libsumo's calls; internal to sumo_bridge/ (only its .cc files include it).
///
/// libsumo reports a call it refuses (an unknown id, an impossible command) by throwing
/// libsumo::TraCIException, and a failure SUMO cannot go on from by libsumo::FatalTraCIError. RunLibsumo
/// (libsumo_call.cc) is the only place in bagflow that catches them, and it maps them once: a refusal becomes
/// a SumoResult with SumoStatus::kRefused and libsumo's words (sumo_result.h), a fatal error a
/// core::RuntimeError. Ask and Must are the two ways to call: a call SUMO may refuse, and a call that must
/// work. No libsumo type appears in this header: the callable is passed through without its type.

#include <string_view>
#include <type_traits>
#include <utility>

#include "sumo_bridge/sumo_result.h"

namespace bagflow::sumo_bridge::internal {

/// A callable passed by reference, without allocation (libsumo is called per cart and step).
class CallRef {
 public:
  template <typename F>
  explicit CallRef(F& call) : call_(&call), invoke_([](void* f) { (*static_cast<F*>(f))(); }) {}
  void operator()() const { invoke_(call_); }

 private:
  void* call_;
  void (*invoke_)(void*);
};

/// Runs `call`: kOk; kRefused with libsumo's message when libsumo throws libsumo::TraCIException. A
/// libsumo::FatalTraCIError throws core::RuntimeError "SUMO <what>: fatal error: <libsumo's message>".
SumoResult<> RunLibsumo(std::string_view what, CallRef call);

/// Throws core::RuntimeError "SUMO <what>: <message>" (a refusal of a call that must work).
[[noreturn]] void ThrowRefused(std::string_view what, const std::string& message);

/// A libsumo call SUMO may refuse: its answer, or the refusal as a value.
template <typename F>
auto Ask(std::string_view what, F&& call) {
  using T = std::invoke_result_t<F&>;
  if constexpr (std::is_void_v<T>) {
    auto run = [&] { call(); };
    return RunLibsumo(what, CallRef(run));
  } else {
    SumoResult<T> result;
    auto run = [&] { result.value = call(); };
    SumoResult<> done = RunLibsumo(what, CallRef(run));
    result.status = done.status;
    result.message = std::move(done.message);
    return result;
  }
}

/// A libsumo call that must work (a query on a cart SUMO has): its answer; a refusal is a core::RuntimeError.
template <typename F>
auto Must(std::string_view what, F&& call) {
  auto result = Ask(what, std::forward<F>(call));
  if (!result.ok()) ThrowRefused(what, result.message);
  if constexpr (!std::is_void_v<std::invoke_result_t<F&>>) return std::move(result.value);
}

}  // namespace bagflow::sumo_bridge::internal
