// The batch adjustment on synthetic shaft sets with known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>

#include "estimator/batch/problem.h"
#include "io/errors.h"
#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/estimator/batch_synthetic.h"
#include "tests/test_util.h"

namespace azt {
namespace batch {
namespace {

using test::MakeSyntheticCampaign;
using test::SyntheticConfig;

SyntheticConfig NoiseFree() {
  SyntheticConfig c;
  c.gyro_noise = c.accel_noise = c.ac_noise = false;
  // No bias prior: a prior around 0 would (rightly) pull the estimate by
  // (sigma_b / sigma_prior)^2 b = 0.002 deg/h, 0.02 mgon over the ride.
  c.bias_offset_deg_per_h = 0.0;
  return c;
}

double TransferErrorMgon(const TransferEstimate& t, const SyntheticConfig& c) {
  const double truth = GonToRad(c.o_bottom_gon - c.o_top_gon);
  const double sign = t.to == "BOTTOM" ? 1.0 : -1.0;
  return RadToMgon(AngleDifferenceRad(t.orientation_offset_rad, sign * truth));
}

const StationEstimate& Station(const BatchResult& r, const std::string& name) {
  for (const auto& s : r.stations)
    if (s.name == name) return s;
  ADD_FAILURE() << "no station " << name;
  return r.stations.front();
}

TEST(BatchProblem, NoiseFreeSetRecoversTruth) {
  const SyntheticConfig c = NoiseFree();
  const CampaignData cd = MakeSyntheticCampaign(c);
  const BatchResult r = RunBatch(cd, BatchOptions());
  ASSERT_EQ(r.transfers.size(), 1u);
  EXPECT_EQ(r.transfers[0].from, "TOP");
  EXPECT_EQ(r.transfers[0].to, "BOTTOM");
  EXPECT_LT(std::abs(TransferErrorMgon(r.transfers[0], c)),
            test::kAzimuthTolMgon);
  const StationEstimate& bottom = Station(r, "BOTTOM");
  EXPECT_TRUE(bottom.estimated);
  EXPECT_LT(std::abs(RadToMgon(AngleDifferenceRad(bottom.orientation_rad,
                                                  GonToRad(c.o_bottom_gon)))),
            test::kAzimuthTolMgon);
  // Bias to 1e-4 deg/h (noise-free: numerics only).
  const Eigen::Vector3d b = r.sets[0].bias_c_rad_s / DegPerHToRadPerS(1.0);
  EXPECT_LT((b - c.bias_c_deg_per_h).norm(), 1e-4);
  EXPECT_TRUE(r.outliers.empty());
  // Residuals are ~0: the variance factor is far below 1.
  EXPECT_LT(r.variance_factor, 1e-6);
  // Static attitudes.
  EXPECT_NEAR(RadToMgon(AngleDifferenceRad(
                  r.sets[0].static_attitudes[1].yaw_rad, c.bottom.yaw_rad)),
              0.0, test::kAzimuthTolMgon);
}

TEST(BatchProblem, NoisySetWithinPredictedSigma) {
  SyntheticConfig c;
  c.seed = 17;
  const CampaignData cd = MakeSyntheticCampaign(c);
  const BatchResult r = RunBatch(cd, BatchOptions());
  ASSERT_EQ(r.transfers.size(), 1u);
  const double err = TransferErrorMgon(r.transfers[0], c);
  const double sigma = RadToMgon(r.transfers[0].sigma_rad);
  EXPECT_LT(std::abs(err), 3.0 * sigma) << err << " vs sigma " << sigma;
  // Predicted sigma of a 70 s / 30 s / 70 s set (see problem.h):
  // ride 0.93 mgon, bias from 140 s 0.43 mgon, AC 0.35 mgon -> 1.08 mgon.
  EXPECT_GT(sigma, 0.9);
  EXPECT_LT(sigma, 1.3);
  for (int k = 0; k < 3; ++k) {
    const double be = r.sets[0].bias_c_rad_s(k) -
                      c.bias_c_deg_per_h(k) * DegPerHToRadPerS(1.0);
    EXPECT_LT(std::abs(be), 3.0 * r.sets[0].bias_sigma_c_rad_s(k))
        << "axis " << k;
  }
  EXPECT_TRUE(r.global_test.passed)
      << r.global_test.statistic << " > " << r.global_test.quantile;
  EXPECT_NEAR(r.variance_factor, 1.0, 0.1);
  EXPECT_TRUE(r.outliers.empty());
  // Redundancy numbers of AC readings lie in (0, 1); with 4 readings per
  // station and one free orientation at BOTTOM they are 3/4 there.
  for (const auto& d : r.ac) {
    EXPECT_GT(d.redundancy, 0.0);
    EXPECT_LT(d.redundancy, 1.0);
    if (d.station == "BOTTOM") {
      EXPECT_NEAR(d.redundancy, 0.75, 0.01);
    }
  }
}

TEST(BatchProblem, GyroBoundOfTheVerticalShaft) {
  // Top-bottom-top, 70 s alignments and 30 s rides, ARW 0.55 deg/h/sqrt(Hz):
  // the predicted transfer sigma must match the bound of problem.h,
  //   sigma^2 = N^2 T_ride + (N / sqrt(T_static))^2 T_ride^2 + AC part,
  // where T_static = 210 s; with many AC readings the AC part vanishes.
  SyntheticConfig c = NoiseFree();
  c.back_to_top = true;
  c.readings_per_period = 200;
  const CampaignData cd = MakeSyntheticCampaign(c);
  const BatchResult r = RunBatch(cd, BatchOptions());
  ASSERT_EQ(r.transfers.size(), 2u);
  const double N = ArwDegPerHPerSqrtHzToRadPerSqrtS(0.55);
  const double bound_mgon =
      RadToMgon(std::sqrt(N * N * 30.0 + N * N / 210.0 * 900.0));
  EXPECT_NEAR(bound_mgon, 0.99, 0.01);
  for (const auto& t : r.transfers) {
    EXPECT_NEAR(RadToMgon(t.sigma_rad) / bound_mgon, 1.0, 0.08)
        << RadToMgon(t.sigma_rad);
    EXPECT_LT(std::abs(TransferErrorMgon(t, c)), test::kAzimuthTolMgon);
  }
}

TEST(BatchProblem, GrossErrorIsFlaggedBySnooping) {
  SyntheticConfig c;
  c.seed = 5;
  c.back_to_top = true;
  CampaignData cd = MakeSyntheticCampaign(c, 3);
  cd.sets[1].ac[5].hz_rad += MgonToRad(15.0);  // BOTTOM reading of set 2
  const BatchResult r = RunBatch(cd, BatchOptions());
  ASSERT_EQ(r.outliers.size(), 1u);
  EXPECT_EQ(r.outliers[0].set, "set2");
  EXPECT_EQ(r.outliers[0].observation, 5);
  EXPECT_GT(std::abs(r.outliers[0].w), 3.29);
  for (const auto& d : r.ac) {
    EXPECT_FALSE(d.set_index == 1 && d.observation == 5)
        << "removed reading still used";
    EXPECT_LT(std::abs(d.w), 3.29);
    EXPECT_GT(d.mdb_rad, 0.0);
  }
  // Without snooping the error is in the solution and the reading stands out.
  BatchOptions no_snoop;
  no_snoop.data_snooping = false;
  const BatchResult r2 = RunBatch(cd, no_snoop);
  EXPECT_TRUE(r2.outliers.empty());
  double max_w = 0.0;
  for (const auto& d : r2.ac) max_w = std::max(max_w, std::abs(d.w));
  EXPECT_GT(max_w, 3.29);
}

// The per-ride adjustment solved on a second thread beside the joint one
// gives the bits of the sequential run (transfers, sigmas, covariance and
// messages compared with ==).
void ExpectPerRideBesideJointAsSequential(const CampaignData& data,
                                          const BatchOptions& options,
                                          std::size_t outliers) {
  BatchOptions beside = options, after = options;
  beside.per_ride_beside_joint = true;
  after.per_ride_beside_joint = false;
  const BatchResult a = RunBatch(data, beside);
  const BatchResult b = RunBatch(data, after);
  EXPECT_EQ(a.outliers.size(), outliers);
  ASSERT_EQ(a.transfers.size(), 4u);
  ASSERT_EQ(a.transfers.size(), b.transfers.size());
  for (std::size_t t = 0; t < a.transfers.size(); ++t) {
    EXPECT_EQ(a.transfers[t].orientation_offset_rad,
              b.transfers[t].orientation_offset_rad);
    EXPECT_EQ(a.transfers[t].sigma_rad, b.transfers[t].sigma_rad);
    EXPECT_EQ(a.transfers[t].sigma_rescaled_rad,
              b.transfers[t].sigma_rescaled_rad);
  }
  EXPECT_TRUE(a.transfer_covariance.matrix == b.transfer_covariance.matrix);
  EXPECT_EQ(a.messages, b.messages);
}

CampaignData PerRideCampaign() {
  SyntheticConfig c;
  c.seed = 5;
  c.back_to_top = true;
  return MakeSyntheticCampaign(c, 2);
}

#define AZT_SKIP_ON_ONE_HARDWARE_THREAD()                                   \
  if (std::thread::hardware_concurrency() < 2)                              \
  GTEST_SKIP() << "one hardware thread: the per-ride solve runs after the " \
                  "joint one either way"

// Clean data: the early solve is used. A gross error that data snooping
// removes changes the joint spec: solved again.
TEST(BatchProblem, PerRideBesideJointGivesTheSequentialBits) {
  AZT_SKIP_ON_ONE_HARDWARE_THREAD();
  const CampaignData clean = PerRideCampaign();
  {
    SCOPED_TRACE("clean");
    ExpectPerRideBesideJointAsSequential(clean, BatchOptions(), 0);
  }
  CampaignData gross = clean;
  gross.sets[1].ac[5].hz_rad += MgonToRad(15.0);
  SCOPED_TRACE("gross error");
  ExpectPerRideBesideJointAsSequential(gross, BatchOptions(), 1);
}

// Variance components change the joint spec's factors: solved again
// (label long: several joint solves, a minute under the sanitizers).
TEST(BatchProblemLong, PerRideBesideJointWithVarianceComponents) {
  AZT_SKIP_ON_ONE_HARDWARE_THREAD();
  BatchOptions components;
  components.variance_components = true;
  ExpectPerRideBesideJointAsSequential(PerRideCampaign(), components, 0);
}

// The removal of a flagged reading by the rank-one update of the linearised
// adjustment against a full re-adjustment without it: the same estimates,
// sigmas, variance factor and w-tests. Tolerances: the update's
// linearisation error is ~ tilt * dx^2 ~ 1e-2 * (1e-4)^2 rad; the solver
// stops at relative tolerances of 1e-14, ~1e-10 rad in the angles. The
// update keeps the Jacobian of the previous solution, which lies |dx|
// (here ~6e-5 rad) away: sigmas, redundancies and w differ relatively by
// O(|dx|) (3.7e-6 seen), 1e-4 allowed (1e-4 of 0.3 mgon is 3e-5 mgon).
constexpr double kResolveAngleTolRad = 1e-9;
constexpr double kResolveRelTol = 1e-4;
constexpr double kResolveWTol = 1e-3;

TEST(BatchProblem, LinearRemovalEqualsFullReadjustment) {
  SyntheticConfig c;
  c.seed = 5;
  c.back_to_top = true;
  CampaignData cd = MakeSyntheticCampaign(c, 3);
  cd.sets[1].ac[5].hz_rad += MgonToRad(15.0);   // BOTTOM reading of set 2
  cd.sets[2].ac[1].hz_rad -= MgonToRad(12.0);   // TOP reading of set 3
  BatchOptions linear, full;
  linear.per_ride_transfers = full.per_ride_transfers = false;
  full.snooping_full_resolve = true;
  const BatchResult a = RunBatch(cd, linear);
  const BatchResult b = RunBatch(cd, full);
  ASSERT_EQ(a.outliers.size(), 2u);
  ASSERT_EQ(b.outliers.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a.outliers[k].set, b.outliers[k].set);
    EXPECT_EQ(a.outliers[k].observation, b.outliers[k].observation);
    EXPECT_NEAR(a.outliers[k].w, b.outliers[k].w, kResolveWTol);
  }
  ASSERT_EQ(a.stations.size(), b.stations.size());
  for (std::size_t k = 0; k < a.stations.size(); ++k) {
    EXPECT_NEAR(AngleDifferenceRad(a.stations[k].orientation_rad,
                                   b.stations[k].orientation_rad),
                0.0, kResolveAngleTolRad)
        << a.stations[k].name;
    if (b.stations[k].sigma_rad > 0.0) {
      EXPECT_NEAR(a.stations[k].sigma_rad / b.stations[k].sigma_rad, 1.0,
                  kResolveRelTol);
    }
  }
  for (std::size_t s = 0; s < a.sets.size(); ++s) {
    for (std::size_t p = 0; p < a.sets[s].static_attitudes.size(); ++p) {
      EXPECT_NEAR(AngleDifferenceRad(a.sets[s].static_attitudes[p].yaw_rad,
                                     b.sets[s].static_attitudes[p].yaw_rad),
                  0.0, kResolveAngleTolRad);
      EXPECT_NEAR(a.sets[s].static_heading_sigma_rad[p] /
                      b.sets[s].static_heading_sigma_rad[p],
                  1.0, kResolveRelTol);
    }
  }
  EXPECT_NEAR(a.variance_factor / b.variance_factor, 1.0, kResolveRelTol);
  EXPECT_EQ(a.global_test.dof, b.global_test.dof);
  ASSERT_EQ(a.ac.size(), b.ac.size());
  for (std::size_t k = 0; k < a.ac.size(); ++k) {
    EXPECT_EQ(a.ac[k].observation, b.ac[k].observation);
    EXPECT_NEAR(a.ac[k].w, b.ac[k].w, kResolveWTol);
    EXPECT_NEAR(a.ac[k].redundancy, b.ac[k].redundancy, kResolveRelTol);
    EXPECT_NEAR(a.ac[k].mdb_rad / b.ac[k].mdb_rad, 1.0, kResolveRelTol);
  }
}

TEST(BatchProblem, HuberOptionResistsGrossError) {
  SyntheticConfig c;
  c.seed = 9;
  CampaignData cd = MakeSyntheticCampaign(c);
  cd.sets[0].ac[5].hz_rad += MgonToRad(15.0);
  BatchOptions opt;
  opt.data_snooping = false;
  opt.huber_ac_k = 1.5;
  const BatchResult robust = RunBatch(cd, opt);
  opt.huber_ac_k = 0.0;
  const BatchResult plain = RunBatch(cd, opt);
  const double e_robust = std::abs(TransferErrorMgon(robust.transfers[0], c));
  const double e_plain = std::abs(TransferErrorMgon(plain.transfers[0], c));
  // 15 mgon in one of 4 readings moves the plain mean by 3.75 mgon.
  EXPECT_GT(e_plain, 2.0);
  EXPECT_LT(e_robust, 0.5 * e_plain);
}

TEST(BatchProblem, DeltaEstimateWithoutKnownStationIsRefused) {
  const SyntheticConfig c = NoiseFree();
  CampaignData cd = MakeSyntheticCampaign(c);
  cd.delta_rad.reset();
  cd.stations[0].known = false;
  try {
    RunBatch(cd, BatchOptions());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("imu_to_gap1_offset_gon is 'estimate'"),
        std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("known"), std::string::npos);
  }
}

TEST(BatchProblem, DeltaEstimatedFromKnownStationByGyrocompassing) {
  // With TOP known, delta is observable only through the earth rate
  // (gyrocompassing): sigma of a few hundred mgon with 140 s of statics,
  // and the estimate within 3 sigma.
  SyntheticConfig c;
  c.seed = 3;
  CampaignData cd = MakeSyntheticCampaign(c);
  cd.delta_rad.reset();
  const BatchResult r = RunBatch(cd, BatchOptions());
  ASSERT_TRUE(r.delta_estimated);
  const double err =
      RadToMgon(AngleDifferenceRad(r.delta_rad, GonToRad(c.delta_gon)));
  const double sigma = RadToMgon(r.delta_sigma_rad);
  EXPECT_GT(sigma, 50.0);
  EXPECT_LT(sigma, 2000.0);
  EXPECT_LT(std::abs(err), 3.0 * sigma);
  // The transfer does not depend on delta (level, V ~ 100 gon).
  EXPECT_LT(std::abs(TransferErrorMgon(r.transfers[0], c)),
            3.0 * RadToMgon(r.transfers[0].sigma_rad));
}

TEST(BatchProblem, UnobservableTiltIsFixedWithMessage) {
  // eps 'estimate' with near-level poses only: the AC azimuth does not
  // depend on eps to first order... but V != 100 gon and small tilts give
  // a weak handle; at exactly level and V = 100 gon it is a null direction.
  SyntheticConfig c = NoiseFree();
  c.top = EulerZyx{0.0, 0.0, GonToRad(37.0)};
  c.bottom = EulerZyx{0.0, 0.0, GonToRad(237.5)};
  CampaignData cd = MakeSyntheticCampaign(c);
  for (auto& a : cd.sets[0].ac) {
    a.v_rad = GonToRad(100.0);
  }
  cd.epsilon_rad.reset();
  const BatchResult r = RunBatch(cd, BatchOptions());
  EXPECT_FALSE(r.epsilon_estimated);
  bool said = false;
  for (const auto& m : r.messages)
    said |= m.find("epsilon") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_LT(std::abs(TransferErrorMgon(r.transfers[0], c)),
            test::kAzimuthTolMgon);
}

TEST(BatchProblem, StationWithoutReadingsIsReportedNotEstimated) {
  const SyntheticConfig c = NoiseFree();
  CampaignData cd = MakeSyntheticCampaign(c);
  cd.stations.push_back({"SPARE", false, 0.0, 0.0});
  const BatchResult r = RunBatch(cd, BatchOptions());
  const StationEstimate& s = Station(r, "SPARE");
  EXPECT_FALSE(s.estimated);
  EXPECT_EQ(s.readings, 0);
  bool said = false;
  for (const auto& m : r.messages) said |= m.find("SPARE") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(BatchProblem, JointAdjustmentOfSeveralSets) {
  // Four sets: o_BOTTOM from all of them, sigma ~ 1/sqrt(4) of one set's;
  // per-set transfers independent, one per set.
  SyntheticConfig c;
  c.seed = 21;
  const CampaignData cd4 = MakeSyntheticCampaign(c, 4);
  const BatchResult r4 = RunBatch(cd4, BatchOptions());
  const CampaignData cd1 = MakeSyntheticCampaign(c, 1);
  const BatchResult r1 = RunBatch(cd1, BatchOptions());
  ASSERT_EQ(r4.transfers.size(), 4u);
  const StationEstimate& b4 = Station(r4, "BOTTOM");
  const StationEstimate& b1 = Station(r1, "BOTTOM");
  EXPECT_NEAR(b4.sigma_rad / b1.sigma_rad, 0.5, 0.05);
  const double err = RadToMgon(
      AngleDifferenceRad(b4.orientation_rad, GonToRad(c.o_bottom_gon)));
  EXPECT_LT(std::abs(err), 3.0 * RadToMgon(b4.sigma_rad));
  // Joint station sigma with TOP fixed equals the transfer sigma for one set.
  EXPECT_NEAR(b1.sigma_rad / r1.transfers[0].sigma_rad, 1.0, 0.02);
  // Covariance report: named, symmetric, positive diagonal.
  const auto& cov = r4.covariance;
  ASSERT_EQ(cov.parameters.size(), static_cast<std::size_t>(cov.matrix.rows()));
  EXPECT_TRUE(cov.matrix.isApprox(cov.matrix.transpose()));
  for (int i = 0; i < cov.matrix.rows(); ++i) EXPECT_GT(cov.matrix(i, i), 0.0);
  const Eigen::MatrixXd corr = cov.Correlation();
  for (int i = 0; i < corr.rows(); ++i) EXPECT_NEAR(corr(i, i), 1.0, 1e-12);
  EXPECT_EQ(r4.transfer_covariance.matrix.rows(), 4);
}

TEST(BatchProblem, BadInputIsAnInputError) {
  const SyntheticConfig c = NoiseFree();
  CampaignData cd = MakeSyntheticCampaign(c);
  cd.sets[0].ac[0].station = "NOWHERE";
  EXPECT_THROW(RunBatch(cd, BatchOptions()), InputError);
  cd = MakeSyntheticCampaign(c);
  cd.sets[0].static_periods[1].end = cd.sets[0].static_periods[1].begin;
  EXPECT_THROW(RunBatch(cd, BatchOptions()), InputError);
  cd = MakeSyntheticCampaign(c);
  BatchOptions short_knots;
  short_knots.knot_spacing_s = 0.01;
  EXPECT_THROW(RunBatch(cd, short_knots), InputError);
}

}  // namespace
}  // namespace batch
}  // namespace azt
