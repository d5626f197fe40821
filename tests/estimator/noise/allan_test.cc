#include "estimator/noise/allan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "models/imu_noise.h"
#include "tests/estimator/noise/noise_generators.h"

namespace azt {
namespace {

// The cumulative-sum estimator and the brute-force average differences use
// different arithmetic; they agree to round-off.
constexpr double kEstimatorRelTol = 1e-9;

// Brute force O(n m): adjacent overlapping averages of m samples.
double BruteForceAvar(const std::vector<double>& w, std::int64_t m) {
  const std::int64_t n = w.size();
  double sum = 0.0;
  std::int64_t terms = 0;
  for (std::int64_t k = 0; k + 2 * m <= n; ++k) {
    double a = 0.0, b = 0.0;
    for (std::int64_t j = 0; j < m; ++j) {
      a += w[k + j];
      b += w[k + m + j];
    }
    const double d = (b - a) / double(m);
    sum += d * d;
    ++terms;
  }
  return sum / (2.0 * terms);
}

double AdevDegPerH(const AllanAxisResult& r, std::int64_t m) {
  for (const AllanPoint& p : r.points) {
    if (p.m == m) return p.adev_deg_per_h;
  }
  ADD_FAILURE() << "m " << m << " not in the grid";
  return 0.0;
}

// Slope of log adev vs log tau by unweighted least squares over [t0, t1].
double LogLogSlope(const AllanAxisResult& r, double t0, double t1) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const AllanPoint& p : r.points) {
    if (p.tau_s < t0 || p.tau_s > t1) continue;
    const double x = std::log(p.tau_s), y = std::log(p.adev_deg_per_h);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Allan, GridsAreLogSpacedAndBounded) {
  AllanOptions o;
  o.include_tau_1s = false;
  auto m = AllanAveragingFactors(1000, 0.01, o);
  EXPECT_EQ(m, (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32, 64, 128, 256}));
  o.grid = AllanTauGrid::kDecade;
  o.points_per_decade = 3;
  m = AllanAveragingFactors(1000, 0.01, o);
  EXPECT_EQ(m, (std::vector<std::int64_t>{1, 2, 5, 10, 22, 46, 100, 215, 464}));
  o.grid = AllanTauGrid::kList;
  o.taus_s = {0.001, 0.5, 1.0, 100.0};
  std::vector<double> dropped;
  m = AllanAveragingFactors(1000, 0.01, o, &dropped);
  EXPECT_EQ(m, (std::vector<std::int64_t>{50, 100}));
  EXPECT_EQ(dropped, (std::vector<double>{0.001, 100.0}));
  // The 1-s bracket is added for the ARW read-out.
  o.grid = AllanTauGrid::kOctave;
  o.include_tau_1s = true;
  m = AllanAveragingFactors(10000, 1.0 / 300.0, o);
  EXPECT_NE(std::find(m.begin(), m.end(), 300), m.end());
  EXPECT_TRUE(AllanAveragingFactors(1, 0.01, o).empty());
  o.points_per_decade = 0;
  o.grid = AllanTauGrid::kDecade;
  EXPECT_FALSE(o.Validate().empty());
}

TEST(Allan, MatchesBruteForceOnSmallData) {
  std::mt19937_64 rng(11);
  auto w = test::WhiteRateNoise(1500, 100.0, 0.7, &rng);
  test::AddTo(test::GaussMarkovRate(1500, 100.0, 30.0, 2.0, &rng), &w);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] += 1e-3 + 1e-7 * i;  // bias, ramp
  AllanOptions o;
  o.grid = AllanTauGrid::kDecade;
  o.points_per_decade = 7;
  const AllanAxisResult r = ComputeAllan(w, 0.01, o);
  ASSERT_GT(r.points.size(), 15u);
  EXPECT_LE(r.points.back().m, 750);
  for (const AllanPoint& p : r.points) {
    const double ref = RadPerSToDegPerH(std::sqrt(BruteForceAvar(w, p.m)));
    EXPECT_NEAR(p.adev_deg_per_h, ref, kEstimatorRelTol * ref) << "m " << p.m;
    EXPECT_EQ(p.terms, 1500 + 1 - 2 * p.m);
    EXPECT_LE(p.ci_low_deg_per_h, p.adev_deg_per_h);
    EXPECT_GE(p.ci_high_deg_per_h, p.adev_deg_per_h);
  }
  // The last tau, n/2: a single difference, one degree of freedom.
  o.grid = AllanTauGrid::kList;
  o.taus_s = {7.5};
  const AllanAxisResult last = ComputeAllan(w, 0.01, o);
  ASSERT_EQ(last.points.back().m, 750);
  EXPECT_EQ(last.points.back().terms, 1);
  EXPECT_EQ(last.points.back().edf, 1.0);
  const double ref = RadPerSToDegPerH(std::sqrt(BruteForceAvar(w, 750)));
  EXPECT_NEAR(last.points.back().adev_deg_per_h, ref, kEstimatorRelTol * ref);
}

TEST(Allan, ChunkBoundariesDoNotMatter) {
  // More than two chunks of 2^20; compare the chunked sum of squared second
  // differences with a plain pass over the same S_k.
  const std::int64_t n = 2 * CumulativeSumSeries::kChunkSize + 12345;
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g(0.0, 1e-4);
  CumulativeSumSeries s;
  for (std::int64_t i = 0; i < n; ++i) s.Add(g(rng));
  EXPECT_EQ(s.samples(), n);
  for (std::int64_t m : {std::int64_t{1}, std::int64_t{7},
                         (CumulativeSumSeries::kChunkSize >> 1) + 3,
                         CumulativeSumSeries::kChunkSize + 1}) {
    const std::int64_t terms = n + 1 - 2 * m;
    double ref = 0.0;
    for (std::int64_t k = 0; k < terms; ++k) {
      const double d = s.at(k + 2 * m) - 2.0 * s.at(k + m) + s.at(k);
      ref += d * d;
    }
    EXPECT_NEAR(s.SumSquaredSecondDifferences(m, terms), ref, 1e-12 * ref)
        << "m " << m;
  }
  // The blocked all-tau pass gives the same sums.
  const std::vector<std::int64_t> ms = {
      1, 3, 4096, 4097, 700001, CumulativeSumSeries::kChunkSize + 1};
  const std::vector<double> all = s.SumSquaredSecondDifferencesAll(ms);
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const double one = s.SumSquaredSecondDifferences(ms[i], n + 1 - 2 * ms[i]);
    EXPECT_NEAR(all[i], one, 1e-12 * one) << "m " << ms[i];
  }
  // 8 bytes per sample (+ less than one chunk).
  EXPECT_LT(s.MemoryBytes(), (n + CumulativeSumSeries::kChunkSize) * 8 + 4096);
}

// The accumulator appends blocks of samples (AddBlock): its sums and
// deviations are those of the sample-by-sample CumulativeSumSeries::Add bit
// for bit, across chunk and block boundaries and a Compute in the middle of
// the stream; and both agree with long double sums to 1e-12 relative on a
// log with a large constant rate (0.01 rad/s, 2000 deg/h: earth rate plus
// a bias), which the compensated summation keeps from costing digits.
// Also: the deviations of Compute, which for 2^18 samples or more sums
// the taus on two threads, equal those of one pass bit for bit.
TEST(Allan, BlockAccumulationEqualsOneByOneAndLongDouble) {
  const std::int64_t n = CumulativeSumSeries::kChunkSize + 4321;
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0.0, 8.4e-5);  // KVH 1750 at 1 kHz
  std::vector<double> w(static_cast<std::size_t>(3 * n));
  for (std::int64_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      w[static_cast<std::size_t>(3 * i + a)] =
          (a == 2 ? 1e-2 : -3e-5 * a) + 1e-12 * static_cast<double>(i) +
          g(rng);
    }
  }
  AllanAccumulator blocks(3);
  CumulativeSumSeries one_by_one[3];
  AllanOptions o;
  const std::int64_t half = n / 2 + 17;  // not a block boundary
  for (std::int64_t i = 0; i < n; ++i) {
    blocks.Add(&w[static_cast<std::size_t>(3 * i)]);
    for (int a = 0; a < 3; ++a) {
      one_by_one[a].Add(w[static_cast<std::size_t>(3 * i + a)]);
    }
    if (i + 1 == half) {
      // Compute in mid-stream: flushes the pending block, changes nothing.
      EXPECT_EQ(blocks.samples(), half);
      EXPECT_EQ(blocks.Compute(1e-3, o).samples, half);
    }
  }
  EXPECT_EQ(blocks.samples(), n);
  const AllanResult r = blocks.Compute(1e-3, o);
  const std::vector<std::int64_t> ms = AllanAveragingFactors(n, 1e-3, o);
  ASSERT_EQ(r.axes[0].points.size(), ms.size());
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> sums =
        one_by_one[a].SumSquaredSecondDifferencesAll(ms);
    // Any contiguous range of the taus gives each tau's sum bit for bit as
    // the pass over all (Compute, above, splits them over two threads for
    // this many samples; its deviations are compared with sums below).
    for (const std::size_t split : {std::size_t{1}, ms.size() / 2,
                                    ms.size() - 1}) {
      const std::vector<double> low =
          one_by_one[a].SumSquaredSecondDifferencesAll(ms, 0, split);
      const std::vector<double> high =
          one_by_one[a].SumSquaredSecondDifferencesAll(ms, split, ms.size());
      for (std::size_t i = 0; i < ms.size(); ++i) {
        EXPECT_EQ(i < split ? low[i] : high[i], sums[i]) << i;
      }
    }
    // Long double reference of the cumulative sums, no compensation; the
    // first rate subtracted (it cancels in every second difference).
    std::vector<long double> S(static_cast<std::size_t>(n + 1), 0.0L);
    const long double w0 = w[static_cast<std::size_t>(a)];
    for (std::int64_t i = 0; i < n; ++i) {
      S[static_cast<std::size_t>(i + 1)] =
          S[static_cast<std::size_t>(i)] +
          (w[static_cast<std::size_t>(3 * i + a)] - w0);
    }
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::int64_t m = ms[i];
      const std::int64_t terms = n + 1 - 2 * m;
      const double avar_rad2_s2 =
          sums[i] / (2.0 * double(m) * double(m) * double(terms));
      EXPECT_EQ(r.axes[a].points[i].adev_deg_per_h,
                RadPerSToDegPerH(std::sqrt(avar_rad2_s2)))
          << "axis " << a << " m " << m;
      if (m > 4096) continue;  // the reference pass is O(n) per tau
      long double ref = 0.0L;
      for (std::int64_t k = 0; k < terms; ++k) {
        const long double d = S[static_cast<std::size_t>(k + 2 * m)] -
                              2.0L * S[static_cast<std::size_t>(k + m)] +
                              S[static_cast<std::size_t>(k)];
        ref += d * d;
      }
      const double ref_adev = RadPerSToDegPerH(std::sqrt(static_cast<double>(
          ref / (2.0L * m * m * static_cast<long double>(terms)))));
      EXPECT_NEAR(r.axes[a].points[i].adev_deg_per_h, ref_adev,
                  1e-12 * ref_adev)
          << "axis " << a << " m " << m;
    }
  }
}

// Two parts accumulated separately and joined (AllanAccumulator::StartAfter
// / Append, as azt allan does on two threads) give the one-pass deviations
// to 1e-12 relative, with the split inside a block and a chunk, or at the
// first sample.
TEST(Allan, PartsJoinedEqualOnePass) {
  const std::int64_t n = CumulativeSumSeries::kChunkSize + 300001;
  std::mt19937_64 rng(23);
  std::normal_distribution<double> g(0.0, 8.4e-5);
  std::vector<double> w(static_cast<std::size_t>(3 * n));
  for (double& x : w) x = 7e-5 + g(rng);
  AllanAccumulator one(3);
  for (std::int64_t i = 0; i < n; ++i) one.Add(&w[static_cast<std::size_t>(3 * i)]);
  const AllanOptions o;
  const AllanResult want = one.Compute(1e-3, o);
  for (const std::int64_t split :
       {std::int64_t{1}, std::int64_t{777}, n / 2 + 5,
        CumulativeSumSeries::kChunkSize + 3, n - 1}) {
    AllanAccumulator first(3), second(3);
    for (std::int64_t i = 0; i < split; ++i) {
      first.Add(&w[static_cast<std::size_t>(3 * i)]);
    }
    second.StartAfter(first);
    for (std::int64_t i = split; i < n; ++i) {
      second.Add(&w[static_cast<std::size_t>(3 * i)]);
    }
    first.Append(&second);
    EXPECT_EQ(first.samples(), n);
    EXPECT_EQ(second.samples(), 0);  // its memory handed over
    const AllanResult got = first.Compute(1e-3, o);
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(got.axes[a].points.size(), want.axes[a].points.size());
      for (std::size_t i = 0; i < want.axes[a].points.size(); ++i) {
        const double x = want.axes[a].points[i].adev_deg_per_h;
        EXPECT_NEAR(got.axes[a].points[i].adev_deg_per_h, x, 1e-12 * x)
            << "split " << split << " axis " << a << " point " << i;
      }
    }
  }
}

// Append stores S_n + S'_j for every sample of the later series, bit for
// bit, where the later series spans several chunks (which become this
// series' chunks as they are read) and the join falls inside a chunk.
TEST(Allan, AppendStoresTheJoinedSums) {
  constexpr std::int64_t kChunk = CumulativeSumSeries::kChunkSize;
  std::mt19937_64 rng(31);
  std::normal_distribution<double> g(7e-5, 8.4e-5);
  for (const std::int64_t n : {std::int64_t{1}, kChunk / 2 + 3, kChunk - 1}) {
    CumulativeSumSeries first, later;
    for (std::int64_t i = 0; i < n; ++i) first.Add(g(rng));
    later.StartWithReference(first.reference_rad_s());
    const std::int64_t m = 2 * kChunk + 11;
    for (std::int64_t i = 0; i < m; ++i) later.Add(g(rng));
    std::vector<double> before(static_cast<std::size_t>(n + 1));
    for (std::int64_t k = 0; k <= n; ++k) before[k] = first.at(k);
    std::vector<double> tail(static_cast<std::size_t>(m + 1));
    for (std::int64_t j = 0; j <= m; ++j) tail[j] = later.at(j);
    first.Append(&later);
    ASSERT_EQ(first.samples(), n + m);
    for (std::int64_t k = 0; k <= n; ++k) ASSERT_EQ(first.at(k), before[k]);
    const double base = before[n];
    for (std::int64_t j = 1; j <= m; ++j) {
      ASSERT_EQ(first.at(n + j), base + tail[j]) << "n " << n << " j " << j;
    }
    // One chunk more than the samples need at most, as for one series.
    EXPECT_LE(first.MemoryBytes(),
              static_cast<std::size_t>((n + m + 1 + kChunk) * 8 + 4096));
  }
}

TEST(Allan, ConstantRateGivesZero) {
  std::vector<double> w(1000, DegPerHToRadPerS(17.6));
  const AllanAxisResult r = ComputeAllan(w, 0.004, AllanOptions());
  for (const AllanPoint& p : r.points) EXPECT_EQ(p.adev_deg_per_h, 0.0);
}

// White rate noise of ARW 0.55 deg/h/sqrt(Hz) at 250 Hz for 1 h (docs/conventions.md):
// the Allan deviation at tau = 1 s equals ARW within its confidence
// interval, the slope is -1/2, the fit agrees.
TEST(Allan, WhiteNoiseReadsArwAtOneSecond) {
  const double fs = 250.0, arw = 0.55;
  std::mt19937_64 rng(21);
  const auto w = test::WhiteRateNoise(3600 * 250, fs, arw, &rng);
  AllanOptions o;
  o.confidence_level = 0.99;  // a fixed seed must not sit on a 1-sigma edge
  const AllanAxisResult r = ComputeAllan(w, 1.0 / fs, o);
  EXPECT_FALSE(r.arw_extrapolated);
  EXPECT_TRUE(r.arw_interpolated || r.arw_bracket_tau_s[0] == 1.0);
  EXPECT_LE(r.arw_ci_low, arw);
  EXPECT_GE(r.arw_ci_high, arw);
  // The 1-s point itself (m = 250).
  EXPECT_NEAR(AdevDegPerH(r, 250), r.arw_deg_per_h_per_sqrt_hz, 1e-12);
  EXPECT_NEAR(LogLogSlope(r, 0.004, 100.0), -0.5, 0.02);
  EXPECT_NEAR(r.arw_fit_deg_per_h_per_sqrt_hz / arw, 1.0, 0.02);
  EXPECT_DOUBLE_EQ(r.arw_fit_tau_min_s, 0.128);
  EXPECT_DOUBLE_EQ(r.arw_fit_tau_max_s, 8.192);
  ASSERT_TRUE(r.fit.valid);
  EXPECT_NEAR(r.fit.arw_deg_per_h_per_sqrt_hz / arw, 1.0, 0.02);
}

// The confidence intervals mean what they say: over 300 independent white
// series the 68.3 % interval holds the true value in ~68 % of the cases
// (binomial sd 2.7 % -> 10 % is > 3 sigma).
TEST(Allan, ConfidenceIntervalsCoverTheTruth) {
  const double fs = 100.0, arw = 1.0;
  std::mt19937_64 rng(22);
  AllanOptions o;
  o.grid = AllanTauGrid::kList;
  o.taus_s = {0.01, 0.1, 1.0, 5.0};
  o.include_tau_1s = false;
  std::vector<int> covered(4, 0);
  const int runs = 300;
  for (int run = 0; run < runs; ++run) {
    const auto w = test::WhiteRateNoise(4000, fs, arw, &rng);
    const AllanAxisResult r = ComputeAllan(w, 1.0 / fs, o);
    ASSERT_EQ(r.points.size(), 4u);
    for (int i = 0; i < 4; ++i) {
      // True Allan deviation of white noise: ARW / sqrt(tau).
      const double truth = arw / std::sqrt(r.points[i].tau_s);
      if (r.points[i].ci_low_deg_per_h <= truth &&
          truth <= r.points[i].ci_high_deg_per_h) {
        ++covered[i];
      }
    }
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(covered[i] / double(runs), 0.683, 0.1) << "tau " << o.taus_s[i];
  }
}

TEST(Allan, GaussMarkovAllanPeakIsAbout062SigmaAt19Tc) {
  // Analytic curve (IEEE 952 exponentially correlated noise).
  double peak = 0.0, peak_tau = 0.0;
  for (double t = 1.0; t < 1e4; t *= 1.0005) {
    const double a = std::sqrt(GaussMarkovAllanVarianceUnit(t, 1000.0));
    if (a > peak) {
      peak = a;
      peak_tau = t;
    }
  }
  EXPECT_NEAR(peak, kGaussMarkovAllanPeakFactor, 0.002);  // 0.6174 vs 0.6166
  EXPECT_NEAR(peak_tau / 1000.0, kGaussMarkovAllanPeakTauFactor, 0.01);
  // Small-tau series and closed form join smoothly.
  EXPECT_NEAR(GaussMarkovAllanVarianceUnit(19.999, 1000.0) /
                  GaussMarkovAllanVarianceUnit(20.001, 1000.0),
              1.0, 1e-4);
  EXPECT_NEAR(GaussMarkovAllanVarianceUnit(1e-3, 1000.0), 2.0 / 3.0 * 1e-6,
              1e-12);

  // Simulated: sigma 1 deg/h, tau_c 1000 s, 1e6 s at 1 Hz (1000 tau_c; edf
  // ~300 at the peak -> 4 % sd of the deviation).
  std::mt19937_64 rng(31);
  const auto w = test::GaussMarkovRate(1000000, 1.0, 1.0, 1000.0, &rng);
  AllanOptions o;
  o.grid = AllanTauGrid::kDecade;
  o.points_per_decade = 10;
  o.edf_noise = AllanEdfNoise::kFlickerFm;
  o.fit_gauss_markov = true;
  o.noise_fit_tau_min_s = 1.0;
  const AllanAxisResult r = ComputeAllan(w, 1.0, o);
  double max_adev = 0.0, max_tau = 0.0;
  for (const AllanPoint& p : r.points) {
    if (p.adev_deg_per_h > max_adev && p.tau_s < 1e5) {
      max_adev = p.adev_deg_per_h;
      max_tau = p.tau_s;
    }
  }
  EXPECT_NEAR(max_adev, 0.62, 0.62 * 0.08);
  EXPECT_GT(max_tau, 1.2 * 1000.0);  // the peak is flat: +-40 % in tau
  EXPECT_LT(max_tau, 2.7 * 1000.0);
  ASSERT_TRUE(r.fit.valid);
  EXPECT_NE(r.fit.terms.find("gauss_markov"), std::string::npos) << r.fit.terms;
  EXPECT_NEAR(r.fit.gauss_markov_sigma_deg_per_h, 1.0, 0.15);
  EXPECT_NEAR(r.fit.gauss_markov_correlation_time_s / 1000.0, 1.0, 0.3);
}

// Table 1 of the paper: ARW 0.55 deg/h/sqrt(Hz), BI 0.025 deg/h, Allan
// minimum near 1000 s. Bias instability as a first-order Gauss-Markov
// process with tau_c = 1000 s and sigma_GM = BI * 0.664 / 0.6166 (so that its
// Allan peak equals the flicker floor 0.664 BI).
double SigmaGmForBi(double bi_deg_per_h) {
  return bi_deg_per_h * kFlickerAllanFloorFactor / kGaussMarkovAllanPeakFactor;
}

TEST(Allan, SimulatedOneHourStaticRecoversArwWithin3Percent) {
  const double fs = 250.0, arw = 0.55, bi = 0.025;
  const std::size_t n = 3600 * 250;
  for (int axis = 0; axis < 3; ++axis) {
    std::mt19937_64 rng(100 + axis);
    auto w = test::WhiteRateNoise(n, fs, arw, &rng);
    test::AddTo(test::GaussMarkovRate(n, fs, SigmaGmForBi(bi), 1000.0, &rng),
                &w);
    const AllanAxisResult r = ComputeAllan(w, 1.0 / fs, AllanOptions());
    EXPECT_NEAR(r.arw_deg_per_h_per_sqrt_hz / arw, 1.0, 0.03)
        << "axis " << axis;
    EXPECT_NEAR(r.arw_fit_deg_per_h_per_sqrt_hz / arw, 1.0, 0.03);
    // Below the BI region the curve follows the -1/2 slope (paper Fig. 3).
    EXPECT_NEAR(LogLogSlope(r, 0.004, 30.0), -0.5, 0.03);
  }
}

// 10 h static at 10 Hz with Table-1 noise (ARW 0.55, BI 0.025 deg/h), BI
// as flicker noise or as Gauss-Markov with tau_c = 1000 s. One 10 h record
// holds only ~10-20 degrees of freedom near the Allan minimum, so a single
// BI estimate scatters by ~20 % (1 sigma) whatever the estimator; the test
// therefore runs 8 independent records per kind and asks for an rms error
// below 25 %, for the fit and for minimum / 0.664, and a bias of the fit
// below 10 %. The minimum / 0.664 is biased high by construction: at the
// minimum (1600-4000 s) the white part still adds to the flicker floor,
// sqrt(0.55^2/tau + (0.664 BI)^2) / 0.664 = BI (1.05 ... 1.16); its bias
// bound is 20 %.
TEST(Allan, TenHourStaticRecoversBiWithin25Percent) {
  const double fs = 10.0, arw = 0.55, bi = 0.025;
  const std::size_t n = 10 * 3600 * 10;
  const int runs = 8;
  for (int kind = 0; kind < 2; ++kind) {
    const char* name = kind == 0 ? "flicker" : "Gauss-Markov";
    double sum_fit = 0, sum2_fit = 0, sum_min = 0, sum2_min = 0;
    for (int run = 0; run < runs; ++run) {
      std::mt19937_64 rng(200 + 10 * kind + run);
      auto w = test::WhiteRateNoise(n, fs, arw, &rng);
      AllanOptions o;
      o.grid = AllanTauGrid::kDecade;
      o.points_per_decade = 10;
      if (kind == 0) {
        test::AddTo(test::FlickerRate(n, bi, &rng), &w);
      } else {
        test::AddTo(
            test::GaussMarkovRate(n, fs, SigmaGmForBi(bi), 1000.0, &rng), &w);
        o.fit_gauss_markov = true;
      }
      const AllanAxisResult r = ComputeAllan(w, 1.0 / fs, o);
      ASSERT_TRUE(r.fit.valid);
      std::printf(
          "%s run %d: BI fit %.4f deg/h (%s, T %.0f s, at %.0f s), "
          "min/0.664 %.4f at %.0f s%s, ARW %.4f\n",
          name, run, r.fit.bias_instability_deg_per_h, r.fit.terms.c_str(),
          r.fit.gauss_markov_correlation_time_s, r.fit.bias_instability_tau_s,
          r.bi_min_deg_per_h, r.bi_min_tau_s,
          r.bi_min_at_grid_end ? " (grid end)" : "",
          r.arw_deg_per_h_per_sqrt_hz);
      const double e_fit = r.fit.bias_instability_deg_per_h / bi - 1.0;
      const double e_min = r.bi_min_deg_per_h / bi - 1.0;
      sum_fit += e_fit;
      sum2_fit += e_fit * e_fit;
      sum_min += e_min;
      sum2_min += e_min * e_min;
      EXPECT_NEAR(r.fit.arw_deg_per_h_per_sqrt_hz / arw, 1.0, 0.03) << name;
      EXPECT_NEAR(r.arw_deg_per_h_per_sqrt_hz / arw, 1.0, 0.03) << name;
    }
    std::printf("%s: fit bias %+.3f rms %.3f; minimum bias %+.3f rms %.3f\n",
                name, sum_fit / runs, std::sqrt(sum2_fit / runs),
                sum_min / runs, std::sqrt(sum2_min / runs));
    EXPECT_LT(std::fabs(sum_fit / runs), 0.10) << name;
    EXPECT_LT(std::sqrt(sum2_fit / runs), 0.25) << name;
    EXPECT_LT(std::fabs(sum_min / runs), 0.20) << name;
    EXPECT_LT(std::sqrt(sum2_min / runs), 0.25) << name;
  }
}

}  // namespace
}  // namespace azt
