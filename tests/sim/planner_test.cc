// sim/planner.h on its own: the plan of the level turning table (one ride
// TS -> TS2 a set, TS the fixed datum, the IMU-to-GAP1 offset given) in
// closed-form cases, and against a Monte Carlo of the batch method of the
// same scenario.
#include "sim/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "estimator/stats/chi_square.h"
#include "models/angle.h"
#include "sim/monte_carlo.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Numerics of two adjustments at the noise-free truth (the covariance is
// evaluated at slightly different linearisation points): relative.
constexpr double kCovarianceRelTol = 1e-3;
// The noise-free adjustment's offset against the truth, as a fraction of
// the ride's sigma (measured 0.026 mgon of 1.148: the sampled trajectory
// and the bias segments, not noise).
constexpr double kNoiseFreeOffsetFraction = 0.05;
// Runs of the Monte Carlo in CI (about 1 s a run on one core); more with
// AZT_MC_RUNS. The bounds come from the chi-square distribution of the
// empirical variance, so they tighten with the count.
constexpr int kCiRuns = 8;
// Two-sided probability outside the chi-square bound.
constexpr double kMonteCarloAlpha = 0.002;

PlanResult Plan(int sets) {
  PlanOptions o;
  o.sets = sets;
  return PlanCampaign(test::ExampleScenario("turning_table_level.yaml"), o);
}

// The sets are independent (own bias, own attitude) and alike: a ride's
// sigma does not depend on the number of sets, and TS2, reached once a
// set from the fixed TS, has sigma_ride / sqrt(N).
TEST(Planner, IndependentSetsAverageAsOneOverRootN) {
  const PlanResult one = Plan(1);
  const PlanResult four = Plan(4);
  ASSERT_EQ(one.transfers.size(), 1u);
  ASSERT_EQ(four.transfers.size(), 4u);  // one ride a set
  const double ride_rad = one.transfers[0].sigma_rad;
  ASSERT_GT(ride_rad, 0.0);
  for (const PlannedTransfer& t : four.transfers) {
    EXPECT_EQ(t.from, "TS");
    EXPECT_EQ(t.to, "TS2");
    EXPECT_NEAR(t.sigma_rad, ride_rad, kCovarianceRelTol * ride_rad);
    // Closed loop: TS2 is the same set-up as TS, the true offset is 0; the
    // noise-free adjustment returns it to a small fraction of its sigma.
    EXPECT_LT(std::fabs(t.orientation_offset_rad),
              kNoiseFreeOffsetFraction * ride_rad);
  }
  EXPECT_FALSE(four.delta_estimated);  // the scenario gives the offset
  auto station = [](const PlanResult& p, const std::string& name) {
    for (const PlannedStation& s : p.stations)
      if (s.name == name) return s;
    ADD_FAILURE() << "no station " << name;
    return PlannedStation();
  };
  ASSERT_EQ(four.stations.size(), 2u);
  EXPECT_TRUE(station(four, "TS").known);
  EXPECT_EQ(station(four, "TS").sigma_rad, 0.0);  // the fixed datum
  EXPECT_FALSE(station(four, "TS2").known);
  // One set: the station is the ride; four: half of it.
  EXPECT_NEAR(station(one, "TS2").sigma_rad, ride_rad,
              kCovarianceRelTol * ride_rad);
  EXPECT_NEAR(station(four, "TS2").sigma_rad, ride_rad / 2.0,
              kCovarianceRelTol * ride_rad);
}

// A coarser AC reading or a noisier gyro can only make the ride worse.
TEST(Planner, MoreNoiseNeverPredictsBetter) {
  const Scenario base = test::ExampleScenario("turning_table_level.yaml");
  PlanOptions o;
  o.sets = 1;
  const double ride_rad = PlanCampaign(base, o).transfers.at(0).sigma_rad;
  Scenario coarse_ac = base;
  coarse_ac.ac_sigma_rad *= 4.0;
  EXPECT_GT(PlanCampaign(coarse_ac, o).transfers.at(0).sigma_rad,
            1.05 * ride_rad);
  Scenario noisy_gyro = base;
  noisy_gyro.imu.model.arw_deg_per_h_per_sqrt_hz *= 4.0;
  EXPECT_GT(PlanCampaign(noisy_gyro, o).transfers.at(0).sigma_rad,
            1.05 * ride_rad);
}

// What the plan predicts is what a Monte Carlo of the batch method of
// the same scenario scatters by: (n - 1) s^2 / sigma^2 ~ chi^2(n - 1).
TEST(Planner, AgreesWithAMonteCarloOfTheBatchMethod) {
  const Scenario s = test::ExampleScenario("turning_table_level.yaml");
  PlanOptions po;
  po.sets = 1;
  const double predicted_mgon =
      RadToMgon(PlanCampaign(s, po).transfers.at(0).sigma_rad);
  MonteCarloOptions mo;
  mo.runs = test::MonteCarloRuns(kCiRuns);
  mo.sets = 1;
  mo.threads = 2;
  mo.methods = {Method::kBatch};
  const MonteCarloResult mc = RunMonteCarlo(s, mo);
  ASSERT_EQ(mc.methods.size(), 1u);
  const ErrorStats& e = mc.methods[0].error;
  ASSERT_EQ(e.count, mo.runs);
  const double dof = e.count - 1;
  const double lo =
      std::sqrt(ChiSquareQuantile(0.5 * kMonteCarloAlpha, dof) / dof);
  const double hi =
      std::sqrt(ChiSquareQuantile(1.0 - 0.5 * kMonteCarloAlpha, dof) / dof);
  std::printf("plan %.3f mgon, Monte Carlo SD %.3f mgon, mean %.3f mgon "
              "over %d runs (bound %.2f .. %.2f x plan)\n",
              predicted_mgon, e.sd_mgon, e.mean_mgon, e.count, lo, hi);
  EXPECT_GT(e.sd_mgon, lo * predicted_mgon);
  EXPECT_LT(e.sd_mgon, hi * predicted_mgon);
  // Unbiased: the mean within 3.1 predicted sigma / sqrt(n) of 0 (0.2 %).
  EXPECT_LT(std::fabs(e.mean_mgon), 3.1 * predicted_mgon / std::sqrt(dof + 1));
  // The Monte Carlo's own a-priori sigma is the same covariance model.
  EXPECT_NEAR(mc.methods[0].mean_predicted_sigma_mgon, predicted_mgon,
              0.1 * predicted_mgon);
}

}  // namespace
}  // namespace azt
