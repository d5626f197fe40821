#include "sim/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "models/angle.h"
#include "models/conventions.h"
#include "models/earth.h"
#include "models/rotation.h"
#include "sim/scenario.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Rotation angle (rad) between two attitudes.
double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return LogSO3<double>(a.transpose() * b).norm();
}

// Re-integrates the gyro output of [t0, t1] with the exact SO(3) step of the
// midpoint rule, C <- C Exp(omega_nb_b(t + dt/2) dt), where omega_nb_b =
// omega_ib_b - C_b_n (omega_ie_n + omega_en_n) uses the INTEGRATED attitude
// and the IMU output of the trajectory at the step's midpoint.
Eigen::Matrix3d Reintegrate(const Trajectory& traj, double t0_s, double t1_s,
                            double dt_s) {
  Eigen::Matrix3d C_n_b = traj.At(t0_s).C_n_b;
  const int steps = static_cast<int>(std::lround((t1_s - t0_s) / dt_s));
  for (int k = 0; k < steps; ++k) {
    const TrajectoryState x = traj.At(t0_s + (k + 0.5) * dt_s);
    const Eigen::Vector3d omega_ib_b = CaseToBody() * x.omega_ib_c_rad_s;
    const Eigen::Vector3d omega_nb_b =
        omega_ib_b -
        C_n_b.transpose() * (x.omega_ie_n_rad_s + x.omega_en_n_rad_s);
    C_n_b = C_n_b * ExpSO3<double>(omega_nb_b * dt_s);
  }
  return C_n_b;
}

TEST(Trajectory, StaticLevelGivesEarthRateAndGravityExactly) {
  const Scenario s = ParseScenario(test::StaticLevelScenario(), "static.yaml");
  const Trajectory traj(s);
  ASSERT_EQ(traj.num_samples(), 60u * 250u + 1u);
  const double lat = s.site.latitude_rad;
  const Eigen::Matrix3d C_n_b = EulerToRotation(0.0, 0.0, DegToRad(41.3));
  const Eigen::Vector3d omega_expected_c =
      CaseToBody() * (C_n_b.transpose() * EarthRateNed(lat));
  const Eigen::Vector3d g_n = NormalGravityNed(lat, s.site.height_m);
  const Eigen::Vector3d f_expected_c =
      CaseToBody() * (C_n_b.transpose() * -g_n);
  for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{7777},
                        traj.num_samples() - 1}) {
    const TrajectoryState x = traj.At(traj.SampleTime(k));
    // Bit for bit: at rest nothing numerical enters.
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(x.omega_ib_c_rad_s[i], omega_expected_c[i]) << k << " " << i;
      EXPECT_EQ(x.f_ib_c_m_s2[i], f_expected_c[i]) << k << " " << i;
    }
    EXPECT_EQ(x.omega_nb_b_rad_s, Eigen::Vector3d::Zero());
    EXPECT_EQ(x.v_n_m_s, Eigen::Vector3d::Zero());
  }
  // Level: the case z axis (up) reads + the down component of gravity, and
  // the horizontal earth rate w cos(phi) splits by the heading.
  const TrajectoryState x = traj.At(10.0);
  EXPECT_EQ(x.f_ib_c_m_s2[2], g_n[2]);
  EXPECT_NEAR(x.f_ib_c_m_s2.norm(), NormalGravityMPerS2(lat, 560.0),
              test::kGravityTolMPerS2);
  const double w = kEarthRateRadPerS;
  EXPECT_NEAR(x.omega_ib_c_rad_s[2], w * std::sin(lat), 1e-20);  // up
  EXPECT_NEAR(x.omega_ib_c_rad_s[0],
              w * std::cos(lat) * std::cos(DegToRad(41.3)), 1e-19);
  // Heading 41.3 deg: body y (right) points 131.3 deg; case y (left) sees
  // -w cos(phi) cos(131.3 deg) = +w cos(phi) sin(41.3 deg).
  EXPECT_NEAR(x.omega_ib_c_rad_s[1],
              w * std::cos(lat) * std::sin(DegToRad(41.3)), 1e-19);
}

TEST(Trajectory, SmoothedTrajectoryIsC1WhileTheInterpolantIsNot) {
  // A ramp in yaw and east with corners at 10 s and 20 s.
  const std::string text = test::ScenarioText(
      "    - [0, 0, 0, 0, 0, 0, 0]\n"
      "    - [10, 0, 0, 0, 0, 0, 0]\n"
      "    - [20, 5, 0, 0, 0, 0, 90]\n"
      "    - [30, 5, 0, 0, 0, 0, 90]\n",
      "  - [0, 8]\n  - [22, 30]\n");
  const Scenario s = ParseScenario(text, "ramp.yaml");
  const Trajectory traj(s);
  const double window_s = s.smoothing_window_s;
  const double eps = 1e-6;
  // Slopes (per s) left and right of every breakpoint of s: the corners
  // t_i and t_i +- W/2 (where s'' jumps).
  for (double tc : {10.0 - 0.5 * window_s, 10.0, 10.0 + 0.5 * window_s,
                    20.0 - 0.5 * window_s, 20.0, 20.0 + 0.5 * window_s}) {
    const TrajectoryCoordinates left =
        (traj.Smoothed(tc) - traj.Smoothed(tc - eps)) / eps;
    const TrajectoryCoordinates right =
        (traj.Smoothed(tc + eps) - traj.Smoothed(tc)) / eps;
    // s' is continuous: the one-sided slopes differ by O(eps * |s''|),
    // |s''| <= slope jump / W = (9 deg/s) / 2 s.
    EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 1e-5) << "t = " << tc;
    // and the analytic s'(t) = (f(t + W/2) - f(t - W/2)) / W matches.
    const TrajectoryCoordinates analytic =
        (traj.Interpolated(tc + 0.5 * window_s) -
         traj.Interpolated(tc - 0.5 * window_s)) /
        window_s;
    EXPECT_LT((left - analytic).cwiseAbs().maxCoeff(), 1e-5) << "t = " << tc;
  }
  // The raw interpolant has a slope jump of 9 deg/s at the corner.
  const double jump =
      ((traj.Interpolated(10.0 + eps) - traj.Interpolated(10.0)) / eps -
       (traj.Interpolated(10.0) - traj.Interpolated(10.0 - eps)) / eps)[5];
  EXPECT_NEAR(jump, DegToRad(9.0), 1e-6);
  // Central-difference rates of At() equal the analytic s' away from the
  // breakpoints (the smoothed curve is piecewise quadratic there).
  for (double t : {9.5, 12.0, 15.0, 18.3}) {
    const TrajectoryCoordinates analytic =
        (traj.Interpolated(t + 0.5 * window_s) -
         traj.Interpolated(t - 0.5 * window_s)) /
        window_s;
    EXPECT_NEAR(traj.At(t).euler_rate_rad_s[2], analytic[5], 1e-10) << t;
    EXPECT_NEAR(traj.At(t).v_n_m_s[1], analytic[0], 1e-10) << t;  // east
  }
}

TEST(Trajectory, StaticPeriodsAreExactlyAtRest) {
  const Scenario s =
      ParseScenario(test::ScenarioText("    - [0, 0, 0, 0, 1, 2, 3]\n"
                                       "    - [10, 0, 0, 0, 1, 2, 3]\n"
                                       "    - [20, 1, 2, 3, 4, 5, 6]\n",
                                       "  - [0, 9]\n"),
                    "rest.yaml");
  const Trajectory traj(s);
  double moving_at = 0.0;
  EXPECT_TRUE(traj.IsAtRest(0.0, 9.0, &moving_at));
  EXPECT_FALSE(traj.IsAtRest(0.0, 9.5, &moving_at));  // window reaches 10 s
  const TrajectoryCoordinates a = traj.Smoothed(0.0);
  for (double t = 0.0; t <= 9.0; t += 0.25) {
    EXPECT_EQ(traj.Smoothed(t), a) << t;
  }
}

TEST(Trajectory, BodyRatesReintegrateToTheTrueAttitude) {
  // Hand-held like: wobble of a few degrees in roll and pitch, a 180 deg
  // turn, horizontal and vertical motion.
  const Scenario s =
      ParseScenario(test::ScenarioText("    - [0, 0, 0, 0, 0, 0, 90]\n"
                                       "    - [10, 0, 0, 0, 0, 0, 90]\n"
                                       "    - [12, 1, 0.5, 0.4, 3, -2, 92]\n"
                                       "    - [14, 3, 1.0, 0.3, -2.5, 3, 88]\n"
                                       "    - [16, 5, 1.5, 0.5, 2, -3, 91]\n"
                                       "    - [20, 5, 1.5, 0.5, -1, 2, 271]\n"
                                       "    - [22, 3, 1.0, 0.4, 3, -2.5, 268]\n"
                                       "    - [24, 0, 0, 0, 0, 0, 270]\n"
                                       "    - [30, 0, 0, 0, 0, 0, 270]\n",
                                       "  - [0, 9]\n  - [25, 30]\n",
                                       test::kAllErrorsOff, "", 1.0),
                    "wobble.yaml");
  const Trajectory traj(s);
  // Midpoint rule with exact SO(3) steps: second order; at dt = 1 ms the
  // attitude error after 20 s of tumbling stays far below 0.1 mgon.
  const double tol_rad = MgonToRad(0.1);
  for (double t1 : {13.0, 17.3, 25.0, 30.0}) {
    const Eigen::Matrix3d C_int = Reintegrate(traj, 0.0, t1, 1e-3);
    EXPECT_LT(AngleBetween(C_int, traj.At(t1).C_n_b), tol_rad) << "t1 = " << t1;
  }
}

bool SameState(const TrajectoryState& a, const TrajectoryState& b) {
  // Bit for bit: every field of both (the struct holds doubles only, in
  // Eigen objects and EulerZyx / GeodeticPosition).
  auto same = [](const double* x, const double* y, int n) {
    return std::memcmp(x, y, sizeof(double) * static_cast<std::size_t>(n)) ==
           0;
  };
  return a.t_s == b.t_s && same(a.p_l_m.data(), b.p_l_m.data(), 3) &&
         same(a.v_n_m_s.data(), b.v_n_m_s.data(), 3) &&
         same(a.a_n_m_s2.data(), b.a_n_m_s2.data(), 3) &&
         same(&a.position.latitude_rad, &b.position.latitude_rad, 1) &&
         same(&a.position.longitude_rad, &b.position.longitude_rad, 1) &&
         same(&a.position.height_m, &b.position.height_m, 1) &&
         same(&a.attitude.roll_rad, &b.attitude.roll_rad, 1) &&
         same(&a.attitude.pitch_rad, &b.attitude.pitch_rad, 1) &&
         same(&a.attitude.yaw_rad, &b.attitude.yaw_rad, 1) &&
         same(a.euler_rate_rad_s.data(), b.euler_rate_rad_s.data(), 3) &&
         same(a.C_n_b.data(), b.C_n_b.data(), 9) &&
         same(a.omega_nb_b_rad_s.data(), b.omega_nb_b_rad_s.data(), 3) &&
         same(a.omega_ie_n_rad_s.data(), b.omega_ie_n_rad_s.data(), 3) &&
         same(a.omega_en_n_rad_s.data(), b.omega_en_n_rad_s.data(), 3) &&
         same(a.omega_ib_b_rad_s.data(), b.omega_ib_b_rad_s.data(), 3) &&
         same(a.g_n_m_s2.data(), b.g_n_m_s2.data(), 3) &&
         same(a.f_ib_b_m_s2.data(), b.f_ib_b_m_s2.data(), 3) &&
         same(a.omega_ib_c_rad_s.data(), b.omega_ib_c_rad_s.data(), 3) &&
         same(a.f_ib_c_m_s2.data(), b.f_ib_c_m_s2.data(), 3);
}

// The simulator's sampler (walks instead of binary searches, no integral
// over a window at rest, the state of a rest reused) gives Trajectory::At
// bit for bit: every sample of a trajectory with rests, rides, tumbling,
// support points closer than the window, settles (one still decaying at
// the end), in sample order and then at random times.
TEST(Trajectory, SamplerGivesAtBitForBit) {
  const Scenario s =
      ParseScenario(test::ScenarioText("    - [0, 0, 0, 0, 0, 0, 90]\n"
                                       "    - [10, 0, 0, 0, 0, 0, 90]\n"
                                       "    - [12, 1, 0.5, 0.4, 3, -2, 92]\n"
                                       "    - [12.3, 1, 0.5, 0.4, 3, -2, 92]\n"
                                       "    - [14, 3, 1.0, 0.3, -2.5, 3, 88]\n"
                                       "    - [16, 5, 1.5, 0.5, 2, -3, 91]\n"
                                       "    - [20, 5, 1.5, 0.5, -1, 2, 271]\n"
                                       "    - [20.2, 5, 1.5, 0.5, -1, 2, 271]\n"
                                       "    - [22, 3, 1.0, 0.4, 3, -2.5, 268]\n"
                                       "    - [24, 0, 0, 0, 0, 0, 270]\n"
                                       "    - [30, 0, 0, 0, 0, 0, 270]\n"
                                       "    - [32, 0, 0, 2, 0, 0, 270]\n"
                                       "    - [40, 0, 0, 2, 0, 0, 270]\n",
                                       "  - [0, 9]\n  - [25, 29]\n",
                                       test::kAllErrorsOff, "", 1.0),
                    "sampler.yaml");
  Trajectory traj(s);
  // The first settle is over (exactly) by 26.4 s, the second still decays.
  traj.SetSettles({{24.5, 1e-4, 0.05}, {38.0, -2e-5, 3.0}});
  TrajectorySampler sampler(traj);
  long rest_samples = 0;
  for (std::size_t k = 0; k < traj.num_samples(); ++k) {
    const double t = traj.SampleTime(k);
    const TrajectoryState want = traj.At(t);
    ASSERT_TRUE(SameState(sampler.At(t), want)) << "sample " << k;
    if (want.v_n_m_s.isZero(0.0) && want.euler_rate_rad_s.isZero(0.0)) {
      ++rest_samples;
    }
  }
  EXPECT_GT(rest_samples, 4000);  // three rests were sampled, and reused
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 41.0);
  for (int i = 0; i < 2000; ++i) {
    const double t = u(rng);
    ASSERT_TRUE(SameState(sampler.At(t), traj.At(t))) << t;
  }
}

// Must show (issue 3): tilted turning table, roll -6.5 deg, pitch -4.2 deg
// (7.7 deg together), 360 deg about the vertical in 35 s, noise free.
// With constant z-y-x roll eta and pitch chi, C_n_b(t) = Rz(alpha(t)) C0:
// a rotation about the vertical, and by the inverse of eq. (1)
//   omega_nb_b = E^-1(eta, chi) (0, 0, dalpha/dt)
//              = (-sin chi, sin eta cos chi, cos eta cos chi) dalpha/dt.
// A plain 1D integration of the z gyro therefore sees only
// cos(eta) cos(chi) = cos(7.73 deg) of the turn and misses
//   400 gon (cos eta cos chi - 1) = -3.641 gon
// (the projection of the rotation vector onto the tilted z axis, paper
// 3.3.2 and Fig. 10: -3.6 gon).
TEST(Trajectory, TiltedTurningTableProjectionEffectAndExact3D) {
  const double roll_deg = -6.5, pitch_deg = -4.2;
  const Scenario s = ParseScenario(
      test::ScenarioText("    - [0, 0, 0, 0, -6.5, -4.2, 20]\n"
                         "    - [122, 0, 0, 0, -6.5, -4.2, 20]\n"
                         "    - [157, 0, 0, 0, -6.5, -4.2, 380]\n"
                         "    - [279, 0, 0, 0, -6.5, -4.2, 380]\n",
                         "  - {interval: [0, 121], station: A}\n"
                         "  - {interval: [158, 279], station: B}\n"),
      "tilted.yaml");
  const Trajectory traj(s);
  const double tilt_cos =
      std::cos(DegToRad(roll_deg)) * std::cos(DegToRad(pitch_deg));
  const double expected_miss_gon = 400.0 * (tilt_cos - 1.0);
  EXPECT_NEAR(expected_miss_gon, -3.6, 0.05);  // the paper's figure

  // 1D: sum of the sampled z gyro (case z up: heading rate = -omega_z),
  // the alignment mean (earth rate's z share + bias) removed as the 1D
  // method of the paper does, over [121 s, 158 s].
  const double dt = 1.0 / s.rate_hz;
  double align_mean = 0.0;
  int n_align = 0;
  for (double t = 0.0; t <= 121.0 + 1e-9; t += dt, ++n_align) {
    align_mean += traj.At(t).omega_ib_c_rad_s[2];
  }
  align_mean /= n_align;
  double heading_1d_rad = 0.0, heading_nb_rad = 0.0;
  const int k0 = static_cast<int>(std::lround(121.0 * s.rate_hz));
  const int k1 = static_cast<int>(std::lround(158.0 * s.rate_hz));
  for (int k = k0; k < k1; ++k) {
    // Trapezoid over [t_k, t_k+1].
    const TrajectoryState a = traj.At(k * dt), b = traj.At((k + 1) * dt);
    heading_1d_rad -=
        0.5 * dt *
        (a.omega_ib_c_rad_s[2] + b.omega_ib_c_rad_s[2] - 2 * align_mean);
    heading_nb_rad +=
        0.5 * dt * (a.omega_nb_b_rad_s[2] + b.omega_nb_b_rad_s[2]);
  }
  const double miss_nb_gon = RadToGon(heading_nb_rad) - 400.0;
  const double miss_1d_gon = RadToGon(heading_1d_rad) - 400.0;
  // Pure kinematics: exact but for the central difference at the four
  // samples that sit on breakpoints of s'' (121, 123, 156, 158 s), each off
  // by h |jump s''| / 4 = 0.004 s * 0.09 rad/s^2 / 4 for one sample interval:
  // 4 x 1e-7 rad = 0.025 mgon.
  EXPECT_NEAR(miss_nb_gon, expected_miss_gon, MgonToGon(0.05));
  // With earth rotation: the tilted z axis' share of the earth rate changes
  // with heading during the turn, |delta| <= w cos(phi) sin(7.7 deg) * 37 s
  // = 2.5e-4 rad = 16 mgon.
  EXPECT_NEAR(miss_1d_gon, expected_miss_gon, MgonToGon(16.0));
  std::printf(
      "tilted turning table: 1D miss %.4f gon (body rates), %.4f gon "
      "(gyro, alignment-compensated), predicted %.4f gon\n",
      miss_nb_gon, miss_1d_gon, expected_miss_gon);

  // 3D: the exact SO(3) integration of the IMU output minus earth rate
  // returns the true attitude within 0.1 mgon: at 250 Hz from the samples
  // themselves (trapezoidal rate per step) and at a fine midpoint step.
  Eigen::Matrix3d C_n_b = traj.At(0.0).C_n_b;
  const int n = static_cast<int>(traj.num_samples());
  TrajectoryState prev = traj.At(0.0);
  for (int k = 1; k < n; ++k) {
    const TrajectoryState cur = traj.At(k * dt);
    const Eigen::Vector3d omega_ib_b =
        CaseToBody() * (0.5 * (prev.omega_ib_c_rad_s + cur.omega_ib_c_rad_s));
    const Eigen::Vector3d omega_nb_b =
        omega_ib_b - C_n_b.transpose() * cur.omega_ie_n_rad_s;
    C_n_b = C_n_b * ExpSO3<double>(omega_nb_b * dt);
    prev = cur;
  }
  const Eigen::Matrix3d C_true = traj.At(279.0).C_n_b;
  const double err_mgon = RadToMgon(AngleBetween(C_n_b, C_true));
  EXPECT_LT(err_mgon, 0.1);
  EXPECT_LT(std::fabs(RadToMgon(
                WrapRadSymmetric(HeadingRad(C_n_b) - HeadingRad(C_true)))),
            0.1);
  const double err_fine_mgon =
      RadToMgon(AngleBetween(Reintegrate(traj, 0.0, 279.0, 2e-3), C_true));
  EXPECT_LT(err_fine_mgon, 0.1);
  std::printf(
      "tilted turning table: 3D attitude error %.6f mgon (250 Hz "
      "samples), %.6f mgon (midpoint 2 ms)\n",
      err_mgon, err_fine_mgon);
}

TEST(Trajectory, VerticalRideSpecificForce) {
  // 27 m down: the accelerometer z reads g + a_down... i.e. less than g
  // while accelerating downwards. Check f = C_b_n (a - g) with a from the
  // second difference against the analytic s'' = (f'(t+W/2) - f'(t-W/2))/W.
  const Scenario s =
      ParseScenario(test::ScenarioText("    - [0, 0, 0, 0, 0, 0, 41.3]\n"
                                       "    - [10, 0, 0, 0, 0, 0, 41.3]\n"
                                       "    - [40, 0, 0, -27, 0, 0, 41.3]\n"
                                       "    - [50, 0, 0, -27, 0, 0, 41.3]\n",
                                       "  - [0, 8]\n  - [42, 50]\n",
                                       test::kAllErrorsOff, "", 4.0),
                    "ride.yaml");
  const Trajectory traj(s);
  // At t = 10.5 s (inside the first smoothing ramp) the down acceleration is
  // (0.9 m/s) / 4 s = 0.225 m/s^2.
  const TrajectoryState x = traj.At(10.5);
  EXPECT_NEAR(x.a_n_m_s2[2], 0.9 / 4.0, 1e-7);
  const double g_down = x.g_n_m_s2[2];
  EXPECT_NEAR(x.f_ib_c_m_s2[2], g_down - 0.9 / 4.0, 1e-6);
  // Height changes gravity: at the bottom |g| is larger by ~0.3086 mGal/m.
  const TrajectoryState bottom = traj.At(45.0);
  EXPECT_NEAR(bottom.p_l_m[2], -27.0, 1e-12);
  EXPECT_NEAR(bottom.g_n_m_s2[2] - traj.At(5.0).g_n_m_s2[2], 27.0 * 3.086e-6,
              0.2e-6);
}

}  // namespace
}  // namespace azt
