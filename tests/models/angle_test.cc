#include "models/angle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "tests/test_util.h"

namespace azt {
namespace {

TEST(Angle, ConversionsRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = u(rng);
    EXPECT_NEAR(RadToGon(GonToRad(x)), x, 1e-12);
    EXPECT_NEAR(RadToDeg(DegToRad(x)), x, 1e-12);
    EXPECT_NEAR(RadToMgon(MgonToRad(x)), x, 1e-12);
    EXPECT_NEAR(DegToGon(GonToDeg(x)), x, 1e-12);
  }
}

TEST(Angle, KnownValues) {
  EXPECT_DOUBLE_EQ(GonToDeg(400.0), 360.0);
  EXPECT_DOUBLE_EQ(GonToRad(200.0), kPi);
  // 1 mgon = 3.24 arcsec.
  EXPECT_NEAR(RadToDeg(MgonToRad(1.0)) * 3600.0, 3.24, 1e-12);
}

TEST(Angle, WrapGon0To400) {
  EXPECT_DOUBLE_EQ(WrapGon0To400(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapGon0To400(400.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapGon0To400(-1.0), 399.0);
  EXPECT_DOUBLE_EQ(WrapGon0To400(801.5), 1.5);
  // -tiny must not come back as 400.
  const double w = WrapGon0To400(-1e-18);
  EXPECT_GE(w, 0.0);
  EXPECT_LT(w, 400.0);
  EXPECT_TRUE(std::isnan(WrapGon0To400(std::numeric_limits<double>::quiet_NaN())));
}

TEST(Angle, WrapGonSymmetricHalfOpen) {
  EXPECT_DOUBLE_EQ(WrapGonSymmetric(200.0), 200.0);    // included
  EXPECT_DOUBLE_EQ(WrapGonSymmetric(-200.0), 200.0);   // excluded -> +200
  EXPECT_NEAR(WrapGonSymmetric(399.999), -0.001, 1e-12);
  EXPECT_NEAR(WrapGonSymmetric(0.001 - 400.0), 0.001, 1e-12);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-5000.0, 5000.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = u(rng);
    const double w = WrapGonSymmetric(x);
    EXPECT_GT(w, -200.0);
    EXPECT_LE(w, 200.0);
    EXPECT_NEAR(std::remainder(w - x, 400.0), 0.0, 1e-9);
  }
}

TEST(Angle, WrapRad) {
  EXPECT_NEAR(WrapRadSymmetric(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapRad0To2Pi(-0.5), 2.0 * kPi - 0.5, 1e-12);
}

TEST(Angle, DifferenceAcrossWrap) {
  EXPECT_NEAR(AngleDifferenceRad(GonToRad(0.001), GonToRad(399.999)),
              GonToRad(0.002), test::kAngleTolRad);
  EXPECT_NEAR(AngleDifferenceRad(GonToRad(399.999), GonToRad(0.001)),
              GonToRad(-0.002), test::kAngleTolRad);
}

TEST(CircularMean, AcrossTheWrapAndAgainstTheArithmeticMean) {
  // 399.9 and 0.1 gon: the mean is 0, not 200 gon.
  const double m = CircularMeanRad({GonToRad(399.9), GonToRad(0.1)});
  EXPECT_NEAR(WrapRadSymmetric(m), 0.0, 1e-15);
  // Away from the wrap, close angles: the arithmetic mean to second order.
  const std::vector<double> a = {1.0, 1.001, 1.003};
  EXPECT_NEAR(CircularMeanRad(a), (1.0 + 1.001 + 1.003) / 3.0, 1e-6);
  EXPECT_NEAR(CircularMeanRad({-3.0}), -3.0, 1e-15);
}

}  // namespace
}  // namespace azt
