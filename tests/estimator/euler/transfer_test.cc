// Transfers, the joint station combination and the failure handling of the
// Euler pipeline on synthetic campaigns with known answers.
#include "estimator/euler/transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/motion_detection.h"
#include "estimator/pipeline.h"
#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/estimator/synthetic.h"
#include "tests/test_util.h"

namespace azt {
namespace {

constexpr double kRateHz = 250.0;
const double kLatitudeRad = DegToRad(47.408);
const double kDeltaRad = GonToRad(100.4321);
const double kTopGon = 37.12345;
const double kBottomGon = 251.98765;

// A top-bottom-top set: 70 s rests, 30 s rides that lift by 27 m and turn
// by 30 gon (there) and -30 gon (back); three AC readings per rest.
SetData MakeShaftSet(const std::string& name, double white_sigma_rad_s,
                     unsigned seed, double yaw0_gon = 80.0) {
  const double turn = GonToRad(30.0) / 30.0;
  EulerZyx start;
  start.yaw_rad = GonToRad(yaw0_gon);
  std::vector<test::Segment> seg = {test::Rest(70),
                                    test::Lift(5, -0.4),
                                    test::Turn(20, {0, 0, turn}),
                                    test::Lift(5, 0.4),
                                    test::Rest(70),
                                    test::Lift(5, 0.4),
                                    test::Turn(20, {0, 0, -turn}),
                                    test::Lift(5, -0.4),
                                    test::Rest(70)};
  test::SyntheticLog log =
      test::MakeLog(start, seg, kRateHz, kLatitudeRad, white_sigma_rad_s,
                    Eigen::Vector3d(1e-6, -2e-6, 3e-6), seed);
  SetData set;
  set.name = name;
  set.imu_file = name + "_imu.csv";
  set.samples = log.samples;
  set.rate_hz = kRateHz;
  set.static_periods = DetectStaticPeriods(set.samples, kRateHz, {});
  const double rest_t0[3] = {0.0, 100.0, 200.0};
  const char* stations[3] = {"TOP", "BOTTOM", "TOP"};
  const double o_gon[3] = {kTopGon, kBottomGon, kTopGon};
  int line = 1;
  for (int p = 0; p < 3; ++p) {
    for (double dt : {20.0, 30.0, 40.0}) {
      AcObservation a;
      a.station = stations[p];
      a.time_s = rest_t0[p] + dt;
      const std::size_t k = static_cast<std::size_t>(a.time_s * kRateHz);
      // docs/conventions.md, level: Hz + o = heading + delta.
      a.hz_rad =
          WrapRad0To2Pi(log.truth[k].yaw_rad + kDeltaRad - GonToRad(o_gon[p]));
      a.v_rad = GonToRad(100.0);
      for (std::size_t q = 0; q < set.static_periods.size(); ++q) {
        if (a.time_s >= set.static_periods[q].t0_s &&
            a.time_s <= set.static_periods[q].t1_s) {
          a.period = static_cast<int>(q);
        }
      }
      a.source_file = name + "_tps.txt";
      a.source_line = line++;
      set.ac.push_back(a);
    }
  }
  return set;
}

CampaignData MakeCampaign() {
  CampaignData c;
  c.name = "synthetic shaft";
  c.site.latitude_rad = kLatitudeRad;
  c.imu.arw_deg_per_h_per_sqrt_hz = 0.55;
  // The synthetic logs carry white rate noise only: no bias instability
  // in the campaign's model either (its a-priori term, transfer.h).
  c.imu.bias_instability_deg_per_h = 0.0;
  c.ac_sigma_rad = MgonToRad(0.5);
  c.delta_rad = kDeltaRad;
  c.epsilon_rad = 0.0;
  StationPrior top;
  top.name = "TOP";
  top.known = true;
  top.orientation_rad = GonToRad(kTopGon);
  StationPrior bottom;
  bottom.name = "BOTTOM";
  c.stations = {top, bottom};
  return c;
}

TEST(Transfer, NoiseFreeShaftRecoversOrientationOffsets) {
  CampaignData c = MakeCampaign();
  c.sets.push_back(MakeShaftSet("set01", 0.0, 1));
  ASSERT_EQ(c.sets[0].static_periods.size(), 3u);
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    TransferOptions opt;
    opt.method = m;
    const SetResult r = ProcessSet(c, c.sets[0], opt);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.transfers.size(), 2u);
    EXPECT_EQ(r.transfers[0].from, "TOP");
    EXPECT_EQ(r.transfers[0].to, "BOTTOM");
    const double truth_gon = WrapGonSymmetric(kBottomGon - kTopGon);
    EXPECT_NEAR(RadToMgon(r.transfers[0].orientation_offset_rad),
                GonToMgon(truth_gon), test::kAzimuthTolMgon)
        << MethodName(m);
    EXPECT_NEAR(RadToMgon(r.transfers[1].orientation_offset_rad),
                -GonToMgon(truth_gon), test::kAzimuthTolMgon)
        << MethodName(m);
    ASSERT_EQ(r.loops.size(), 1u);
    EXPECT_NEAR(RadToMgon(r.loops[0].misclosure_rad), 0.0,
                test::kAzimuthTolMgon);
    EXPECT_EQ(r.static_periods[1].readings, 3);
  }
}

TEST(Transfer, SigmaFormula) {
  // ARW 0.55 deg/h/sqrt(Hz) = 2.667e-6 rad/sqrt(s); readings at 30 s
  // (mean) in the alignment [0, 70] s and at 130 s; 3 + 3 readings of
  // 0.5 mgon. Overlap 40 s.
  const double q = std::pow(ArwDegPerHPerSqrtHzToRadPerSqrtS(0.55), 2);
  const double expected =
      std::sqrt(q * (100.0 + 100.0 * 100.0 / 70.0 - 2.0 * 100.0 * 40.0 / 70.0) +
                2.0 * std::pow(MgonToRad(0.5), 2) / 3.0);
  EXPECT_NEAR(
      TransferSigmaRad(0.55, 30.0, 130.0, 0.0, 70.0, MgonToRad(0.5), 3, 3),
      expected, 1e-18);
  // Without the alignment overlap (a later ride) it is larger.
  EXPECT_GT(
      TransferSigmaRad(0.55, 130.0, 230.0, 0.0, 70.0, MgonToRad(0.5), 3, 3),
      expected);
  // Of the order of the paper's simulated 1.6-1.7 mgon.
  EXPECT_GT(RadToMgon(expected), 1.5);
  EXPECT_LT(RadToMgon(expected), 2.5);
}

// Statistical ensembles (tens of sets through code that the tests above
// run once): ctest estimator.transfer_ensemble, label long, optimised build
// only.
TEST(TransferEnsemble, NoisyShaftScatterMatchesPredictedSigma) {
  // 40 sets with KVH 1750 white noise: the empirical SD of the offsets
  // lies within the chi-square 99 % band of the predicted sigma (without
  // the AC part, as the synthetic readings are exact).
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, kRateHz);
  CampaignData c = MakeCampaign();
  c.ac_sigma_rad = 0.0;
  for (int i = 0; i < 40; ++i) {
    c.sets.push_back(MakeShaftSet("set" + std::to_string(i), sigma, 100 + i));
  }
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    ProcessOptions opt;
    opt.method = m;
    const ProcessResult r = ProcessCampaignData(c, opt);
    ASSERT_TRUE(r.AllSetsOk());
    ASSERT_EQ(r.summary.size(), 2u);
    const double predicted = r.transfers[0].sigma_rad;
    const double sd = r.summary[0].sd_rad;
    // chi2(39) 0.5 % and 99.5 % quantiles: 19.99 and 65.48.
    EXPECT_GT(sd, predicted * std::sqrt(19.99 / 39.0)) << MethodName(m);
    EXPECT_LT(sd, predicted * std::sqrt(65.48 / 39.0)) << MethodName(m);
    std::printf("%s: TOP->BOTTOM SD %.3f mgon, predicted %.3f mgon\n",
                MethodName(m), RadToMgon(sd), RadToMgon(predicted));
    const double sd2 = r.summary[1].sd_rad;
    const double predicted2 = r.transfers[1].sigma_rad;
    EXPECT_GT(sd2, predicted2 * std::sqrt(19.99 / 39.0)) << MethodName(m);
    EXPECT_LT(sd2, predicted2 * std::sqrt(65.48 / 39.0)) << MethodName(m);
    // Joint combination: TOP fixed, BOTTOM close to truth.
    ASSERT_EQ(r.stations.size(), 2u);
    EXPECT_EQ(r.stations[0].sigma_rad, 0.0);
    EXPECT_NEAR(RadToMgon(AngleDifferenceRad(r.stations[1].orientation_rad,
                                             GonToRad(kBottomGon))),
                0.0, 4.0 * RadToMgon(r.stations[1].sigma_rad));
  }
}

TEST(TransferEnsemble, JointStationSigmaOfOneSetIsHonest) {
  // Each of 40 noisy shaft sets alone: o_BOTTOM from its two rides. The
  // rides share the alignment bias, so their estimates of o_BOTTOM are
  // correlated; the reported sigma must match the scatter (chi-square 99 %
  // band), which treating the rides as independent would not.
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, kRateHz);
  std::vector<double> err_mgon;
  double reported_mgon = 0.0, independent_mgon = 0.0;
  for (int i = 0; i < 40; ++i) {
    CampaignData c = MakeCampaign();
    c.ac_sigma_rad = 0.0;
    c.sets.push_back(MakeShaftSet("set" + std::to_string(i), sigma, 300 + i));
    ProcessOptions opt;
    opt.method = Method::kEuler1d;
    const ProcessResult r = ProcessCampaignData(c, opt);
    ASSERT_TRUE(r.AllSetsOk());
    ASSERT_EQ(r.stations.size(), 2u);
    err_mgon.push_back(RadToMgon(AngleDifferenceRad(
        r.stations[1].orientation_rad, GonToRad(kBottomGon))));
    reported_mgon = RadToMgon(r.stations[1].sigma_rad);
    const double s0 = r.transfers[0].sigma_rad, s1 = r.transfers[1].sigma_rad;
    independent_mgon = RadToMgon(s0 * s1 / std::hypot(s0, s1));
  }
  double ss = 0.0;
  for (double e : err_mgon) ss += e * e;  // truth known: 40 degrees of freedom
  const double rms = std::sqrt(ss / 40.0);
  std::printf(
      "o_BOTTOM of one set: RMS error %.3f mgon, reported sigma %.3f, "
      "as if independent %.3f\n",
      rms, reported_mgon, independent_mgon);
  // chi2(40) 0.5 % and 99.5 % quantiles: 20.71 and 66.77.
  EXPECT_GT(rms, reported_mgon * std::sqrt(20.71 / 40.0));
  EXPECT_LT(rms, reported_mgon * std::sqrt(66.77 / 40.0));
  EXPECT_GT(std::abs(reported_mgon - independent_mgon), 0.05);
}

TEST(Transfer, FailingSetsAreReportedAndOthersProcessed) {
  CampaignData c = MakeCampaign();
  c.sets.push_back(MakeShaftSet("good", 0.0, 1));
  SetData none = MakeShaftSet("no_static", 0.0, 2);
  none.static_periods.clear();
  c.sets.push_back(none);
  SetData outside = MakeShaftSet("outside", 0.0, 3);
  outside.ac[4].time_s = 85.0;  // during the ride
  outside.ac[4].period = -1;
  c.sets.push_back(outside);
  SetData unknown = MakeShaftSet("unknown", 0.0, 4);
  unknown.ac[7].station = "MIDDLE";
  c.sets.push_back(unknown);
  SetData short_al = MakeShaftSet("short", 0.0, 5);
  short_al.static_periods[0].begin = short_al.static_periods[0].end - 250;
  short_al.static_periods[0].t0_s =
      short_al.samples[short_al.static_periods[0].begin].time_s;
  for (AcObservation& a : short_al.ac) {
    if (a.period == 0) a.time_s = short_al.static_periods[0].t1_s - 0.5;
  }
  c.sets.push_back(short_al);
  const ProcessResult r = ProcessCampaignData(c, ProcessOptions());
  ASSERT_EQ(r.sets.size(), 5u);
  EXPECT_TRUE(r.sets[0].ok);
  EXPECT_EQ(r.failed_sets, (std::vector<std::string>{"no_static", "outside",
                                                     "unknown", "short"}));
  EXPECT_NE(r.sets[1].error.find("no_static_imu.csv"), std::string::npos);
  EXPECT_NE(r.sets[1].error.find("no static period"), std::string::npos);
  EXPECT_NE(r.sets[2].error.find("outside_tps.txt:5:"), std::string::npos)
      << r.sets[2].error;
  EXPECT_NE(r.sets[2].error.find("outside every static period"),
            std::string::npos);
  EXPECT_NE(r.sets[3].error.find("unknown_tps.txt:8:"), std::string::npos)
      << r.sets[3].error;
  EXPECT_NE(r.sets[3].error.find("MIDDLE"), std::string::npos);
  EXPECT_NE(r.sets[4].error.find("too short for the alignment"),
            std::string::npos)
      << r.sets[4].error;
  EXPECT_EQ(r.transfers.size(), 2u);  // only the good set's
}

TEST(CombineStations, LeastSquaresAverageAndDatum) {
  std::vector<StationPrior> st(3);
  st[0].name = "A";
  st[0].known = true;
  st[0].orientation_rad = GonToRad(399.9);
  st[1].name = "B";
  st[2].name = "C";  // not connected
  std::vector<TransferResult> t(2);
  t[0].from = "A";
  t[0].to = "B";
  t[0].orientation_offset_rad = GonToRad(0.2);
  t[0].sigma_rad = MgonToRad(1.0);
  t[1].from = "B";
  t[1].to = "A";
  t[1].orientation_offset_rad = GonToRad(-0.204);
  t[1].sigma_rad = MgonToRad(1.0);
  const std::vector<StationResult> r = CombineStations(st, t);
  EXPECT_TRUE(r[0].determined);
  EXPECT_EQ(r[0].sigma_rad, 0.0);
  // Mean of +0.200 and +0.204 across the 400 gon wrap: 0.102 gon.
  EXPECT_NEAR(RadToGon(r[1].orientation_rad), 0.102, 1e-9);
  EXPECT_NEAR(RadToMgon(r[1].sigma_rad), 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(r[2].determined);
}

// Transfers of one top-bottom-top set: T (readings at 35 s, inside the
// 0..70 s alignment) -> B (135 s) -> T (235 s), 3 readings per occupation.
std::vector<TransferResult> ShaftTransfers() {
  const auto make = [](const char* from, const char* to, int period,
                       double t_from_s) {
    TransferResult x;
    x.from = from;
    x.to = to;
    x.from_period = period;
    x.to_period = period + 1;
    x.t_from_s = t_from_s;
    x.t_to_s = t_from_s + 100.0;
    x.readings_from = 3;
    x.readings_to = 3;
    return x;
  };
  return {make("T", "B", 0, 35.0), make("B", "T", 1, 135.0)};
}

TEST(TransferCovariance, DiagonalIsTheTransferSigmaAndLoopCancelsB) {
  const double arw = 0.55, ac = MgonToRad(0.5);
  const std::vector<TransferResult> t = ShaftTransfers();
  const Eigen::MatrixXd c = TransferCovarianceRad2(arw, 0.0, 70.0, ac, t);
  for (int k = 0; k < 2; ++k) {
    const double s =
        TransferSigmaRad(arw, t[k].t_from_s, t[k].t_to_s, 0.0, 70.0, ac, 3, 3);
    EXPECT_NEAR(c(k, k), s * s, 1e-24);
  }
  // Off-diagonal by hand: gyro q (0 - 0 - 100 * 35 / 70 + 100 * 100 / 70),
  // AC -sigma^2 / 3 for the readings at B.
  const double q = std::pow(ArwDegPerHPerSqrtHzToRadPerSqrtS(arw), 2);
  EXPECT_NEAR(c(0, 1), q * (-50.0 + 1e4 / 70.0) - ac * ac / 3.0, 1e-24);
  EXPECT_EQ(c(0, 1), c(1, 0));
  // The loop T -> B -> T: its error is the noise integrated over 35..235 s
  // minus 200 s times the alignment bias, plus the two occupations of T;
  // the readings at B cancel:
  // q (200 + 200^2 / 70 - 2 * 200 * 35 / 70) + 2 sigma^2 / 3.
  const std::vector<LoopMisclosure> loops = FindLoops(t, c);
  ASSERT_EQ(loops.size(), 1u);
  const double loop_var =
      q * (200.0 + 4e4 / 70.0 - 200.0) + 2.0 * ac * ac / 3.0;
  EXPECT_NEAR(loops[0].sigma_rad * loops[0].sigma_rad, loop_var,
              1e-12 * loop_var);  // rounding of the sqrt round trip
}

// The formula against a direct simulation of the error model it describes:
// white rate noise integrated over each transfer minus T times the
// alignment-mean bias, plus the mean reading noise of each occupation.
TEST(TransferCovariance, MatchesMonteCarloOfItsErrorModel) {
  const double arw = 0.55, ac = MgonToRad(0.5), dt = 0.5;
  const std::vector<TransferResult> t = ShaftTransfers();
  const Eigen::MatrixXd c = TransferCovarianceRad2(arw, 0.0, 70.0, ac, t);
  const double sq = ArwDegPerHPerSqrtHzToRadPerSqrtS(arw) / std::sqrt(dt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  const int runs = 20000;
  Eigen::MatrixXd emp = Eigen::MatrixXd::Zero(2, 2);
  const int steps = static_cast<int>(235.0 / dt);
  for (int r = 0; r < runs; ++r) {
    std::vector<double> heading(steps + 1, 0.0);  // integral of the noise
    for (int i = 0; i < steps; ++i)
      heading[i + 1] = heading[i] + sq * n01(rng) * dt;
    const auto h = [&](double ts) {
      return heading[static_cast<int>(ts / dt)];
    };
    const double bias = h(70.0) / 70.0;
    const double occ_t = ac * n01(rng) / std::sqrt(3.0);
    const double occ_b = ac * n01(rng) / std::sqrt(3.0);
    const double occ_t2 = ac * n01(rng) / std::sqrt(3.0);
    Eigen::Vector2d e;
    e(0) = (h(135.0) - h(35.0)) - 100.0 * bias - occ_b + occ_t;
    e(1) = (h(235.0) - h(135.0)) - 100.0 * bias - occ_t2 + occ_b;
    emp += e * e.transpose();
  }
  emp /= runs;
  // 20000 runs: relative SE of a variance sqrt(2/20000) = 1 %; of the
  // covariance similar in units of sqrt(c00 c11). 5 SE.
  const double scale = std::sqrt(c(0, 0) * c(1, 1));
  EXPECT_NEAR(emp(0, 0) / c(0, 0), 1.0, 0.05);
  EXPECT_NEAR(emp(1, 1) / c(1, 1), 1.0, 0.05);
  EXPECT_NEAR(emp(0, 1) / scale, c(0, 1) / scale, 0.05);
}

// The closed form of J against a midpoint quadrature: overlapping,
// disjoint, nested and reversed intervals.
TEST(TransferCovariance, GaussMarkovDoubleIntegralClosedForm) {
  const double tau = 300.0;
  const auto quad = [&](double a, double b, double c, double d) {
    const int n = 400;
    const double ha = (b - a) / n, hc = (d - c) / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        sum += std::exp(-std::abs((a + (i + 0.5) * ha) - (c + (j + 0.5) * hc)) /
                        tau);
    return sum * ha * hc;
  };
  const double cases[][4] = {{0, 200, 0, 200},  {100, 343, 0, 200},
                             {343, 583, 0, 200}, {100, 343, 343, 583},
                             {50, 60, 0, 200},   {343, 100, 0, 200}};
  for (const auto& q : cases) {
    const double j = GaussMarkovDoubleIntegral(tau, q[0], q[1], q[2], q[3]);
    EXPECT_NEAR(j, quad(q[0], q[1], q[2], q[3]), 1e-4 * std::abs(j))
        << q[0] << " " << q[1] << " " << q[2] << " " << q[3];
  }
}

// The bias-instability term against a Monte Carlo of its error model: a
// Gauss-Markov bias x (sigma_GM, tau_c 300 s, as gauss_markov_drift.yaml),
// the alignment's mean over [0, 200] s removed, integrated over two
// transfers. The mid-epoch model of before gave 33.0 mgon for the first
// (this: 19.66).
TEST(TransferCovariance, GaussMarkovTermMatchesMonteCarloOfItsModel) {
  TransferNoise noise;
  noise.bias_instability_deg_per_h = 0.5;
  noise.bias_correlation_time_s = 300.0;
  std::vector<TransferResult> t(2);
  t[0].t_from_s = 100.0;
  t[0].t_to_s = 343.0;
  t[1].t_from_s = 343.0;
  t[1].t_to_s = 583.0;
  const Eigen::MatrixXd c = TransferCovarianceRad2(noise, 0.0, 200.0, t);
  EXPECT_NEAR(RadToMgon(std::sqrt(c(0, 0))), 19.66, 0.01);
  const double sigma = DegPerHToRadPerS(0.5) * 0.664 / 0.6166;
  const double dt = 0.5, phi = std::exp(-dt / 300.0);
  const double drive = sigma * std::sqrt(1.0 - phi * phi);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  const int runs = 4000, steps = static_cast<int>(583.0 / dt);
  Eigen::MatrixXd emp = Eigen::MatrixXd::Zero(2, 2);
  for (int r = 0; r < runs; ++r) {
    double x = sigma * n01(rng);
    std::vector<double> area(steps + 1, 0.0);  // int_0^t x
    for (int i = 0; i < steps; ++i) {
      area[i + 1] = area[i] + x * dt;
      x = phi * x + drive * n01(rng);
    }
    const auto a = [&](double ts) { return area[static_cast<int>(ts / dt)]; };
    const double b = a(200.0) / 200.0;
    Eigen::Vector2d e;
    e(0) = a(343.0) - a(100.0) - 243.0 * b;
    e(1) = a(583.0) - a(343.0) - 240.0 * b;
    emp += e * e.transpose();
  }
  emp /= runs;
  // 4000 runs: relative SE of a variance 2.2 %; 4 SE.
  EXPECT_NEAR(emp(0, 0) / c(0, 0), 1.0, 0.09);
  EXPECT_NEAR(emp(1, 1) / c(1, 1), 1.0, 0.09);
  const double scale = std::sqrt(c(0, 0) * c(1, 1));
  EXPECT_NEAR(emp(0, 1) / scale, c(0, 1) / scale, 0.09);
}

TEST(CombineStations, CorrelatedRidesOfOneSet) {
  std::vector<StationPrior> st(2);
  st[0].name = "T";
  st[0].known = true;
  st[0].orientation_rad = GonToRad(10.0);
  st[1].name = "B";
  std::vector<TransferResult> t = ShaftTransfers();
  t[0].orientation_offset_rad = GonToRad(0.3);
  t[1].orientation_offset_rad = GonToRad(-0.3);
  for (TransferResult& x : t) x.sigma_rad = MgonToRad(2.0);
  Eigen::Matrix2d c;
  c << 4.0, -1.0, -1.0, 4.0;
  c *= std::pow(MgonToRad(1.0), 2);
  const std::vector<StationResult> r = CombineStations(st, t, c);
  // Design A = [1; -1] (T -> B, B -> T): the two estimates of o_B, x_1
  // and -x_2, have errors e_1 and -e_2 with covariance +1 mgon^2, so
  // sigma^2 = 1 / (A^T C^-1 A) = (16 - 1) / (4 + 4 - 2) = 2.5 mgon^2, not
  // the 2 mgon^2 of independent rides.
  EXPECT_NEAR(RadToMgon(r[1].sigma_rad), std::sqrt(2.5), 1e-9);
  EXPECT_NEAR(RadToGon(r[1].orientation_rad), 10.3, 1e-9);
}

TEST(FindLoops, ClosedAndOpenChains) {
  std::vector<TransferResult> t(3);
  t[0].from = "A";
  t[0].to = "B";
  t[0].orientation_offset_rad = 0.1;
  t[1].from = "B";
  t[1].to = "A";
  t[1].orientation_offset_rad = -0.1 + 1e-5;
  t[2].from = "A";
  t[2].to = "C";
  const std::vector<LoopMisclosure> l = FindLoops(t);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_NEAR(l[0].misclosure_rad, 1e-5, 1e-15);
  EXPECT_EQ(l[0].stations, (std::vector<std::string>{"A", "B", "A"}));
}

}  // namespace
}  // namespace azt
