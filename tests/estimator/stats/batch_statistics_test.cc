// Distribution functions of the adjustment tests against tabulated values.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/stats/baarda.h"

namespace azt {
namespace batch {
namespace {

// Tables give 6 significant digits.
constexpr double kTableRelTol = 2e-6;

TEST(BatchStatistics, ChiSquareQuantileMatchesTables) {
  // chi^2_{dof, p} (Abramowitz & Stegun table 26.8; NIST handbook 1.3.6.7.4).
  struct Row {
    double p, dof, x;
  };
  const Row rows[] = {{0.95, 1, 3.841459},   {0.95, 2, 5.991465},
                      {0.95, 10, 18.307038}, {0.95, 100, 124.342113},
                      {0.05, 10, 3.940299},  {0.999, 5, 20.515006},
                      {0.99, 30, 50.892181}, {0.5, 1, 0.454936}};
  for (const Row& r : rows) {
    EXPECT_NEAR(ChiSquareQuantile(r.p, r.dof) / r.x, 1.0, kTableRelTol)
        << "p " << r.p << " dof " << r.dof;
    EXPECT_NEAR(ChiSquareCdf(r.x, r.dof), r.p, 1e-6);
  }
}

TEST(BatchStatistics, ChiSquareQuantileLargeDof) {
  // For large dof the quantile tends to dof + z sqrt(2 dof) (+ O(1)):
  // with dof = 1e6, z(0.95) = 1.644854, the Wilson-Hilferty value
  // dof (1 - h + z sqrt(h))^3, h = 2/(9 dof), is exact to ~1e-9 relative.
  const double dof = 1e6, z = 1.6448536269514722, h = 2.0 / (9.0 * dof);
  const double wh = dof * std::pow(1.0 - h + z * std::sqrt(h), 3);
  EXPECT_NEAR(ChiSquareQuantile(0.95, dof) / wh, 1.0, 1e-8);
  EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(0.95, dof), dof), 0.95, 1e-9);
}

TEST(BatchStatistics, NormalQuantileAndBaarda) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963985, 1e-9);
  EXPECT_NEAR(NormalQuantile(1.0 - 0.0005), 3.290526731, 1e-9);
  EXPECT_NEAR(NormalQuantile(0.8), 0.841621234, 1e-9);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902, 1e-8);
  // Baarda's delta0 for alpha0 = 0.1 %, beta = 80 %: 4.13 (Baarda 1968).
  EXPECT_NEAR(BaardaNonCentrality(0.001, 0.80), 4.132, 1e-3);
}

TEST(BatchStatistics, GammaEdgeCases) {
  EXPECT_EQ(RegularizedGammaP(2.0, 0.0), 0.0);
  EXPECT_NEAR(RegularizedGammaP(1.0, 1.0), 1.0 - std::exp(-1.0), 1e-14);
  EXPECT_NEAR(RegularizedGammaP(1.0, 50.0), 1.0, 1e-14);
}

}  // namespace
}  // namespace batch
}  // namespace azt
