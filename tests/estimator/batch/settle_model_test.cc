// The batch's settle model (docs/rests.md, "The settle in the batch";
// estimator/batch/settle.h, factors/settle_factor.h): the factors'
// derivatives against numerical ones and against the exact rate of the
// model, the settle recovered on a simulated settling set with a smaller
// transfer sigma than the ride carrying the settle, clean rests untouched,
// and the rest check on the new model both ways.
#include <ceres/numeric_diff_cost_function.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/batch/factors/settle_factor.h"
#include "estimator/batch/preintegration.h"
#include "estimator/batch/problem.h"
#include "estimator/motion_detection.h"
#include "estimator/rest_check.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/imu_noise.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "sim/trajectory.h"
#include "tests/estimator/batch_synthetic.h"
#include "tests/sim_campaign.h"

namespace azt {
namespace batch {
namespace {

// Evaluates a cost function's residuals and Jacobians (ambient).
void Evaluate(const ceres::CostFunction& f, const std::vector<double*>& p,
              std::vector<double>* r, std::vector<std::vector<double>>* J) {
  r->assign(f.num_residuals(), 0.0);
  J->clear();
  std::vector<double*> jp;
  for (int size : f.parameter_block_sizes()) {
    J->emplace_back(static_cast<std::size_t>(size * f.num_residuals()), 0.0);
    jp.push_back(J->back().data());
  }
  ASSERT_TRUE(f.Evaluate(p.data(), r->data(), jp.data()));
}

void ExpectSameJacobians(const ceres::CostFunction& autodiff,
                         const ceres::CostFunction& numeric,
                         const std::vector<double*>& p) {
  std::vector<double> ra, rn;
  std::vector<std::vector<double>> Ja, Jn;
  Evaluate(autodiff, p, &ra, &Ja);
  Evaluate(numeric, p, &rn, &Jn);
  ASSERT_EQ(Ja.size(), Jn.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_NEAR(ra[i], rn[i], 1e-9);
  for (std::size_t b = 0; b < Ja.size(); ++b) {
    double scale = 1.0;
    for (double v : Ja[b]) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < Ja[b].size(); ++i) {
      EXPECT_NEAR(Ja[b][i], Jn[b][i], 1e-6 * scale) << "block " << b << " " << i;
    }
  }
}

// 1 s of samples at 250 Hz of a rest at C_n_b_rest Exp(theta_b g(t)):
// body rate -(theta_b / tau) g(t) (the interval's exact mean) plus the
// earth rate, no noise.
std::vector<ImuSample> SettleSamples(const Eigen::Quaterniond& q_rest,
                                     const Eigen::Vector3d& theta_b,
                                     double tau_s, double t_from_s,
                                     const Eigen::Vector3d& omega_ie_n) {
  const double rate_hz = 250.0, dt = 1.0 / rate_hz;
  std::vector<ImuSample> s;
  for (int i = 0; i <= 250; ++i) {
    const double t = t_from_s + i * dt;
    const double ga = std::exp(-t / tau_s), gb = std::exp(-(t + dt) / tau_s);
    const Eigen::Matrix3d C = (q_rest * ExpQuaternion(Eigen::Vector3d(
                                            theta_b * ga))).toRotationMatrix();
    ImuSample x;
    x.time_s = t;
    const Eigen::Vector3d w_b = theta_b * ((gb - ga) / dt) +
                                C.transpose() * omega_ie_n;
    x.omega_ib_c_rad_s = CaseToBody().transpose() * w_b;
    s.push_back(x);
  }
  return s;
}

// The chunk [0.5, 1.5] s of a settle of 3 mrad (tau 2 s) from a rest at
// q_rest, pre-integrated without bias and scale; s_a, s_b its ends in
// seconds after the settle's start, g_a, g_b the settle's shape there.
struct SettleChunk {
  Eigen::Vector3d omega_ie_n{5e-5, 0.0, -5e-5};
  Eigen::Quaterniond q_rest = ExpQuaternion(Eigen::Vector3d(0.01, -0.02, 1.3));
  Eigen::Vector3d theta_b{1e-4, -2e-4, 3e-3};
  std::vector<ImuSample> s = SettleSamples(q_rest, theta_b, 2.0, 0.5,
                                           omega_ie_n);
  PreintegratedRotation pre =
      Preintegrate(s, 0, s.size() - 1, 250.0, Eigen::Vector3d::Zero(),
                   Eigen::Vector3d::Zero());
  double s_a = 0.5, s_b = 1.5;
  double g_a = std::exp(-0.5 / 2.0), g_b = std::exp(-1.5 / 2.0);
  // q_rest as raw x y z w.
  std::array<double, 4> q_raw{q_rest.x(), q_rest.y(), q_rest.z(), q_rest.w()};
};

TEST(SettleModel, FactorJacobiansMatchNumerical) {
  SettleChunk k;
  const Eigen::Vector3d& omega_ie_n = k.omega_ie_n;
  const PreintegratedRotation& pre = k.pre;
  const double s_a = k.s_a, s_b = k.s_b;
  double* q = k.q_raw.data();
  double q_k[4] = {0.01, 0.02, 0.6, 0.8};
  double th[3] = {k.theta_b.x() * 1.1, k.theta_b.y(), k.theta_b.z() * 0.9};
  double tau = 2.3;  // off the true 2 s: the derivative in tau is not 0
  // Ridders' default first step, 1 % of tau, is too long for the
  // extrapolation to reach 1e-6 in tau (8e-5 left; a central difference
  // agrees with the automatic derivative to 1e-9 at steps of 1e-3 s).
  ceres::NumericDiffOptions small_step;
  small_step.ridders_relative_initial_step_size = 1e-3;
  double bias[3] = {1e-6, -2e-6, 3e-6}, scale[3] = {1e-4, 0.0, -1e-4};
  double delta = 0.01, eps = 0.002, o = 0.7;
  using ceres::RIDDERS;
  using ceres::NumericDiffCostFunction;
  {
    std::unique_ptr<ceres::CostFunction> a(GyroSettleStaticFactor::Create(
        &pre, omega_ie_n, 1e-5, s_a, s_b));
    NumericDiffCostFunction<GyroSettleStaticFactor, RIDDERS, 3, 4, 3, 1, 3, 3>
        n(new GyroSettleStaticFactor(&pre, omega_ie_n, 1e-5, s_a, s_b),
          ceres::TAKE_OWNERSHIP, 3, small_step);
    ExpectSameJacobians(*a, n, {q, th, &tau, bias, scale});
  }
  {
    // The ride's last interval ending 0.4 s after the settle's start (a
    // rest that begins later than the settle).
    std::unique_ptr<ceres::CostFunction> a(
        GyroIntoSettleFactor::Create(&pre, omega_ie_n, 1e-5, 0.4));
    NumericDiffCostFunction<GyroIntoSettleFactor, RIDDERS, 3, 4, 4, 3, 1, 3,
                            3>
        n(new GyroIntoSettleFactor(&pre, omega_ie_n, 1e-5, 0.4),
          ceres::TAKE_OWNERSHIP, 3, small_step);
    ExpectSameJacobians(*a, n, {q_k, q, th, &tau, bias, scale});
  }
  {
    const Eigen::Vector3d f(0.1, 0.2, 9.8);
    std::unique_ptr<ceres::CostFunction> a(
        StaticAccelSettleFactor::Create(f, 1e-4, 0.3));
    NumericDiffCostFunction<StaticAccelSettleFactor, RIDDERS, 2, 4, 3> n(
        new StaticAccelSettleFactor(f, 1e-4, 0.3));
    ExpectSameJacobians(*a, n, {q, th});
  }
  {
    std::unique_ptr<ceres::CostFunction> a(
        AcSettleFactor::Create(0.4, DegToRad(90.0), 1e-5, 3.2));
    NumericDiffCostFunction<AcSettleFactor, RIDDERS, 1, 4, 3, 1, 1, 1, 1> n(
        new AcSettleFactor(0.4, DegToRad(90.0), 1e-5, 3.2),
        ceres::TAKE_OWNERSHIP, 1, small_step);
    ExpectSameJacobians(*a, n, {q, th, &tau, &delta, &eps, &o});
  }
  {
    // tau <= 0: no residual (the solver refuses the step).
    std::unique_ptr<ceres::CostFunction> a(GyroSettleStaticFactor::Create(
        &pre, omega_ie_n, 1e-5, s_a, s_b));
    double bad_tau = 0.0, r[3];
    const double* p[] = {q, th, &bad_tau, bias, scale};
    EXPECT_FALSE(a->Evaluate(p, r, nullptr));
  }
}

TEST(SettleModel, StaticResidualVanishesOnTheModelsOwnRate) {
  // The chunk [0.5, 1.5] s of a settle of 3 mrad (tau 2 s): zero residual
  // at the true theta, one of ~ the settle's turn over the chunk (in
  // units of a 1e-7 rad sigma) when the model is left out.
  const SettleChunk k;
  const Eigen::Vector3d& theta_b = k.theta_b;
  const double g_a = k.g_a, g_b = k.g_b;
  const double* q = k.q_raw.data();
  const double zero[3] = {0, 0, 0};
  const double th[3] = {theta_b.x(), theta_b.y(), theta_b.z()};
  const double tau = 2.0;
  double r[3];
  const GyroSettleStaticFactor f(&k.pre, k.omega_ie_n, 1e-7, k.s_a, k.s_b);
  ASSERT_TRUE(f(q, th, &tau, zero, zero, r));
  EXPECT_LT(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 0.02);
  // A wrong tau leaves the share of the turn it misplaces: g_a - g_b at
  // 2.2 s instead of 2 s.
  const double tau_off = 2.2;
  ASSERT_TRUE(f(q, th, &tau_off, zero, zero, r));
  const double misplaced_rad =
      theta_b.norm() * std::abs((std::exp(-k.s_a / tau_off) -
                                 std::exp(-k.s_b / tau_off)) -
                                (g_a - g_b));
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), misplaced_rad / 1e-7,
              0.01 * misplaced_rad / 1e-7);
  ASSERT_TRUE(f(q, zero, &tau, zero, zero, r));
  const double turn_rad = theta_b.norm() * (g_a - g_b);
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), turn_rad / 1e-7,
              0.01 * turn_rad / 1e-7);
}

// One set of the settling shaft (tau 2 s, 0.5 .. 1.5 deg of random sign)
// with the detected rests, every reading tied to the rest that holds it.
struct SettleSet {
  Scenario s;
  CampaignData c;
  std::vector<TrueTransfer> truth;
  Trajectory traj;
  double origin_s = 0.0;
};

SettleSet MakeSettleSet(std::uint64_t seed) {
  SettleSet out{test::ExampleScenario("vertical_shaft_settle.yaml"), {}, {},
                Trajectory(test::ExampleScenario("vertical_shaft.yaml")),
                0.0};
  SimulationResult r = test::SimulateInMemory(out.s, 1, seed);
  out.truth = r.transfers;
  out.origin_s = r.sets[0].time_origin_s;
  out.traj = SetTrajectory(out.s, seed, 0);
  out.c = test::SimulationToCampaign(out.s, &r);
  const MotionDetectionOptions motion =
      MotionOptionsForImu(MotionDetectionOptions(), out.s.imu.model);
  for (SetData& d : out.c.sets) {
    std::vector<StaticPeriod> steady;
    d.static_periods =
        DetectStaticPeriods(d.samples, d.rate_hz, motion, &steady);
    // As the loader: a reading in the steady run a rest was cut from (the
    // settle) belongs to that rest.
    for (AcObservation& a : d.ac) {
      a.period = -1;
      for (std::size_t p = 0; p < steady.size(); ++p) {
        if (a.time_s >= steady[p].t0_s && a.time_s <= steady[p].t1_s)
          a.period = static_cast<int>(p);
      }
    }
  }
  return out;
}

TEST(SettleModel, RecoversTheSettleAndShrinksTheTransferSigma) {
  SettleSet set = MakeSettleSet(6001);
  const SetData& d = set.c.sets[0];
  ASSERT_EQ(d.static_periods.size(), 3u);
  EXPECT_EQ(d.static_periods[0].settle_tau_s, 0.0);  // no ride before it
  for (int p = 1; p < 3; ++p) {
    EXPECT_NEAR(d.static_periods[p].settle_tau_s, 2.0, 0.05) << p;
    // The model begins well before the detection's start.
    EXPECT_LT(d.static_periods[p].settle_begin + 5 * 250,
              d.static_periods[p].begin) << p;
  }
  BatchOptions with, without;
  without.settle_model = false;
  const BatchResult a = RunBatch(set.c, with);
  const BatchResult b = RunBatch(set.c, without);
  ASSERT_EQ(a.settles.size(), 2u);
  EXPECT_TRUE(b.settles.empty());
  // theta against the true yaw still to come at the settle's start (the
  // attitude goes from C_rest Exp(theta) at t0 to C_rest: the yaw to come
  // is -theta_z for the level car), tau against the simulated 2 s; their
  // sigmas from the Fisher information of the pair over the decay,
  // N_g sqrt(4 tau) and N_g sqrt(8 tau^3) / |theta| (docs/rests.md), which
  // the adjustment's covariance gives.
  const double n_g =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(set.s.imu.model.arw_deg_per_h_per_sqrt_hz);
  for (const RestSettle& r : a.settles) {
    const double t_end = d.static_periods[r.period].t1_s - set.origin_s;
    const double to_come_rad = set.traj.At(t_end).attitude.yaw_rad -
                               set.traj.At(r.t0_s - set.origin_s).attitude.yaw_rad;
    const double sigma_rad = n_g * std::sqrt(4.0 * r.tau_s);
    const double sigma_tau_s =
        n_g * std::sqrt(8.0 * std::pow(r.tau_s, 3)) / r.theta_b_rad.norm();
    std::printf("rest %d: -theta_z %.3f mgon, true %.3f mgon (sigma %.3f, "
                "adjustment's %.3f); tau %.5f s (sigma %.5f, adjustment's "
                "%.5f); %.1f s before the detected start\n",
                r.period + 1, RadToMgon(-r.theta_b_rad.z()),
                RadToMgon(to_come_rad), RadToMgon(sigma_rad),
                RadToMgon(r.theta_sigma_b_rad.z()), r.tau_s, sigma_tau_s,
                r.tau_sigma_s, r.detected_t0_s - r.t0_s);
    EXPECT_GT(std::abs(to_come_rad), 20.0 * sigma_rad);  // a real settle
    EXPECT_NEAR(-r.theta_b_rad.z(), to_come_rad, 4.0 * sigma_rad);
    EXPECT_NEAR(r.theta_sigma_b_rad.z(), sigma_rad, 0.25 * sigma_rad);
    EXPECT_NEAR(r.tau_s, 2.0, 4.0 * sigma_tau_s);
    EXPECT_NEAR(r.tau_sigma_s, sigma_tau_s, 0.25 * sigma_tau_s);
    EXPECT_GT(r.detected_t0_s - r.t0_s, 5.0);
  }
  ASSERT_EQ(a.transfers.size(), set.truth.size());
  ASSERT_EQ(b.transfers.size(), set.truth.size());
  for (std::size_t k = 0; k < set.truth.size(); ++k) {
    const double err_a = AngleDifferenceRad(a.transfers[k].orientation_offset_rad,
                                            set.truth[k].orientation_offset_rad);
    const double err_b = AngleDifferenceRad(b.transfers[k].orientation_offset_rad,
                                            set.truth[k].orientation_offset_rad);
    std::printf("transfer %zu: error %.3f mgon (sigma %.3f) with the settle "
                "model, %.3f (sigma %.3f) without\n",
                k, RadToMgon(err_a), RadToMgon(a.transfers[k].sigma_rad),
                RadToMgon(err_b), RadToMgon(b.transfers[k].sigma_rad));
    EXPECT_LT(std::abs(err_a), 4.0 * a.transfers[k].sigma_rad);
    // The ride no longer carries ~17 s of settle: sigma 1.43 -> ~1.2 mgon.
    EXPECT_LT(a.transfers[k].sigma_rad, 0.92 * b.transfers[k].sigma_rad);
  }
}

TEST(SettleModel, RestCheckRunsOnTheModel) {
  // The batch's rests after ApplySettles pass the 1 s chunk test with
  // the model's rate taken out; the same extended rests without the
  // model's rate (theta 0) still turn and are rejected.
  SettleSet set = MakeSettleSet(6003);
  const BatchResult a = RunBatch(set.c, BatchOptions());
  ASSERT_EQ(a.settles.size(), 2u);
  CampaignData used = set.c;
  ApplySettles(a.settles, &used);
  const MotionDetectionOptions motion =
      MotionOptionsForImu(MotionDetectionOptions(), set.s.imu.model);
  EXPECT_TRUE(CheckRests(used.sets[0], motion, RestCheckOptions()).empty());
  for (StaticPeriod& q : used.sets[0].static_periods)
    q.settle_theta_b_rad.setZero();
  EXPECT_EQ(CheckRests(used.sets[0], motion, RestCheckOptions()).size(), 2u);
}

TEST(SettleModel, CleanRestsHaveNoSettle) {
  const Scenario s = test::ExampleScenario("vertical_shaft.yaml");
  SimulationResult r = test::SimulateInMemory(s, 2, 7001);
  CampaignData c = test::SimulationToCampaign(s, &r);
  const MotionDetectionOptions motion =
      MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
  for (SetData& d : c.sets) {
    d.static_periods = DetectStaticPeriods(d.samples, d.rate_hz, motion);
    ASSERT_EQ(d.static_periods.size(), 3u);
    for (const StaticPeriod& q : d.static_periods) {
      EXPECT_EQ(q.settle_tau_s, 0.0);
      EXPECT_FALSE(q.settle_modelled);
    }
  }
}

// The settle model's sigma on data from another generator than the
// simulator the model was built against: the batch tests' synthetic shaft
// (tests/estimator/batch_synthetic.h: exact body increments of an attitude
// history, 100 Hz, a cosine-blended ride that turns 200 gon and tilts)
// with a settle after each ride whose time constant differs from run to
// run (1.5 to 3 s) and from the simulator's 2 s, and whose ride ends in a
// stop of its roll rate. Rests detected as in azt process (a reading in
// the fitted decay tied to its rest); hardly a run may lose a rest to a
// split (MotionDetection.FalseAlarmSplitsOfARestAreMended), every other
// run must give both transfers, nearly every settle must be modelled, the
// transfers' spread must match their sigma and the estimated tau's errors
// their sigma_tau.
// AZT_SETTLE_MC_RUNS for the big count (docs/rests.md).
TEST(SettleModelLong, HonestOnAnIndependentGenerator) {
  const char* env = std::getenv("AZT_SETTLE_MC_RUNS");
  const int runs = env != nullptr && std::atoi(env) > 0 ? std::atoi(env) : 40;
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> amplitude(0.5, 1.5), tau(1.5, 3.0);
  std::bernoulli_distribution sign(0.5);
  std::vector<double> err, sig, tau_z;
  int settles = 0, split_runs = 0;
  for (int run = 0; run < runs; ++run) {
    test::SyntheticConfig c;
    c.back_to_top = true;
    c.seed = 500 + run;
    for (int k = 0; k < 2; ++k) {
      c.settle_deg[k] = (sign(rng) ? 1.0 : -1.0) * amplitude(rng);
      c.settle_tau_s[k] = tau(rng);
    }
    CampaignData cd = test::MakeSyntheticCampaign(c);
    const MotionDetectionOptions motion =
        MotionOptionsForImu(MotionDetectionOptions(), cd.imu);
    bool split = false;
    for (SetData& d : cd.sets) {
      std::vector<StaticPeriod> steady;
      d.static_periods =
          DetectStaticPeriods(d.samples, d.rate_hz, motion, &steady);
      if (d.static_periods.size() != 3u) {
        // A rest split by a false alarm that was not mended: counted, and
        // bounded below.
        std::printf("run %d: %zu rests detected, 3 simulated\n", run,
                    d.static_periods.size());
        split = true;
        break;
      }
      for (AcObservation& a : d.ac) {
        a.period = -1;
        for (std::size_t p = 0; p < steady.size(); ++p) {
          if (a.time_s >= steady[p].t0_s && a.time_s <= steady[p].t1_s)
            a.period = static_cast<int>(p);
        }
      }
    }
    if (split) {
      ++split_runs;
      continue;
    }
    const BatchResult r = RunBatch(cd, BatchOptions());
    ASSERT_EQ(r.transfers.size(), 2u) << "run " << run;
    const double truth[2] = {GonToRad(c.o_bottom_gon - c.o_top_gon),
                             GonToRad(c.o_top_gon - c.o_bottom_gon)};
    for (int k = 0; k < 2; ++k) {
      err.push_back(RadToMgon(AngleDifferenceRad(
          r.transfers[k].orientation_offset_rad, truth[k])));
      sig.push_back(RadToMgon(r.transfers[k].sigma_rad));
    }
    for (const RestSettle& s : r.settles) {
      ++settles;
      const double tau_true = c.settle_tau_s[s.period - 1];
      tau_z.push_back((s.tau_s - tau_true) / s.tau_sigma_s);
    }
  }
  // Hardly a rest split (2000 runs: 1, 8 before the mend's fix), and nearly
  // every settle modelled (2000 runs: 3962 of 3998; where the fit fails
  // the ride carries the settle, honestly).
  EXPECT_LE(split_runs, 1 + runs / 100);
  EXPECT_GE(settles, 0.95 * 2 * (runs - split_runs));
  const int n = static_cast<int>(err.size());
  double mean = 0.0, sd = 0.0, pred = 0.0, z2 = 0.0;
  for (double e : err) mean += e / n;
  for (double e : err) sd += (e - mean) * (e - mean) / (n - 1);
  sd = std::sqrt(sd);
  for (double s : sig) pred += s / n;
  for (double z : tau_z) z2 += z * z / static_cast<double>(tau_z.size());
  std::printf("independent generator, %d runs (%d with a rest split): %d "
              "transfers, mean %.3f SD %.3f mgon, mean sigma %.3f (SD/sigma "
              "%.3f); %zu settles, mean ((tau - true) / sigma_tau)^2 %.3f\n",
              runs, split_runs, n, mean, sd, pred, sd / pred, tau_z.size(),
              z2);
  EXPECT_LT(std::abs(mean), 4.0 * sd / std::sqrt(n));
  // The sample SD's relative SD is 1 / sqrt(2 (n - 1)); 3.3 of those.
  const double band = 3.3 / std::sqrt(2.0 * (n - 1));
  EXPECT_NEAR(sd / pred, 1.0, band);
  // The mean of m squared z-scores: 1 +- 3.3 sqrt(2 / m).
  EXPECT_NEAR(z2, 1.0, 3.3 * std::sqrt(2.0 / tau_z.size()));
}

}  // namespace
}  // namespace batch
}  // namespace azt
