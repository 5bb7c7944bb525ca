#pragma once
/// \file
/// Perron–Frobenius structure of a positive matrix (thesis App. 5.A): irreducibility, index of cyclicity h,
/// the spectral partition σ^ρ / σ⁻ with the A₁/A₂ split of Def. 5.22, the Frobenius eigenvectors v_f,i and
/// the limit generators A_f,i b of Def. 5.24, and the root conditions (C1)–(C4) of Thm 5.26 (the corrected
/// Thm 5.12, App. 5.B) on which Thms 5.13 and 5.15 rest.
///
/// Structural facts (irreducibility, h, cyclic classes) come from the digraph of A and are exact. Decisions
/// on eigenvalues (is it zero, is it positive, are two moduli equal, is an angle a rational multiple of 2π)
/// take the explicit tolerances of SpectralOptions, because data such as the thesis' four-decimal matrices
/// only approximate the intended spectra.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace bagflow::positive {

using Complex = std::complex<double>;

/// Tolerances of every spectral decision.
struct SpectralOptions {
  /// Relative modulus tolerance: |λ| ≤ modulus_tol·ρ(A) counts as λ = 0; moduli r, s > 0 count as equal when
  /// |r − s| ≤ modulus_tol·max(r, s); eigenvalues λ, μ count as equal when |λ − μ| ≤ modulus_tol·max(|λ|,
  /// |μ|). 1e-3 suits data given to four decimals (the thesis' examples).
  double modulus_tol = 1e-3;
  /// Polar angles (radians) count as equal when they differ by at most this; λ ≠ 0 is positive when
  /// |arg λ| ≤ angle_tol_rad.
  double angle_tol_rad = 1e-3;
  /// A polar angle counts as a rational multiple of 2π only as p/q·2π with q ≤ this (every real number is
  /// close to some rational; the bound makes "rational" decidable on floating-point data).
  int max_root_of_unity_order = 24;
  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

/// The digraph structure of A (edge i → j when A(i, j) > 0).
struct CyclicStructure {
  bool irreducible = false;       ///< A ≠ 0 and the digraph is strongly connected (Def. 5.20)
  int index_of_cyclicity = 0;     ///< h: gcd of the cycle lengths (= Def. 5.21's count); 0 when reducible
  std::vector<int> cyclic_class;  ///< class 0..h−1 of each state: A(i, j) > 0 only when class(j) =
                                  ///< class(i) + 1 mod h (the Frobenius form (5.37)); empty when reducible
};

/// Irreducibility, h and the cyclic classes of a square A ≥ 0 (exact; no tolerance).
CyclicStructure AnalyzeCyclicStructure(const Eigen::MatrixXd& a);

/// The spectrum of A and its partition (Def. 5.22).
struct SpectralPartition {
  std::vector<Complex> spectrum;  ///< all n eigenvalues, by decreasing modulus then increasing angle
  double spectral_radius = 0.0;   ///< ρ(A)
  double zero_threshold = 0.0;    ///< modulus_tol·ρ(A): eigenvalues at most this count as 0
  int peripheral_count = 0;       ///< eigenvalues with |λ| = ρ(A) up to modulus_tol (Def. 5.21's count)
  std::vector<Complex> sigma_rho;  ///< σ^ρ(A) = spec(A₁); for irreducible A the h values nearest ρ·e^{2πij/h}
  std::vector<Complex> sigma_minus;     ///< σ⁻(A) = spec(A₂), Def. 5.22
  double rho_a2 = 0.0;                  ///< ρ(A₂) (0 when A₂ is empty)
  std::vector<Complex> sigma_rho_a2;    ///< σ^ρ(A₂): spec(A₂) with |λ| = ρ(A₂) up to modulus_tol
  std::vector<Complex> sigma_minus_a2;  ///< σ⁻(A₂): the rest of spec(A₂)
  std::vector<std::string> warnings;  ///< e.g. the tolerance count of σ^ρ disagrees with h from the digraph
};

/// Eigenvalues (Eigen's EigenSolver) and their partition. For irreducible A, σ^ρ(A) is the h eigenvalues
/// nearest ρ(A)·e^{2πij/h} (Perron–Frobenius: exactly these, all simple), with a warning when one is farther
/// than modulus_tol·ρ(A). For reducible A, σ^ρ(A) is decided by the modulus tolerance.
SpectralPartition PartitionSpectrum(const Eigen::MatrixXd& a, const CyclicStructure& cyclic,
                                    const SpectralOptions& options);

/// The Frobenius data of an irreducible A.
struct FrobeniusData {
  double rho = 0.0;       ///< the Perron root ρ(A)
  Eigen::VectorXd right;  ///< right Perron vector (A v = ρ v, v > 0, ‖v‖₁ = 1)
  Eigen::VectorXd left;   ///< left Perron vector (wᵀA = ρ wᵀ, w > 0, ‖w‖₁ = 1)
  Eigen::MatrixXd v_f;    ///< n×h: v_f,j = v restricted to cyclic class j, the positive eigenvectors of A^h
                          ///< at ρ^h (Def. 5.24), each scaled to unit ∞-norm
  Eigen::MatrixXd limit_projector;  ///< A_f,0 = lim_k (A/ρ)^{hk} = Σ_j v_j w_jᵀ/(w_jᵀ v_j)
};

/// Perron vectors, v_f,j and A_f,0 of an irreducible A. Precondition: cyclic.irreducible.
FrobeniusData ComputeFrobeniusData(const Eigen::MatrixXd& a, const CyclicStructure& cyclic);

/// The limit generators A_f,i b = A_f,0 A^i b, i = 0..h−1 (Def. 5.24), as the columns of an n×h matrix, each
/// scaled to unit ∞-norm.
Eigen::MatrixXd LimitGenerators(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                const FrobeniusData& frob);

/// Conditions (C1)–(C4) of Thm 5.26 (Benvenuti–Farina's corrected Thm 5.12) on the roots of a monic real
/// polynomial P: P divides a polynomial x^m − Σ c_i x^i with c ≥ 0 (P has a nonnegative recursion) iff, in
/// case P has a positive root r: (C1) r ≥ |α| for every root α; (C2) every root α with |α| = r has α/r a root
/// of unity; (C3) those roots are simple; (C4) with d the least integer such that ε^d = 1 for *all* such ε =
/// α/r, P has no root sω with 0 < s < r and ω^d = 1.
struct RecursionConditions {
  bool has_positive_root = false;
  double positive_root = 0.0;                       ///< r: the largest positive root (when has_positive_root)
  bool c1 = true, c2 = true, c3 = true, c4 = true;  ///< each true when it holds (vacuously without r)
  int order_d = 0;  ///< d of (C4): lcm of base_order and the orders of the α/r (0 when not reached)
  std::vector<int> peripheral_orders;  ///< order of each α/r on |α| = r (0 when not a root of unity)
  std::string failure;                 ///< the first condition that fails, with the root; "" when all hold
  bool holds() const { return c1 && c2 && c3 && c4; }
};

/// Evaluates (C1)–(C4) on `roots` (with multiplicity). Roots with |α| ≤ zero_threshold count as 0 (never
/// positive, never of the form sω with s > 0). `base_order` is folded into d (d = lcm(base_order, orders)):
/// 1 gives Thm 5.26 exactly; h gives the thesis' Mh of Lemma 5.23 used in Thm 5.13 (c4).
RecursionConditions CheckRecursionConditions(const std::vector<Complex>& roots, double zero_threshold,
                                             const SpectralOptions& options, int base_order = 1);

/// The least q ≤ options.max_root_of_unity_order with |arg z − 2πp/q| ≤ angle_tol_rad for an integer p, or 0
/// when there is none (z ≠ 0).
int RootOfUnityOrder(Complex z, const SpectralOptions& options);

/// Formats λ as "0.9", "-0.8" or "1 + 1i" with `digits` significant digits.
std::string FormatComplex(Complex z, int digits = 6);

}  // namespace bagflow::positive
