#pragma once
/// \file
/// The one place where a solver's answer (solvers::SolveResult) becomes a controller's typed status
/// (model::PlanStatus): "did the call work" and "what is the answer" from the solver, one plan status for
/// the engine.

#include "model/controller.h"
#include "solvers/lp_backend.h"

namespace bagflow::mpc {

/// kOptimal, the model status of a solve that is not optimal, or kBackendError when the call itself failed.
model::PlanStatus ToPlanStatus(const solvers::SolveResult& result);

/// The SolveInfo of a solve: its status and, for a backend error, the backend's message as the reason.
model::SolveInfo SolveInfoOf(const solvers::SolveResult& result);

}  // namespace bagflow::mpc
