// Must-show of the Euler baseline (issue 4), every number through the files
// `azt simulate` writes and the campaign loader `azt process` uses
// (RunMonteCarlo simulates to disk and processes campaign.yaml).
//
// Tolerances are statistical: a mean is checked to within 4 standard
// errors (sd / sqrt(n)), an SD against the a priori sigma within the
// chi-square 99.9 % band for its n - 1 degrees of freedom (approximated by
// sd/sigma in 1 +- 3.3 / sqrt(2 (n - 1)), fine for n >= 20).
#include "sim/monte_carlo.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "models/angle.h"
#include "models/earth.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
}

const MethodStats& Stats(const MonteCarloResult& r, Method m) {
  for (const MethodStats& s : r.methods) {
    if (s.method == m) return s;
  }
  ADD_FAILURE() << "no method " << MethodName(m);
  return r.methods.front();
}

void ExpectSdMatchesSigma(const ErrorStats& e, double sigma_mgon) {
  const double band = 3.3 / std::sqrt(2.0 * (e.count - 1));
  EXPECT_GT(e.sd_mgon, sigma_mgon * (1.0 - band));
  EXPECT_LT(e.sd_mgon, sigma_mgon * (1.0 + band));
}

MonteCarloResult RunScenario(const std::string& scenario, int runs,
                     std::optional<int> sets = std::nullopt) {
  MonteCarloOptions o;
  o.runs = runs;
  o.threads = 2;
  o.sets = sets;
  o.work_dir = test::TempDir();
  return RunMonteCarlo(LoadScenario(ScenarioPath(scenario)), o);
}

// Paper 3.1.2: vertical shaft, KVH 1750 (ARW 0.55), 70 s alignments, 30 s
// rides, top-bottom-top. 2 runs x 10 sets = 20 transfers per direction.
TEST(MonteCarlo, VerticalShaftMatchesAPrioriSigma) {
  const MonteCarloResult r = RunScenario("vertical_shaft", 2);
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    const MethodStats& s = Stats(r, m);
    EXPECT_EQ(s.failed_sets, 0) << (s.failures.empty() ? "" : s.failures[0]);
    EXPECT_EQ(s.sets_simulated, 20);
    EXPECT_EQ(s.sets_processed, 20);
    EXPECT_EQ(s.sets_matched, 20);
    ASSERT_EQ(s.error.count, 40);
    // Per direction: its own mean a priori sigma; the two directions
    // together make the pooled mean.
    ASSERT_EQ(s.by_transfer.size(), 2u);
    EXPECT_NEAR(0.5 * (s.by_transfer[0].mean_predicted_sigma_mgon +
                       s.by_transfer[1].mean_predicted_sigma_mgon),
                s.mean_predicted_sigma_mgon, 1e-9);
    EXPECT_GT(s.by_transfer[0].mean_predicted_sigma_mgon, 0.5);
    EXPECT_LT(std::abs(s.error.mean_mgon),
              4.0 * s.error.sd_mgon / std::sqrt(s.error.count));
    ExpectSdMatchesSigma(s.error, s.mean_predicted_sigma_mgon);
    std::printf("vertical shaft %s: mean %.3f SD %.3f mgon (a priori %.3f)\n",
                MethodName(m), s.error.mean_mgon, s.error.sd_mgon,
                s.mean_predicted_sigma_mgon);
  }
  // Level platform: 1D and 3D see the same rates (to a few hundredths of
  // an mgon: the tilt of < 0.01 deg changes nothing).
  for (std::size_t k = 0; k < Stats(r, Method::kEuler1d).errors_mgon.size();
       ++k) {
    EXPECT_NEAR(Stats(r, Method::kEuler1d).errors_mgon[k],
                Stats(r, Method::kEuler3d).errors_mgon[k], 0.1);
  }
}

// The paper's 20 Monte Carlo runs (200 sets): SD of the order of the
// paper's 1.7 / 1.6 mgon; see README for why ours is ~2.1 / 2.5 mgon.
TEST(MonteCarloLong, VerticalShaftTwentyRuns) {
  const MonteCarloResult r = RunScenario("vertical_shaft", 20);
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    const MethodStats& s = Stats(r, m);
    EXPECT_EQ(s.failed_sets, 0);
    ASSERT_EQ(s.error.count, 400);
    ExpectSdMatchesSigma(s.error, s.mean_predicted_sigma_mgon);
    for (const DirectionErrorStats& d : s.by_transfer) {
      std::printf("vertical shaft x20 %s %s->%s: mean %.3f SD %.3f mgon\n",
                  MethodName(m), d.from.c_str(), d.to.c_str(),
                  d.error.mean_mgon, d.error.sd_mgon);
      EXPECT_GT(d.error.sd_mgon, 1.0);
      EXPECT_LT(d.error.sd_mgon, 3.5);
    }
  }
}

// Paper 3.3.2: tilted by roll -6.5 deg, pitch -4.2 deg, turned 360 deg
// about the vertical. The case z axis sees cos(eta) cos(chi) of the turn,
// so 1D misses 400 gon (1 - cos eta cos chi) = 3.64 gon (paper: -3.6 gon);
// 3D integrates eq. (1) and has no such error (paper: -40 mgon).
TEST(MonteCarlo, TiltedTurningTable) {
  const MonteCarloResult r = RunScenario("turning_table_tilted", 10);
  const double expected_1d_mgon =
      GonToMgon(400.0 * (std::cos(DegToRad(-6.5)) * std::cos(DegToRad(-4.2)) -
                         1.0));
  const MethodStats& s1 = Stats(r, Method::kEuler1d);
  const MethodStats& s3 = Stats(r, Method::kEuler3d);
  ASSERT_EQ(s1.error.count, 20);
  ASSERT_EQ(s3.error.count, 20);
  std::printf("tilted table: 1D mean %.1f mgon (formula %.1f), SD %.2f; 3D "
              "mean %.3f SD %.2f mgon\n",
              s1.error.mean_mgon, expected_1d_mgon, s1.error.sd_mgon,
              s3.error.mean_mgon, s3.error.sd_mgon);
  // Besides: the 1D bias removed the horizontal earth rate the tilted z
  // axis saw at the first heading, while during the 35 s turn it sees it
  // from all sides (mean zero): at most w cos(phi) sin(7.7 deg) 35 s =
  // 15 mgon, plus 4 standard errors of the mean.
  EXPECT_NEAR(s1.error.mean_mgon, expected_1d_mgon,
              15.0 + 4.0 * s1.error.sd_mgon / std::sqrt(s1.error.count));
  EXPECT_NEAR(MgonToGon(s1.error.mean_mgon), -3.6, 0.05);
  EXPECT_LT(std::abs(s3.error.mean_mgon),
            4.0 * s3.error.sd_mgon / std::sqrt(s3.error.count) + 0.5);
}

// Paper 3.4: level alignment, tilted by (eta, chi) = (-6.5, -4.2) deg for
// ~257 s at heading alpha = 157 deg (examples/scenarios/earth_rotation.yaml,
// the heading that reproduces the paper's +27 mgon), level again. The 1D z bias holds
// w sin(phi) from the level alignment; tilted, the case z axis sees
// w [sin(phi) cos(chi) cos(eta) - cos(phi)(cos(a) sin(chi) cos(eta) +
// sin(a) sin(eta))], so the 1D error is
//   e = w T [cos(phi)(cos(a) sin(chi) cos(eta) + sin(a) sin(eta))
//            + sin(phi)(1 - cos(chi) cos(eta))],
// T the tilted time between the middles of the two 5 s tilts (124.5 s to
// 381.5 s). 3D removes C_b_n omega_ie_n with the tilt and has no error.
TEST(MonteCarlo, EarthRotationTest) {
  const MonteCarloResult r = RunScenario("earth_rotation", 20);
  const double phi = DegToRad(47.408), a = DegToRad(157.0);
  const double eta = DegToRad(-6.5), chi = DegToRad(-4.2);
  const double t_tilted = 381.5 - 124.5;
  const double expected_mgon = RadToMgon(
      kEarthRateRadPerS * t_tilted *
      (std::cos(phi) *
           (std::cos(a) * std::sin(chi) * std::cos(eta) +
            std::sin(a) * std::sin(eta)) +
       std::sin(phi) * (1.0 - std::cos(chi) * std::cos(eta))));
  const MethodStats& s1 = Stats(r, Method::kEuler1d);
  const MethodStats& s3 = Stats(r, Method::kEuler3d);
  ASSERT_EQ(s1.error.count, 20);
  std::printf("earth rotation: 1D mean %.2f mgon (formula %.2f), SD %.2f; "
              "3D mean %.2f SD %.2f mgon\n",
              s1.error.mean_mgon, expected_mgon, s1.error.sd_mgon,
              s3.error.mean_mgon, s3.error.sd_mgon);
  EXPECT_NEAR(s1.error.mean_mgon, expected_mgon,
              4.0 * s1.error.sd_mgon / std::sqrt(s1.error.count));
  EXPECT_LT(std::abs(s3.error.mean_mgon),
            4.0 * s3.error.sd_mgon / std::sqrt(s3.error.count));
}

TEST(MonteCarlo, ReproducibleWhateverTheThreads) {
  MonteCarloOptions o;
  o.runs = 3;
  o.sets = 1;
  o.methods = {Method::kEuler3d};
  o.seed = 77;
  o.work_dir = test::TempDir();
  const Scenario s = LoadScenario(ScenarioPath("turning_table_level"));
  o.threads = 1;
  const MonteCarloResult a = RunMonteCarlo(s, o);
  o.threads = 3;
  const MonteCarloResult b = RunMonteCarlo(s, o);
  EXPECT_EQ(a.methods[0].errors_mgon, b.methods[0].errors_mgon);
  EXPECT_EQ(a.base_seed, 77u);
}

TEST(MonteCarlo, ErrorStats) {
  const ErrorStats e = ComputeErrorStats({1.0, 2.0, 3.0, 6.0});
  EXPECT_EQ(e.count, 4);
  EXPECT_DOUBLE_EQ(e.mean_mgon, 3.0);
  EXPECT_DOUBLE_EQ(e.sd_mgon, std::sqrt(14.0 / 3.0));
  EXPECT_EQ(ComputeErrorStats({}).count, 0);
  EXPECT_EQ(ComputeErrorStats({5.0}).sd_mgon, 0.0);
}

}  // namespace
}  // namespace azt
