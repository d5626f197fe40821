// The simulator as the oracle of the Euler baseline (estimator/): simulate
// from known truth, process, compare with truth.json's transfers. Also the
// paper's 1D-vs-3D contrast on the tilted turning table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "estimator/pipeline.h"
#include "estimator/set_data.h"
#include "models/angle.h"
#include "models/earth.h"
#include "models/rotation.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "sim/trajectory.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

using test::ExampleScenario;

// positions: the stations' rest positions go into the campaign, as
// `azt simulate` writes them into campaign.yaml (else a fixed site).
ProcessResult SimulateAndProcess(const Scenario& s, Method m, int sets,
                                 bool noise_free, bool positions = false,
                                 std::uint64_t seed = 0) {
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
  if (seed != 0) opt.seed = seed;
  SimulationResult r = Simulate(sc, opt);
  const std::vector<TrueTransfer> truth = r.transfers;
  ProcessOptions popt;
  popt.method = m;
  CampaignData c = test::SimulationToCampaign(sc, &r);
  if (positions) {
    for (const auto& [station, enu] : r.station_enu_m)
      c.station_positions[station] = LocalEnuToGeodetic(sc.site, enu);
  }
  ProcessResult pr = ProcessCampaignData(c, popt);
  EXPECT_TRUE(pr.AllSetsOk());
  EXPECT_EQ(pr.transfers.size(), truth.size());
  for (std::size_t k = 0; k < std::min(truth.size(), pr.transfers.size());
       ++k) {
    EXPECT_EQ(pr.transfers[k].from, truth[k].from);
    EXPECT_EQ(pr.transfers[k].to, truth[k].to);
    // Report the error against the truth in place of the estimate.
    pr.transfers[k].orientation_offset_rad =
        AngleDifferenceRad(pr.transfers[k].orientation_offset_rad,
                           truth[k].orientation_offset_rad);
  }
  return pr;
}

TEST(EulerOracle, TiltedTurningTable1dMissesByTheProjection3dDoesNot) {
  const Scenario s = ExampleScenario("turning_table_tilted.yaml");
  const ProcessResult p1 = SimulateAndProcess(s, Method::kEuler1d, 1, true);
  const ProcessResult p3 = SimulateAndProcess(s, Method::kEuler3d, 1, true);
  ASSERT_EQ(p1.transfers.size(), 1u);
  ASSERT_EQ(p3.transfers.size(), 1u);
  const double err1_gon = RadToGon(p1.transfers[0].orientation_offset_rad);
  const double err3_mgon = RadToMgon(p3.transfers[0].orientation_offset_rad);
  std::printf(
      "tilted turning table, noise free: euler1d error %.4f gon, "
      "euler3d error %.3f mgon\n",
      err1_gon, err3_mgon);
  // The heading change is 400 cos(6.5) cos(4.2) gon seen by the 1D z gyro;
  // the orientation offset errs by the same 3.64 gon (sign: offset = heading
  // change - Hz change). 16 mgon from the earth rate share (trajectory_test).
  EXPECT_NEAR(std::fabs(err1_gon), 3.64, 0.02);
  // 3D removes it: noise free, only the numerics of the Euler stepping
  // remain (measured 0.03 mgon; the paper's simulation: -40 mgon).
  EXPECT_LT(std::fabs(err3_mgon), 1.0);
}

// Paper 3.4: tilted (roll -6.5, pitch -4.2 deg) at rest for 250 s between
// level alignments. The tilted case z axis sees another share of the earth
// rate than the level one the alignment removed:
//   e_1D = -int (omega_z,tilted - omega_z,level) dt,
//   omega_z = -(C_n_b e_3) . omega_ie_n  (case z up),
// about +26 mgon at heading 157 deg over the 255 s between the alignments
// (paper: 27.8 mgon measured, 26.7 mgon simulated); 3D removes it.
TEST(EulerOracle, EarthRotationOnTheTiltedPlatform) {
  const Scenario s = ExampleScenario("earth_rotation.yaml");
  const ProcessResult p1 = SimulateAndProcess(s, Method::kEuler1d, 1, true);
  const ProcessResult p3 = SimulateAndProcess(s, Method::kEuler3d, 1, true);
  ASSERT_EQ(p1.transfers.size(), 1u);
  ASSERT_EQ(p3.transfers.size(), 1u);
  const Eigen::Vector3d omega_ie_n = EarthRateNed(s.site.latitude_rad);
  const Eigen::Vector3d z_b_tilted =
      EulerToRotation(DegToRad(-6.5), DegToRad(-4.2), DegToRad(157.0)).col(2);
  const double dz = -z_b_tilted.dot(omega_ie_n) -
                    kEarthRateRadPerS * std::sin(s.site.latitude_rad);
  // Tilted 250 s at rest plus half of each 5 s transition (first order).
  const double expected_mgon = RadToMgon(-dz * 255.0);
  const double err1_mgon = RadToMgon(p1.transfers[0].orientation_offset_rad);
  const double err3_mgon = RadToMgon(p3.transfers[0].orientation_offset_rad);
  std::printf(
      "earth rotation, noise free: euler1d error %.2f mgon (predicted "
      "%.2f), euler3d error %.3f mgon\n",
      err1_mgon, expected_mgon, err3_mgon);
  EXPECT_NEAR(expected_mgon, 26.0, 3.0);
  // Transitions are not exactly half-weighted: 2 x 2.5 s x |dz| ~ 0.5 mgon.
  EXPECT_NEAR(err1_mgon, expected_mgon, 2.0);
  EXPECT_LT(std::fabs(err3_mgon), 1.0);
}

TEST(EulerOracle, VerticalShaftTransfersWithinTheirSigma) {
  const Scenario s = ExampleScenario("vertical_shaft.yaml");
  const ProcessResult p = SimulateAndProcess(s, Method::kEuler3d, 10, false);
  ASSERT_EQ(p.transfers.size(), 20u);
  double sum = 0.0, sum2 = 0.0, sigma2 = 0.0;
  for (const TransferResult& t : p.transfers) {
    const double e = RadToMgon(t.orientation_offset_rad);
    sum += e;
    sum2 += e * e;
    sigma2 += RadToMgon(t.sigma_rad) * RadToMgon(t.sigma_rad);
  }
  const double n = static_cast<double>(p.transfers.size());
  const double rms = std::sqrt(sum2 / n), predicted = std::sqrt(sigma2 / n);
  std::printf(
      "vertical shaft, 10 sets, euler3d: mean error %.2f mgon, rms "
      "%.2f mgon, predicted sigma %.2f mgon (paper sim: 1.6 mgon)\n",
      sum / n, rms, predicted);
  // 20 transfers (pairwise correlated through the shared BOTTOM period):
  // rms within a factor 2 of the a priori sigma, no bias beyond 4
  // sigma/sqrt(n/2).
  EXPECT_LT(rms, 2.0 * predicted);
  EXPECT_GT(rms, 0.4 * predicted);
  EXPECT_LT(std::fabs(sum / n), 4.0 * predicted / std::sqrt(n / 2.0));
}

// Errors (mgon) and sigmas of a result from SimulateAndProcess, per
// direction "FROM->TO".
struct DirectionErrors {
  std::vector<double> error_mgon, sigma_mgon;
};
std::map<std::string, DirectionErrors> ByDirection(const ProcessResult& p) {
  std::map<std::string, DirectionErrors> out;
  for (const TransferResult& t : p.transfers) {
    DirectionErrors& d = out[t.from + "->" + t.to];
    d.error_mgon.push_back(RadToMgon(t.orientation_offset_rad));
    d.sigma_mgon.push_back(RadToMgon(t.sigma_rad));
  }
  return out;
}

// 500 m east-west at 47 deg latitude (tunnel_portal.yaml): the local north
// at INSIDE is turned against PORTAL's by the meridian convergence
// dlambda sin(phi) = 5.34 mgon. The Euler methods integrate in the local
// level frame of the platform's position (the batch's platform track), so
// with the stations' positions their transfers refer to each station's own
// north, as the simulator's truth and the batch's do. Noise free they are
// exact to the numerics; on a fixed site (no positions: the frame does not
// turn) they miss by the convergence, + out and - back.
TEST(EulerOracle, TunnelPortalTransfersInEachStationsOwnNorth) {
  const Scenario s = ExampleScenario("tunnel_portal.yaml");
  const double dlambda_rad =
      500.0 / (PrimeVerticalRadiusM(s.site.latitude_rad) *
               std::cos(s.site.latitude_rad));
  const double convergence_mgon =
      RadToMgon(dlambda_rad * std::sin(s.site.latitude_rad));
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    const auto with = ByDirection(SimulateAndProcess(s, m, 1, true, true));
    const auto without = ByDirection(SimulateAndProcess(s, m, 1, true, false));
    ASSERT_EQ(with.size(), 2u);
    ASSERT_EQ(without.size(), 2u);
    for (const auto& [dir, e] : with) {
      ASSERT_EQ(e.error_mgon.size(), 1u);
      const double fixed_site_mgon = without.at(dir).error_mgon[0];
      std::printf("tunnel portal, noise free, %s %s: error %.4f mgon with "
                  "positions, %.4f on a fixed site (convergence %.3f)\n",
                  MethodName(m), dir.c_str(), e.error_mgon[0],
                  fixed_site_mgon, convergence_mgon);
      EXPECT_LT(std::fabs(e.error_mgon[0]), 0.05) << dir;
      // INSIDE lies west: its north is turned by -convergence.
      const double sign = dir == "PORTAL->INSIDE" ? 1.0 : -1.0;
      EXPECT_NEAR(fixed_site_mgon, sign * convergence_mgon, 0.1) << dir;
    }
  }
}

// The same with noise, 6 sets (6 transfers per direction): the mean error
// of each direction within 3 sigma / sqrt(n) of zero (4.4 and 5.4 mgon;
// six sets cannot see the 5.3 mgon of convergence against the noise: the
// noise-free test above does, this one checks the noisy path).
TEST(EulerOracle, TunnelPortalNoBiasPerDirection) {
  const Scenario s = ExampleScenario("tunnel_portal.yaml");
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    const auto by_dir =
        ByDirection(SimulateAndProcess(s, m, 6, false, true, 11));
    ASSERT_EQ(by_dir.size(), 2u);
    for (const auto& [dir, e] : by_dir) {
      const double n = static_cast<double>(e.error_mgon.size());
      const double sigma = test::Rms(e.sigma_mgon);
      const double mean = test::Mean(e.error_mgon);
      std::printf("tunnel portal, 6 sets, %s %s: n %.0f, mean %.2f, SD "
                  "%.2f, sigma %.2f mgon\n",
                  MethodName(m), dir.c_str(), n, mean,
                  test::Sd(e.error_mgon), sigma);
      EXPECT_EQ(n, 6.0);
      EXPECT_LT(std::fabs(mean), 3.0 * sigma / std::sqrt(n)) << dir;
    }
  }
}

// The error of a 1D integration (paper 2.3.3 and 3.3.2, figure 10: the
// case z gyro sees the projection of the actual rotation on the tilted z
// axis) between two rests, from the scenario's true trajectory. The 1D
// heading rate is the body z rate less the alignment's (earth rate
// included), so with the z-y-x Euler rates (roll eta, pitch chi, yaw psi)
//   omega_ib_b,z = -sin(eta) chi_dot + cos(eta) cos(chi) psi_dot
//                  + (C_b_n omega_in_n)_z
// the error against the true heading change is
//   e_1D = int (cos(eta) cos(chi) - 1) psi_dot dt     (yaw on a tilt)
//        - int sin(eta) chi_dot dt                    (pitch under roll)
//        + int (w_z(t) - w_z(t_al)) dt                (earth rate, paper 3.4)
// with w_z = (C_b_n omega_in_n)_z - omega_in_n,D: the share of the
// navigation frame's rate the tilted z gyro sees beyond the frame's own
// down rate, which the 1D integration takes off (euler_integration.h). Midpoint quadrature at
// the log's rate over [t_a, t_b].
struct OneDError {
  double yaw_on_tilt_rad = 0.0, pitch_under_roll_rad = 0.0, earth_rad = 0.0;
  double Total() const {
    return yaw_on_tilt_rad + pitch_under_roll_rad + earth_rad;
  }
};
OneDError Predicted1dError(const Scenario& s, double t_align_s, double t_a_s,
                           double t_b_s) {
  const Trajectory traj(s);
  // What the z gyro sees of the navigation frame's rate, less the down
  // rate of the frame itself, which the 1D integration takes off
  // (euler_integration.h): zero on a level platform.
  const auto earth_z = [](const TrajectoryState& x) {
    const Eigen::Vector3d omega_in_n = x.omega_ie_n_rad_s + x.omega_en_n_rad_s;
    return (x.C_n_b.transpose() * omega_in_n).z() - omega_in_n.z();
  };
  const double w_z_al = earth_z(traj.At(t_align_s));
  const double h = 1.0 / s.rate_hz;
  OneDError e;
  for (double t = t_a_s + 0.5 * h; t < t_b_s; t += h) {
    const TrajectoryState x = traj.At(t);
    const double eta = x.attitude.roll_rad, chi = x.attitude.pitch_rad;
    e.yaw_on_tilt_rad +=
        (std::cos(eta) * std::cos(chi) - 1.0) * x.euler_rate_rad_s(2) * h;
    e.pitch_under_roll_rad += -std::sin(eta) * x.euler_rate_rad_s(1) * h;
    e.earth_rad += (earth_z(x) - w_z_al) * h;
  }
  return e;
}

// Every bundled scenario with one set, noise free: the 1D error of each
// transfer is the formula above, evaluated on the scenario's trajectory
// between the readings' mean epochs (the paper's figure 10 projection and
// its earth-rate effect: hand held, paper 3.2.2, a few degrees of roll
// and pitch wobble and a 180 deg turn; the tilted turning table, 3.3.2;
// the earth-rotation test, 3.4), and 3D has no error: its exact per-sample step leaves < 0.05
// mgon (an Euler step of the angles left 0.94 mgon on the hand-held
// wobble at 250 Hz, first order in the sample spacing). Level scenarios
// (trolley, tunnel portal, level turning table) predict and give ~0.
TEST(EulerOracleScenarios, OneDErrorIsTheTiltProjection) {
  for (const char* name :
       {"handheld.yaml", "trolley.yaml", "tunnel_portal.yaml",
        "turning_table_level.yaml", "turning_table_tilted.yaml",
        "earth_rotation.yaml"}) {
    const Scenario s = ExampleScenario(name);
    const ProcessResult p1 =
        SimulateAndProcess(s, Method::kEuler1d, 1, true, true);
    const ProcessResult p3 =
        SimulateAndProcess(s, Method::kEuler3d, 1, true, true);
    SimulationOptions opt;
    opt.write_files = false;
    opt.sets = 1;
    const SimulationResult truth = Simulate(s, opt);
    ASSERT_EQ(p1.transfers.size(), truth.transfers.size()) << name;
    ASSERT_EQ(p3.transfers.size(), truth.transfers.size()) << name;
    const auto mean_epoch = [&](int period_1based) {
      const ScenarioStaticPeriod& p = s.static_periods.at(period_1based - 1);
      double t = 0.0;
      for (const PlannedReading& r : p.readings) t += r.time_s;
      return t / static_cast<double>(p.readings.size());
    };
    const ScenarioStaticPeriod& al = s.static_periods.front();
    for (std::size_t k = 0; k < truth.transfers.size(); ++k) {
      const TrueTransfer& tt = truth.transfers[k];
      const OneDError e = Predicted1dError(s, 0.5 * (al.t0_s + al.t1_s),
                                           mean_epoch(tt.from_period),
                                           mean_epoch(tt.to_period));
      const double pred_mgon = RadToMgon(e.Total());
      const double err1_mgon =
          RadToMgon(p1.transfers[k].orientation_offset_rad);
      const double err3_mgon =
          RadToMgon(p3.transfers[k].orientation_offset_rad);
      std::printf(
          "%s %s->%s (rests %d->%d), noise free: euler1d error %.3f mgon, "
          "predicted %.3f (yaw on tilt %.3f, pitch under roll %.3f, earth "
          "rate %.3f); euler3d error %.4f mgon\n",
          name, tt.from.c_str(), tt.to.c_str(), tt.from_period, tt.to_period,
          err1_mgon, pred_mgon, RadToMgon(e.yaw_on_tilt_rad),
          RadToMgon(e.pitch_under_roll_rad), RadToMgon(e.earth_rad),
          err3_mgon);
      EXPECT_NEAR(err1_mgon, pred_mgon, 0.005 * std::fabs(pred_mgon) + 0.1)
          << name << " transfer " << k;
      EXPECT_LT(std::fabs(err3_mgon), 0.05) << name << " transfer " << k;
    }
  }
}

}  // namespace
}  // namespace azt
