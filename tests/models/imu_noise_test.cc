#include "models/imu_noise.h"

#include <cmath>

#include <gtest/gtest.h>

namespace azt {
namespace {

TEST(ImuNoise, ArwUnits) {
  // 0.55 deg/h/sqrt(Hz) = 0.0091667 deg/sqrt(h).
  EXPECT_NEAR(ArwDegPerHPerSqrtHzToDegPerSqrtH(0.55), 0.55 / 60.0, 1e-15);
  EXPECT_NEAR(ArwDegPerSqrtHToDegPerHPerSqrtHz(0.55 / 60.0), 0.55, 1e-15);
  const double rad = ArwDegPerHPerSqrtHzToRadPerSqrtS(0.55);
  EXPECT_NEAR(rad, 0.55 / 3600.0 * kPi / 180.0, 1e-20);
  EXPECT_NEAR(ArwRadPerSqrtSToDegPerHPerSqrtHz(rad), 0.55, 1e-14);
  // Paper eq. (3): per-sample sigma in deg/s = ARW/3600 * sqrt(BW).
  EXPECT_NEAR(RadToDeg(WhiteRateSigmaPerSampleRadPerS(0.55, 250.0)),
              0.55 / 3600.0 * std::sqrt(250.0), 1e-15);
}

TEST(ImuNoise, BiasUnits) {
  EXPECT_NEAR(DegPerHToRadPerS(15.041067), 7.292115e-5, 1e-10);
  EXPECT_NEAR(RadPerSToDegPerH(DegPerHToRadPerS(0.025)), 0.025, 1e-15);
  EXPECT_NEAR(MgToMPerS2(1000.0), 9.80665, 1e-12);
}

}  // namespace
}  // namespace azt
