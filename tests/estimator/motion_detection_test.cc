#include "estimator/motion_detection.h"

#include <cmath>

#include <gtest/gtest.h>

#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/estimator/batch_synthetic.h"
#include "tests/estimator/synthetic.h"

namespace azt {
namespace {

constexpr double kRateHz = 250.0;
const double kLat = DegToRad(47.4);
// A detected period lies inside the true rest and misses at most the edge
// margin plus the window half-width (0.5 s + 0.5 s) at each end.
constexpr double kEdgeTolS = 1.1;

void ExpectPeriods(const std::vector<StaticPeriod>& got,
                   const std::vector<std::array<double, 2>>& truth,
                   double last_t) {
  ASSERT_EQ(got.size(), truth.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_GE(got[i].t0_s, truth[i][0] - 1e-9) << i;
    EXPECT_LE(got[i].t1_s, truth[i][1] + 1e-9) << i;
    EXPECT_LT(got[i].t0_s - truth[i][0], kEdgeTolS) << i;
    if (truth[i][1] < last_t) {
      EXPECT_LT(truth[i][1] - got[i].t1_s, kEdgeTolS) << i;
    }
    EXPECT_LT(got[i].begin, got[i].end);
  }
}

TEST(MotionDetection, VerticalShaftByVelocity) {
  // No rotation at all: only the vertical velocity tells rest from ride
  // (5 s at 0.4 m/s^2, 20 s at 2 m/s, 5 s braking). KVH gyro noise and
  // accelerometer noise 0.12 mg/sqrt(Hz) (per sample 1.9 mg at 250 Hz),
  // whose velocity random walk over the 270 s log (2 cm/s) would be as
  // large as the threshold without the per-segment drift handling.
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, kRateHz);
  const double accel_sigma = MgToMPerS2(0.12) * std::sqrt(kRateHz);
  const test::SyntheticLog log = test::MakeLog(
      EulerZyx{},
      {test::Rest(70), test::Lift(5, -0.4), test::Rest(20), test::Lift(5, 0.4),
       test::Rest(70), test::Lift(5, 0.4), test::Rest(20), test::Lift(5, -0.4),
       test::Rest(70)},
      kRateHz, kLat, sigma, Eigen::Vector3d::Zero(), 7, 9.806, accel_sigma);
  const std::vector<StaticPeriod> p =
      DetectStaticPeriods(log.samples, kRateHz, {});
  ExpectPeriods(p, {{0, 70}, {100, 170}, {200, 270}}, 270 - 1 / kRateHz);
}

TEST(MotionDetection, TurningTableByRotation) {
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, kRateHz);
  const test::SyntheticLog log = test::MakeLog(
      EulerZyx{},
      {test::Rest(120), test::Turn(35, {0, 0, 2 * kPi / 35}), test::Rest(120)},
      kRateHz, kLat, sigma, Eigen::Vector3d(5e-6, 5e-6, 5e-6));
  const std::vector<StaticPeriod> p =
      DetectStaticPeriods(log.samples, kRateHz, {});
  ExpectPeriods(p, {{0, 120}, {155, 275}}, 275 - 1 / kRateHz);
}

TEST(MotionDetection, ShortRestsAreDropped) {
  const test::SyntheticLog log = test::MakeLog(
      EulerZyx{},
      {test::Rest(30), test::Turn(5, {0.1, 0, 0}), test::Rest(3),
       test::Turn(5, {-0.1, 0, 0}), test::Rest(30)},
      kRateHz, kLat);
  EXPECT_EQ(DetectStaticPeriods(log.samples, kRateHz, {}).size(), 2u);
  MotionDetectionOptions opt;
  opt.min_static_s = 1.0;
  EXPECT_EQ(DetectStaticPeriods(log.samples, kRateHz, opt).size(), 3u);
}

TEST(MotionDetection, NoRestInAContinuousMotion) {
  const test::SyntheticLog log = test::MakeLog(
      EulerZyx{}, {test::Turn(60, {0, 0, 0.1})}, kRateHz, kLat);
  EXPECT_TRUE(DetectStaticPeriods(log.samples, kRateHz, {}).empty());
  EXPECT_TRUE(DetectStaticPeriods({}, kRateHz, {}).empty());
}

TEST(MotionDetection, ManualIntervals) {
  const test::SyntheticLog log =
      test::MakeLog(EulerZyx{}, {test::Rest(100)}, kRateHz, kLat);
  std::vector<StaticPeriod> p;
  std::string err;
  ASSERT_TRUE(StaticPeriodsFromIntervals(log.samples, {{{0, 10}}, {{20.002, 30}}},
                                         &p, &err));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].begin, 0u);
  EXPECT_EQ(p[0].end, 2501u);
  EXPECT_EQ(p[1].begin, 5001u);  // first sample at or after 20.002 s
  EXPECT_DOUBLE_EQ(p[1].t1_s, 30.0);
  EXPECT_FALSE(StaticPeriodsFromIntervals(log.samples, {{{10, 5}}}, &p, &err));
  EXPECT_NE(err.find("t0 < t1"), std::string::npos);
  EXPECT_FALSE(
      StaticPeriodsFromIntervals(log.samples, {{{0, 10}}, {{5, 20}}}, &p, &err));
  EXPECT_NE(err.find("overlaps"), std::string::npos);
  EXPECT_FALSE(
      StaticPeriodsFromIntervals(log.samples, {{{200, 300}}}, &p, &err));
  EXPECT_NE(err.find("no IMU sample"), std::string::npos);
}

// The mend both ways: a 0.5 s nudge of 10 mgon in yaw inside a rest is
// motion the change test sees (60 sigma of the window means), and leaves
// the platform turned by some 8 times the 4 sigma the mend allows: two
// rests. The same nudge turned back 0.5 s later leaves it where it was:
// one rest, with the gap.
TEST(MotionDetection, NudgeThatStaysSplitsARestOneTurnedBackDoesNot) {
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, kRateHz);
  const double accel_sigma = MgToMPerS2(0.12) * std::sqrt(kRateHz);
  const Eigen::Vector3d nudge(0.0, 0.0, MgonToRad(10.0) / 0.5);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const test::SyntheticLog stays = test::MakeLog(
        EulerZyx{},
        {test::Rest(40), test::Turn(0.5, nudge), test::Rest(40)}, kRateHz,
        kLat, sigma, Eigen::Vector3d::Zero(), seed, 9.806, accel_sigma);
    const std::vector<StaticPeriod> two =
        DetectStaticPeriods(stays.samples, kRateHz, {});
    ASSERT_EQ(two.size(), 2u) << "seed " << seed;
    EXPECT_LE(two[0].t1_s, 40.0) << "seed " << seed;
    EXPECT_GE(two[1].t0_s, 40.5) << "seed " << seed;

    const test::SyntheticLog back = test::MakeLog(
        EulerZyx{},
        {test::Rest(40), test::Turn(0.5, nudge), test::Turn(0.5, -nudge),
         test::Rest(40)},
        kRateHz, kLat, sigma, Eigen::Vector3d::Zero(), seed, 9.806,
        accel_sigma);
    const std::vector<StaticPeriod> one =
        DetectStaticPeriods(back.samples, kRateHz, {});
    ASSERT_EQ(one.size(), 1u) << "seed " << seed;
    EXPECT_LT(one[0].t0_s, 1.0) << "seed " << seed;
    EXPECT_GT(one[0].t1_s, 80.0) << "seed " << seed;
  }
}

// A false alarm of the change test inside a rest splits its steady run;
// the edge test then trims the noise next to it off both pieces. The split
// is mended when the platform is back at the same attitude: seed 1110 of
// the synthetic shaft split its first rest at 47.5 s with 5.7 s trimmed
// around a gap of 0.01 s, seed 1372 at 60.6 s with a 0.2 s gap whose angle
// was 4.1 sigma of its random walk. Of 2000 runs of
// SettleModelLong.HonestOnAnIndependentGenerator, 11 without the settles and 8 with them
// lost a rest so before; none and 1 since.
TEST(MotionDetection, FalseAlarmSplitsOfARestAreMended) {
  for (unsigned seed : {1110u, 1372u}) {
    test::SyntheticConfig c;
    c.back_to_top = true;
    c.seed = seed;
    const CampaignData cd = test::MakeSyntheticCampaign(c);
    const SetData& d = cd.sets[0];
    std::vector<StaticPeriod> steady;
    const std::vector<StaticPeriod> rests = DetectStaticPeriods(
        d.samples, d.rate_hz,
        MotionOptionsForImu(MotionDetectionOptions(), cd.imu), &steady);
    ASSERT_EQ(rests.size(), 3u) << "seed " << seed;
    EXPECT_EQ(steady.size(), 3u) << "seed " << seed;
    // Each the simulated rest, nearly whole (70 s, the edge guard and the
    // ride's smooth start and end off).
    const double t0[3] = {0.0, 100.0, 200.0};
    for (int p = 0; p < 3; ++p) {
      EXPECT_GE(rests[p].t0_s, t0[p]) << "seed " << seed << " rest " << p;
      EXPECT_LE(rests[p].t1_s, t0[p] + 70.0)
          << "seed " << seed << " rest " << p;
      EXPECT_GT(rests[p].t1_s - rests[p].t0_s, 60.0)
          << "seed " << seed << " rest " << p;
    }
  }
}

}  // namespace
}  // namespace azt
