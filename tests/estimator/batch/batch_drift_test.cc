// Gauss-Markov bias drift and platform positions of the batch adjustment
// (issue 5): the new cost functions against numeric differentiation, the
// discrete Gauss-Markov step, the segment spacing rule, and the positions
// and navigation-frame rates of platform_track.h against closed forms.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "estimator/batch/factors/bias_drift_factor.h"
#include "estimator/batch/platform_track.h"
#include "estimator/batch/problem.h"
#include "io/errors.h"
#include "models/angle.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "tests/test_util.h"

namespace azt {
namespace batch {
namespace {

// Linear residuals: autodiff and central differences agree to round-off.
constexpr double kJacobianRelTol = 1e-8;
// Closed forms of the track evaluated in double precision.
constexpr double kRateTolRadPerS = 1e-18;

void ExpectGradientsOk(const ceres::CostFunction* f,
                       std::vector<std::vector<double>> params) {
  ceres::NumericDiffOptions nd;
  const std::vector<const ceres::Manifold*> euclidean(params.size(), nullptr);
  ceres::GradientChecker checker(f, &euclidean, nd);
  std::vector<double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(ptrs.data(), kJacobianRelTol, &results))
      << results.error_log;
}

TEST(BiasDrift, DiscreteGaussMarkovIsStationaryAndExact) {
  const double sigma = 2.6e-6, tau = 300.0;
  for (double dt : {0.0, 1e-3, 4.3, 300.0, 1e4}) {
    const GaussMarkovStep s = DiscreteGaussMarkov(sigma, tau, dt);
    EXPECT_DOUBLE_EQ(s.phi, std::exp(-dt / tau));
    // Stationarity: phi^2 sigma^2 + sigma_d^2 = sigma^2.
    EXPECT_NEAR(s.phi * s.phi * sigma * sigma + s.sigma_rad_s * s.sigma_rad_s,
                sigma * sigma, 1e-15 * sigma * sigma);
  }
  // Two half steps compose to one step (the process is Markov).
  const GaussMarkovStep a = DiscreteGaussMarkov(sigma, tau, 2.0);
  const GaussMarkovStep b = DiscreteGaussMarkov(sigma, tau, 4.0);
  EXPECT_NEAR(a.phi * a.phi, b.phi, 1e-15);
  EXPECT_NEAR(a.phi * a.phi * a.sigma_rad_s * a.sigma_rad_s +
                  a.sigma_rad_s * a.sigma_rad_s,
              b.sigma_rad_s * b.sigma_rad_s, 1e-25);
  // Small dt: the random-walk limit sigma_d^2 = 2 sigma^2 dt / tau, to
  // first order (the next term is relatively -dt / tau = -3.3e-9).
  const GaussMarkovStep c = DiscreteGaussMarkov(sigma, tau, 1e-6);
  EXPECT_NEAR(c.sigma_rad_s * c.sigma_rad_s, 2 * sigma * sigma * 1e-6 / tau,
              1e-8 * sigma * sigma * 1e-6 / tau);
}

TEST(BiasDrift, GaussMarkovFactorValueAndGradient) {
  const GaussMarkovStep step = DiscreteGaussMarkov(2.6e-6, 300.0, 4.0);
  std::unique_ptr<ceres::CostFunction> f(GaussMarkovBiasFactor::Create(step));
  std::vector<std::vector<double>> p = {
      {1.1e-5, -2e-6, 3e-6}, {1.3e-5, -1e-6, 2e-6}, {1e-5, 4e-6, -5e-6}};
  const double* ptr[] = {p[0].data(), p[1].data(), p[2].data()};
  double r[3];
  ASSERT_TRUE(f->Evaluate(ptr, r, nullptr));
  for (int i = 0; i < 3; ++i) {
    const double expected =
        ((p[1][i] - p[2][i]) - step.phi * (p[0][i] - p[2][i])) /
        step.sigma_rad_s;
    EXPECT_NEAR(r[i], expected, 1e-12 * std::abs(expected) + 1e-15);
  }
  ExpectGradientsOk(f.get(), p);

  std::unique_ptr<ceres::CostFunction> g(GaussMarkovStartFactor::Create(2.6e-6));
  std::vector<std::vector<double>> q = {{1.1e-5, -2e-6, 3e-6},
                                        {1e-5, 4e-6, -5e-6}};
  const double* qptr[] = {q[0].data(), q[1].data()};
  ASSERT_TRUE(g->Evaluate(qptr, r, nullptr));
  EXPECT_NEAR(r[1], (-2e-6 - 4e-6) / 2.6e-6, 1e-12);
  ExpectGradientsOk(g.get(), q);
}

TEST(BiasDrift, SegmentSpacingAndModeSelection) {
  ImuErrorModel imu;
  imu.arw_deg_per_h_per_sqrt_hz = 0.55;
  imu.bias_instability_deg_per_h = 0.5;
  imu.bias_correlation_time_s = 300.0;
  BatchOptions opt;
  // N sqrt(0.06 tau) / sigma_GM = 2.666e-6 * 4.243 / 2.611e-6 = 4.33 s.
  const double sigma_gm = GaussMarkovSigmaPerBiasInstability() *
                          DegPerHToRadPerS(imu.bias_instability_deg_per_h);
  EXPECT_NEAR(sigma_gm, 2.611e-6, 1e-9);
  EXPECT_NEAR(BiasDriftSegmentS(imu, opt), 4.33, 0.01);
  // KVH 1750 (BI 0.025 deg/h, tau 1000 s): capped at 10 s.
  imu.bias_instability_deg_per_h = 0.025;
  imu.bias_correlation_time_s = 1000.0;
  EXPECT_EQ(BiasDriftSegmentS(imu, opt), 10.0);
  // Short tau: tau / 30, at least 1 s.
  imu.bias_correlation_time_s = 15.0;
  EXPECT_EQ(BiasDriftSegmentS(imu, opt), 1.0);
  opt.bias_drift_spacing_s = 2.5;
  EXPECT_EQ(BiasDriftSegmentS(imu, opt), 2.5);

  CampaignData c;
  c.name = "drift.yaml";
  c.imu = imu;
  EXPECT_TRUE(UsesBiasDrift(c, BatchOptions()));  // auto, the model has tau
  opt.bias_drift = BiasDrift::kConstant;
  EXPECT_FALSE(UsesBiasDrift(c, opt));
  c.imu.bias_correlation_time_s = 0.0;  // flicker model: constant
  EXPECT_FALSE(UsesBiasDrift(c, BatchOptions()));
  opt.bias_drift = BiasDrift::kGaussMarkov;
  EXPECT_THROW(UsesBiasDrift(c, opt), InputError);

  BiasDrift b = BiasDrift::kAuto;
  EXPECT_TRUE(ParseBiasDrift("gauss_markov", &b));
  EXPECT_EQ(b, BiasDrift::kGaussMarkov);
  EXPECT_STREQ(BiasDriftName(b), "gauss_markov");
  EXPECT_TRUE(ParseBiasDrift("constant", &b));
  EXPECT_EQ(b, BiasDrift::kConstant);
  EXPECT_FALSE(ParseBiasDrift("Gauss", &b));
}

// A set with static periods [0, 90], [190, 280], [380, 470] (the times are
// all the track needs) and readings of the given stations in periods 0, 2.
SetData ThreeRests(const std::string& first, const std::string& last) {
  SetData s;
  s.name = "set01";
  const double t[3][2] = {{0, 90}, {190, 280}, {380, 470}};
  for (const auto& iv : t) {
    StaticPeriod p;
    p.t0_s = iv[0];
    p.t1_s = iv[1];
    s.static_periods.push_back(p);
  }
  AcObservation a;
  a.station = first;
  a.period = 0;
  s.ac.push_back(a);
  a.station = last;
  a.period = 2;
  s.ac.push_back(a);
  return s;
}

TEST(PlatformTrack, PositionsFromStationsAndInterpolation) {
  CampaignData c;
  c.site = {DegToRad(47.0), DegToRad(8.5), 500.0};
  StationPrior a, b;
  a.name = "PORTAL";  // no position: at the site
  b.name = "INSIDE";
  const GeodeticPosition inside =
      LocalEnuToGeodetic(c.site, Eigen::Vector3d(-500, 0, 2));
  c.station_positions["INSIDE"] = inside;
  c.stations = {a, b};
  const SetData s = ThreeRests("PORTAL", "INSIDE");
  const auto pos = StaticPeriodPositions(c, s);
  ASSERT_EQ(pos.size(), 3u);
  EXPECT_EQ(pos[0].latitude_rad, c.site.latitude_rad);
  EXPECT_EQ(pos[2].longitude_rad, inside.longitude_rad);
  // Period 1 has no readings: halfway in time between periods 0 and 2.
  EXPECT_NEAR(pos[1].longitude_rad,
              0.5 * (c.site.longitude_rad + inside.longitude_rad), 1e-15);
  EXPECT_NEAR(pos[1].height_m, 0.5 * (500.0 + inside.height_m), 1e-9);

  // Without any station position: everything at the site, nothing moves.
  CampaignData fixed = c;
  fixed.station_positions.clear();
  const auto at_site = StaticPeriodPositions(fixed, s);
  const PlatformTrack still(s, at_site);
  EXPECT_FALSE(still.moves());
  const Eigen::Vector3d w = still.MeanOmegaInNed(100.0, 150.0);
  EXPECT_NEAR((w - EarthRateNed(c.site.latitude_rad)).norm(), 0.0,
              kRateTolRadPerS);

  // Explicit positions override; the wrong count is an input error.
  SetData given = s;
  given.static_positions = {c.site, c.site};
  EXPECT_THROW(StaticPeriodPositions(c, given), InputError);
  given.static_positions.push_back(inside);
  EXPECT_EQ(StaticPeriodPositions(c, given)[1].latitude_rad,
            c.site.latitude_rad);
}

TEST(PlatformTrack, RideIntegratesToTheMeridianConvergence) {
  CampaignData c;
  c.site = {DegToRad(47.0), DegToRad(8.5), 500.0};
  StationPrior a, b;
  a.name = "PORTAL";
  b.name = "INSIDE";
  const GeodeticPosition inside =
      LocalEnuToGeodetic(c.site, Eigen::Vector3d(-500, 0, 0));
  c.station_positions["INSIDE"] = inside;
  c.stations = {a, b};
  const SetData s = ThreeRests("PORTAL", "INSIDE");
  // PORTAL, (interpolated), INSIDE: rides 90 -> 190 and 280 -> 380 s.
  const PlatformTrack track(s, StaticPeriodPositions(c, s));
  EXPECT_TRUE(track.moves());
  // Integral over both rides (0 .. 470 s, in pieces that straddle the
  // ride ends as knot intervals do): omega_en integrates to
  // (dlambda cos phi, -dphi, -dlambda sin phi).
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  const double dt = 0.7;
  for (double t = 0.0; t < 470.0; t += dt) {
    const double t1 = std::min(470.0, t + dt);
    integral += (track.MeanOmegaInNed(t, t1) -
                 EarthRateNed(track.At(0.5 * (t + t1)).latitude_rad)) *
                (t1 - t);
  }
  const double dlambda = inside.longitude_rad - c.site.longitude_rad;
  const double dphi = inside.latitude_rad - c.site.latitude_rad;
  const double phi = 0.5 * (inside.latitude_rad + c.site.latitude_rad);
  // 500 m west at 47 deg: -dlambda sin(phi) = +8.39e-5 rad = 5.34 mgon.
  EXPECT_NEAR(RadToMgon(-dlambda * std::sin(phi)), 5.34, 0.01);
  EXPECT_NEAR(integral.z(), -dlambda * std::sin(phi), 1e-12);
  EXPECT_NEAR(integral.x(), dlambda * std::cos(phi), 1e-12);
  EXPECT_NEAR(integral.y(), -dphi, 1e-12);
  // At rest: earth rate at the rest's own latitude, no transport rate.
  const Eigen::Vector3d w = track.MeanOmegaInNed(400.0, 401.0);
  EXPECT_NEAR((w - EarthRateNed(track.StaticPosition(2).latitude_rad)).norm(),
              0.0, kRateTolRadPerS);
  // Mid-ride position: halfway.
  EXPECT_NEAR(track.At(140.0).longitude_rad,
              c.site.longitude_rad + 0.25 * dlambda, 1e-15);
}

TEST(PlatformTrack, LocalEnuToGeodeticMatchesTheRadii) {
  const GeodeticPosition site{DegToRad(47.0), DegToRad(8.5), 500.0};
  const GeodeticPosition e =
      LocalEnuToGeodetic(site, Eigen::Vector3d(100.0, 0, 0));
  const GeodeticPosition n =
      LocalEnuToGeodetic(site, Eigen::Vector3d(0, 100.0, 0));
  const GeodeticPosition u = LocalEnuToGeodetic(site, Eigen::Vector3d(0, 0, 7));
  // 100 m along the radii of curvature; the tangent plane departs from the
  // ellipsoid by d^2 / 2R = 0.8 mm at 100 m, i.e. 1e-5 relative here.
  EXPECT_NEAR((e.longitude_rad - site.longitude_rad) *
                  (PrimeVerticalRadiusM(site.latitude_rad) + 500.0) *
                  std::cos(site.latitude_rad),
              100.0, 1e-3);
  EXPECT_NEAR((n.latitude_rad - site.latitude_rad) *
                  (MeridianRadiusM(site.latitude_rad) + 500.0),
              100.0, 1e-3);
  EXPECT_NEAR(u.height_m, 507.0, 1e-6);
  EXPECT_NEAR(u.latitude_rad, site.latitude_rad, 1e-15);
  const GeodeticPosition z = LocalEnuToGeodetic(site, Eigen::Vector3d::Zero());
  EXPECT_EQ(z.latitude_rad, site.latitude_rad);
}

}  // namespace
}  // namespace batch
}  // namespace azt
