// The Ipopt NLP backend (solvers/nlp_backend.h). Ipopt's headers stop here.
#include <IpoptConfig.h>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "solvers/nlp_backend.h"

namespace bagflow::solvers {
namespace {

using Eigen::Map;
using Eigen::VectorXd;
using Ipopt::Index;
using Ipopt::Number;

constexpr double kIpoptInfinity = 1e19;  // Ipopt's default nlp_{lower,upper}_bound_inf

double ToIpopt(double bound) { return std::isinf(bound) ? std::copysign(kIpoptInfinity, bound) : bound; }

// The one place Ipopt's return codes are mapped (STYLE: "map backend codes in exactly one switch").
void MapStatus(Ipopt::ApplicationReturnStatus status, SolveResult* r) {
  r->raw_status = static_cast<int>(status);
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      r->model_status = ModelStatus::kOptimal;
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r->model_status = ModelStatus::kInfeasible;
      break;
    case Ipopt::Diverging_Iterates:
      r->model_status = ModelStatus::kUnbounded;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      r->model_status = ModelStatus::kIterationLimit;
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      r->model_status = ModelStatus::kTimeLimit;
      break;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
    case Ipopt::User_Requested_Stop:
    case Ipopt::Feasible_Point_Found:
      r->model_status = ModelStatus::kNumericalFailure;
      break;
    default:  // invalid problem or option, too few degrees of freedom, exceptions, memory, internal errors
      r->call_status = CallStatus::kBackendError;
      r->model_status = ModelStatus::kNotSolved;
      break;
  }
  r->raw_message = fmt::format("Ipopt ApplicationReturnStatus {}", r->raw_status);
}

// SolveResult's contract: a point only when optimal or when a limit was hit with a current iterate (Ipopt
// also reports its last iterate after failing, which callers must not mistake for an answer).
bool HasPoint(const SolveResult& r) {
  return r.ok() &&
         (r.model_status == ModelStatus::kOptimal || r.model_status == ModelStatus::kIterationLimit ||
          r.model_status == ModelStatus::kTimeLimit);
}

void DropPoint(SolveResult* r) {
  r->primal.resize(0);
  r->row_activity.resize(0);
  r->row_duals.resize(0);
  r->reduced_costs.resize(0);
  r->objective = std::numeric_limits<double>::quiet_NaN();
}

// NlpProblem as an Ipopt TNLP; finalize_solution writes the point into the result.
class Adapter : public Ipopt::TNLP {
 public:
  Adapter(const NlpProblem& p, SolveResult* r) : p_(p), r_(*r) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.num_vars;
    m = p_.num_constraints;
    nnz_jac = static_cast<Index>(p_.jacobian_rows.size());
    nnz_h = p_.hessian ? static_cast<Index>(p_.hessian_rows.size()) : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) x_l[i] = ToIpopt(p_.x_lower[i]), x_u[i] = ToIpopt(p_.x_upper[i]);
    for (Index i = 0; i < m; ++i) g_l[i] = ToIpopt(p_.g_lower[i]), g_u[i] = ToIpopt(p_.g_upper[i]);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // no dual start is offered (warm_start_init_point is off)
    if (init_x) Map<VectorXd>(x, n) = p_.x_start;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = p_.objective(Map<const VectorXd>(x, n));
    return std::isfinite(f);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    VectorXd g = VectorXd::Zero(n);
    p_.gradient(Map<const VectorXd>(x, n), &g);
    Map<VectorXd>(grad, n) = g;
    return g.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    VectorXd v = VectorXd::Zero(m);
    if (m > 0) p_.constraints(Map<const VectorXd>(x, n), &v);
    Map<VectorXd>(g, m) = v;
    return v.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nnz, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {  // the pattern
      for (Index k = 0; k < nnz; ++k) rows[k] = p_.jacobian_rows[k], cols[k] = p_.jacobian_cols[k];
      return true;
    }
    VectorXd v = VectorXd::Zero(nnz);
    if (nnz > 0) p_.jacobian(Map<const VectorXd>(x, n), &v);
    Map<VectorXd>(values, nnz) = v;
    return v.allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number sigma, Index m, const Number* lambda, bool, Index nnz,
              Index* rows, Index* cols, Number* values) override {
    if (!p_.hessian) return false;
    if (values == nullptr) {
      for (Index k = 0; k < nnz; ++k) rows[k] = p_.hessian_rows[k], cols[k] = p_.hessian_cols[k];
      return true;
    }
    VectorXd v = VectorXd::Zero(nnz);
    p_.hessian(Map<const VectorXd>(x, n), sigma, Map<const VectorXd>(lambda, m), &v);
    Map<VectorXd>(values, nnz) = v;
    return v.allFinite();
  }

  // Ipopt's Lagrangian is f + λᵀg with ∇f + Jᵀλ − z_L + z_U = 0; in the LP backend's convention (row duals
  // ≥ 0 at a lower bound, reduced cost = ∇f − Jᵀ·duals) the duals are −λ and the reduced costs z_L − z_U.
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l, const Number* z_u,
                         Index m, const Number* g, const Number* lambda, Number f, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    r_.primal = Map<const VectorXd>(x, n);
    r_.row_activity = Map<const VectorXd>(g, m);
    r_.row_duals = -Map<const VectorXd>(lambda, m);
    r_.reduced_costs = Map<const VectorXd>(z_l, n) - Map<const VectorXd>(z_u, n);
    r_.objective = f;
  }

 private:
  const NlpProblem& p_;
  SolveResult& r_;
};

void SetOptions(const NlpProblem& problem, const NlpSolveOptions& o, Ipopt::IpoptApplication* app) {
  Ipopt::SmartPtr<Ipopt::OptionsList> list = app->Options();
  list->SetIntegerValue("print_level", o.print_level);
  list->SetStringValue("sb", "yes");  // no banner
  list->SetIntegerValue("max_iter", o.iteration_limit);
  list->SetNumericValue("tol", o.tolerance);
  if (std::isfinite(o.time_limit_s)) list->SetNumericValue("max_cpu_time", o.time_limit_s);
  if (o.limited_memory || !problem.hessian) list->SetStringValue("hessian_approximation", "limited-memory");
}

}  // namespace

std::string NlpProblem::Validate() const {
  if (num_vars < 1) return fmt::format("NLP: num_vars {} must be >= 1", num_vars);
  if (num_constraints < 0) return fmt::format("NLP: num_constraints {} must be >= 0", num_constraints);
  if (x_lower.size() != num_vars || x_upper.size() != num_vars || x_start.size() != num_vars)
    return fmt::format("NLP: x_lower, x_upper and x_start need {} entries", num_vars);
  if (g_lower.size() != num_constraints || g_upper.size() != num_constraints)
    return fmt::format("NLP: g_lower and g_upper need {} entries", num_constraints);
  for (int i = 0; i < num_vars; ++i) {
    if (std::string e = ValidateBounds(fmt::format("NLP variable {}", i), x_lower[i], x_upper[i]); !e.empty())
      return e;
  }
  for (int i = 0; i < num_constraints; ++i) {
    if (std::string e = ValidateBounds(fmt::format("NLP constraint {}", i), g_lower[i], g_upper[i]);
        !e.empty())
      return e;
  }
  if (!objective || !gradient) return "NLP: objective and gradient callbacks are required";
  if (num_constraints > 0 && (!constraints || !jacobian))
    return "NLP: constraints and jacobian callbacks are required when there are constraints";
  if (jacobian_rows.size() != jacobian_cols.size())
    return "NLP: jacobian_rows and jacobian_cols differ in size";
  for (std::size_t k = 0; k < jacobian_rows.size(); ++k) {
    if (jacobian_rows[k] < 0 || jacobian_rows[k] >= num_constraints || jacobian_cols[k] < 0 ||
        jacobian_cols[k] >= num_vars)
      return fmt::format("NLP: Jacobian entry {} ({}, {}) is out of range", k, jacobian_rows[k],
                         jacobian_cols[k]);
  }
  if (hessian_rows.size() != hessian_cols.size()) return "NLP: hessian_rows and hessian_cols differ in size";
  for (std::size_t k = 0; k < hessian_rows.size(); ++k) {
    if (hessian_cols[k] < 0 || hessian_rows[k] < hessian_cols[k] || hessian_rows[k] >= num_vars)
      return fmt::format("NLP: Hessian entry {} ({}, {}) is not in the lower triangle", k, hessian_rows[k],
                         hessian_cols[k]);
  }
  return "";
}

std::string NlpSolveOptions::Validate() const {
  if (iteration_limit < 0) return fmt::format("iteration_limit {} must be >= 0", iteration_limit);
  if (!(time_limit_s > 0.0)) return fmt::format("time_limit_s {} must be > 0", time_limit_s);
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return fmt::format("tolerance {} must be finite and > 0", tolerance);
  if (print_level < 0 || print_level > 12)
    return fmt::format("print_level {} must be in [0, 12]", print_level);
  return "";
}

SolveResult SolveNlpIpopt(const NlpProblem& problem, const NlpSolveOptions& options) {
  if (std::string e = problem.Validate(); !e.empty()) throw core::InputError("NLP problem", e);
  if (std::string e = options.Validate(); !e.empty()) throw core::InputError("NLP solve options", e);
  SolveResult result;
  const auto start = std::chrono::steady_clock::now();
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    SetOptions(problem, options, Ipopt::GetRawPtr(app));
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      result.call_status = CallStatus::kBackendError;
      result.raw_message = "Ipopt failed to initialise";
      return result;
    }
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = new Adapter(problem, &result);
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
    MapStatus(status, &result);
    if (!HasPoint(result)) DropPoint(&result);
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
      result.iterations = stats->IterationCount();
  } catch (const std::exception& e) {
    result.call_status = CallStatus::kBackendError;
    result.raw_message = fmt::format("Ipopt threw: {}", e.what());
  } catch (...) {
    result.call_status = CallStatus::kBackendError;
    result.raw_message = "Ipopt threw a non-standard exception";
  }
  result.solve_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string IpoptVersion() { return IPOPT_VERSION; }

}  // namespace bagflow::solvers
