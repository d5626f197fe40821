#include "estimator/stats/chi_square.h"

#include <gtest/gtest.h>

#include <cmath>

namespace azt {
namespace {

// Published table values carry 4-6 significant digits.
constexpr double kTableTol = 2e-5;
// Inversion of our own CDF: limited by the iteration's stopping rule.
constexpr double kRoundTripTol = 1e-10;

TEST(ChiSquare, NormalQuantileKnownValues) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963985, 1e-9);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.1586552539), -1.0, 1e-8);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902, 1e-7);
}

TEST(ChiSquare, CdfOfTwoDofIsExponential) {
  for (double x : {0.01, 0.5, 2.0, 10.0, 50.0}) {
    EXPECT_NEAR(ChiSquareCdf(x, 2.0), 1.0 - std::exp(-x / 2.0), 1e-14);
  }
}

TEST(ChiSquare, QuantilesMatchTables) {
  // Abramowitz & Stegun table 26.8 / standard chi-square tables.
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1.0), 3.841459, kTableTol * 3.84);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 10.0), 20.48318, kTableTol * 20.5);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 10.0), 3.246973, kTableTol * 3.25);
  EXPECT_NEAR(ChiSquareQuantile(0.99, 100.0), 135.8067, kTableTol * 136);
  EXPECT_NEAR(ChiSquareQuantile(0.005, 3.0), 0.07172177, kTableTol * 0.0717);
}

TEST(ChiSquare, QuantileInvertsCdfForRealDof) {
  for (double nu : {0.3, 1.0, 1.7, 4.5, 33.3, 1000.0, 15000.0}) {
    for (double p : {1e-6, 0.0015, 0.1585, 0.5, 0.8415, 0.999}) {
      const double x = ChiSquareQuantile(p, nu);
      EXPECT_NEAR(ChiSquareCdf(x, nu), p, kRoundTripTol * std::max(p, 1e-3))
          << "nu " << nu << " p " << p;
    }
  }
}

TEST(ChiSquare, WilsonHilfertyIsGoodAtLargeDof) {
  // The Allan code switches to Wilson-Hilferty above edf 2e4.
  for (double p : {0.0015, 0.1585, 0.8415, 0.9985}) {
    const double exact = ChiSquareQuantile(p, 2e4);
    EXPECT_NEAR(ChiSquareQuantileWilsonHilferty(p, 2e4) / exact, 1.0, 5e-7);
  }
  // ... and poor at small dof (why the exact inversion exists).
  EXPECT_GT(std::fabs(ChiSquareQuantileWilsonHilferty(0.005, 1.0) /
                          ChiSquareQuantile(0.005, 1.0) -
                      1.0),
            0.1);
}

}  // namespace
}  // namespace azt
