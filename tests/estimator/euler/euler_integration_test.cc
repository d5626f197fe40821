// The Euler integration against synthetic logs built from the models.
#include "estimator/euler/euler_integration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "estimator/euler/alignment.h"
#include "models/angle.h"
#include "models/earth.h"
#include "tests/estimator/synthetic.h"
#include "tests/test_util.h"

namespace azt {
namespace {

constexpr double kRateHz = 250.0;
const double kLatitudeRad = DegToRad(47.408);

TEST(EulerIntegration, PureTurnOf100GonLevel1dAnd3d) {
  // 100 gon in 20 s at constant rate, level, earth rate on.
  const double rate = GonToRad(100.0) / 20.0;
  const test::SyntheticLog log = test::MakeLog(
      EulerZyx{}, {test::Rest(30), test::Turn(20, {0, 0, rate}), test::Rest(30)},
      kRateHz, kLatitudeRad);
  StaticPeriod first;
  first.begin = 0;
  first.end = 30 * 250;
  const PeriodMeans m = ComputePeriodMeans(log.samples, first);
  const HeadingTrack h1 =
      IntegrateHeading1d(log.samples, 0, AlignZBias(m), 0.0);
  // Level, the case z sees the vertical earth rate only, which is the bias.
  EXPECT_NEAR(RadToMgon(h1.HeadingAt(70.0) - h1.HeadingAt(10.0)), 100000.0,
              test::kAzimuthTolMgon);
  const Alignment3d a = Align3d(m, kLatitudeRad, 0.0);
  const HeadingTrack h3 = IntegrateAttitude3d(log.samples, 0,
                                              a.gyro_bias_b_rad_s, a.attitude,
                                              kLatitudeRad);
  EXPECT_NEAR(RadToMgon(h3.HeadingAt(70.0) - h3.HeadingAt(10.0)), 100000.0,
              test::kAzimuthTolMgon);
}

TEST(EulerIntegration, TiltedTurn1dShowsProjectionError) {
  // Paper 3.3.2: roll -6.5 deg, pitch -4.2 deg, 400 gon turn about the
  // vertical. The case z axis sees alpha_dot cos(eta) cos(chi), so 1D gives
  // 400 gon * cos(eta) cos(chi); 3D gives 400 gon.
  EulerZyx tilt;
  tilt.roll_rad = DegToRad(-6.5);
  tilt.pitch_rad = DegToRad(-4.2);
  const double rate = GonToRad(400.0) / 35.0;
  const test::SyntheticLog log = test::MakeLog(
      tilt, {test::Rest(60), test::Turn(35, {0, 0, rate}), test::Rest(60)},
      kRateHz, kLatitudeRad);
  StaticPeriod first;
  first.end = 60 * 250;
  const PeriodMeans m = ComputePeriodMeans(log.samples, first);
  // The 1D bias takes up the earth rate seen by the tilted z axis at the
  // alignment heading; during the turn the horizontal part of it is seen
  // from all sides (mean zero), which 1D ignores (bounded below).
  const HeadingTrack h1 =
      IntegrateHeading1d(log.samples, 0, AlignZBias(m), 0.0);
  const double expected_1d_gon =
      400.0 * std::cos(tilt.roll_rad) * std::cos(tilt.pitch_rad);
  const double d1_gon = RadToGon(h1.HeadingAt(120.0) - h1.HeadingAt(30.0));
  // Earth-rate projection changing over the turn: at most
  // w * sin(7.7 deg) * 35 s = 3.4e-4 rad = 22 mgon.
  EXPECT_NEAR(d1_gon, expected_1d_gon, 0.022);
  std::printf("tilted turn 1D: %.4f gon, formula %.4f gon\n", d1_gon - 400.0,
              expected_1d_gon - 400.0);
  EXPECT_NEAR(d1_gon - 400.0, -3.639, 0.03);  // paper: -3.6 gon

  const Alignment3d a = Align3d(m, kLatitudeRad, 0.0);
  EXPECT_NEAR(a.attitude.roll_rad, tilt.roll_rad, test::kRotationTolRad * 1e3);
  EXPECT_NEAR(a.attitude.pitch_rad, tilt.pitch_rad, test::kRotationTolRad * 1e3);
  const HeadingTrack h3 = IntegrateAttitude3d(log.samples, 0,
                                              a.gyro_bias_b_rad_s, a.attitude,
                                              kLatitudeRad);
  EXPECT_NEAR(RadToMgon(h3.HeadingAt(120.0) - h3.HeadingAt(30.0)), 400000.0,
              test::kAzimuthTolMgon);
}

TEST(EulerIntegration, RecordStepKeepsEveryStepthSampleOfTheFullTrack) {
  // The batch report's decimated heading track: every sample integrated,
  // every step-th recorded, bit for bit the full track's values there.
  EulerZyx tilt;
  tilt.roll_rad = DegToRad(-1.5);
  tilt.pitch_rad = DegToRad(2.2);
  const test::SyntheticLog log = test::MakeLog(
      tilt, {test::Rest(4), test::Turn(3, {0.01, -0.02, 0.5}), test::Rest(4)},
      kRateHz, kLatitudeRad);
  const Eigen::Vector3d bias(1e-6, -2e-6, 3e-6);
  const std::size_t begin = 17;
  const HeadingTrack full =
      IntegrateAttitude3d(log.samples, begin, bias, tilt, kLatitudeRad);
  ASSERT_EQ(full.time_s.size(), log.samples.size() - begin);
  for (std::size_t step :
       {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{25},
        full.time_s.size() - 1, full.time_s.size() + 5}) {
    const HeadingTrack part =
        IntegrateAttitude3d(log.samples, begin, bias, tilt, kLatitudeRad, step);
    const std::size_t s = std::max<std::size_t>(step, 1);
    ASSERT_EQ(part.time_s.size(), (full.time_s.size() + s - 1) / s) << step;
    ASSERT_EQ(part.heading_rad.size(), part.time_s.size());
    ASSERT_EQ(part.roll_rad.size(), part.time_s.size());
    ASSERT_EQ(part.pitch_rad.size(), part.time_s.size());
    for (std::size_t r = 0; r < part.time_s.size(); ++r) {
      // Exact equality: the same arithmetic, only fewer values kept.
      EXPECT_EQ(part.time_s[r], full.time_s[r * s]);
      EXPECT_EQ(part.heading_rad[r], full.heading_rad[r * s]);
      EXPECT_EQ(part.roll_rad[r], full.roll_rad[r * s]);
      EXPECT_EQ(part.pitch_rad[r], full.pitch_rad[r * s]);
    }
  }
  // The navigation-rate overload decimates the same way.
  const Eigen::Vector3d w = EarthRateNed(kLatitudeRad);
  const NavigationRateFn nav = [&w](double, double) { return w; };
  const HeadingTrack nav_full =
      IntegrateAttitude3d(log.samples, begin, bias, tilt, nav);
  const HeadingTrack nav_part =
      IntegrateAttitude3d(log.samples, begin, bias, tilt, nav, 10);
  ASSERT_EQ(nav_part.heading_rad.size(), (nav_full.time_s.size() + 9) / 10);
  for (std::size_t r = 0; r < nav_part.heading_rad.size(); ++r)
    EXPECT_EQ(nav_part.heading_rad[r], nav_full.heading_rad[r * 10]);
  EXPECT_EQ(nav_full.heading_rad, full.heading_rad);
}

TEST(EulerIntegration, EarthRateOnlyGivesNoHeadingChangeIn3d) {
  EulerZyx att;
  att.roll_rad = DegToRad(1.0);
  att.pitch_rad = DegToRad(-2.0);
  att.yaw_rad = GonToRad(137.0);
  const test::SyntheticLog log =
      test::MakeLog(att, {test::Rest(300)}, kRateHz, kLatitudeRad);
  StaticPeriod first;
  first.end = 60 * 250;
  const PeriodMeans m = ComputePeriodMeans(log.samples, first);
  const Alignment3d a = Align3d(m, kLatitudeRad, att.yaw_rad);
  EXPECT_LT(a.gyro_bias_b_rad_s.norm(), 1e-15);
  const HeadingTrack h3 = IntegrateAttitude3d(log.samples, 0,
                                              a.gyro_bias_b_rad_s, a.attitude,
                                              kLatitudeRad);
  EXPECT_NEAR(RadToMgon(h3.HeadingAt(299.0) - h3.HeadingAt(0.0)), 0.0,
              test::kAzimuthTolMgon);
  // Without the earth-rate term the heading would run at the vertical
  // component of w: 300 s * w sin(phi) = 1.6e-2 rad, i.e. 1 gon.
}

TEST(EulerIntegration, EarthRotationTest1dErrorFollowsFormula) {
  // Paper 3.4: level alignment, tilted (roll eta, pitch chi) for T s at
  // heading alpha, level again. The 1D bias holds w sin(phi) from the level
  // alignment; tilted, the case z axis sees
  //   w [sin(phi) cos(chi) cos(eta) - cos(phi)(cos(a) sin(chi) cos(eta)
  //      + sin(a) sin(eta))],
  // so the 1D heading error over T is
  //   e = w T [cos(phi)(cos(a) sin(chi) cos(eta) + sin(a) sin(eta))
  //            + sin(phi)(1 - cos(chi) cos(eta))].
  // The tilt there and back along the same path adds nothing.
  const double eta = DegToRad(-6.5), chi = DegToRad(-4.2);
  const double alpha = GonToRad(60.0);
  const double t_tilt = 5.0, t_tilted = 250.0;
  EulerZyx att;
  att.yaw_rad = alpha;
  const Eigen::Vector3d tilt_rate(eta / t_tilt, chi / t_tilt, 0.0);
  const test::SyntheticLog log = test::MakeLog(
      att,
      {test::Rest(120), test::Turn(t_tilt, tilt_rate), test::Rest(t_tilted),
       test::Turn(t_tilt, -tilt_rate), test::Rest(60)},
      kRateHz, kLatitudeRad);
  StaticPeriod first;
  first.end = 120 * 250;
  const PeriodMeans m = ComputePeriodMeans(log.samples, first);
  const HeadingTrack h1 =
      IntegrateHeading1d(log.samples, 0, AlignZBias(m), 0.0);
  const double t_end = 120.0 + 2 * t_tilt + t_tilted + 30.0;
  const double e1 = h1.HeadingAt(t_end) - h1.HeadingAt(60.0);
  const double w = kEarthRateRadPerS;
  const double phi = kLatitudeRad;
  const double expected =
      w * t_tilted *
      (std::cos(phi) * (std::cos(alpha) * std::sin(chi) * std::cos(eta) +
                        std::sin(alpha) * std::sin(eta)) +
       std::sin(phi) * (1.0 - std::cos(chi) * std::cos(eta)));
  // The tilting itself (2 x 5 s) sees part of the same projection: at most
  // 10 s / 250 s = 4 % of the tilted error, hence the 5 % tolerance.
  EXPECT_NEAR(RadToMgon(e1), RadToMgon(expected),
              0.05 * std::abs(RadToMgon(expected)) + 0.5);
  EXPECT_GT(std::abs(RadToMgon(expected)), 20.0);
  std::printf("earth rotation 1D: %.2f mgon, formula %.2f mgon\n",
              RadToMgon(e1), RadToMgon(expected));  // the effect is visible

  // 3D: the synthetic log steps its Euler angles by an Euler step
  // (tests/estimator/synthetic.h), which differs from the rotation its
  // held rates make by a first-order error where roll and pitch change
  // together (the two 5 s tilts: 0.42 mgon of yaw); the exact step of
  // IntegrateAttitude3d follows the rotation, so it returns within that.
  const Alignment3d a = Align3d(m, kLatitudeRad, alpha);
  const HeadingTrack h3 = IntegrateAttitude3d(log.samples, 0,
                                              a.gyro_bias_b_rad_s, a.attitude,
                                              kLatitudeRad);
  EXPECT_NEAR(RadToMgon(h3.HeadingAt(t_end) - h3.HeadingAt(60.0)), 0.0, 0.5);
}

TEST(EulerIntegration, TurningNavigationFrameEntersTheHeading) {
  // The platform stays inertially where it is (earth rate only, level, at
  // rest) while the navigation frame turns about its down axis by an
  // extra w_D for 100 s (a transport rate; 1e-6 rad/s: 6.4 mgon). The
  // heading against that frame changes by -int w_D dt in 1D and 3D; with
  // the earth rate alone (w_D = 0) it does not change.
  const double w_down_rad_s = 1e-6;
  EulerZyx att;
  att.yaw_rad = GonToRad(70.0);
  const test::SyntheticLog log =
      test::MakeLog(att, {test::Rest(300)}, kRateHz, kLatitudeRad);
  const Eigen::Vector3d omega_ie_n = EarthRateNed(kLatitudeRad);
  const NavigationRateFn nav_rate = [&](double t0_s, double t1_s) {
    const double overlap =
        std::max(0.0, std::min(t1_s, 200.0) - std::max(t0_s, 100.0));
    const double len = t1_s - t0_s;
    const double share = len > 0.0 ? overlap / len : 0.0;
    return Eigen::Vector3d(omega_ie_n + Eigen::Vector3d(0, 0, w_down_rad_s) *
                                            share);
  };
  StaticPeriod first;
  first.end = 60 * 250;
  const PeriodMeans m = ComputePeriodMeans(log.samples, first);
  const double expected_mgon = RadToMgon(-w_down_rad_s * 100.0);
  const HeadingTrack h1 =
      IntegrateHeading1d(log.samples, 0, AlignZBias(m), 0.0, nav_rate);
  EXPECT_NEAR(RadToMgon(h1.HeadingAt(250.0) - h1.HeadingAt(50.0)),
              expected_mgon, 1e-6);
  EXPECT_NEAR(RadToMgon(h1.HeadingAt(90.0) - h1.HeadingAt(10.0)), 0.0, 1e-6);
  const Alignment3d a = Align3d(m, kLatitudeRad, att.yaw_rad);
  const HeadingTrack h3 = IntegrateAttitude3d(
      log.samples, 0, a.gyro_bias_b_rad_s, a.attitude, nav_rate);
  EXPECT_NEAR(RadToMgon(h3.HeadingAt(250.0) - h3.HeadingAt(50.0)),
              expected_mgon, test::kAzimuthTolMgon);
  // The fixed-site overload is the constant earth rate.
  const HeadingTrack h3_fixed = IntegrateAttitude3d(
      log.samples, 0, a.gyro_bias_b_rad_s, a.attitude, kLatitudeRad);
  EXPECT_NEAR(RadToMgon(h3_fixed.HeadingAt(250.0) - h3_fixed.HeadingAt(50.0)),
              0.0, test::kAzimuthTolMgon);
}

TEST(EulerIntegration, AxesIntegrateTheirOwnRate) {
  std::vector<ImuSample> s(101);
  for (int k = 0; k <= 100; ++k) {
    s[k].time_s = 0.01 * k;
    s[k].omega_ib_c_rad_s = Eigen::Vector3d(0.1, -0.2, 0.3);
  }
  const Eigen::Vector3d th =
      IntegrateAxes1d(s, 0, s.size(), Eigen::Vector3d(0.1, 0, 0));
  EXPECT_NEAR(th.x(), 0.0, 1e-15);
  EXPECT_NEAR(th.y(), -0.2, 1e-12);
  EXPECT_NEAR(th.z(), 0.3, 1e-12);
}

}  // namespace
}  // namespace azt
