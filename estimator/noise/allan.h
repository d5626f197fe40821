// Overlapping Allan deviation of gyro rates, with equivalent-degrees-of-
// freedom confidence intervals and the IEEE 952 read-outs of angle random
// walk (ARW) and bias instability (BI).
//
// Estimator (IEEE Std 952-1997 annex C; Riley, NIST SP 1065, eq. 14):
// n rate samples omega_i at the interval tau0 give the cumulative sums
// S_0 = 0, S_k = sum_{i<k} omega_i (N = n + 1 "phase" points; the angle is
// theta_k = tau0 S_k). For the averaging factor m (tau = m tau0)
//
//   AVAR(tau) = 1 / (2 m^2 (N - 2m)) * sum_{k=0}^{N-2m-1}
//               (S_{k+2m} - 2 S_{k+m} + S_k)^2            [(rad/s)^2]
//
// i.e. half the mean square difference of adjacent averages of m samples,
// taken at every start k (overlapping). tau0 cancels: the accumulator stores
// sums of rates and needs tau0 only to label tau. m runs up to n/2.
//
// Cost: one blocked pass over S for all taus (SumSquaredSecondDifferencesAll),
// about 10 ns per sample and axis for a 25-tau octave grid
// (benchmarks/README.md).
//
// Memory: AllanAccumulator keeps only S_k, one double per sample and axis
// (8 bytes/sample/axis, in chunks of 2^20 so that growing never copies;
// plus a block of 1024 samples per axis not yet summed), so
// a log is read once and never held as samples. S is accumulated with
// Neumaier-compensated summation after subtracting the first sample's rate,
// which removes a constant rate exactly from every second difference and
// keeps S small.
//
// Equivalent degrees of freedom (Riley SP 1065 sec. 5.3.3, after Howe, Allan
// & Barnes 1981 and Lesage & Audoin 1973), N phase points:
//   white FM (= white rate noise, ARW):
//     edf = (3(N-1)/(2m) - 2(N-2)/N) * 4m^2/(4m^2 + 5)
//   flicker FM (= bias instability): m = 1: 2(N-2)^2/(2.3N - 4.9),
//     m >= 2: 5N^2/(4m(N + 3m))
//   random-walk FM (= rate random walk):
//     (N-2)/m * ((N-1)^2 - 3m(N-1) + 4m^2)/(N-3)^2
// The confidence interval of level c for AVAR is
//   [AVAR edf / chi2_{(1+c)/2}(edf), AVAR edf / chi2_{(1-c)/2}(edf)]
// with exact chi-square quantiles (estimator/stats/chi_square.h).
//
// Read-outs (all reported with the tau where they were read):
//  - ARW: the Allan deviation at tau = 1 s (IEEE 952; docs/conventions.md; the paper
//    reads it so), interpolated linearly in log tau - log sigma between the
//    computed points that bracket 1 s (the grid always holds floor and ceil
//    of 1 s / tau0, so this is practically exact). Beside it a fit of
//    sigma = N tau^{-1/2} (slope fixed at -1/2) in log-log over the white-noise
//    region [arw_fit_tau_min_s, arw_fit_tau_max_s], each point weighted by
//    its edf (var(ln sigma_hat) = 1/(2 edf)).
//  - BI from the minimum: min over tau of the Allan deviation / 0.664
//    (flicker floor sqrt(2 ln 2 / pi) B, IEEE 952), over the points with
//    edf >= min_edf_for_minimum; flagged when the minimum is the last such
//    point (then the curve has not turned up and this is an upper bound).
//  - BI from a fit of the Allan variance, weighted by the degrees of freedom:
//      AVAR(tau) = N^2/tau + (0.664 B)^2 [+ K^2 tau/3]
//                  [+ q^2 T^2/tau^2 (2 tau/T - 3 + 4 e^{-tau/T} - e^{-2
//                  tau/T})]
//    (white, flicker, optional rate random walk, optional first-order
//    Gauss-Markov of standard deviation q and correlation time T). For a
//    given T the model is linear in (N^2, B^2, K^2, q^2) >= 0; it is solved
//    by iteratively reweighted least squares with var(AVAR_hat) =
//    2 AVAR_model^2 / edf, for every subset of the terms (flicker and
//    Gauss-Markov are alternatives, as in the simulator), keeping the subset
//    with all coefficients > 0 that minimises
//      sum_i edf_i/2 (ln AVAR_hat_i - ln AVAR_model_i)^2 + 2 (parameters)
//    (an Akaike-like penalty; T counts as a parameter). T is given or
//    searched on a log grid (20 per decade) over [10 tau_first, tau_last]. The
//    fitted BI is the peak of the Allan deviation of the bias part (flicker +
//    Gauss-Markov) / 0.664, so that a flicker B gives B and a Gauss-Markov q
//    gives 0.6166 q / 0.664 (equivalently sigma_GM = BI * 0.664 / 0.6166,
//    models/imu_noise.h).
#ifndef AZT_ESTIMATOR_NOISE_ALLAN_H_
#define AZT_ESTIMATOR_NOISE_ALLAN_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace azt {

enum class AllanTauGrid { kOctave, kDecade, kList };
// Noise type assumed by the edf formula.
enum class AllanEdfNoise { kWhiteFm, kFlickerFm, kRandomWalkFm };

struct AllanOptions {
  AllanTauGrid grid = AllanTauGrid::kOctave;
  int points_per_decade = 10;  // kDecade
  std::vector<double> taus_s;  // kList: rounded to the nearest m tau0
  // Add floor and ceil of 1 s / tau0 to the grid (ARW read-out at 1 s).
  bool include_tau_1s = true;
  AllanEdfNoise edf_noise = AllanEdfNoise::kWhiteFm;
  double confidence_level = 0.683;  // two-sided, of each interval

  // -1/2-slope fit of the white-noise region. Below 0.1 s real KVH data are
  // not white (docs/conventions.md: per-sample sigma 1.1-2 x ARW sqrt(f_s)); at 10 s the
  // KVH 1750 bias instability adds < 1 % to the variance.
  double arw_fit_tau_min_s = 0.1;
  double arw_fit_tau_max_s = 10.0;

  // BI from the minimum: only points whose edf reaches this (the tail of the
  // curve, with a few degrees of freedom, scatters by tens of percent).
  double min_edf_for_minimum = 10.0;

  // Noise-model fit of the Allan variance.
  double noise_fit_tau_min_s = 0.1;
  bool fit_rate_random_walk = false;
  bool fit_gauss_markov = false;
  double gauss_markov_correlation_time_s = 0.0;  // 0: searched

  // Empty when valid, else what is wrong.
  std::string Validate() const;
};

// One point of the curve.
struct AllanPoint {
  std::int64_t m = 0;      // averaging factor
  double tau_s = 0.0;      // m tau0
  std::int64_t terms = 0;  // second differences averaged (N - 2m)
  double adev_deg_per_h = 0.0;
  double edf = 0.0;
  double ci_low_deg_per_h = 0.0;
  double ci_high_deg_per_h = 0.0;
};

struct AllanNoiseFit {
  bool valid = false;
  double arw_deg_per_h_per_sqrt_hz = 0.0;        // N
  double flicker_bi_deg_per_h = 0.0;             // B
  double rrw_deg_per_h_per_sqrt_h = 0.0;         // K (K^2 tau / 3 term)
  double gauss_markov_sigma_deg_per_h = 0.0;     // q
  double gauss_markov_correlation_time_s = 0.0;  // T
  // Peak of the bias part (flicker + Gauss-Markov) / 0.664, and its tau
  // (for flicker alone the plateau: the tau where white and flicker are
  // equal, N^2 / (0.664 B)^2).
  double bias_instability_deg_per_h = 0.0;
  double bias_instability_tau_s = 0.0;
  // Minimum of the fitted curve over the tau span of the data.
  double model_min_adev_deg_per_h = 0.0;
  double model_min_tau_s = 0.0;
  double tau_min_s = 0.0;  // tau range used
  double tau_max_s = 0.0;
  int points = 0;
  double weighted_rms_log = 0.0;  // sqrt(mean edf/2 (ln AVAR/model)^2)
  std::string terms;              // e.g. "white+flicker"
};

struct AllanAxisResult {
  std::vector<AllanPoint> points;

  // ARW = Allan deviation at tau = 1 s.
  double arw_deg_per_h_per_sqrt_hz = 0.0;
  double arw_ci_low = 0.0;  // same unit
  double arw_ci_high = 0.0;
  double arw_tau_s = 1.0;
  bool arw_interpolated = false;  // between arw_bracket_tau_s
  bool arw_extrapolated = false;  // 1 s outside the grid: -1/2 law used
  double arw_bracket_tau_s[2] = {0.0, 0.0};

  // -1/2-slope fit.
  double arw_fit_deg_per_h_per_sqrt_hz = 0.0;
  double arw_fit_sigma = 0.0;  // formal, ignores correlation between taus
  double arw_fit_tau_min_s = 0.0;
  double arw_fit_tau_max_s = 0.0;
  int arw_fit_points = 0;

  // BI from the minimum.
  double bi_min_deg_per_h = 0.0;
  double bi_min_tau_s = 0.0;
  double adev_min_deg_per_h = 0.0;
  double adev_min_ci_low_deg_per_h = 0.0;
  double adev_min_ci_high_deg_per_h = 0.0;
  bool bi_min_at_grid_end = false;

  AllanNoiseFit fit;
};

struct AllanResult {
  double sample_interval_s = 0.0;
  std::int64_t samples = 0;
  std::vector<AllanAxisResult> axes;
  std::vector<double> dropped_taus_s;  // kList values outside [tau0, T/2]
};

// Averaging factors of the grid for n samples at tau0 (sorted, unique,
// 1 <= m <= n/2). Taus of a kList outside that range go to *dropped_taus_s.
std::vector<std::int64_t> AllanAveragingFactors(
    std::int64_t samples, double sample_interval_s, const AllanOptions& options,
    std::vector<double>* dropped_taus_s = nullptr);

// Edf of the overlapping Allan variance, N = samples + 1 phase points.
double AllanEdf(std::int64_t samples, std::int64_t m, AllanEdfNoise noise);

// Allan variance model terms (rad/s)^2 of the noise fit, for tests:
// first-order Gauss-Markov process of standard deviation 1 and correlation
// time T (IEEE 952 annex C exponentially correlated noise).
double GaussMarkovAllanVarianceUnit(double tau_s, double correlation_time_s);

// Cumulative sums S_k of one axis in chunks (see above).
class CumulativeSumSeries {
 public:
  static constexpr int kChunkBits = 20;
  static constexpr std::int64_t kChunkSize = std::int64_t{1} << kChunkBits;

  void Add(double omega_rad_s);
  // n samples at once: the same sums as n calls of Add, bit for bit, in a
  // loop without calls or branches (a few ns per sample).
  void AddBlock(const double* omega_rad_s, std::int64_t n);
  // Before the first Add: subtract `omega_rad_s` instead of the first
  // sample (a part of a log that does not start at its first sample).
  void StartWithReference(double omega_rad_s);
  double reference_rad_s() const { return reference_rad_s_; }
  // Appends the sums of `later`, the samples that follow this one's,
  // started with StartWithReference(reference_rad_s()): S_{n+j} = S_n +
  // S'_j, one rounding more than one pass (about an ulp of S). Frees
  // later's memory chunk by chunk.
  void Append(CumulativeSumSeries* later);
  std::int64_t samples() const { return samples_; }
  // S_k, k in [0, samples].
  double at(std::int64_t k) const {
    return chunks_[k >> kChunkBits][k & (kChunkSize - 1)];
  }
  // sum_{k=k_begin}^{k_end-1} (S_{k+2m} - 2 S_{k+m} + S_k)^2.
  double SumSquaredSecondDifferences(std::int64_t m, std::int64_t k_begin,
                                     std::int64_t k_end) const;
  double SumSquaredSecondDifferences(std::int64_t m, std::int64_t terms) const {
    return SumSquaredSecondDifferences(m, 0, terms);
  }
  // The same for every m of the list (each over its N - 2m terms) in one
  // pass over S: blocks of k, all m per block. The regions S_{k+m} and
  // S_{k+2m} of neighbouring taus coincide (octave: 2m is the next m) and
  // the small m share the block itself, so each region of S is read from
  // memory about once per distinct offset instead of three times per tau.
  std::vector<double> SumSquaredSecondDifferencesAll(
      const std::vector<std::int64_t>& ms) const;
  // The same for ms[i], i in [i_begin, i_end) (each sum bit for bit as in
  // the pass over all: its blocks are added in the same order).
  std::vector<double> SumSquaredSecondDifferencesAll(
      const std::vector<std::int64_t>& ms, std::size_t i_begin,
      std::size_t i_end) const;
  std::size_t MemoryBytes() const;

 private:
  void Push(double s);
  std::vector<std::unique_ptr<double[]>> chunks_;
  std::int64_t stored_ = 0;  // = samples_ + 1 once the first sample arrived
  std::int64_t samples_ = 0;
  double reference_rad_s_ = 0.0;
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

// Streams samples in, one at a time; computes all axes at the end. Samples
// are gathered per axis in blocks of kPending and appended to the sums a
// block at a time (CumulativeSumSeries::AddBlock), which keeps the running
// sum of each axis in registers.
class AllanAccumulator {
 public:
  explicit AllanAccumulator(int axes = 3);
  void Add(const Eigen::Vector3d& omega_rad_s);  // needs axes == 3
  void Add(const double* omega_rad_s);           // axes values
  std::int64_t samples() const;
  int axes() const { return static_cast<int>(series_.size()); }
  std::size_t MemoryBytes() const;
  // Bytes kept per sample and axis (8).
  static constexpr std::size_t kBytesPerSamplePerAxis = sizeof(double);

  // Needs options.Validate() empty, at least 2 samples, tau0 > 0.
  AllanResult Compute(double sample_interval_s,
                      const AllanOptions& options) const;

  // Parts of one log accumulated on separate threads: `later` holds the
  // samples that follow this one's, begun with later.StartAfter(*this)
  // before its first Add (this one must have a sample). The result equals
  // one pass to about 1e-15 relative in the sums (tested against it to
  // 1e-12 in the deviations).
  void StartAfter(const AllanAccumulator& earlier);
  void Append(AllanAccumulator* later);

 private:
  static constexpr int kPending = 1024;
  // Appends the pending samples to the sums. Const because the pending
  // block is part of the accumulator's value: the sums with the block
  // appended hold the same samples.
  void Flush() const;
  // SumSquaredSecondDifferencesAll of every axis (on two threads for long
  // logs, the same bits).
  std::vector<std::vector<double>> AxisSums(
      const std::vector<std::int64_t>& ms) const;
  mutable std::vector<CumulativeSumSeries> series_;
  mutable std::vector<double> pending_;  // kPending per axis
  mutable int pending_count_ = 0;
};

// Convenience for one axis held in memory.
AllanAxisResult ComputeAllan(const std::vector<double>& omega_rad_s,
                             double sample_interval_s,
                             const AllanOptions& options);

}  // namespace azt

#endif  // AZT_ESTIMATOR_NOISE_ALLAN_H_
