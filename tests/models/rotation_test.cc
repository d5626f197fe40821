#include "models/rotation.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "models/angle.h"
#include "models/conventions.h"
#include "tests/test_util.h"

namespace azt {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d JekeliR1(double t) {
  Matrix3d r;
  r << 1, 0, 0, 0, std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t);
  return r;
}
Matrix3d JekeliR2(double t) {
  Matrix3d r;
  r << std::cos(t), 0, -std::sin(t), 0, 1, 0, std::sin(t), 0, std::cos(t);
  return r;
}
Matrix3d JekeliR3(double t) {
  Matrix3d r;
  r << std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1;
  return r;
}

TEST(Rotation, NavigationFrameStepsAreExpSO3BitForBit) {
  // Time steps as a log's are: a few rounded values, then runs of many
  // distinct ones (more than the 16 remembered), a changing rate, and
  // both signed zeros.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> few(0, 5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double rounded[6] = {0.003999999999990678,
                             0.004000000000019099,
                             0.0040000000000048885,
                             0.003999999999997783,
                             0.0,
                             -0.0};
  NavigationFrameSteps steps;
  Eigen::Vector3d omega(7.29e-5, -1e-6, 5.4e-5);
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    if (k % 5000 == 4999)
      omega = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-4;
    const double dt =
        (k / 1000) % 2 == 0 ? rounded[few(rng)] : 0.004 + 1e-9 * u(rng);
    const Eigen::Matrix3d expected = ExpSO3(Eigen::Vector3d(-omega * dt));
    const Eigen::Matrix3d& got = steps.Of(omega, dt);
    ASSERT_EQ(std::memcmp(expected.data(), got.data(), sizeof(double) * 9), 0)
        << "step " << k << " dt " << dt;
    ++checked;
  }
  EXPECT_EQ(checked, 20000);
}

TEST(Rotation, EulerMatchesJekeliFrameRotations) {
  // Corrected eq. (2): C_n_b = R3(-alpha) R2(-chi) R1(-eta).
  const double roll = 0.3, pitch = -0.2, yaw = 2.1;
  const Matrix3d expected = JekeliR3(-yaw) * JekeliR2(-pitch) * JekeliR1(-roll);
  EXPECT_LT((EulerToRotation(roll, pitch, yaw) - expected).norm(),
            test::kRotationTolRad);
}

TEST(Rotation, SignConventions) {
  // Yaw 90 deg: body x points east (NED y).
  Matrix3d C = EulerToRotation(0.0, 0.0, kPi / 2);
  EXPECT_NEAR((C * Vector3d::UnitX() - Vector3d::UnitY()).norm(), 0.0, 1e-15);
  // Positive pitch: x points up (NED z negative).
  C = EulerToRotation(0.0, 0.1, 0.0);
  EXPECT_LT((C * Vector3d::UnitX()).z(), 0.0);
  // Positive roll: right side (body y) down (NED z positive).
  C = EulerToRotation(0.1, 0.0, 0.0);
  EXPECT_GT((C * Vector3d::UnitY()).z(), 0.0);
  // The case frame is x fwd, y left, z up: the case y axis goes up.
  EXPECT_LT((C * CaseToBody() * Vector3d::UnitY()).z(), 0.0);
}

TEST(Rotation, EulerRoundTripRandom) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-kPi + 1e-9, kPi);
  std::uniform_real_distribution<double> pit(-kPi / 2 + 1e-6, kPi / 2 - 1e-6);
  for (int i = 0; i < 2000; ++i) {
    EulerZyx e{ang(rng), pit(rng), ang(rng)};
    const EulerZyx back = RotationToEuler(EulerToRotation(e));
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-8);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-10);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-8);
    const EulerZyx q = QuaternionToEuler(EulerToQuaternion(e));
    EXPECT_LT((EulerToRotation(q) - EulerToRotation(e)).norm(), 1e-12);
  }
}

TEST(Rotation, GimbalLockNeighbourhood) {
  for (double eps : {1e-3, 1e-6, 1e-9, 0.0}) {
    for (double sign : {-1.0, 1.0}) {
      EulerZyx e{0.4, sign * (kPi / 2 - eps), -1.2};
      const Matrix3d C = EulerToRotation(e);
      const EulerZyx back = RotationToEuler(C);
      // The angles may differ near the singularity, the rotation may not.
      EXPECT_LT((EulerToRotation(back) - C).norm(), 1e-7) << eps;
      EXPECT_FALSE(std::isnan(back.roll_rad + back.pitch_rad + back.yaw_rad));
    }
  }
}

TEST(Rotation, HeadingIsYawForAnyTilt) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> tilt(-0.5, 0.5), yaw(-3.1, 3.1);
  for (int i = 0; i < 200; ++i) {
    EulerZyx e{tilt(rng), tilt(rng), yaw(rng)};
    EXPECT_NEAR(HeadingRad(EulerToRotation(e)), e.yaw_rad, 1e-12);
  }
}

TEST(Rotation, ExpLogRoundTripTinyMediumNearPi) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double angle : {0.0, 1e-12, 1e-7, 1e-4, 0.1, 1.0, 3.0, kPi - 1e-6,
                       kPi - 1e-9}) {
    for (int k = 0; k < 20; ++k) {
      Vector3d axis(n(rng), n(rng), n(rng));
      axis.normalize();
      const Vector3d phi = angle * axis;
      const Matrix3d R = ExpSO3(phi);
      EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      const Matrix3d R_ref =
          Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_LT((R - R_ref).norm(), 1e-14);
      const Vector3d back = LogSO3(R);
      // Near pi the axis direction is recovered up to sign ambiguity only
      // at exactly pi; compare rotations there.
      EXPECT_LT((ExpSO3(back) - R).norm(), 1e-9) << angle;
      if (angle < 3.0) {
        EXPECT_LT((back - phi).norm(), 1e-12) << angle;
      }
      const Eigen::Quaterniond q = ExpQuaternion(phi);
      EXPECT_LT((q.toRotationMatrix() - R).norm(), 1e-14);
      EXPECT_LT((ExpSO3(LogQuaternion(q)) - R).norm(), 1e-9);
    }
  }
}

TEST(Rotation, LogOfExactlyPi) {
  const Matrix3d R = Eigen::AngleAxisd(kPi, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d phi = LogSO3(R);
  EXPECT_NEAR(phi.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(phi.z()), kPi, 1e-12);
}

TEST(Rotation, EulerRateMatrixInverse) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> r(-3.0, 3.0), p(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const double roll = r(rng), pitch = p(rng);
    const Matrix3d E = EulerRateMatrix(roll, pitch);
    const Matrix3d Einv = EulerRateMatrixInverse(roll, pitch);
    EXPECT_LT((E * Einv - Matrix3d::Identity()).norm(), 1e-9);
  }
  // The (3,3) entry is cos(eta) sec(chi) (Jekeli 2001, p. 112).
  const Matrix3d E = EulerRateMatrix(0.3, 0.2);
  EXPECT_NEAR(E(2, 2), std::cos(0.3) / std::cos(0.2), 1e-15);
}

TEST(Rotation, EulerRateMatrixMatchesKinematics) {
  // d/dt C_n_b = C_n_b [omega_nb_b]x; compare the Euler-angle rates of eq.
  // (1) with a numerical derivative of the angles along a rotation.
  const EulerZyx e0{0.2, -0.3, 1.0};
  const Vector3d omega_nb_b(0.01, -0.02, 0.03);
  const double dt = 1e-6;
  const Matrix3d C1 = EulerToRotation(e0) * ExpSO3(Vector3d(omega_nb_b * dt));
  const EulerZyx e1 = RotationToEuler(C1);
  const Vector3d numeric((e1.roll_rad - e0.roll_rad) / dt,
                         (e1.pitch_rad - e0.pitch_rad) / dt,
                         (e1.yaw_rad - e0.yaw_rad) / dt);
  const Vector3d analytic =
      EulerRateMatrix(e0.roll_rad, e0.pitch_rad) * omega_nb_b;
  EXPECT_LT((numeric - analytic).norm(), 1e-8);
}

TEST(Rotation, TemplatesRunOnJets) {
  using Jet = ceres::Jet<double, 3>;
  Vector3<Jet> phi(Jet(0.1, 0), Jet(-0.2, 1), Jet(0.3, 2));
  const Matrix3<Jet> R = ExpSO3(phi);
  const Vector3<Jet> back = LogSO3(R);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(back(k).a, phi(k).a, 1e-14);
    // d log(exp(phi)) / d phi = I.
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(back(k).v[j], k == j ? 1.0 : 0.0, 1e-12);
    }
  }
  // Zero rotation: the small-angle branch must carry derivatives too.
  Vector3<Jet> zero(Jet(0.0, 0), Jet(0.0, 1), Jet(0.0, 2));
  const Vector3<Jet> log0 = LogQuaternion(ExpQuaternion(zero));
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(log0(k).v[j], k == j ? 1.0 : 0.0, 1e-12);
    }
  }
  const Matrix3<Jet> C = EulerToRotation(Jet(0.1, 0), Jet(0.2, 1), Jet(0.3, 2));
  EXPECT_NEAR(C(1, 0).a, EulerToRotation(0.1, 0.2, 0.3)(1, 0), 1e-15);
  const Matrix3<Jet> E = EulerRateMatrix(Jet(0.1, 0), Jet(0.2, 1));
  EXPECT_NEAR(E(2, 2).a, std::cos(0.1) / std::cos(0.2), 1e-15);
}

}  // namespace
}  // namespace azt
