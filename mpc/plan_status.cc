#include "mpc/plan_status.h"

namespace bagflow::mpc {

model::PlanStatus ToPlanStatus(const solvers::SolveResult& result) {
  using model::PlanStatus;
  if (!result.ok()) return PlanStatus::kBackendError;
  switch (result.model_status) {
    case solvers::ModelStatus::kNotSolved:
      return PlanStatus::kNotSolved;
    case solvers::ModelStatus::kOptimal:
      return PlanStatus::kOptimal;
    case solvers::ModelStatus::kInfeasible:
      return PlanStatus::kInfeasible;
    case solvers::ModelStatus::kUnbounded:
      return PlanStatus::kUnbounded;
    case solvers::ModelStatus::kIterationLimit:
      return PlanStatus::kIterationLimit;
    case solvers::ModelStatus::kTimeLimit:
      return PlanStatus::kTimeLimit;
    case solvers::ModelStatus::kNumericalFailure:
      return PlanStatus::kNumericalFailure;
  }
  return PlanStatus::kNotSolved;
}

model::SolveInfo SolveInfoOf(const solvers::SolveResult& result) {
  model::SolveInfo info;
  info.status = ToPlanStatus(result);
  if (info.status == model::PlanStatus::kBackendError) info.reason = result.raw_message;
  return info;
}

}  // namespace bagflow::mpc
