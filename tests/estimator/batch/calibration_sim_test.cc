// azt calibrate's estimator (estimator/batch/calibration.h) against the
// simulator as oracle: examples/scenarios/calibration.yaml simulated in
// memory with known delta, epsilon and scale factors; the estimates must
// lie within 3 sigma of the truth, and over an ensemble the empirical SD
// must match the reported sigma. Also: what a campaign that cannot
// calibrate gets told, and a shaft campaign processed with a calibration
// prior.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "estimator/batch/calibration.h"
#include "estimator/batch/factors/calibration_prior_factor.h"
#include "estimator/batch/problem.h"
#include "io/errors.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Normal deviates beyond 3 sigma: 0.27 % per quantity.
constexpr double kSigmaBound = 3.0;

Scenario Example(const std::string& name) {
  return test::ExampleScenario(name);
}

// Campaign data straight from the simulator (tests/sim_campaign.h), with
// sigma_AC 0.5 mgon as weight when the scenario has none.
CampaignData ToCampaign(const Scenario& s, SimulationResult* r) {
  CampaignData c = test::SimulationToCampaign(s, r);
  if (!(c.ac_sigma_rad > 0.0)) c.ac_sigma_rad = MgonToRad(0.5);
  return c;
}

struct CalRun {
  batch::CalibrationResult cal;
  Eigen::Vector3d true_scale = Eigen::Vector3d::Zero();
  double true_delta_rad = 0.0, true_epsilon_rad = 0.0;
};

CalRun Calibrate(const Scenario& s, std::uint64_t seed) {
  SimulationOptions so;
  so.seed = seed;
  so.write_files = false;
  so.keep_samples = true;
  SimulationResult sim = Simulate(s, so);
  CalRun run;
  run.true_scale = sim.sets.front().drawn.gyro_scale;
  run.true_delta_rad = s.delta_rad;
  run.true_epsilon_rad = s.epsilon_rad;
  const CampaignData c = ToCampaign(s, &sim);
  run.cal = batch::RunCalibration(c, batch::CalibrationOptions());
  return run;
}

// Normalised errors (estimate - truth) / sigma: delta, eps, s_x, s_y, s_z.
std::array<double, 5> Normalised(const CalRun& r, std::array<double, 5>* err) {
  const auto& c = r.cal;
  (*err)[0] = WrapRadSymmetric(c.delta_rad - r.true_delta_rad);
  (*err)[1] = c.epsilon_rad - r.true_epsilon_rad;
  for (int i = 0; i < 3; ++i) (*err)[2 + i] = c.scale(i) - r.true_scale(i);
  const double sig[5] = {c.delta_sigma_rad, c.epsilon_sigma_rad,
                         c.scale_sigma(0), c.scale_sigma(1), c.scale_sigma(2)};
  std::array<double, 5> z;
  for (int k = 0; k < 5; ++k) z[k] = (*err)[k] / sig[k];
  return z;
}

void Print(const CalRun& r, std::uint64_t seed) {
  std::array<double, 5> e;
  const auto z = Normalised(r, &e);
  std::printf(
      "seed %2llu: delta %+8.2f mgon (sigma %6.2f)  eps %+6.2f mgon (sigma "
      "%5.2f)  scale x %+6.2f (%5.2f) y %+6.2f (%5.2f) z %+6.2f (%5.2f) ppm  "
      "[z: %+.2f %+.2f %+.2f %+.2f %+.2f]\n",
      static_cast<unsigned long long>(seed), RadToMgon(e[0]),
      RadToMgon(r.cal.delta_sigma_rad), RadToMgon(e[1]),
      RadToMgon(r.cal.epsilon_sigma_rad), e[2] * 1e6,
      r.cal.scale_sigma(0) * 1e6, e[3] * 1e6, r.cal.scale_sigma(1) * 1e6,
      e[4] * 1e6, r.cal.scale_sigma(2) * 1e6, z[0], z[1], z[2], z[3], z[4]);
}

// One calibration of the simulated campaign with the given seed: every
// parameter estimated and within kSigmaBound sigma of the truth, the
// covariance report consistent with the sigmas.
void CheckOracleSeed(std::uint64_t seed) {
  const Scenario s = Example("calibration.yaml");
  const CalRun r = Calibrate(s, seed);
  Print(r, seed);
  const auto& c = r.cal;
  ASSERT_TRUE(c.delta_estimated);
  ASSERT_TRUE(c.epsilon_estimated);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(c.scale_estimated[i]) << i;
  std::array<double, 5> e;
  const auto z = Normalised(r, &e);
  for (int k = 0; k < 5; ++k) EXPECT_LT(std::abs(z[k]), kSigmaBound) << k;
  // The covariance report has all five, consistent with the sigmas.
  ASSERT_EQ(c.parameters.size(), 5u);
  EXPECT_NEAR(std::sqrt(c.covariance(0, 0)), c.delta_sigma_rad,
              1e-12 + 1e-9 * c.delta_sigma_rad);
  const Eigen::MatrixXd rho = c.Correlation();
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(rho(i, i), 1.0, 1e-12);
    for (int j = 0; j < 5; ++j) EXPECT_LE(std::abs(rho(i, j)), 1.0 + 1e-12);
  }
}

TEST(CalibrationOracle, WithinThreeSigmaOfTruth) { CheckOracleSeed(1); }

// Two more seeds: the same code paths as above, so they run in the
// optimised build only (ctest estimator.calibration_ensemble, label long).
TEST(CalibrationEnsemble, WithinThreeSigmaOfTruthSeeds2And3) {
  CheckOracleSeed(2);
  CheckOracleSeed(3);
}

// Ensemble: N seeds (100..100+N-1, two threads; N = 100 with
// AZT_MC_RUNS=100, 50 in CI). The empirical SD of each error must match the
// mean reported sigma within 3 sigma of an SD estimate from N normal
// values, 3 / sqrt(2 (N - 1)): 21 % at N = 100 (the ~20 % the issue asks),
// 30 % at N = 50; and the mean error must lie within 3 SD/sqrt(N) of zero.
TEST(CalibrationEnsemble, EmpiricalSdMatchesReportedSigma) {
  const Scenario s = Example("calibration.yaml");
  const int kRuns = test::MonteCarloRuns(50);
  const double sd_rel_tol = 3.0 / std::sqrt(2.0 * (kRuns - 1));
  std::vector<CalRun> runs(kRuns);
  std::vector<std::thread> pool;
  std::atomic<int> next{0};
  for (int t = 0; t < 2; ++t) {
    pool.emplace_back([&] {
      for (int i = next++; i < kRuns; i = next++)
        runs[i] = Calibrate(s, 100 + i);
    });
  }
  for (auto& t : pool) t.join();
  std::array<std::vector<double>, 5> err;
  std::array<double, 5> sigma_sum{};
  for (int i = 0; i < kRuns; ++i) {
    const CalRun& r = runs[i];
    Print(r, 100 + i);
    std::array<double, 5> e;
    Normalised(r, &e);
    const double sig[5] = {r.cal.delta_sigma_rad, r.cal.epsilon_sigma_rad,
                           r.cal.scale_sigma(0), r.cal.scale_sigma(1),
                           r.cal.scale_sigma(2)};
    for (int k = 0; k < 5; ++k) {
      err[k].push_back(e[k]);
      sigma_sum[k] += sig[k];
    }
  }
  const char* names[5] = {"delta", "epsilon", "scale_x", "scale_y", "scale_z"};
  const double unit[5] = {RadToMgon(1.0), RadToMgon(1.0), 1e6, 1e6, 1e6};
  for (int k = 0; k < 5; ++k) {
    double mean = 0.0;
    for (double v : err[k]) mean += v;
    mean /= kRuns;
    double ss = 0.0;
    for (double v : err[k]) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / (kRuns - 1));
    const double sigma = sigma_sum[k] / kRuns;
    std::printf(
        "%-8s mean %+9.3f  SD %8.3f  reported sigma %8.3f  SD/sigma "
        "%.3f (mgon / ppm)\n",
        names[k], mean * unit[k], sd * unit[k], sigma * unit[k], sd / sigma);
    EXPECT_NEAR(sd / sigma, 1.0, sd_rel_tol) << names[k];
    EXPECT_LT(std::abs(mean), 3.0 * sd / std::sqrt(kRuns)) << names[k];
  }
}

// All level at one heading, no rotation: epsilon and the scale factors
// cannot be determined; the messages say which pose / rotation is missing.
TEST(CalibrationObservability, LevelWithoutRotationIsExplained) {
  Scenario s = Example("calibration.yaml");
  // Keep the first 150 s only: level, heading 20 deg, readings.
  s.points.resize(2);
  s.static_periods.resize(1);
  const CalRun r = Calibrate(s, 1);
  EXPECT_FALSE(r.cal.epsilon_estimated);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(r.cal.scale_estimated[i]);
  std::string all;
  for (const auto& m : r.cal.messages) all += m + "\n";
  std::printf("%s", all.c_str());
  EXPECT_NE(all.find("gyro scale x not determined"), std::string::npos);
  EXPECT_NE(all.find("gyro scale z not determined"), std::string::npos);
  EXPECT_NE(all.find("turning table"), std::string::npos);
  EXPECT_NE(all.find("epsilon not"), std::string::npos);
  EXPECT_NE(all.find("tilted"), std::string::npos);
  EXPECT_EQ(r.cal.parameters, std::vector<std::string>{"delta"});
}

TEST(CalibrationObservability, NoKnownStationIsRefused) {
  Scenario s = Example("calibration.yaml");
  s.points.resize(2);
  s.static_periods.resize(1);
  SimulationOptions so;
  so.write_files = false;
  so.keep_samples = true;
  SimulationResult sim = Simulate(s, so);
  CampaignData c = ToCampaign(s, &sim);
  for (auto& st : c.stations) st.known = false;
  try {
    batch::RunCalibration(c, batch::CalibrationOptions());
    ADD_FAILURE() << "calibrated without a known station";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("known orientation"), std::string::npos)
        << e.what();
  }
}

// The joint prior factor: analytic Jacobians against numeric ones.
TEST(CalibrationPriorFactor, GradientCheck) {
  Eigen::MatrixXd sigma(4, 4);
  sigma << 4e-6, 1e-7, 0, 2e-9, 1e-7, 1e-8, 0, 0, 0, 0, 1e-10, 1e-11, 2e-9, 0,
      1e-11, 4e-10;
  const Eigen::Vector4d x0(1.57, 7e-5, 1e-4, -3e-5);
  batch::CalibrationPriorFactor f({0, 1, 2, 4}, x0, sigma);
  double delta = 1.5701, eps = 8e-5, scale[3] = {1.2e-4, 5e-5, -2e-5};
  std::vector<const double*> params = {&delta, &eps, scale};
  ceres::NumericDiffOptions nd;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&f, no_manifolds, nd);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(params.data(), 1e-7, &results))
      << results.error_log;
  // r^T r is the Mahalanobis distance.
  double r[4];
  const double* p[3] = {&delta, &eps, scale};
  f.Evaluate(p, r, nullptr);
  const Eigen::Vector4d d(delta - x0(0), eps - x0(1), scale[0] - x0(2),
                          scale[2] - x0(3));
  EXPECT_NEAR(Eigen::Map<Eigen::Vector4d>(r).squaredNorm(),
              d.dot(sigma.ldlt().solve(d)), 1e-9);
  // The 0/400 gon wrap does not enter.
  delta = x0(0) + 2.0 * kPi;
  eps = x0(1);
  scale[0] = x0(2);
  scale[2] = x0(3);
  f.Evaluate(p, r, nullptr);
  EXPECT_NEAR(Eigen::Map<Eigen::Vector4d>(r).norm(), 0.0, 1e-9);
}

// A shaft campaign with a calibration prior (delta, scale z): the batch
// transfers stay consistent with the truth, and with the prior delta is
// estimated with a sigma no larger than the prior's.
TEST(CalibrationPrior, ShaftCampaignWithCalibration) {
  const Scenario s = Example("vertical_shaft.yaml");
  SimulationOptions so;
  so.seed = 7;
  so.sets = 2;
  so.write_files = false;
  so.keep_samples = true;
  SimulationResult sim = Simulate(s, so);
  const std::vector<TrueTransfer> truth = sim.transfers;
  const double true_scale_z = sim.sets.front().drawn.gyro_scale(2);
  CampaignData c = ToCampaign(s, &sim);
  batch::BatchOptions opt;
  batch::CalibrationPrior prior;
  const double sd = MgonToRad(80.0), ss = 2e-6;
  prior.delta_rad = s.delta_rad + 0.5 * sd;  // a calibration off by sigma/2
  prior.scale[2] = true_scale_z - 0.5 * ss;
  prior.covariance = Eigen::Vector2d(sd * sd, ss * ss).asDiagonal();
  opt.calibration_prior = prior;
  const batch::BatchResult r = batch::RunBatch(c, opt);
  EXPECT_TRUE(r.delta_estimated);
  EXPECT_LE(r.delta_sigma_rad, sd * (1 + 1e-9));
  EXPECT_TRUE(r.scale_estimated);
  EXPECT_TRUE(r.scale_axis_estimated[2]);
  EXPECT_FALSE(r.scale_axis_estimated[0]);
  EXPECT_GT(r.scale_sigma(2), 0.0);
  EXPECT_LE(r.scale_sigma(2), ss * (1 + 1e-9));
  ASSERT_EQ(r.transfers.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double e = WrapRadSymmetric(r.transfers[k].orientation_offset_rad -
                                      truth[k].orientation_offset_rad);
    EXPECT_LT(std::abs(e), kSigmaBound * r.transfers[k].sigma_rad)
        << RadToMgon(e) << " mgon";
  }
  // The covariance report names the estimated scale axis only.
  bool found_z = false, found_x = false;
  for (const auto& p : r.covariance.parameters) {
    found_z |= p == "gyro_scale_z";
    found_x |= p == "gyro_scale_x";
  }
  EXPECT_TRUE(found_z);
  EXPECT_FALSE(found_x);
}

}  // namespace
}  // namespace azt
