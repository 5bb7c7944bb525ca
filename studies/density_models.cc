#include "studies/density_models.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bagflow::studies {

namespace {

double SpeedTravelS(double length_m, double free_speed_mps, double speed_mps) {
  return length_m / std::max(speed_mps, kMinSpeedShare * free_speed_mps);
}

}  // namespace

double GreenshieldsTravelS(const GreenshieldsParams& p, double length_m, double free_speed_mps,
                           double density_per_m) {
  if (!(p.jam_density_per_m > 0)) return length_m / free_speed_mps;
  return SpeedTravelS(length_m, free_speed_mps, free_speed_mps * (1.0 - density_per_m / p.jam_density_per_m));
}

double TriangularTravelS(const TriangularParams& p, double length_m, double free_speed_mps,
                         double density_per_m, double jam_density_per_m) {
  if (!(p.wave_speed_mps > 0) || density_per_m <= 0) return length_m / free_speed_mps;
  // v = q / ρ: min(v_f, w·(ρ_jam/ρ − 1)); at or above jam density nothing moves (the floor speed).
  const double congested_mps = p.wave_speed_mps * (jam_density_per_m / density_per_m - 1.0);
  return SpeedTravelS(length_m, free_speed_mps, std::min(free_speed_mps, congested_mps));
}

double BprTravelS(const BprParams& p, double length_m, double free_speed_mps, double density_per_m,
                  double jam_density_per_m) {
  const double ratio = std::max(0.0, density_per_m / jam_density_per_m);
  return length_m / free_speed_mps * (1.0 + p.alpha * std::pow(ratio, p.beta));
}

namespace {

// Σ (predicted − measured)² of a one-parameter model.
template <typename Predict>
double SquaredError(const std::vector<DensityObservation>& obs, double param, Predict predict) {
  double sse = 0.0;
  for (const DensityObservation& o : obs) {
    const double e = predict(param, o) - o.travel_s;
    sse += e * e;
  }
  return sse;
}

// The parameter in [lo, hi] with the smallest squared error: a log-spaced grid, then golden-section search
// between the best point's neighbours (the error need not be convex over the whole range).
template <typename Predict>
double MinimiseLogGrid(const std::vector<DensityObservation>& obs, double lo, double hi, Predict predict) {
  constexpr int kGrid = 400;
  const double step = std::log(hi / lo) / kGrid;
  int best = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kGrid; ++i) {
    const double sse = SquaredError(obs, lo * std::exp(step * i), predict);
    if (sse < best_sse) {
      best_sse = sse;
      best = i;
    }
  }
  double a = std::log(lo) + step * std::max(0, best - 1), b = std::log(lo) + step * std::min(kGrid, best + 1);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (SquaredError(obs, std::exp(c), predict) < SquaredError(obs, std::exp(d), predict)) {
      b = d;
    } else {
      a = c;
    }
  }
  return std::exp(0.5 * (a + b));
}

bool AnySlowerThanFreeFlow(const std::vector<DensityObservation>& obs) {
  for (const DensityObservation& o : obs) {
    if (o.density_per_m > 0 && o.travel_s > 1.01 * o.length_m / o.free_speed_mps) return true;
  }
  return false;
}

}  // namespace

GreenshieldsParams FitGreenshields(const std::vector<DensityObservation>& obs) {
  if (!AnySlowerThanFreeFlow(obs)) return {};
  double rho_jam = 0.0;
  for (const DensityObservation& o : obs) rho_jam = std::max(rho_jam, o.jam_density_per_m);
  return {MinimiseLogGrid(obs, 0.05 * rho_jam, 50.0 * rho_jam, [](double rho_g, const DensityObservation& o) {
    return GreenshieldsTravelS({rho_g}, o.length_m, o.free_speed_mps, o.density_per_m);
  })};
}

TriangularParams FitTriangular(const std::vector<DensityObservation>& obs) {
  if (!AnySlowerThanFreeFlow(obs)) return {};
  return {MinimiseLogGrid(obs, 1e-3, 1e3, [](double w, const DensityObservation& o) {
    return TriangularTravelS({w}, o.length_m, o.free_speed_mps, o.density_per_m, o.jam_density_per_m);
  })};
}

BprParams FitBpr(const std::vector<DensityObservation>& obs) {
  // t − t_0 = α·t_0·g, g = (ρ/ρ_jam)^β: for fixed β, α = Σ t_0·g·(t − t_0) / Σ (t_0·g)².
  BprParams best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 1950; ++i) {
    const double beta = 0.5 + 0.01 * i;
    double num = 0.0, den = 0.0;
    for (const DensityObservation& o : obs) {
      const double t0 = o.length_m / o.free_speed_mps;
      const double x = t0 * std::pow(std::max(0.0, o.density_per_m / o.jam_density_per_m), beta);
      num += x * (o.travel_s - t0);
      den += x * x;
    }
    const double alpha = den > 0 ? std::max(0.0, num / den) : 0.0;
    double sse = 0.0;
    for (const DensityObservation& o : obs) {
      const double e =
          BprTravelS({alpha, beta}, o.length_m, o.free_speed_mps, o.density_per_m, o.jam_density_per_m) -
          o.travel_s;
      sse += e * e;
    }
    if (sse < best_sse) {
      best_sse = sse;
      best = {alpha, beta};
    }
  }
  if (best.alpha == 0.0) best.beta = 1.0;
  return best;
}

}  // namespace bagflow::studies
