// Rest detection against the simulator: every bundled scenario's rests
// are found and lie where the true trajectory is at rest; a first-order
// settle after each ride is left to the ride; a hand-given interval that
// holds part of the settle is flagged.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/motion_detection.h"
#include "estimator/rest_check.h"
#include "models/angle.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "sim/trajectory.h"
#include "tests/sim_campaign.h"

namespace azt {
namespace {

SimulationResult SimulateSets(const Scenario& s, int sets, std::uint64_t seed) {
  SimulationOptions o;
  o.write_files = false;
  o.keep_samples = true;
  o.sets = sets;
  o.seed = seed;
  return Simulate(s, o);
}

// The detected rests of one simulated set must contain every reading of
// the scenario (time order) and begin and end where the smoothed
// trajectory is exactly at rest; the smoothed rest edge is at most
// kLateS before a detected edge (a false alarm of the edge test costs up
// to its 2 s confirmation run; the
// window of the change test: 1 s, plus the smoothing's soft end).
constexpr double kLateS = 2.0;

void ExpectRestsFound(const std::string& file, int sets, std::uint64_t seed) {
  SCOPED_TRACE(file);
  const Scenario s = test::ExampleScenario(file);
  SimulationResult r = SimulateSets(s, sets, seed);
  const Trajectory traj(s);
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  for (const SimulatedSet& set : r.sets) {
    SCOPED_TRACE(set.name);
    const std::vector<StaticPeriod> p =
        DetectStaticPeriods(set.samples, s.rate_hz, opt);
    ASSERT_FALSE(p.empty());
    // Every sample of a rest is at rest: its rate is the central difference
    // over +- one sample period h (sim/trajectory.h), so the trajectory must
    // rest from h before the first sample to h after the last. (Without the
    // edge guard the hand-held rest after the put-down began at the exact
    // end of the motion, 181.4 s, whose first sample carried 0.33 mgon of
    // it: +0.39 mgon in the batch's mean over 100 runs.)
    const double h = 1.0 / s.rate_hz;
    for (const StaticPeriod& q : p) {
      double moving_at = 0.0;
      EXPECT_TRUE(traj.IsAtRest(q.t0_s - set.time_origin_s - h,
                                q.t1_s - set.time_origin_s + h, &moving_at))
          << "detected rest [" << q.t0_s << ", " << q.t1_s
          << "] moves at " << moving_at;
    }
    for (const TpsReading& rd : set.readings) {
      bool inside = false;
      for (const StaticPeriod& q : p) {
        inside = inside || (rd.time_s >= q.t0_s && rd.time_s <= q.t1_s);
      }
      EXPECT_TRUE(inside) << "reading at " << rd.time_s;
    }
    // Each scenario period is found nearly whole: a detected rest starts at
    // most kLateS after the period's (smoothed) start.
    for (const ScenarioStaticPeriod& sp : s.static_periods) {
      if (sp.readings.empty()) continue;
      const double mid = 0.5 * (sp.t0_s + sp.t1_s) + set.time_origin_s;
      for (const StaticPeriod& q : p) {
        if (mid < q.t0_s || mid > q.t1_s) continue;
        EXPECT_LT(q.t0_s - set.time_origin_s, sp.t0_s + kLateS);
        EXPECT_GT(q.t1_s - set.time_origin_s, sp.t1_s - kLateS);
      }
    }
  }
}

TEST(RestDetectionSim, VerticalShaft) { ExpectRestsFound("vertical_shaft.yaml", 3, 11); }
TEST(RestDetectionSim, Trolley) { ExpectRestsFound("trolley.yaml", 3, 12); }
TEST(RestDetectionSim, Handheld) { ExpectRestsFound("handheld.yaml", 3, 13); }
TEST(RestDetectionSim, TunnelPortal) { ExpectRestsFound("tunnel_portal.yaml", 2, 14); }
TEST(RestDetectionSim, TurningTables) {
  ExpectRestsFound("turning_table_level.yaml", 1, 15);
  ExpectRestsFound("turning_table_tilted.yaml", 1, 16);
}
TEST(RestDetectionSim, EarthRotationAndDrift) {
  ExpectRestsFound("earth_rotation.yaml", 1, 17);
  ExpectRestsFound("gauss_markov_drift.yaml", 1, 18);
}

// The edge guard both ways: without it (edge_guard_s = 0) the hand-held
// rest after the put-down begins at the grid point where the motion ends,
// and its first sample still carries the last of the turn (the central
// difference over +- h); with it no rest holds a moving sample.
TEST(RestDetectionSim, EdgeGuardKeepsTheMotionsLastSampleOutOfTheRest) {
  const Scenario s = test::ExampleScenario("handheld.yaml");
  const SimulationResult r = SimulateSets(s, 3, 13);
  const Trajectory traj(s);
  const double h = 1.0 / s.rate_hz;
  for (const double guard_s : {0.0, 0.1}) {
    SCOPED_TRACE(guard_s);
    MotionDetectionOptions opt =
        MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
    opt.edge_guard_s = guard_s;
    int moving_first_samples = 0, rests = 0;
    for (const SimulatedSet& set : r.sets) {
      for (const StaticPeriod& q :
           DetectStaticPeriods(set.samples, s.rate_hz, opt)) {
        const double t0 = q.t0_s - set.time_origin_s;
        ++rests;
        double moving_at = 0.0;
        if (t0 > 0.0 && !traj.IsAtRest(t0 - h, t0 + h, &moving_at))
          ++moving_first_samples;
      }
    }
    EXPECT_EQ(rests, 6);
    if (guard_s == 0.0) {
      EXPECT_GE(moving_first_samples, 1);
    } else {
      EXPECT_EQ(moving_first_samples, 0);
    }
  }
}

// The shaft with this settle: the yaw creeps on after each ride
// with tau = 2 s and 0.5 .. 1.5 deg of random sign.
Scenario SettleShaft() {
  Scenario s = test::ExampleScenario("vertical_shaft.yaml");
  s.settle.enabled = true;
  s.settle.amplitude_min_rad = DegToRad(0.5);
  s.settle.amplitude_max_rad = DegToRad(1.5);
  s.settle.time_constant_s = 2.0;
  s.settle.random_sign = true;
  return s;
}

TEST(RestDetectionSim, SettleBelongsToTheRide) {
  // Between where a detected rest begins and where it ends, the true yaw
  // may turn by at most 0.5 mgon (the fixed thresholds of before declared
  // rest at 0.013 deg/s with ~25 mgon still to come). The detection limit
  // of one test is ~1.7 mgon for tau = 2 s (docs/rests.md); the fitted
  // decay takes it to the trade's N_g sqrt(tau / 2) = 0.17 mgon (before
  // it, with the margin Delta only, ~1.1 in the worst of these 12 rests).
  const Scenario s = SettleShaft();
  const std::uint64_t seed = 21;
  SimulationResult r = SimulateSets(s, 6, seed);
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  double worst_mgon = 0.0;
  for (int k = 0; k < static_cast<int>(r.sets.size()); ++k) {
    const SimulatedSet& set = r.sets[static_cast<std::size_t>(k)];
    SCOPED_TRACE(set.name);
    const Trajectory traj = SetTrajectory(s, seed, k);
    const std::vector<StaticPeriod> p =
        DetectStaticPeriods(set.samples, s.rate_hz, opt);
    ASSERT_EQ(p.size(), 3u);
    for (const StaticPeriod& q : p) {
      const double turn_mgon =
          RadToMgon(std::abs(traj.At(q.t1_s - set.time_origin_s).attitude.yaw_rad -
                             traj.At(q.t0_s - set.time_origin_s).attitude.yaw_rad));
      worst_mgon = std::max(worst_mgon, turn_mgon);
      EXPECT_LT(turn_mgon, 0.5) << "rest [" << q.t0_s << ", " << q.t1_s << "]";
    }
    for (const TpsReading& rd : set.readings) {
      bool inside = false;
      for (const StaticPeriod& q : p) {
        inside = inside || (rd.time_s >= q.t0_s && rd.time_s <= q.t1_s);
      }
      EXPECT_TRUE(inside) << "reading at " << rd.time_s;
    }
  }
  std::printf("worst turn inside a detected rest: %.3f mgon\n", worst_mgon);
}

TEST(RestDetectionSim, HandGivenIntervalWithSettleIsFlagged) {
  // Rest 2 given from 1 s after the ride: 3+ s of the settle are in it.
  const Scenario s = SettleShaft();
  SimulationResult r = SimulateSets(s, 1, 22);
  const SimulatedSet& set = r.sets[0];
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  std::vector<StaticPeriod> p;
  std::string err;
  ASSERT_TRUE(StaticPeriodsFromIntervals(
      set.samples, {{{0, 70}}, {{104, 172}}, {{206, 276}}}, &p, &err));
  // The first rest has no settle: quiet.
  EXPECT_FALSE(CheckSettled(set.samples, s.rate_hz, p[0], opt).moves);
  for (std::size_t i = 1; i < 3; ++i) {
    const SettleCheck c = CheckSettled(set.samples, s.rate_hz, p[i], opt);
    EXPECT_TRUE(c.moves) << i;
    EXPECT_TRUE(c.settled) << i;
    EXPECT_GT(c.period.t0_s, p[i].t0_s + 3.0) << i;
  }
}

TEST(RestDetectionSim, NoiseEstimateFromTheLog) {
  // Without the campaign's imu the densities come from the log's quietest
  // part: within 10 % of the simulated 0.55 deg/h/sqrt(Hz) and
  // 0.12 mg/sqrt(Hz) (one estimate from ~60 window pairs has a relative
  // SD of about 7 %).
  const Scenario s = test::ExampleScenario("vertical_shaft.yaml");
  SimulationResult r = SimulateSets(s, 1, 23);
  const ImuNoiseEstimate e =
      EstimateImuNoise(r.sets[0].samples, s.rate_hz, 1.0);
  EXPECT_NEAR(e.gyro_rad_per_sqrt_s / ArwDegPerHPerSqrtHzToRadPerSqrtS(0.55),
              1.0, 0.1);
  EXPECT_NEAR(e.accel_m_s2_per_sqrt_s / MgToMPerS2(0.12), 1.0, 0.1);
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

TEST(RestCheck, RejectsAHandGivenRestThatTurnsAndPassesDetectedOnes) {
  const Scenario s = SettleShaft();
  SimulationResult r = SimulateSets(s, 1, 31);
  SetData d;
  d.name = "set01";
  d.imu_file = "set01_imu.csv";
  d.rate_hz = s.rate_hz;
  d.samples = r.sets[0].samples;
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  std::string err;
  ASSERT_TRUE(StaticPeriodsFromIntervals(
      d.samples, {{{0, 70}}, {{104, 172}}, {{206, 276}}}, &d.static_periods,
      &err));
  const std::vector<RestCheckResult> bad = CheckRests(d, opt, {});
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0].period, 1);
  EXPECT_NEAR(bad[0].t0_s, 104.0, 0.01);
  EXPECT_EQ(bad[1].period, 2);
  CampaignData c;
  c.sets.push_back(d);
  std::vector<Finding> f;
  AddRestCheckFindings(c, opt, {}, &f);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].severity, FindingSeverity::kModelRejected);
  EXPECT_EQ(f[0].check, "rest_motion");
  EXPECT_EQ(f[0].set, "set01");
  EXPECT_NE(f[0].where.find("set01_imu.csv"), std::string::npos);
  // The detected rests of the same log pass.
  d.static_periods = DetectStaticPeriods(d.samples, d.rate_hz, opt);
  EXPECT_TRUE(CheckRests(d, opt, {}).empty());
}

TEST(RestCheck, FalseAlarmsOnCleanRestsAtMostAlpha) {
  // 8 sets of the clean shaft, 24 detected rests, tested at alpha 0.1 per
  // rest (Bonferroni over the chunks: the rate is at most alpha): expected
  // at most 2.4 rejections; more than 8 has probability < 1e-3 at 0.1.
  const Scenario s = test::ExampleScenario("vertical_shaft.yaml");
  SimulationResult r = SimulateSets(s, 8, 32);
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  RestCheckOptions rc;
  rc.alpha = 0.1;
  int rests = 0, rejected = 0;
  for (SimulatedSet& set : r.sets) {
    SetData d;
    d.rate_hz = s.rate_hz;
    d.samples = std::move(set.samples);
    d.static_periods = DetectStaticPeriods(d.samples, d.rate_hz, opt);
    rests += static_cast<int>(d.static_periods.size());
    rejected += static_cast<int>(CheckRests(d, opt, rc).size());
  }
  EXPECT_EQ(rests, 24);
  EXPECT_LE(rejected, 8);
  std::printf("rest check at alpha 0.1: %d of %d clean rests rejected\n",
              rejected, rests);
}

// The fixed-threshold detection of before issue 10, as a reference for
// clean data: rest where the centred 1 s mean rate is within 0.02 deg/s
// of the earth rate and the centred 1 s mean of |f| - g (g the median
// |f|) within 1 mg, and the vertical velocity integrated through the
// accelerating parts was below 5 cm/s when that quiet part began; runs of
// at least 5 s, trimmed by 0.5 s where they touch motion.
std::vector<StaticPeriod> FixedThresholdRests(const std::vector<ImuSample>& s,
                                              double rate_hz) {
  const std::size_t n = s.size();
  const std::size_t half = static_cast<std::size_t>(std::round(0.5 * rate_hz));
  const std::size_t trim = static_cast<std::size_t>(std::round(0.5 * rate_hz));
  std::vector<Eigen::Vector3d> w_sum(n + 1, Eigen::Vector3d::Zero());
  std::vector<double> f_norm(n), a_sum(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    w_sum[k + 1] = w_sum[k] + s[k].omega_ib_c_rad_s;
    f_norm[k] = s[k].f_ib_c_m_s2.norm();
  }
  std::vector<double> sorted = f_norm;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double g = sorted[n / 2];
  for (std::size_t k = 0; k < n; ++k) a_sum[k + 1] = a_sum[k] + f_norm[k] - g;
  std::vector<char> rest(n, 0);
  double v = 0.0;
  bool quiet_before = false, entered_slow = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      v += 0.5 * (f_norm[k - 1] + f_norm[k] - 2.0 * g) *
           (s[k].time_s - s[k - 1].time_s);
    }
    const std::size_t b = k >= half ? k - half : 0;
    const std::size_t e = std::min(n, k + half + 1);
    const double w = (w_sum[e] - w_sum[b]).norm() / static_cast<double>(e - b);
    const double a = (a_sum[e] - a_sum[b]) / static_cast<double>(e - b);
    const bool quiet = std::abs(a) <= MgToMPerS2(1.0);
    if (quiet && !quiet_before) entered_slow = std::abs(v) <= 0.05;
    quiet_before = quiet;
    if (quiet && entered_slow) v = 0.0;
    rest[k] = quiet && entered_slow &&
              w - kEarthRateRadPerS <= DegToRad(0.02);
  }
  std::vector<StaticPeriod> out;
  for (std::size_t k = 0; k < n;) {
    if (!rest[k]) {
      ++k;
      continue;
    }
    std::size_t b = k;
    while (k < n && rest[k]) ++k;
    std::size_t e = k;
    if (b > 0) b += trim;
    if (e < n) e -= std::min(e, trim);
    if (e > b && static_cast<double>(e - b) >= 5.0 * rate_hz) {
      StaticPeriod p;
      p.begin = b;
      p.end = e;
      p.t0_s = s[b].time_s;
      p.t1_s = s[e - 1].time_s;
      out.push_back(p);
    }
  }
  return out;
}

TEST(RestDetectionSim, CleanShaftRestsAgainstTheFixedThresholds) {
  // On the clean shaft (no settle) the noise-model detection finds the
  // rests the fixed thresholds found, and reaches the true rest edges
  // (the scenario's points +- half the 3 s smoothing: 70.5, 103.5, 172.5,
  // 205.5 s) within 0.5 s at >= 90 % of the edges, never beyond them; the
  // fixed thresholds stopped ~1 s short of them (their 0.5 s trim and half
  // their 1 s window), so the new rests are at most 1.5 s longer at an
  // edge. A false alarm of the edge test moves an edge inward (< 4.5 s).
  const Scenario s = test::ExampleScenario("vertical_shaft.yaml");
  SimulationResult r = SimulateSets(s, 8, 24);
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  const double half_smoothing_s = 1.5;
  const std::vector<std::array<double, 2>> truth = {
      {0.0, 72.0 - half_smoothing_s},
      {102.0 + half_smoothing_s, 174.0 - half_smoothing_s},
      {204.0 + half_smoothing_s, 276.0}};
  double worst_true_s = 0.0, worst_old_s = 0.0;
  int edges = 0, near = 0;
  for (const SimulatedSet& set : r.sets) {
    SCOPED_TRACE(set.name);
    const std::vector<StaticPeriod> now =
        DetectStaticPeriods(set.samples, s.rate_hz, opt);
    const std::vector<StaticPeriod> before =
        FixedThresholdRests(set.samples, s.rate_hz);
    ASSERT_EQ(now.size(), 3u);
    ASSERT_EQ(before.size(), 3u);
    for (std::size_t i = 0; i < now.size(); ++i) {
      SCOPED_TRACE("rest " + std::to_string(i + 1));
      const double t0 = now[i].t0_s - set.time_origin_s;
      const double t1 = now[i].t1_s - set.time_origin_s;
      // Never into the motion; inward by at most a false alarm of the
      // edge test (its 2 s confirmation run, doubled by the margin).
      EXPECT_GT(t0, truth[i][0] - 0.5);
      EXPECT_LT(t1, truth[i][1] + 0.5);
      EXPECT_LT(t0, truth[i][0] + 4.5);
      EXPECT_GT(t1, truth[i][1] - 4.5);
      EXPECT_LT(before[i].t0_s - now[i].t0_s, 1.5);
      EXPECT_LT(now[i].t1_s - before[i].t1_s, 1.5);
      for (const double d : {t0 - truth[i][0], t1 - truth[i][1]}) {
        ++edges;
        near += std::abs(d) <= 0.5;
        worst_true_s = std::max(worst_true_s, std::abs(d));
      }
      worst_old_s = std::max({worst_old_s, before[i].t0_s - now[i].t0_s,
                              now[i].t1_s - before[i].t1_s});
    }
  }
  // At the edge test's alpha 1e-3 per test a false alarm at some edge is
  // no rare event: most edges, not all, lie within 0.5 s.
  EXPECT_GE(near, edges * 9 / 10);
  std::printf("rest edges: %d of %d within 0.5 s of the true edge (worst "
              "%.2f s); new beyond the fixed thresholds' by up to %.2f s\n",
              near, edges, worst_true_s, worst_old_s);
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

// The settle left in the detected rests of 10 settling sets, against the
// trade of docs/rests.md: the ride takes the settle up to where what is
// still to come is N_g sqrt(tau / 2) = 0.17 mgon (KVH 1750, tau = 2 s);
// more would cost more angle random walk than it removes. Before the
// fitted decay the edge test's pass left up to 2.1 mgon (RMS 0.58) in
// the rests whose pass came early by the noise.
TEST(RestDetectionSim, SettleLeftAtTheTradeOptimum) {
  const Scenario s = SettleShaft();
  const MotionDetectionOptions opt =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  const std::uint64_t seed = 101;
  SimulationResult r = SimulateSets(s, 10, seed);
  double sum_sq_mgon2 = 0.0, worst_mgon = 0.0, latest_s = 0.0;
  int rests = 0;
  for (int k = 0; k < static_cast<int>(r.sets.size()); ++k) {
    const SimulatedSet& set = r.sets[static_cast<std::size_t>(k)];
    SCOPED_TRACE(set.name);
    const Trajectory traj = SetTrajectory(s, seed, k);
    const double o = set.time_origin_s;
    const std::vector<StaticPeriod> p =
        DetectStaticPeriods(set.samples, s.rate_hz, opt);
    ASSERT_EQ(p.size(), 3u);
    for (std::size_t j = 1; j < 3; ++j) {
      // What the readings see of the settle after the rest's start: the
      // true yaw at their mean epoch less the yaw at the start.
      double t_mean = 0.0;
      int n = 0;
      for (const TpsReading& rd : set.readings) {
        if (rd.time_s >= p[j].t0_s && rd.time_s <= p[j].t1_s) {
          t_mean += rd.time_s;
          ++n;
        }
      }
      ASSERT_GT(n, 0);
      t_mean /= n;
      const double left_mgon =
          RadToMgon(traj.At(t_mean - o).attitude.yaw_rad -
                    traj.At(p[j].t0_s - o).attitude.yaw_rad);
      sum_sq_mgon2 += left_mgon * left_mgon;
      worst_mgon = std::max(worst_mgon, std::abs(left_mgon));
      // The rides end at 102 and 204 s (the scenario's points).
      latest_s = std::max(latest_s, p[j].t0_s - o - (j == 1 ? 102.0 : 204.0));
      ++rests;
    }
  }
  const double rms_mgon = std::sqrt(sum_sq_mgon2 / rests);
  std::printf("settle left in %d rests: RMS %.3f, worst %.3f mgon; rests "
              "begin at most %.1f s after the ride\n",
              rests, rms_mgon, worst_mgon, latest_s);
  EXPECT_LT(rms_mgon, 0.25);
  EXPECT_LT(worst_mgon, 0.35);
  EXPECT_LT(latest_s, 26.0);
}

}  // namespace
}  // namespace azt
