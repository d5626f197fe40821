// Rest detection against the simulator: every bundled scenario's rests
// are found and lie where the true trajectory is at rest; a first-order
// settle after each ride is left to the ride; a hand-given interval that
// holds part of the settle is flagged.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/motion_detection.h"
#include "estimator/rest_check.h"
#include "models/angle.h"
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
    for (const StaticPeriod& q : p) {
      double moving_at = 0.0;
      EXPECT_TRUE(traj.IsAtRest(q.t0_s - set.time_origin_s,
                                q.t1_s - set.time_origin_s, &moving_at))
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
  // may turn by at most 1.5 mgon (the fixed thresholds of before declared
  // rest at 0.013 deg/s with ~25 mgon still to come). The detection limit
  // of one test is ~1.7 mgon for tau = 2 s (docs/rests.md); the
  // confirmation run and the margin after a detected settle take it to
  // 0.5 mgon typically, ~1.1 in the worst of these 12 rests.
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
      EXPECT_LT(turn_mgon, 1.5) << "rest [" << q.t0_s << ", " << q.t1_s << "]";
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

}  // namespace
}  // namespace azt
