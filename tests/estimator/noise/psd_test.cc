#include "estimator/noise/psd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "estimator/noise/allan.h"
#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/estimator/noise/noise_generators.h"

namespace azt {
namespace {

// Parseval holds per segment up to round-off.
constexpr double kParsevalRelTol = 1e-12;

TEST(Psd, ValidatesSegmentLength) {
  WelchOptions o;
  o.segment_length = 4;
  EXPECT_FALSE(o.Validate().empty());
  o.segment_length = 1000;
  EXPECT_TRUE(o.Validate().empty());
}

TEST(Psd, ParsevalPerSegment) {
  // One segment, mean kept: sum_k P_k df = sum_n (w_n x_n)^2 / U.
  for (int L : {1024, 1000}) {
    std::mt19937_64 rng(3);
    const double fs = 250.0;
    auto x = test::WhiteRateNoise(L, fs, 0.7, &rng);
    for (int n = 0; n < L; ++n) x[n] += DegPerHToRadPerS(5.0);  // a bias
    WelchOptions o;
    o.segment_length = L;
    o.remove_segment_mean = false;
    const PsdResult r = WelchPsd(x, fs, o);
    ASSERT_EQ(r.segments, 1);
    double lhs = 0.0;
    for (double p : r.psd_deg2_per_h2_per_hz[0]) lhs += p * fs / L;
    double rhs = 0.0, U = 0.0;
    for (int n = 0; n < L; ++n) {
      const double w = 0.5 * (1.0 - std::cos(2.0 * kPi * n / L));
      rhs += std::pow(w * RadPerSToDegPerH(x[n]), 2);
      U += w * w;
    }
    EXPECT_NEAR(lhs, rhs / U, kParsevalRelTol * rhs / U) << "L " << L;
  }
}

TEST(Psd, SegmentCountingAndStreaming) {
  std::vector<double> x(10000, 0.0);
  WelchOptions o;
  o.segment_length = 1024;
  const PsdResult r = WelchPsd(x, 100.0, o);
  // Segments start at 0, 512, ..., 17*512; 1024 + 17*512 = 9728 used.
  EXPECT_EQ(r.segments, 18);
  EXPECT_EQ(r.unused_samples, 272);
  EXPECT_EQ(r.frequency_hz.size(), 513u);
  EXPECT_DOUBLE_EQ(r.frequency_hz[512], 50.0);
}

// White noise of per-sample sigma at f_s has one-sided PSD 2 sigma^2 / f_s,
// and with sigma = ARW sqrt(f_s): PSD = 2 ARW^2, ARW = sqrt(PSD / 2), which
// is also the Allan deviation at 1 s.
TEST(Psd, WhiteNoiseLevelAndArwRelation) {
  const double fs = 250.0, arw = 0.55;
  std::mt19937_64 rng(4);
  const auto x = test::WhiteRateNoise(250 * 600, fs, arw, &rng);
  for (int L : {2048, 2000}) {  // radix-2 and Bluestein
    WelchOptions o;
    o.segment_length = L;
    const PsdResult r = WelchPsd(x, fs, o);
    // Band 1..120 Hz: ~1000 bins x 145 segments; Hann/50 % overlap leaves
    // ~1e5 effective dof: 1 % on the mean PSD is > 3 sigma.
    const double level = r.MeanPsdInBand(0, 1.0, 120.0);
    const double sigma_deg_per_h = arw * std::sqrt(fs);
    EXPECT_NEAR(level / (2.0 * sigma_deg_per_h * sigma_deg_per_h / fs), 1.0,
                0.01);
    EXPECT_NEAR(r.ArwFromBand(0, 1.0, 120.0) / arw, 1.0, 0.005);
  }
  // The Allan reading at 1 s over 600 s has edf ~900 (2.4 % sd): 3 sigma.
  const AllanAxisResult a = ComputeAllan(x, 1.0 / fs, AllanOptions());
  WelchOptions o;
  const PsdResult r = WelchPsd(x, fs, o);
  EXPECT_NEAR(a.arw_deg_per_h_per_sqrt_hz / r.ArwFromBand(0, 1.0, 120.0), 1.0,
              0.075);
}

TEST(Psd, SinusoidPowerAndNoiseFloor) {
  // 20 Hz sine of amplitude 50 deg/h plus white noise: the peak holds the
  // sine's power A^2/2 (Hann spreads it over ~3 bins; sum +-4 bins), and the
  // floor away from it is 2 sigma^2 / f_s.
  const double fs = 1000.0, f0 = 20.0, amp = 50.0, arw = 0.5;
  const int L = 4096;
  std::mt19937_64 rng(5);
  auto x = test::WhiteRateNoise(200000, fs, arw, &rng);
  for (std::size_t n = 0; n < x.size(); ++n) {
    x[n] += DegPerHToRadPerS(amp * std::sin(2.0 * kPi * f0 * n / fs));
  }
  WelchOptions o;
  o.segment_length = L;
  const PsdResult r = WelchPsd(x, fs, o);
  const double df = fs / L;
  const int k0 = static_cast<int>(std::lround(f0 / df));
  double power = 0.0;
  for (int k = k0 - 4; k <= k0 + 4; ++k)
    power += r.psd_deg2_per_h2_per_hz[0][k] * df;
  const double floor_level = r.MeanPsdInBand(0, 50.0, 400.0);
  power -= 9 * floor_level * df;  // the noise inside the summed bins
  EXPECT_NEAR(power / (amp * amp / 2.0), 1.0, 0.01);
  EXPECT_NEAR(floor_level / (2.0 * arw * arw), 1.0, 0.01);
  // Far from the line the sine leaks nothing visible (Hann sidelobes fall
  // as 1/k^3).
  EXPECT_LT(r.MeanPsdInBand(0, 40.0, 45.0) / floor_level, 1.05);
}

}  // namespace
}  // namespace azt
