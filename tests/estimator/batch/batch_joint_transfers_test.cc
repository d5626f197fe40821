// Per-ride transfers from one joint adjustment (issue 15, item 3): one
// orientation per occupation and the shared calibration (delta, epsilon,
// scale, biases), the transfers o_end - o_start and their full covariance
// from that one solve. The simulator is the oracle: the tilted turning
// table (a 400 gon turn, where the gyro scale matters) and the vertical
// shaft, with the scale factors (prior from the IMU model) and delta
// estimated. The Monte Carlo runs AZT_MC_RUNS runs (tests/test_util.h).
// Variance components (item 4): AC noise twice the declared sigma gives AC
// factors ~4 and an IMU factor ~1; the declared noise gives factors ~1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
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
  SimulationResult sim = test::SimulateInMemory(sc, sets, seed);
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

using test::Mean;
using test::Rms;
using test::Sd;

// SD of the errors against the RMS of the predicted sigma. The band: three
// relative SDs of a sample SD, 3 / sqrt(2 (n - 1)), with n the number of
// independent runs (the transfers of one run share the scale), and at
// least the brief's 10 %.
void MonteCarlo(const std::string& scenario, int sets, double scale_ppm,
                int ci_runs, std::uint64_t seed0) {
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

// Measured once (AZT_MC_RUNS, 2 sets per run, scale prior 20 ppm, delta
// estimated): turning table 400 runs, SD 7.589 mgon against sigma 7.938
// mgon (SD/sigma 0.956, mean 0.289 mgon); vertical shaft 200 runs, SD
// 1.129 mgon against 1.127 mgon (1.002, mean -0.038 mgon).
TEST(BatchJointTransfersLong, TurningTableSdMatchesSigma) {
  MonteCarlo("turning_table_tilted.yaml", 2, 20.0, 12, 5000);
}

TEST(BatchJointTransfersLong, VerticalShaftSdMatchesSigma) {
  MonteCarlo("vertical_shaft.yaml", 2, 20.0, 12, 7000);
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

// Variance components (issue 15, item 4): the vertical shaft simulated
// with AC noise `ac_factor` times the declared sigma_AC, adjusted with
// variance component estimation.
batch::BatchResult ShaftWithVce(double ac_factor, std::uint64_t seed,
                                int sets) {
  Scenario sc = test::ExampleScenario("vertical_shaft.yaml");
  const double declared = sc.ac_sigma_rad;
  sc.ac_sigma_rad = ac_factor * declared;
  SimulationResult sim = test::SimulateInMemory(sc, sets, seed);
  CampaignData cd = test::SimulationToCampaign(sc, &sim);
  cd.ac_sigma_rad = declared;
  batch::BatchOptions bo;
  bo.data_snooping = false;
  bo.variance_components = true;
  return batch::RunBatch(cd, bo);
}

void PrintComponents(const char* what, const batch::BatchResult& r) {
  for (const batch::VarianceComponent& vc : r.variance_components)
    std::printf("%s: %s %s factor %.3f +- %.3f (r %.1f, n %d)\n", what,
                vc.group.c_str(), vc.station.c_str(), vc.factor, vc.sigma,
                vc.redundancy, vc.residuals);
  std::printf("%s: %d iterations, converged %d, s0^2 %.3f\n", what,
              r.variance_component_iterations,
              r.variance_components_converged ? 1 : 0, r.variance_factor);
}

TEST(BatchVarianceComponents, AcNoiseTwiceTheDeclaredGivesFactorFour) {
  const batch::BatchResult r = ShaftWithVce(2.0, 21, 4);
  PrintComponents("AC sigma 2x", r);
  ASSERT_TRUE(r.variance_components_converged);
  ASSERT_EQ(r.variance_components.size(), 3u);  // TOP, BOTTOM, IMU
  for (const batch::VarianceComponent& vc : r.variance_components) {
    ASSERT_TRUE(vc.estimated);
    if (vc.group == "ac") {
      // Within 2 sigma (a single draw; the sigma is f sqrt(2 / r)).
      EXPECT_NEAR(vc.factor, 4.0, 2.0 * vc.sigma) << vc.station;
    } else {
      EXPECT_NEAR(vc.factor, 1.0, std::max(0.1, 3.0 * vc.sigma));
    }
  }
  // The factors are carried: the a-posteriori variance factor is ~1 and
  // the readings' sigma is the estimated one.
  EXPECT_NEAR(r.variance_factor, 1.0, 0.1);
  ASSERT_FALSE(r.ac.empty());
  EXPECT_GT(r.ac[0].sigma_rad, 1.5 * MgonToRad(0.5));
}

TEST(BatchVarianceComponents, DeclaredNoiseGivesFactorsNearOne) {
  const batch::BatchResult r = ShaftWithVce(1.0, 22, 4);
  PrintComponents("AC sigma as declared", r);
  ASSERT_EQ(r.variance_components.size(), 3u);
  for (const batch::VarianceComponent& vc : r.variance_components) {
    ASSERT_TRUE(vc.estimated);
    EXPECT_NEAR(vc.factor, 1.0, std::max(0.1, 3.0 * vc.sigma)) << vc.station;
  }
}

// An ensemble of AZT_MC_RUNS campaigns (4 by default) with AC noise twice
// the declared: the mean AC factor of each station is 4 and the IMU factor
// 1, each within three standard errors of the runs' factors.
TEST(BatchVarianceComponentsLong, EnsembleMeanFactors) {
  const int runs = test::MonteCarloRuns(4);
  std::map<std::string, std::vector<double>> factors;
  for (int k = 0; k < runs; ++k) {
    const batch::BatchResult r = ShaftWithVce(2.0, 9000 + k, 4);
    ASSERT_TRUE(r.variance_components_converged);
    for (const batch::VarianceComponent& vc : r.variance_components)
      factors[vc.group + " " + vc.station].push_back(vc.factor);
  }
  for (const auto& [group, f] : factors) {
    double mean = 0.0, var = 0.0;
    for (double x : f) mean += x / f.size();
    for (double x : f) var += (x - mean) * (x - mean) / (f.size() - 1);
    const double se = std::sqrt(var / f.size());
    std::printf("VCE ensemble, %d runs, AC sigma 2x: %s mean factor %.3f, "
                "SD %.3f, standard error %.3f\n",
                runs, group.c_str(), mean, std::sqrt(var), se);
    const double truth = group.rfind("ac", 0) == 0 ? 4.0 : 1.0;
    EXPECT_NEAR(mean, truth, std::max(3.0 * se, 0.05 * truth)) << group;
  }
}

TEST(BatchVarianceComponents, OffByDefault) {
  Scenario sc = test::ExampleScenario("vertical_shaft.yaml");
  SimulationOptions so;
  so.write_files = false;
  so.keep_samples = true;
  so.sets = 1;
  so.seed = 3;
  SimulationResult sim = Simulate(sc, so);
  CampaignData cd = test::SimulationToCampaign(sc, &sim);
  batch::BatchOptions bo;
  bo.data_snooping = false;
  const batch::BatchResult r = batch::RunBatch(cd, bo);
  EXPECT_TRUE(r.variance_components.empty());
  ASSERT_FALSE(r.ac.empty());
  EXPECT_DOUBLE_EQ(r.ac[0].sigma_rad, cd.ac_sigma_rad);
}

}  // namespace
}  // namespace azt
