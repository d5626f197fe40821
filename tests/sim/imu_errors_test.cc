#include "sim/imu_errors.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "models/angle.h"
#include "models/imu_noise.h"
#include "sim/scenario.h"

namespace azt {
namespace {

// An IMU with every term present and every switch off; tests switch on
// what they look at.
ScenarioImu AllTermsImu() {
  ScenarioImu imu;
  imu.model.arw_deg_per_h_per_sqrt_hz = 0.55;
  imu.model.bias_instability_deg_per_h = 0.025;
  imu.model.bias_correlation_time_s = 1000.0;
  imu.model.bias_offset_deg_per_h = 2.0;
  imu.model.accel_noise_mg_per_sqrt_hz = 0.12;
  imu.model.accel_bias_mg = 0.05;
  imu.model.gyro_scale_ppm = 100.0;
  imu.gyro_misalignment_mrad = 0.5;
  imu.vibration.gyro_deg_per_h_per_sqrt_hz = 20.0;
  imu.vibration.accel_mg_per_sqrt_hz = 1.0;
  imu.vibration.band_low_hz = 5.0;
  imu.vibration.band_high_hz = 50.0;
  imu.errors =
      ImuErrorSwitches{false, false, false, false, false, false, false, false};
  return imu;
}

// Gyro errors (output - truth) of n samples at rest, per axis.
std::array<std::vector<double>, 3> GyroErrors3(const ScenarioImu& imu,
                                               double rate_hz, std::size_t n,
                                               std::uint64_t seed = 5,
                                               bool moving = false) {
  ImuErrorGenerator gen(imu, rate_hz, seed, 0, true);
  std::array<std::vector<double>, 3> out;
  for (auto& v : out) v.resize(n);
  const Eigen::Vector3d w0 = Eigen::Vector3d::Zero(), f0(0, 0, 9.8);
  Eigen::Vector3d w, f;
  for (std::size_t k = 0; k < n; ++k) {
    gen.Apply(w0, f0, moving, &w, &f);
    for (int a = 0; a < 3; ++a) out[a][k] = w[a];
  }
  return out;
}
std::vector<double> GyroErrors(const ScenarioImu& imu, double rate_hz,
                               std::size_t n, int axis, std::uint64_t seed = 5,
                               bool moving = false) {
  return GyroErrors3(imu, rate_hz, n, seed, moving)[axis];
}

double Mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}
double StdDev(const std::vector<double>& x) {
  const double m = Mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

// Overlapping Allan deviation of rate samples at tau = m / rate (IEEE 952),
// from the cumulative sum (a test oracle, independent of estimator/).
double OverlappingAdev(const std::vector<double>& rate, double rate_hz,
                       std::size_t m) {
  std::vector<double> theta(rate.size() + 1, 0.0);
  for (std::size_t k = 0; k < rate.size(); ++k)
    theta[k + 1] = theta[k] + rate[k];
  const double tau = static_cast<double>(m) / rate_hz;
  double s = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k + 2 * m < theta.size(); ++k, ++count) {
    const double d =
        (theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k]) / rate_hz;
    s += d * d;
  }
  return std::sqrt(s / (2.0 * tau * tau * static_cast<double>(count)));
}

TEST(NormalRng, SameSeedSameStreamAndMoments) {
  NormalRng a(42, 0, 1, 2, 3), b(42, 0, 1, 2, 3), c(42, 0, 1, 2, 4);
  std::vector<double> x;
  bool differs = false;
  for (int k = 0; k < 200000; ++k) {
    const double va = a.Normal();
    EXPECT_EQ(va, b.Normal());
    differs |= va != c.Normal();
    x.push_back(va);
  }
  EXPECT_TRUE(differs);
  // Sampling error of the mean 1/sqrt(N) = 0.0022, of the sd 0.0016: 4 sigma.
  EXPECT_NEAR(Mean(x), 0.0, 0.009);
  EXPECT_NEAR(StdDev(x), 1.0, 0.0064);
}

TEST(ImuErrors, WhiteNoisePerSampleSigmaAndAllanAtOneSecond) {
  ScenarioImu imu = AllTermsImu();
  imu.errors.white = true;
  const double rate_hz = 250.0;
  const std::size_t n = 250 * 2000;  // 2000 s
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, rate_hz);
  const auto errors = GyroErrors3(imu, rate_hz, n);
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double>& e = errors[axis];
    // Relative sampling error of an sd: 1/sqrt(2N) = 0.1 %; 4 sigma.
    EXPECT_NEAR(StdDev(e) / sigma, 1.0, 4.0 / std::sqrt(2.0 * n)) << axis;
    // Allan deviation at tau = 1 s equals ARW (paper eq. 3, IEEE 952);
    // about 2000 one-second clusters: relative sd ~ 1/sqrt(2000) = 2.2 %.
    const double adev = OverlappingAdev(e, rate_hz, 250);
    EXPECT_NEAR(RadPerSToDegPerH(adev) / 0.55, 1.0, 0.07) << axis;
  }
  // Axes are independent.
  const std::vector<double>& x = errors[0];
  const std::vector<double>& y = errors[1];
  double sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) sxy += x[k] * y[k];
  EXPECT_LT(std::fabs(sxy / (n * sigma * sigma)), 4.0 / std::sqrt(double(n)));
}

TEST(ImuErrors, GaussMarkovStationarySigmaCorrelationAndAllanPeak) {
  ScenarioImu imu = AllTermsImu();
  imu.errors.bias_instability = true;
  imu.model.bias_correlation_time_s = 10.0;
  const double rate_hz = 10.0;    // tau_c = 10 s = 100 samples
  const std::size_t n = 2000000;  // 2e5 s = 2e4 correlation times
  const std::vector<double> e = GyroErrors(imu, rate_hz, n, 2);
  const double sigma_gm = DegPerHToRadPerS(0.025) * kFlickerAllanFloorFactor /
                          kGaussMarkovAllanPeakFactor;
  EXPECT_NEAR(GaussMarkovSigmaPerBi(), 1.0769, 1e-4);
  // ~T / (2 tau_c) = 1e4 independent samples: sd of the sd ~ 0.7 %.
  EXPECT_NEAR(StdDev(e) / sigma_gm, 1.0, 0.04);
  // Lag-1 and lag-tau_c autocorrelation: exp(-dt/tau_c) = exp(-0.01),
  // exp(-1); sampling sd of r at lag 100 ~ sqrt(2 tau_c / T) = 1 %.
  const double m = Mean(e), var = StdDev(e) * StdDev(e);
  auto autocorr = [&](std::size_t lag) {
    double s = 0.0;
    for (std::size_t k = 0; k + lag < n; ++k)
      s += (e[k] - m) * (e[k + lag] - m);
    return s / (static_cast<double>(n - lag) * var);
  };
  EXPECT_NEAR(autocorr(1), std::exp(-0.01), 0.001);
  EXPECT_NEAR(autocorr(100), std::exp(-1.0), 0.03);
  // Its Allan deviation peaks at 0.6166 sigma_GM near 1.89 tau_c, i.e. at
  // the IEEE 952 floor 0.664 BI: the mapping sigma_GM = BI 0.664 / 0.6166.
  const double peak = OverlappingAdev(e, rate_hz, 189);
  EXPECT_NEAR(RadPerSToDegPerH(peak) / (0.664 * 0.025), 1.0, 0.05);
  std::printf(
      "Gauss-Markov: sd / sigma_GM = %.4f, adev(1.89 tau_c) / "
      "(0.664 BI) = %.4f\n",
      StdDev(e) / sigma_gm, RadPerSToDegPerH(peak) / (0.664 * 0.025));
  EXPECT_LT(OverlappingAdev(e, rate_hz, 50), peak);
  EXPECT_LT(OverlappingAdev(e, rate_hz, 1000), peak);
}

TEST(ImuErrors, FlickerAllanFloorIs0664Bi) {
  ScenarioImu imu = AllTermsImu();
  imu.errors.bias_instability = true;
  imu.model.bias_correlation_time_s = 0.0;  // flicker
  const double rate_hz = 10.0;
  const std::size_t n = 1000000;  // 1e5 s
  const double floor_rad_s = 0.664 * DegPerHToRadPerS(0.025);
  const auto errors = GyroErrors3(imu, rate_hz, n, 9);
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double>& e = errors[axis];
    // Flat within the 1/f range; tolerance from the few clusters (1e5 s /
    // 2 tau; flicker has fewer degrees of freedom than white noise) and
    // the 3-per-decade ripple (< 2 %); measured within 2 % (seed 9).
    for (std::size_t m : {100u, 1000u}) {  // tau = 10 s, 100 s
      const double adev = OverlappingAdev(e, rate_hz, m);
      EXPECT_NEAR(adev / floor_rad_s, 1.0, 0.10)
          << axis << " tau " << m / rate_hz;
      std::printf("flicker axis %d: adev(%g s) / (0.664 BI) = %.3f\n", axis,
                  m / rate_hz, adev / floor_rad_s);
    }
  }
}

TEST(ImuErrors, SwitchOnOffsetsUniformWithinBound) {
  ScenarioImu imu = AllTermsImu();
  imu.errors.bias_offset = true;
  const double bound_rad_s = DegPerHToRadPerS(2.0);
  std::vector<double> x;
  int bins[4] = {0, 0, 0, 0};
  for (int set = 0; set < 2000; ++set) {
    ImuErrorGenerator gen(imu, 250.0, 17, set, true);
    for (int axis = 0; axis < 3; ++axis) {
      const double b = gen.drawn().gyro_bias_offset_rad_s[axis];
      ASSERT_LE(std::fabs(b), bound_rad_s);
      x.push_back(b / bound_rad_s);
      ++bins[std::min(3, static_cast<int>((b / bound_rad_s + 1.0) * 2.0))];
    }
  }
  const double n = static_cast<double>(x.size());
  // U(-1, 1): mean 0 (sd 1/sqrt(3N)), variance 1/3, each quarter 25 %.
  EXPECT_NEAR(Mean(x), 0.0, 4.0 / std::sqrt(3.0 * n));
  EXPECT_NEAR(StdDev(x) * StdDev(x), 1.0 / 3.0, 0.02);
  for (int b : bins) EXPECT_NEAR(b / n, 0.25, 4.0 * std::sqrt(0.1875 / n));
  // A new switch-on per set, or one for all sets.
  ImuErrorGenerator a(imu, 250.0, 17, 0, false), b(imu, 250.0, 17, 5, false);
  EXPECT_EQ(a.drawn().gyro_bias_offset_rad_s, b.drawn().gyro_bias_offset_rad_s);
  ImuErrorGenerator c(imu, 250.0, 17, 5, true);
  EXPECT_NE(a.drawn().gyro_bias_offset_rad_s, c.drawn().gyro_bias_offset_rad_s);
}

TEST(ImuErrors, EachSwitchIsolatesItsError) {
  const double rate_hz = 250.0;
  const Eigen::Vector3d w_true(0.3, -0.2, 0.5), f_true(0.1, 0.2, 9.8);
  const int n = 2000;
  auto run = [&](const ImuErrorSwitches& on, std::vector<Eigen::Vector3d>* dw,
                 std::vector<Eigen::Vector3d>* df, DrawnImuErrors* drawn) {
    ScenarioImu imu = AllTermsImu();
    imu.errors = on;
    ImuErrorGenerator gen(imu, rate_hz, 23, 2, true);
    *drawn = gen.drawn();
    Eigen::Vector3d w, f;
    for (int k = 0; k < n; ++k) {
      gen.Apply(w_true, f_true, /*moving=*/true, &w, &f);
      dw->push_back(w - w_true);
      df->push_back(f - f_true);
    }
  };
  ImuErrorSwitches none{false, false, false, false, false, false, false, false};
  std::vector<Eigen::Vector3d> sum_w(n, Eigen::Vector3d::Zero()),
      sum_f(n, Eigen::Vector3d::Zero());
  bool* fields[8];
  for (int i = 0; i < 8; ++i) {
    ImuErrorSwitches on = none;
    fields[0] = &on.white;
    fields[1] = &on.bias_instability;
    fields[2] = &on.bias_offset;
    fields[3] = &on.scale;
    fields[4] = &on.misalignment;
    fields[5] = &on.vibration;
    fields[6] = &on.accel_noise;
    fields[7] = &on.accel_bias;
    *fields[i] = true;
    std::vector<Eigen::Vector3d> dw, df;
    DrawnImuErrors d;
    run(on, &dw, &df, &d);
    const bool gyro_term = i <= 5;
    const bool accel_term = i == 5 || i >= 6;
    double max_w = 0.0, max_f = 0.0;
    for (int k = 0; k < n; ++k) {
      max_w = std::max(max_w, dw[k].cwiseAbs().maxCoeff());
      max_f = std::max(max_f, df[k].cwiseAbs().maxCoeff());
      sum_w[k] += dw[k];
      sum_f[k] += df[k];
    }
    EXPECT_EQ(max_w > 0.0, gyro_term) << "switch " << i;
    EXPECT_EQ(max_f > 0.0, accel_term) << "switch " << i;
    // The deterministic terms are exactly what was drawn.
    if (i == 2) {
      // (w + b) - w: one rounding of |w| = 0.5 rad/s, 1 ulp = 1.1e-16.
      EXPECT_NEAR((dw[n - 1] - d.gyro_bias_offset_rad_s).norm(), 0.0, 3e-16);
      EXPECT_LE(d.gyro_bias_offset_rad_s.cwiseAbs().maxCoeff(),
                DegPerHToRadPerS(2.0));
    }
    if (i == 3) {
      EXPECT_NEAR((dw[0] - d.gyro_scale.cwiseProduct(w_true)).norm(), 0.0,
                  3e-16);
      EXPECT_GT(d.gyro_scale.cwiseAbs().maxCoeff(), 0.0);
    }
    if (i == 4) {
      EXPECT_NEAR((dw[0] - d.gyro_misalignment_rad * w_true).norm(), 0.0,
                  3e-16);
      EXPECT_EQ(d.gyro_misalignment_rad.diagonal(), Eigen::Vector3d::Zero());
    }
    if (i == 7) {
      // (f + b) - f: 1 ulp of 9.8 m/s^2 = 1.8e-15.
      EXPECT_NEAR((df[0] - d.accel_bias_m_s2).norm(), 0.0, 4e-15);
    }
  }
  // All on = the sum of the parts: every term has its own stream.
  ImuErrorSwitches all{true, true, true, true, true, true, true, true};
  std::vector<Eigen::Vector3d> dw, df;
  DrawnImuErrors d;
  run(all, &dw, &df, &d);
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR((dw[k] - sum_w[k]).norm(), 0.0, 1e-15) << k;
    EXPECT_NEAR((df[k] - sum_f[k]).norm(), 0.0, 1e-13) << k;
  }
  // Nothing on: the output is the truth, bit for bit.
  std::vector<Eigen::Vector3d> zw, zf;
  run(none, &zw, &zf, &d);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(zw[k], Eigen::Vector3d::Zero());
    EXPECT_EQ(zf[k], Eigen::Vector3d::Zero());
  }
}

TEST(ImuErrors, VibrationOnlyWhileMovingWithItsInBandLevel) {
  ScenarioImu imu = AllTermsImu();
  imu.errors.vibration = true;
  const double rate_hz = 250.0;
  const std::size_t n = 250 * 400;
  const std::vector<double> at_rest =
      GyroErrors(imu, rate_hz, 1000, 0, 5, false);
  for (double v : at_rest) EXPECT_EQ(v, 0.0);
  const std::vector<double> e = GyroErrors(imu, rate_hz, n, 0, 5, true);
  // Two-sided density A^2 (the ARW convention) over the Butterworth band:
  // variance = 2 A^2 * pi / (2 sqrt 2) * (f_high - f_low) for f_low << f_high
  // (noise bandwidth of |H|^2 = 1 / (1 + (f/fc)^4)); the bilinear transform
  // narrows it slightly near Nyquist, hence 8 %.
  const double a = ArwDegPerHPerSqrtHzToRadPerSqrtS(20.0);
  const double expected =
      std::sqrt(2.0 * a * a * kPi / (2.0 * std::sqrt(2.0)) * 45.0);
  EXPECT_NEAR(StdDev(e) / expected, 1.0, 0.08);
}

TEST(ImuErrors, SameSeedSameOutputDifferentSetDifferentNoise) {
  ScenarioImu imu = AllTermsImu();
  imu.errors = ImuErrorSwitches{};
  const std::vector<double> a = GyroErrors(imu, 250.0, 5000, 1, 77);
  const std::vector<double> b = GyroErrors(imu, 250.0, 5000, 1, 77);
  const std::vector<double> c = GyroErrors(imu, 250.0, 5000, 1, 78);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Instrument terms (scale, misalignment) are the same in every set.
  ImuErrorGenerator s0(imu, 250.0, 77, 0, true), s3(imu, 250.0, 77, 3, true);
  EXPECT_EQ(s0.drawn().gyro_scale, s3.drawn().gyro_scale);
  EXPECT_EQ(s0.drawn().gyro_misalignment_rad, s3.drawn().gyro_misalignment_rad);
  EXPECT_NE(s0.drawn().accel_bias_m_s2, s3.drawn().accel_bias_m_s2);
}

}  // namespace
}  // namespace azt
