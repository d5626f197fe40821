#include "estimator/euler/alignment.h"

#include <cmath>

#include <gtest/gtest.h>

#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/estimator/synthetic.h"
#include "tests/test_util.h"

namespace azt {
namespace {

constexpr double kRateHz = 100.0;
const double kLat = DegToRad(47.408);

TEST(Alignment, LevelAndBiasFromNoiseFreeRest) {
  EulerZyx att;
  att.roll_rad = DegToRad(-6.5);
  att.pitch_rad = DegToRad(-4.2);
  att.yaw_rad = GonToRad(250.0);
  const Eigen::Vector3d bias_c(3e-6, -1e-6, 2e-6);
  const test::SyntheticLog log =
      test::MakeLog(att, {test::Rest(60)}, kRateHz, kLat, 0.0, bias_c);
  StaticPeriod p;
  p.end = log.samples.size();
  const PeriodMeans m = ComputePeriodMeans(log.samples, p);
  EXPECT_EQ(m.samples, 6000u);
  EXPECT_NEAR(m.duration_s, 59.99, 1e-9);
  const Alignment3d a = Align3d(m, kLat, att.yaw_rad);
  EXPECT_NEAR(a.attitude.roll_rad, att.roll_rad, 1e-12);
  EXPECT_NEAR(a.attitude.pitch_rad, att.pitch_rad, 1e-12);
  EXPECT_FALSE(a.gyrocompassed);
  // Bias in body axes = C_b_c bias_c.
  EXPECT_NEAR((a.gyro_bias_b_rad_s - CaseToBody() * bias_c).norm(), 0.0, 1e-15);
  // 1D: the z bias holds the earth rate seen by the case z axis.
  const Eigen::Matrix3d C_n_b = EulerToRotation(att);
  const double earth_z_c =
      -(C_n_b.transpose() * EarthRateNed(kLat)).z();  // case z = -body z
  EXPECT_NEAR(AlignZBias(m), bias_c.z() + earth_z_c, 1e-15);
}

TEST(Alignment, GyrocompassingFindsNorthWithoutBias) {
  for (double yaw_gon : {0.0, 50.0, 123.4, 199.9, 250.0, 399.0}) {
    EulerZyx att;
    att.roll_rad = DegToRad(1.5);
    att.pitch_rad = DegToRad(-0.7);
    att.yaw_rad = GonToRad(yaw_gon);
    const test::SyntheticLog log =
        test::MakeLog(att, {test::Rest(10)}, kRateHz, kLat);
    StaticPeriod p;
    p.end = log.samples.size();
    const Alignment3d a =
        Align3d(ComputePeriodMeans(log.samples, p), kLat, std::nullopt);
    EXPECT_TRUE(a.gyrocompassed);
    EXPECT_NEAR(AngleDifferenceRad(a.attitude.yaw_rad, att.yaw_rad), 0.0, 1e-9)
        << yaw_gon;
    EXPECT_LT(a.gyro_bias_b_rad_s.norm(), 1e-15);
  }
}

TEST(Alignment, GyrocompassHeadingErrorFromHorizontalBias) {
  // A horizontal bias b perpendicular to north biases the heading by about
  // b / (w cos(phi)) rad: 0.1 deg/h gives 0.1 / (15.04 cos 47.4) rad.
  const double b = DegPerHToRadPerS(0.1);
  const test::SyntheticLog log = test::MakeLog(
      EulerZyx{}, {test::Rest(10)}, kRateHz, kLat, 0.0,
      Eigen::Vector3d(0.0, b, 0.0));  // case y (left) = -east at heading 0
  StaticPeriod p;
  p.end = log.samples.size();
  const Alignment3d a =
      Align3d(ComputePeriodMeans(log.samples, p), kLat, std::nullopt);
  const double expected = b / (kEarthRateRadPerS * std::cos(kLat));
  EXPECT_NEAR(std::abs(a.attitude.yaw_rad), expected, 1e-3 * expected);
}

}  // namespace
}  // namespace azt
