// Small Monte Carlo versions of issue 10's must-shows (the big ones are
// measured once, docs/rests.md): through the files `azt simulate` writes
// and the loader `azt process` uses, rests found by the noise-model
// detection. Means within 4 standard errors; SD against the a priori
// sigma within the chi-square 99.9 % band (1 +- 3.3 / sqrt(2 (n - 1))).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "sim/monte_carlo.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Runs of the small CI version, or AZT_RESTS_MC_RUNS for the big one.
int Runs(int ci_runs) {
  const char* env = std::getenv("AZT_RESTS_MC_RUNS");
  return env != nullptr && std::atoi(env) > 0 ? std::atoi(env) : ci_runs;
}

MonteCarloResult RunRests(const std::string& name, int runs, int sets,
                     std::vector<Method> methods) {
  MonteCarloOptions o;
  o.runs = runs;
  o.threads = 2;
  o.sets = sets;
  o.methods = std::move(methods);
  o.work_dir = test::TempDir();
  return RunMonteCarlo(
      LoadScenario(std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" +
                   name + ".yaml"),
      o);
}

void ExpectUnbiasedAndHonest(const MethodStats& s, int transfers) {
  SCOPED_TRACE(MethodName(s.method));
  EXPECT_EQ(s.failed_sets, 0) << (s.failures.empty() ? "" : s.failures[0]);
  ASSERT_EQ(s.error.count, transfers);
  EXPECT_LT(std::abs(s.error.mean_mgon),
            4.0 * s.error.sd_mgon / std::sqrt(s.error.count));
  const double band = 3.3 / std::sqrt(2.0 * (s.error.count - 1));
  EXPECT_LT(s.error.sd_mgon, s.mean_predicted_sigma_mgon * (1.0 + band));
}

// The shaft whose car settles after each ride (tau 2 s, 0.5 .. 1.5 deg of
// random sign): every transfer found (readings in the settle are tied to
// knots at their epochs: no set lost), batch unbiased, SD within its sigma;
// with the settle modelled in the batch (docs/rests.md) the a priori sigma
// is ~1.26 mgon (1.43 with the ride carrying the settle).
TEST(RestsMonteCarlo, SettlingShaftBatch) {
  const int runs = Runs(3);
  const MonteCarloResult r =
      RunRests("vertical_shaft_settle", runs, 4, {Method::kBatch});
  ExpectUnbiasedAndHonest(r.methods[0], runs * 4 * 2);
  EXPECT_LT(r.methods[0].mean_predicted_sigma_mgon, 1.3);
  std::printf("settling shaft, batch, %d runs: mean %.3f SD %.3f mgon, "
              "sigma %.3f\n",
              runs, r.methods[0].error.mean_mgon, r.methods[0].error.sd_mgon,
              r.methods[0].mean_predicted_sigma_mgon);
}

// The trolley (horizontal): the old detector ran the first rest 9 s into
// the ride and biased every method by ~80 mgon.
TEST(RestsMonteCarlo, TrolleyAllMethods) {
  const int runs = Runs(2);
  const MonteCarloResult r = RunRests("trolley", runs, 5,
                                 {Method::kEuler1d, Method::kEuler3d, Method::kBatch});
  for (const MethodStats& s : r.methods) ExpectUnbiasedAndHonest(s, runs * 5);
}

// The tunnel portal (500 m east-west): every method unbiased per direction
// (the Euler methods were off by the meridian convergence, +5.3 mgon out
// and -5.3 back, before they worked in each station's own north), SD
// within its sigma per direction.
TEST(RestsMonteCarlo, TunnelPortalAllMethodsPerDirection) {
  const int runs = Runs(2);
  const MonteCarloResult r = RunRests(
      "tunnel_portal", runs, 5,
      {Method::kEuler1d, Method::kEuler3d, Method::kBatch});
  for (const MethodStats& s : r.methods) {
    SCOPED_TRACE(MethodName(s.method));
    EXPECT_EQ(s.sets_matched, runs * 5);
    ASSERT_EQ(s.by_transfer.size(), 2u);
    for (const DirectionErrorStats& d : s.by_transfer) {
      std::printf("tunnel portal %s %s->%s, %d runs: mean %.3f SD %.3f "
                  "mgon, sigma %.3f\n",
                  MethodName(s.method), d.from.c_str(), d.to.c_str(), runs,
                  d.error.mean_mgon, d.error.sd_mgon,
                  d.mean_predicted_sigma_mgon);
      ASSERT_EQ(d.error.count, runs * 5);
      EXPECT_LT(std::abs(d.error.mean_mgon),
                4.0 * d.error.sd_mgon / std::sqrt(d.error.count));
      const double band = 3.3 / std::sqrt(2.0 * (d.error.count - 1));
      EXPECT_LT(d.error.sd_mgon, d.mean_predicted_sigma_mgon * (1.0 + band));
    }
  }
}

// Hand held: euler3d and batch unbiased; euler1d off by the tilt
// projection the paper predicts (67.78 mgon on this trajectory, test
// EulerOracleScenarios.OneDErrorIsTheTiltProjection) and rejected by the
// 1-D model test in every run.
TEST(RestsMonteCarlo, HandheldAllMethods) {
  const int runs = Runs(2);
  const MonteCarloResult r = RunRests(
      "handheld", runs, 6,
      {Method::kEuler1d, Method::kEuler3d, Method::kBatch});
  const MethodStats& e1 = r.methods[0];
  ASSERT_EQ(e1.error.count, runs * 6);
  EXPECT_NEAR(e1.error.mean_mgon, 67.78,
              4.0 * e1.error.sd_mgon / std::sqrt(e1.error.count));
  EXPECT_EQ(e1.runs_model_rejected, runs);
  EXPECT_EQ(e1.runs_with_check.count("euler1d_model"), 1u);
  ExpectUnbiasedAndHonest(r.methods[1], runs * 6);
  ExpectUnbiasedAndHonest(r.methods[2], runs * 6);
}

}  // namespace
}  // namespace azt
