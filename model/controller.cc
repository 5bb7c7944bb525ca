#include "model/controller.h"

namespace bagflow::model {

std::string_view ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kOptimal:
      return "optimal";
    case PlanStatus::kInfeasible:
      return "infeasible";
    case PlanStatus::kUnbounded:
      return "unbounded";
    case PlanStatus::kIterationLimit:
      return "iteration limit";
    case PlanStatus::kTimeLimit:
      return "time limit";
    case PlanStatus::kNumericalFailure:
      return "numerical failure";
    case PlanStatus::kNotSolved:
      return "not solved";
    case PlanStatus::kBackendError:
      return "backend error";
  }
  return "unknown plan status";
}

bool Succeeded(PlanStatus status) { return status == PlanStatus::kOk || status == PlanStatus::kOptimal; }

std::string StatusText(const SolveInfo& info) {
  std::string text(ToString(info.status));
  if (!info.reason.empty()) text += "; " + info.reason;
  return text;
}

}  // namespace bagflow::model
