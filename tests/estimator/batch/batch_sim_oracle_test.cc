// The simulator as the oracle of the batch adjustment (issue 5, "must
// show"): scenarios of examples/scenarios/ simulated in memory, processed
// by the batch adjustment and by the 1D Euler baseline on the same runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/pipeline.h"
#include "estimator/set_data.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

using test::ExampleScenario;

struct RunErrors {
  std::vector<double> batch_mgon, batch_sigma_mgon, euler_mgon;
};

// One simulated run: transfer errors (estimate - truth) of both methods.
void SimulateRun(const Scenario& s, std::uint64_t seed, int sets,
                 bool noise_free, bool with_euler, RunErrors* out) {
  Scenario sc = s;
  if (noise_free) {
    sc.imu.errors = ImuErrorSwitches{false, false, false, false,
                                     false, false, false, false};
    sc.ac_sigma_rad = 0.0;
  }
  SimulationOptions opt;
  opt.write_files = false;
  opt.keep_samples = true;
  opt.sets = sets;
  opt.seed = seed;
  SimulationResult r = Simulate(sc, opt);
  const std::vector<TrueTransfer> truth = r.transfers;
  CampaignData cd = test::SimulationToCampaign(sc, &r);
  if (!(cd.ac_sigma_rad > 0.0)) cd.ac_sigma_rad = MgonToRad(0.5);  // weights
  batch::BatchOptions bopt;
  bopt.data_snooping = false;
  const batch::BatchResult br = batch::RunBatch(cd, bopt);
  ASSERT_EQ(br.transfers.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(br.transfers[k].from, truth[k].from);
    EXPECT_EQ(br.transfers[k].to, truth[k].to);
    out->batch_mgon.push_back(
        RadToMgon(AngleDifferenceRad(br.transfers[k].orientation_offset_rad,
                                     truth[k].orientation_offset_rad)));
    out->batch_sigma_mgon.push_back(RadToMgon(br.transfers[k].sigma_rad));
  }
  if (!with_euler) return;
  ProcessOptions popt;
  popt.method = Method::kEuler1d;
  const ProcessResult pr = ProcessCampaignData(cd, popt);
  ASSERT_EQ(pr.transfers.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    out->euler_mgon.push_back(
        RadToMgon(AngleDifferenceRad(pr.transfers[k].orientation_offset_rad,
                                     truth[k].orientation_offset_rad)));
  }
}

using test::Mean;
using test::Rms;
using test::Sd;

TEST(BatchSimOracle, VerticalShaftNoiseFree) {
  RunErrors e;
  SimulateRun(ExampleScenario("vertical_shaft.yaml"), 1, 1, true, false, &e);
  ASSERT_EQ(e.batch_mgon.size(), 2u);
  for (double x : e.batch_mgon) {
    std::printf("vertical shaft noise-free batch error %.4f mgon\n", x);
    // The simulator's samples come from its own trajectory integration;
    // what remains noise-free is sampling numerics (measured ~1e-3 mgon).
    EXPECT_LT(std::abs(x), 0.05);
  }
}

TEST(BatchSimOracle, TiltedTurningTableNoiseFree) {
  RunErrors e;
  SimulateRun(ExampleScenario("turning_table_tilted.yaml"), 1, 1, true, false,
              &e);
  ASSERT_FALSE(e.batch_mgon.empty());
  for (double x : e.batch_mgon) {
    std::printf("tilted turning table noise-free batch error %.4f mgon\n", x);
    EXPECT_LT(std::abs(x), 0.5);
  }
}

TEST(BatchSimOracle, VerticalShaftMonteCarloBatchVsEuler1d) {
  // Runs of one set (two transfers each) with every error of the KVH 1750
  // model switched on; batch and 1D Euler on the same data.
  constexpr int kRuns = 40;
  const Scenario s = ExampleScenario("vertical_shaft.yaml");
  RunErrors e;
  for (int run = 0; run < kRuns; ++run)
    SimulateRun(s, 1000 + run, 1, false, true, &e);
  const double sd_b = Sd(e.batch_mgon), sd_e = Sd(e.euler_mgon);
  const double pred = Rms(e.batch_sigma_mgon);
  std::printf(
      "vertical shaft MC, %d runs x 2 transfers: batch mean %.3f SD %.3f mgon "
      "(predicted %.3f), euler1d mean %.3f SD %.3f mgon, SD ratio %.2f\n",
      kRuns, Mean(e.batch_mgon), sd_b, pred, Mean(e.euler_mgon), sd_e,
      sd_b / sd_e);
  // The issue: batch SD at least 40 % below 1D Euler.
  EXPECT_LT(sd_b, 0.6 * sd_e);
  // Honest sigma at this run count (80 transfers, pairwise correlated
  // through the shared BOTTOM period): within 25 %.
  EXPECT_NEAR(sd_b / pred, 1.0, 0.25);
  EXPECT_LT(std::abs(Mean(e.batch_mgon)), 3.0 * sd_b / std::sqrt(kRuns));
}

}  // namespace
}  // namespace azt
