#include "positive/spectrum.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <queue>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace bagflow::positive {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Breadth-first levels from state 0 along edges i → j (A(i, j) > 0), or along reversed edges; −1 when a
/// state is not reached.
std::vector<int> BfsLevels(const Eigen::MatrixXd& a, bool reversed) {
  const int n = static_cast<int>(a.rows());
  std::vector<int> level(n, -1);
  std::queue<int> frontier;
  level[0] = 0;
  frontier.push(0);
  while (!frontier.empty()) {
    const int u = frontier.front();
    frontier.pop();
    for (int v = 0; v < n; ++v) {
      const double entry = reversed ? a(v, u) : a(u, v);
      if (entry > 0.0 && level[v] < 0) {
        level[v] = level[u] + 1;
        frontier.push(v);
      }
    }
  }
  return level;
}

bool AllReached(const std::vector<int>& level) {
  return std::all_of(level.begin(), level.end(), [](int l) { return l >= 0; });
}

bool ModuliEqual(double r, double s, const SpectralOptions& options) {
  return std::abs(r - s) <= options.modulus_tol * std::max(r, s);
}

bool IsPositive(Complex z, double zero_threshold, const SpectralOptions& options) {
  return std::abs(z) > zero_threshold && std::abs(std::arg(z)) <= options.angle_tol_rad;
}

void SortSpectrum(std::vector<Complex>& values) {
  std::sort(values.begin(), values.end(), [](Complex x, Complex y) {
    const double mx = std::abs(x), my = std::abs(y);
    if (std::abs(mx - my) > 1e-12 * std::max(mx, my)) return mx > my;
    const double ax = std::abs(std::arg(x)), ay = std::abs(std::arg(y));
    if (ax != ay) return ax < ay;
    return x.imag() > y.imag();
  });
}

/// σ^ρ(A) for irreducible A: the h eigenvalues nearest ρ·e^{2πij/h} (Perron–Frobenius [9, Th. 2.2.20]).
void SplitIrreducible(int h, SpectralPartition& part, const SpectralOptions& options) {
  std::vector<bool> used(part.spectrum.size(), false);
  for (int j = 0; j < h; ++j) {
    const Complex target = std::polar(part.spectral_radius, kTwoPi * j / h);
    int best = -1;
    for (int i = 0; i < static_cast<int>(part.spectrum.size()); ++i) {
      if (!used[i] &&
          (best < 0 || std::abs(part.spectrum[i] - target) < std::abs(part.spectrum[best] - target))) {
        best = i;
      }
    }
    used[best] = true;
    part.sigma_rho.push_back(part.spectrum[best]);
    if (std::abs(part.spectrum[best] - target) > options.modulus_tol * part.spectral_radius) {
      part.warnings.push_back(fmt::format(
          "eigenvalue {} is the nearest to rho*exp(2*pi*i*{}/{}) = {} but differs by more than the modulus "
          "tolerance",
          FormatComplex(part.spectrum[best]), j, h, FormatComplex(target)));
    }
  }
  for (std::size_t i = 0; i < part.spectrum.size(); ++i) {
    if (!used[i]) part.sigma_minus.push_back(part.spectrum[i]);
  }
  if (part.peripheral_count != h) {
    part.warnings.push_back(fmt::format(
        "{} eigenvalues have modulus rho(A) within the modulus tolerance but the digraph gives h = {}; the "
        "partition uses h",
        part.peripheral_count, h));
  }
}

void Fail(RecursionConditions& result, bool& flag, std::string message) {
  flag = false;
  if (result.failure.empty()) result.failure = std::move(message);
}

/// (C2) every root on |α| = r has α/r a root of unity, (C3) those roots are simple; returns
/// d = lcm(base_order, orders).
int CheckPeriphery(const std::vector<Complex>& peripheral, double r, const SpectralOptions& options,
                   int base_order, RecursionConditions& result) {
  int d = base_order;
  for (const Complex& z : peripheral) {
    const int q = RootOfUnityOrder(z, options);
    result.peripheral_orders.push_back(q);
    if (q == 0) {
      Fail(result, result.c2,
           fmt::format(
               "(C2) fails: root {} has |root| = r = {:.6g} but its angle is not 2*pi*p/q with q <= {}",
               FormatComplex(z), r, options.max_root_of_unity_order));
    } else {
      d = std::lcm(d, q);
    }
  }
  for (std::size_t i = 0; i < peripheral.size(); ++i) {
    for (std::size_t j = i + 1; j < peripheral.size(); ++j) {
      if (std::abs(peripheral[i] - peripheral[j]) <= options.modulus_tol * r) {
        Fail(result, result.c3,
             fmt::format("(C3) fails: root {} on |root| = r = {:.6g} is not simple",
                         FormatComplex(peripheral[i]), r));
      }
    }
  }
  return d;
}

/// (C4) with ONE d for all peripheral roots (Thm 5.26; Thm 5.12's per-group k is the error of App. 5.B): no
/// root sω with 0 < s < r and ω^d = 1.
void CheckC4(const std::vector<Complex>& roots, double r, int d, double zero_threshold,
             const SpectralOptions& options, RecursionConditions& result) {
  result.order_d = d;
  for (const Complex& z : roots) {
    const double s = std::abs(z);
    if (s <= zero_threshold || s >= r || ModuliEqual(s, r, options)) continue;
    const double angle = std::arg(z);
    const double m = std::round(angle * d / kTwoPi);
    if (std::abs(angle - kTwoPi * m / d) <= options.angle_tol_rad) {
      Fail(result, result.c4,
           fmt::format("(C4) fails: root {} = s*w with s = {:.6g} < r = {:.6g} and w^{} = 1",
                       FormatComplex(z), s, r, d));
    }
  }
}

}  // namespace

std::string SpectralOptions::Validate() const {
  if (!(modulus_tol > 0.0 && modulus_tol < 1.0)) {
    return fmt::format("spectral modulus_tol {} must be in (0, 1)", modulus_tol);
  }
  if (!(angle_tol_rad > 0.0 && angle_tol_rad < 0.1)) {
    return fmt::format("spectral angle_tol_rad {} must be in (0, 0.1)", angle_tol_rad);
  }
  if (max_root_of_unity_order < 1 || max_root_of_unity_order > 1000) {
    return fmt::format("spectral max_root_of_unity_order {} must be in [1, 1000]", max_root_of_unity_order);
  }
  return {};
}

CyclicStructure AnalyzeCyclicStructure(const Eigen::MatrixXd& a) {
  BAGFLOW_ASSERT(a.rows() == a.cols(), "A is {}x{}", a.rows(), a.cols());
  CyclicStructure result;
  const int n = static_cast<int>(a.rows());
  if (n == 0 || (a.array() > 0.0).count() == 0) return result;  // Def. 5.20: irreducible needs A ≠ 0
  const std::vector<int> level = BfsLevels(a, false);
  if (!AllReached(level) || !AllReached(BfsLevels(a, true))) return result;
  // h = gcd over edges of level(i) + 1 − level(j): the gcd of all cycle lengths of a strongly connected
  // digraph.
  int h = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (a(i, j) > 0.0) h = std::gcd(h, std::abs(level[i] + 1 - level[j]));
    }
  }
  BAGFLOW_ASSERT(h >= 1, "a strongly connected digraph has a cycle");
  result.irreducible = true;
  result.index_of_cyclicity = h;
  result.cyclic_class.resize(n);
  for (int i = 0; i < n; ++i) result.cyclic_class[i] = level[i] % h;
  return result;
}

SpectralPartition PartitionSpectrum(const Eigen::MatrixXd& a, const CyclicStructure& cyclic,
                                    const SpectralOptions& options) {
  SpectralPartition part;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {  // a numerical outcome, not a bug
    throw core::RuntimeError(
        fmt::format("the eigenvalue iteration did not converge on the {}x{} matrix A", a.rows(), a.cols()));
  }
  for (int i = 0; i < a.rows(); ++i) part.spectrum.push_back(solver.eigenvalues()[i]);
  SortSpectrum(part.spectrum);
  part.spectral_radius = part.spectrum.empty() ? 0.0 : std::abs(part.spectrum.front());
  part.zero_threshold = options.modulus_tol * part.spectral_radius;
  for (const Complex& z : part.spectrum) {
    if (ModuliEqual(std::abs(z), part.spectral_radius, options)) ++part.peripheral_count;
  }
  if (cyclic.irreducible) {
    SplitIrreducible(cyclic.index_of_cyclicity, part, options);
  } else {
    for (const Complex& z : part.spectrum) {
      (ModuliEqual(std::abs(z), part.spectral_radius, options) ? part.sigma_rho : part.sigma_minus)
          .push_back(z);
    }
  }
  for (const Complex& z : part.sigma_minus) part.rho_a2 = std::max(part.rho_a2, std::abs(z));
  for (const Complex& z : part.sigma_minus) {
    const bool on_circle =
        part.rho_a2 <= part.zero_threshold || ModuliEqual(std::abs(z), part.rho_a2, options);
    (on_circle ? part.sigma_rho_a2 : part.sigma_minus_a2).push_back(z);
  }
  return part;
}

FrobeniusData ComputeFrobeniusData(const Eigen::MatrixXd& a, const CyclicStructure& cyclic) {
  BAGFLOW_ASSERT(cyclic.irreducible, "Frobenius data need an irreducible matrix");
  const auto perron_vector = [](const Eigen::MatrixXd& m, double& rho) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(m, /*computeEigenvectors=*/true);
    if (solver.info() != Eigen::Success) {  // a numerical outcome, not a bug
      throw core::RuntimeError("the eigenvalue iteration did not converge on a block of A");
    }
    Eigen::Index best = 0;
    solver.eigenvalues().real().maxCoeff(&best);  // ρ has the largest real part of all eigenvalues
    rho = solver.eigenvalues()[best].real();
    Eigen::VectorXd v = solver.eigenvectors().col(best).real();
    if (v.sum() < 0.0) v = -v;
    v = v.cwiseMax(0.0);  // removes round-off of the opposite sign; the Perron vector is > 0
    return Eigen::VectorXd(v / v.sum());
  };
  FrobeniusData frob;
  double rho_left = 0.0;
  frob.right = perron_vector(a, frob.rho);
  frob.left = perron_vector(a.transpose(), rho_left);
  const int n = static_cast<int>(a.rows());
  const int h = cyclic.index_of_cyclicity;
  frob.v_f = Eigen::MatrixXd::Zero(n, h);
  frob.limit_projector = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < h; ++j) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n), w = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      if (cyclic.cyclic_class[i] == j) v[i] = frob.right[i], w[i] = frob.left[i];
    }
    // A^h is block-diagonal over the cyclic classes with primitive blocks of Perron root ρ^h, so
    // lim (A/ρ)^{hk} = Σ_j v_j w_jᵀ / (w_jᵀ v_j) (proof of Lemma 5.25).
    frob.limit_projector += v * w.transpose() / w.dot(v);
    frob.v_f.col(j) = v / v.maxCoeff();
  }
  return frob;
}

Eigen::MatrixXd LimitGenerators(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                const FrobeniusData& frob) {
  const int h = static_cast<int>(frob.v_f.cols());
  Eigen::MatrixXd generators(a.rows(), h);
  Eigen::VectorXd power = b / b.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < h; ++i) {
    const Eigen::VectorXd g = frob.limit_projector * power;  // A_f,i b = A_f,0 A^i b (Def. 5.24)
    generators.col(i) = g / g.lpNorm<Eigen::Infinity>();
    power = a * power;
    power /= power.lpNorm<Eigen::Infinity>();
  }
  return generators;
}

int RootOfUnityOrder(Complex z, const SpectralOptions& options) {
  const double angle = std::arg(z);
  for (int q = 1; q <= options.max_root_of_unity_order; ++q) {
    const double p = std::round(angle * q / kTwoPi);
    if (std::abs(angle - kTwoPi * p / q) <= options.angle_tol_rad) return q;
  }
  return 0;
}

RecursionConditions CheckRecursionConditions(const std::vector<Complex>& roots, double zero_threshold,
                                             const SpectralOptions& options, int base_order) {
  RecursionConditions result;
  double max_modulus = 0.0;
  std::vector<double> positive;
  for (const Complex& z : roots) {
    if (std::abs(z) <= zero_threshold) continue;
    max_modulus = std::max(max_modulus, std::abs(z));
    if (IsPositive(z, zero_threshold, options)) positive.push_back(std::abs(z));
  }
  if (positive.empty()) return result;  // (C) holds vacuously
  result.has_positive_root = true;
  const double r = *std::max_element(positive.begin(), positive.end());
  result.positive_root = r;
  // (C1) for every positive root s: s ≥ |α| for all roots α.
  for (double s : positive) {
    if (s < max_modulus && !ModuliEqual(s, max_modulus, options)) {
      Fail(result, result.c1,
           fmt::format("(C1) fails: positive root {:.6g} < max |root| = {:.6g}", s, max_modulus));
    }
  }
  std::vector<Complex> peripheral;
  for (const Complex& z : roots) {
    if (std::abs(z) > zero_threshold && ModuliEqual(std::abs(z), r, options)) peripheral.push_back(z);
  }
  const int d = CheckPeriphery(peripheral, r, options, base_order, result);
  if (result.c2) CheckC4(roots, r, d, zero_threshold, options, result);  // d is undefined without (C2)
  return result;
}

std::string FormatComplex(Complex z, int digits) {
  const double scale = std::max(1.0, std::abs(z));
  if (std::abs(z.imag()) <= 1e-12 * scale)
    return fmt::format("{:.{}g}", z.real() == 0.0 ? 0.0 : z.real(), digits);
  return fmt::format("{:.{}g} {} {:.{}g}i", z.real(), digits, z.imag() < 0 ? '-' : '+', std::abs(z.imag()),
                     digits);
}

}  // namespace bagflow::positive
