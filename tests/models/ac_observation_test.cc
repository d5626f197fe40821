#include "models/ac_observation.h"

#include <cmath>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "models/angle.h"
#include "tests/test_util.h"

namespace azt {
namespace {

TEST(AcObservation, LevelReducesToHeadingPlusDelta) {
  for (double yaw_gon : {0.0, 37.1, 199.99, 250.0, 399.9}) {
    for (double delta_gon : {0.0, 100.4321, 310.0}) {
      const Eigen::Matrix3d C = EulerToRotation(0.0, 0.0, GonToRad(yaw_gon));
      double a = 0.0;
      ASSERT_TRUE(AutocollimationAzimuth(C, GonToRad(delta_gon), 0.0,
                                         GonToRad(100.0), &a));
      EXPECT_NEAR(RadToMgon(AngleDifferenceRad(a, GonToRad(yaw_gon + delta_gon))),
                  0.0, 1e-9);
    }
  }
}

TEST(AcObservation, SightLineIsPerpendicularToEdge) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> tilt(-0.02, 0.02), any(-3.1, 3.1),
      v(GonToRad(95.0), GonToRad(105.0));
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix3d C = EulerToRotation(tilt(rng), tilt(rng), any(rng));
    const double delta = any(rng), eps = tilt(rng), zen = v(rng);
    double a = 0.0;
    ASSERT_TRUE(AutocollimationAzimuth(C, delta, eps, zen, &a));
    const Eigen::Vector3d d_l(std::sin(zen) * std::sin(a),
                              std::sin(zen) * std::cos(a), std::cos(zen));
    const Eigen::Vector3d e_c = Gap1EdgeCase(delta, eps);
    const Eigen::Vector3d e_n = C * Eigen::Vector3d(e_c(0), -e_c(1), -e_c(2));
    const Eigen::Vector3d e_l(e_n(1), e_n(0), -e_n(2));
    EXPECT_NEAR(d_l.dot(e_l), 0.0, 1e-12);
    // The root taken is the one near heading + delta.
    EXPECT_LT(std::abs(AngleDifferenceRad(a, HeadingRad(C) + delta)), 0.1);
  }
}

TEST(AcObservation, ImpossibleGeometryIsRefused) {
  // Edge tilted 30 deg and a sight line 40 gon off the horizontal: no root.
  const Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  double a = 0.0;
  EXPECT_FALSE(AutocollimationAzimuth(C, 0.0, DegToRad(60.0), GonToRad(10.0), &a));
}

TEST(AcObservation, RunsOnJets) {
  using Jet = ceres::Jet<double, 2>;
  const Matrix3<Jet> C = EulerToRotation(Jet(0.001), Jet(-0.002), Jet(1.0));
  Jet a;
  ASSERT_TRUE(AutocollimationAzimuth(C, Jet(0.5, 0), Jet(0.0001, 1),
                                     Jet(GonToRad(100.2)), &a));
  // dA/ddelta is 1 to first order for a near-level platform.
  EXPECT_NEAR(a.v[0], 1.0, 1e-3);
}

}  // namespace
}  // namespace azt
