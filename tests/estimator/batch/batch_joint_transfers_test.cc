// Per-ride transfers from one joint adjustment (issue 15, item 3): one
// orientation per occupation and the shared calibration (delta, epsilon,
// scale, biases), the transfers o_end - o_start and their full covariance
// from that one solve. The simulator is the oracle: the tilted turning
// table (a 400 gon turn, where the gyro scale matters) and the vertical
// shaft, with the scale factors (prior from the IMU model) and delta
// estimated. The Monte Carlo runs AZT_MC_RUNS runs (tests/test_util.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

using test::ExampleScenario;

struct SimRun {
  batch::BatchResult result;
  std::vector<double> error_mgon;  // transfer - truth
  std::vector<double> sigma_mgon;
};

// One simulated campaign of `sets` sets; gyro scale error drawn with
// `scale_ppm` (one instrument per campaign) and estimated with that prior;
// delta estimated.
SimRun SimulateAndAdjust(const std::string& scenario, std::uint64_t seed,
                      int sets, double scale_ppm) {
  Scenario sc = ExampleScenario(scenario);
  sc.imu.model.gyro_scale_ppm = scale_ppm;
  SimulationOptions so;
  so.write_files = false;
  so.keep_samples = true;
  so.sets = sets;
  so.seed = seed;
  SimulationResult sim = Simulate(sc, so);
  const std::vector<TrueTransfer> truth = sim.transfers;
  CampaignData cd = test::SimulationToCampaign(sc, &sim);
  if (!(cd.ac_sigma_rad > 0.0)) cd.ac_sigma_rad = MgonToRad(0.5);
  cd.delta_rad.reset();  // 'estimate'
  batch::BatchOptions bo;
  bo.data_snooping = false;
  SimRun run;
  run.result = batch::RunBatch(cd, bo);
  EXPECT_EQ(run.result.transfers.size(), truth.size());
  for (std::size_t k = 0;
       k < truth.size() && k < run.result.transfers.size(); ++k) {
    const TransferResult& t = run.result.transfers[k];
    EXPECT_EQ(t.from, truth[k].from);
    EXPECT_EQ(t.to, truth[k].to);
    run.error_mgon.push_back(RadToMgon(AngleDifferenceRad(
        t.orientation_offset_rad, truth[k].orientation_offset_rad)));
    run.sigma_mgon.push_back(RadToMgon(t.sigma_rad));
  }
  return run;
}

TEST(BatchJointTransfers, SharedScaleCorrelatesTheSets) {
  const SimRun run =
      SimulateAndAdjust("turning_table_tilted.yaml", 11, 2, 20.0);
  const batch::BatchResult& r = run.result;
  ASSERT_EQ(r.transfers.size(), 2u);
  ASSERT_TRUE(r.scale_estimated);
  ASSERT_TRUE(r.delta_estimated);
  const Eigen::MatrixXd& V = r.transfer_covariance.matrix;
  ASSERT_EQ(V.rows(), 2);
  ASSERT_EQ(r.transfer_covariance.parameters.size(), 2u);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(std::sqrt(V(i, i)), r.transfers[i].sigma_rad, 1e-15);
  // Both rides turn 400 gon about the same axis with one scale factor
  // (prior 20 ppm: 8 mgon on the turn, against ~1 mgon of noise): the two
  // transfers are strongly correlated, which two single-set solves could
  // not show.
  const double rho = V(0, 1) / std::sqrt(V(0, 0) * V(1, 1));
  std::printf("turning table, 2 sets: sigma %.3f %.3f mgon, rho %.3f, "
              "errors %.3f %.3f mgon\n",
              run.sigma_mgon[0], run.sigma_mgon[1], rho, run.error_mgon[0],
              run.error_mgon[1]);
  EXPECT_GT(rho, 0.5);
  EXPECT_LT(rho, 1.0);
  EXPECT_GT(run.sigma_mgon[0], 5.0);  // the scale prior is carried
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_LT(std::abs(run.error_mgon[k]), 4.0 * run.sigma_mgon[k]);
}

TEST(BatchJointTransfers, WithoutScaleTheSetsAreNearlyIndependent) {
  // The same campaign with the scale fixed (no prior): only delta and the
  // campaign-wide gauge are shared, the correlation is small.
  const SimRun run = SimulateAndAdjust("turning_table_tilted.yaml", 11, 2, 0.0);
  const Eigen::MatrixXd& V = run.result.transfer_covariance.matrix;
  ASSERT_EQ(V.rows(), 2);
  const double rho = V(0, 1) / std::sqrt(V(0, 0) * V(1, 1));
  std::printf("turning table, scale fixed: sigma %.3f mgon, rho %.3f\n",
              run.sigma_mgon[0], rho);
  EXPECT_LT(std::abs(rho), 0.2);
  EXPECT_LT(run.sigma_mgon[0], 3.0);
}

double Mean(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x / v.size();
  return m;
}
double Sd(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x / v.size();
  return std::sqrt(s);
}

// SD of the errors against the RMS of the predicted sigma. The band: three
// relative SDs of a sample SD, 3 / sqrt(2 (n - 1)), with n the number of
// independent runs (the transfers of one run share the scale), and at
// least the brief's 10 %.
void MonteCarlo(const std::string& scenario, int sets, double scale_ppm,
                int ci_runs, std::uint64_t seed0) {
  if (test::kUnderSanitizers) GTEST_SKIP() << "ensemble; normal build only";
  const int runs = test::MonteCarloRuns(ci_runs);
  std::vector<double> err, sig;
  for (int k = 0; k < runs; ++k) {
    const SimRun run = SimulateAndAdjust(scenario, seed0 + k, sets, scale_ppm);
    err.insert(err.end(), run.error_mgon.begin(), run.error_mgon.end());
    sig.insert(sig.end(), run.sigma_mgon.begin(), run.sigma_mgon.end());
  }
  const double sd = Sd(err), pred = Rms(sig);
  std::printf("%s, %d runs x %zu transfers, scale %.0f ppm, delta "
              "estimated: mean %.3f mgon, SD %.3f mgon, sigma %.3f mgon, "
              "SD/sigma %.3f\n",
              scenario.c_str(), runs, err.size() / runs, scale_ppm, Mean(err),
              sd, pred, sd / pred);
  const double band =
      std::max(0.10, 3.0 / std::sqrt(2.0 * std::max(1, runs - 1)));
  EXPECT_NEAR(sd / pred, 1.0, band);
  EXPECT_LT(std::abs(Mean(err)), 3.0 * pred / std::sqrt(runs));
}

TEST(BatchJointTransfersLong, TurningTableSdMatchesSigma) {
  MonteCarlo("turning_table_tilted.yaml", 2, 20.0, 12, 5000);
}

TEST(BatchJointTransfersLong, VerticalShaftSdMatchesSigma) {
  MonteCarlo("vertical_shaft.yaml", 2, 20.0, 12, 7000);
}

}  // namespace
}  // namespace azt
