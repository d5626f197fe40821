#include "estimator/preprocess.h"

#include <cmath>

#include <gtest/gtest.h>

#include "models/angle.h"

namespace azt {
namespace {

std::vector<ImuSample> Ramp(int n, double rate_hz) {
  std::vector<ImuSample> s(n);
  for (int k = 0; k < n; ++k) {
    s[k].time_s = k / rate_hz;
    s[k].omega_ib_c_rad_s = Eigen::Vector3d(1e-3 * k / rate_hz, 0.01, -0.02);
    s[k].f_ib_c_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.8);
  }
  return s;
}

TEST(Preprocess, SpikesAreFlaggedCountedAndInterpolated) {
  std::vector<ImuSample> s = Ramp(1000, 250.0);
  const std::vector<ImuSample> clean = s;
  s[100].omega_ib_c_rad_s.y() += 5.0;     // single spike
  s[500].omega_ib_c_rad_s.z() -= 3.0;     // two-sample burst
  s[501].omega_ib_c_rad_s.z() -= 3.0;
  s[999].omega_ib_c_rad_s.x() = NAN;      // bad last sample
  PreprocessOptions opt;
  const PreprocessReport r = Preprocess(opt, 250.0, &s);
  EXPECT_EQ(r.outliers, 4u);
  EXPECT_TRUE(r.filter.empty());
  for (int k : {100, 500, 501}) {
    // A linear signal is restored exactly by linear interpolation.
    EXPECT_NEAR((s[k].omega_ib_c_rad_s - clean[k].omega_ib_c_rad_s).norm(),
                0.0, 1e-15);
  }
  EXPECT_TRUE(s[999].omega_ib_c_rad_s.allFinite());
}

TEST(Preprocess, NoThresholdNoChange) {
  std::vector<ImuSample> s = Ramp(100, 250.0);
  s[50].omega_ib_c_rad_s.x() += 10.0;
  PreprocessOptions opt;
  opt.max_rate_step_rad_s = 0.0;
  EXPECT_EQ(Preprocess(opt, 250.0, &s).outliers, 0u);
  EXPECT_GT(s[50].omega_ib_c_rad_s.x(), 9.0);
}

TEST(Preprocess, ButterworthPassesDcKeepsIntegralAndIsZeroPhase) {
  const double fs = 250.0, fc = 10.0;
  // Constant: unchanged (steady-state start, DC gain 1).
  std::vector<double> c(500, 0.7);
  for (double v : ZeroPhaseButterworth2(c, fc, fs)) EXPECT_NEAR(v, 0.7, 1e-12);
  // Sine at the corner: -6 dB forward-backward (|H|^2 = 1/2); far above
  // the corner (60 Hz): |H|^2 = 1 / (1 + (f/fc)^4) per pass in analog
  // terms, strongly attenuated.
  auto amplitude = [&](double f) {
    std::vector<double> x(5000);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sin(2 * kPi * f * k / fs);
    const std::vector<double> y = ZeroPhaseButterworth2(x, fc, fs);
    double m = 0.0;
    for (std::size_t k = 1000; k < 4000; ++k) m = std::max(m, std::abs(y[k]));
    return m;
  };
  EXPECT_NEAR(amplitude(fc), 0.5, 0.01);
  EXPECT_LT(amplitude(60.0), 0.01);
  // Zero phase: a symmetric pulse keeps its centroid (a one-way filter
  // would delay it by its group delay, ~ 2.3 samples here); its integral
  // (a heading change, for a rate) is kept.
  std::vector<double> p(1001, 0.0);
  for (int k = 480; k <= 520; ++k) p[k] = 1.0;
  const std::vector<double> q = ZeroPhaseButterworth2(p, fc, fs);
  double sp = 0.0, sq = 0.0, mq = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    sp += p[k];
    sq += q[k];
    mq += q[k] * static_cast<double>(k);
  }
  EXPECT_NEAR(mq / sq, 500.0, 1e-6);
  EXPECT_NEAR(sq, sp, 1e-6 * sp);
}

TEST(Preprocess, FilterIsReported) {
  std::vector<ImuSample> s = Ramp(300, 250.0);
  PreprocessOptions opt;
  opt.lowpass_corner_hz = 20.0;
  const PreprocessReport r = Preprocess(opt, 250.0, &s);
  EXPECT_NE(r.filter.find("Butterworth"), std::string::npos);
  EXPECT_NE(r.filter.find("20 Hz"), std::string::npos);
}

}  // namespace
}  // namespace azt
