#pragma once
/// \file
/// Density-dependent travel-time models of the traffic literature, as the travel-time study compares them
/// with SUMO (docs/travel-time.md, "Models"): a cart enters a track of length s at free-flow speed v_f
/// when ρ carts per metre are on it; each model gives its speed or time, and a least-squares fit of its
/// parameters to measured traversals. Pure functions: no scenario, no SUMO.
///  - Greenshields: v(ρ) = v_f·(1 − ρ/ρ_G), ρ_G the fitted jam density;
///  - triangular fundamental diagram: q(ρ) = min(v_f·ρ, w·(ρ_jam − ρ)), so v(ρ) = min(v_f, w·(ρ_jam/ρ − 1)),
///    w the fitted backward wave speed, ρ_jam = 1 / (cart length + gap) fixed;
///  - BPR: t = t_0·(1 + α·(ρ/ρ_jam)^β), t_0 = s / v_f, α and β fitted.
/// A speed model's time is s / v with v at least kMinSpeedShare × v_f, so that a full track gives a long but
/// finite time (a cart in a standing queue still leaves it eventually).

#include <vector>

namespace bagflow::studies {

/// The floor of a speed model's speed, as a share of v_f.
inline constexpr double kMinSpeedShare = 0.01;

/// One measured traversal as the fits read it.
struct DensityObservation {
  double length_m = 0.0;           ///< s
  double free_speed_mps = 0.0;     ///< v_f
  double density_per_m = 0.0;      ///< ρ at entry: carts on the track / s
  double jam_density_per_m = 0.0;  ///< ρ_jam = 1 / l_DCV
  double travel_s = 0.0;           ///< measured, > 0
};

struct GreenshieldsParams {
  double jam_density_per_m = 0.0;  ///< ρ_G; 0: no fit (free flow)
};
struct TriangularParams {
  double wave_speed_mps = 0.0;  ///< w; 0: no fit (free flow)
};
struct BprParams {
  double alpha = 0.0;
  double beta = 1.0;
};

double GreenshieldsTravelS(const GreenshieldsParams& p, double length_m, double free_speed_mps,
                           double density_per_m);
double TriangularTravelS(const TriangularParams& p, double length_m, double free_speed_mps,
                         double density_per_m, double jam_density_per_m);
double BprTravelS(const BprParams& p, double length_m, double free_speed_mps, double density_per_m,
                  double jam_density_per_m);

/// The fits are least squares in the time (the quantity the study's errors are in), so a model is fitted to
/// be judged by the measure it is judged by. The one-parameter fits search a log-spaced grid and refine the
/// best cell by golden section; no fit (parameter 0, free flow) when no traversal with ρ > 0 is more than
/// 1 % slower than free flow.
/// ρ_G in [0.05, 50] × ρ_jam (the largest ρ_jam of the observations).
GreenshieldsParams FitGreenshields(const std::vector<DensityObservation>& obs);
/// w in [0.001, 1000] m/s.
TriangularParams FitTriangular(const std::vector<DensityObservation>& obs);
/// For each β on a grid of step 0.01 over [0.5, 20] the best α ≥ 0 in closed form, the pair with the
/// smallest squared error kept. α 0 (free flow) when nothing is slower than t_0.
BprParams FitBpr(const std::vector<DensityObservation>& obs);

}  // namespace bagflow::studies
