#pragma once
/// \file
/// L2-gain-optimal state feedback by LMIs (thesis §3.4, (3.14)–(3.34); docs/l2-two-level.md), on
/// generic matrices. For x(k+1) = A x + B₁ d + B₂ u, z = C₁ x + D₁ d + D₂ u and u = K x:
///  - kNone: minimise γ subject to (3.19) and Q > 0;
///  - kHard: the same with the state constraints a_iᵀx ≤ 1 (3.23) by the convex (3.29), or (3.30) with a
///    given α > 0;
///  - kSoft: minimise c_γ γ + λ subject to (3.19), Q > 0 and (3.33), or (3.34) with a given α > 0;
/// then K = Y Q⁻¹ and P = Q⁻¹ satisfies the bounded-real inequality (3.16). The SDP runs on
/// solvers::SdpBackend (SDPA). docs/l2-two-level.md has the equations and the decisions.

#include <limits>
#include <string>

#include <Eigen/Core>

#include "solvers/sdp_backend.h"

namespace bagflow::mpc {

/// The plant (3.14). C₁, D₁ and D₂ may be left empty: then C₁ = I, D₁ = 0, D₂ = 0 (the thesis' example).
struct L2System {
  Eigen::MatrixXd a;   ///< n × n
  Eigen::MatrixXd b1;  ///< n × n_d (disturbance)
  Eigen::MatrixXd b2;  ///< n × m (control)
  Eigen::MatrixXd c1;  ///< n_z × n
  Eigen::MatrixXd d1;  ///< n_z × n_d
  Eigen::MatrixXd d2;  ///< n_z × m

  int n() const { return static_cast<int>(a.rows()); }
  /// A copy with the defaults filled in (C₁ = I, D₁ = 0, D₂ = 0 where empty).
  L2System WithDefaults() const;
  /// "" when the dimensions conform and every entry is finite, else the first rule broken, naming the matrix
  /// ("B2: 3 rows, expected 4 (the rows of A)"). Call on WithDefaults().
  std::string Validate() const;
};

enum class L2ConstraintForm {
  kNone,  ///< minimise γ s.t. (3.19), Q > 0
  kHard,  ///< and (3.29) / (3.30) per row of `state_constraints`
  kSoft   ///< minimise c_γ γ + λ s.t. (3.19), Q > 0, (3.33) / (3.34)
};

struct L2SynthesisOptions {
  /// Tolerance 1e-7 and an acceptable gap of 1e-5 (SdpSolveOptions::acceptable_gap): these LMIs are
  /// degenerate at their optimum and SDPA often stops just short of its own criterion there.
  static solvers::SdpSolveOptions DefaultSdpOptions() {
    solvers::SdpSolveOptions o;
    o.tolerance = 1e-7;
    o.acceptable_gap = 1e-5;
    return o;
  }
  L2ConstraintForm form = L2ConstraintForm::kSoft;
  double c_gamma = 40.0;  ///< weight of γ in (3.33) (Table 3.1)
  /// α of (3.30) / (3.34); 0 gives (3.29) / (3.33). Its premise ‖γI − Q‖ ≥ α, read as σ_min(γI − Q) ≥ α (what
  /// (3.27) needs), is not convex and is checked after the solve (L2SynthesisResult::alpha_premise_holds).
  double alpha = 0.0;
  /// The rows a_iᵀ of (3.23), r × n, for kHard (the polytope must contain the origin: the rows bound a_iᵀx ≤
  /// 1).
  Eigen::MatrixXd state_constraints;
  /// Q and Y diagonal, hence K diagonal (decentralised: input i reacts to state i only); needs m = n.
  bool diagonal = false;
  /// Q > 0 is imposed as Q ⪰ q_margin·I.
  double q_margin = 1e-6;
  /// (3.19) is imposed as −(3.19) ⪰ lmi_margin·I: the solver's feasibility error (~its tolerance) would
  /// otherwise be amplified by ‖P‖² = ‖Q⁻¹‖² when (3.16) is checked with P = Q⁻¹, and a margin keeps the
  /// certificate strictly valid.
  double lmi_margin = 1e-6;
  /// The SDP solve; on a numerical failure the synthesis retries with the tolerance relaxed tenfold (never
  /// beyond 1e-6), then with SDPA's stable parameters (l2_synthesis.cc says why).
  solvers::SdpSolveOptions sdp = DefaultSdpOptions();
  /// "" when valid for a system with n states, else the first rule broken, with the value.
  std::string Validate(int n) const;
};

struct L2SynthesisResult {
  solvers::SdpSolveResult sdp;  ///< the solve's status contract, as the backend returned it
  bool feasible() const { return sdp.optimal(); }
  double tolerance_used = 0.0;  ///< the SDP tolerance of the solve that answered

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double gamma = kNaN;         ///< the γ the synthesis promises (an upper bound on the closed-loop L2 gain)
  double lambda = kNaN;        ///< λ of (3.33)/(3.34) (kSoft), the bound on λ_max(γQ)
  double objective = kNaN;     ///< γ, or c_γ γ + λ
  Eigen::MatrixXd q, y, k, p;  ///< Q, Y, K = Y Q⁻¹, P = Q⁻¹
  double lambda_max_gamma_q = kNaN;     ///< λ_max(γQ); √ of it is the semi-major axis of ε_γ
  double semi_major_axis = kNaN;        ///< √λ_max(γQ)
  double semi_major_axis_bound = kNaN;  ///< √λ (kSoft)
  double max_constraint_value = kNaN;   ///< max_i a_iᵀ γQ a_i (kHard; ≤ 1 keeps ε_γ inside (3.24))
  bool alpha_premise_holds = true;      ///< σ_min(γI − Q) ≥ α (trivially true for α = 0)
  double bounded_real_max_eigenvalue = kNaN;  ///< λ_max of (3.16) with K, P, γ: ≤ 0 up to round-off
  double spectral_radius = kNaN;              ///< of A + B₂K
};

/// Solves the synthesis SDP. Throws core::InputError when the system or the options are invalid; an
/// infeasible or failed SDP is reported in result.sdp (feasible() false), never thrown.
L2SynthesisResult SynthesizeL2(const L2System& system, const L2SynthesisOptions& options);

/// λ_max of the left-hand side of (3.16) for the closed loop (3.17) of `system` with gain K, a given P and γ.
double BoundedRealMaxEigenvalue(const L2System& system, const Eigen::MatrixXd& k, const Eigen::MatrixXd& p,
                                double gamma);

/// The closed loop's L2 gain sup_ω σ_max(𝒞(e^{jω}I − 𝒜)⁻¹ℬ + 𝒟) by a sweep of `points` frequencies in [0, π]
/// refined around the peak; +inf when A + B₂K is not Schur stable.
double ClosedLoopL2GainBySweep(const L2System& system, const Eigen::MatrixXd& k, int points = 2000);

}  // namespace bagflow::mpc
