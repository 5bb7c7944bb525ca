// The density models' fits (studies/density_models.h) recover the parameters synthetic traversals were made
// with, and give free flow when nothing is slower than free flow.

#include "studies/density_models.h"

#include <vector>

#include <gtest/gtest.h>

namespace bagflow::studies {
namespace {

constexpr double kJam = 1.0 / 1.3;  // ch4-robust: 1.2 m carts, 0.1 m gap

// Traversals of 64 m and 30 m tracks at 8 m/s over densities 0 … 0.95·ρ_jam, timed by `travel`.
template <typename Travel>
std::vector<DensityObservation> Synthetic(Travel travel) {
  std::vector<DensityObservation> obs;
  for (const double length : {64.0, 30.0}) {
    for (int i = 0; i <= 40; ++i) {
      const double rho = 0.95 * kJam * i / 40.0;
      obs.push_back({length, 8.0, rho, kJam, travel(length, rho)});
    }
  }
  return obs;
}

TEST(DensityModelFits, GreenshieldsRecoversItsJamDensity) {
  const GreenshieldsParams truth{1.1};
  const auto obs = Synthetic([&](double s, double rho) { return GreenshieldsTravelS(truth, s, 8.0, rho); });
  EXPECT_NEAR(FitGreenshields(obs).jam_density_per_m, 1.1, 1e-4);
  // By hand: half of ρ_G halves the speed, 64 m at 4 m/s.
  EXPECT_DOUBLE_EQ(GreenshieldsTravelS(truth, 64.0, 8.0, 0.55), 16.0);
}

TEST(DensityModelFits, TriangularRecoversItsWaveSpeed) {
  const TriangularParams truth{0.9};
  const auto obs =
      Synthetic([&](double s, double rho) { return TriangularTravelS(truth, s, 8.0, rho, kJam); });
  EXPECT_NEAR(FitTriangular(obs).wave_speed_mps, 0.9, 1e-4);
  // By hand: at ρ = ρ_jam / 2 the congested branch gives v = w·(2 − 1) = 0.9 m/s (below v_f).
  EXPECT_DOUBLE_EQ(TriangularTravelS(truth, 64.0, 8.0, kJam / 2, kJam), 64.0 / 0.9);
  // Free flow below the critical density ρ_c = w·ρ_jam / (v_f + w).
  EXPECT_DOUBLE_EQ(TriangularTravelS(truth, 64.0, 8.0, 0.05, kJam), 8.0);
}

TEST(DensityModelFits, BprRecoversAlphaAndBeta) {
  const BprParams truth{2.5, 3.0};
  const auto obs = Synthetic([&](double s, double rho) { return BprTravelS(truth, s, 8.0, rho, kJam); });
  const BprParams fit = FitBpr(obs);
  EXPECT_NEAR(fit.alpha, 2.5, 1e-6);
  EXPECT_NEAR(fit.beta, 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(BprTravelS(truth, 64.0, 8.0, kJam, kJam), 8.0 * 3.5);
}

TEST(DensityModelFits, FreeFlowDataFitsNoCongestion) {
  const auto obs = Synthetic([](double s, double) { return s / 8.0; });
  EXPECT_EQ(FitGreenshields(obs).jam_density_per_m, 0.0);
  EXPECT_EQ(FitTriangular(obs).wave_speed_mps, 0.0);
  EXPECT_EQ(FitBpr(obs).alpha, 0.0);
  // No fit predicts free flow at any density.
  EXPECT_DOUBLE_EQ(GreenshieldsTravelS({}, 64.0, 8.0, 0.7), 8.0);
  EXPECT_DOUBLE_EQ(TriangularTravelS({}, 64.0, 8.0, 0.7, kJam), 8.0);
}

TEST(DensityModelFits, AFullTrackGivesTheFloorSpeed) {
  // At jam density the speed models floor the speed at 1 % of v_f: 64 m at 0.08 m/s.
  EXPECT_DOUBLE_EQ(TriangularTravelS({0.9}, 64.0, 8.0, kJam, kJam), 800.0);
  EXPECT_DOUBLE_EQ(GreenshieldsTravelS({kJam}, 64.0, 8.0, kJam), 800.0);
}

}  // namespace
}  // namespace bagflow::studies
