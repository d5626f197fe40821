// Welch power spectral density of gyro rates per axis (the paper's Fig. 4
// analysis, section 3.1.1, that chose 250 Hz).
//
// Segments of L samples, overlapping by 50 % (hop L/2), each with its mean
// removed and multiplied by the periodic Hann window
// w_n = 0.5 (1 - cos(2 pi n / L)), n = 0..L-1; with X_k its DFT
// (estimator/noise/fft.h) and U = sum_n w_n^2, the one-sided PSD is the average
// over the segments of
//   P_k = c_k |X_k|^2 / (f_s U),  c_k = 2 for 0 < k < L/2, 1 for k = 0, L/2,
// at f_k = k f_s / L, k = 0..floor(L/2)   [(rad/s)^2/Hz inside; reported in
// (deg/h)^2/Hz and as the amplitude sqrt(P) in deg/h/sqrt(Hz)].
// Parseval per segment: sum_k P_k f_s/L = sum_n (w_n x_n)^2 / U.
// White noise of per-sample sigma at f_s has P = 2 sigma^2 / f_s; with
// sigma = ARW sqrt(f_s) (docs/conventions.md) this is P = 2 ARW^2, so
//   ARW [deg/h/sqrt(Hz)] = sqrt(P [(deg/h)^2/Hz] / 2).
// (IEEE 952 writes the two-sided rate PSD N^2; one-sided is twice that.)
//
// Streaming: WelchAccumulator keeps one segment of L samples per axis and
// accumulates |X_k|^2, so memory is O(L) whatever the log length; samples
// after the last full segment are counted in unused_samples.
#ifndef AZT_ESTIMATOR_NOISE_PSD_H_
#define AZT_ESTIMATOR_NOISE_PSD_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace azt {

struct WelchOptions {
  int segment_length = 4096;  // any length >= 8 (radix-2 or Bluestein FFT)
  bool remove_segment_mean = true;
  std::string Validate() const;  // empty when valid
};

struct PsdResult {
  double sample_rate_hz = 0.0;
  int segment_length = 0;
  int segments = 0;
  std::int64_t samples = 0;
  std::int64_t unused_samples = 0;
  std::vector<double> frequency_hz;                         // floor(L/2)+1
  std::vector<std::vector<double>> psd_deg2_per_h2_per_hz;  // [axis][k]

  // sqrt(P) in deg/h/sqrt(Hz).
  double AmplitudeDegPerHPerSqrtHz(int axis, int k) const;
  // Mean of P over f_lo <= f <= f_hi ((deg/h)^2/Hz); NaN when no bin.
  double MeanPsdInBand(int axis, double f_lo_hz, double f_hi_hz) const;
  // sqrt(mean P / 2) over the band: the white-noise ARW the PSD implies.
  double ArwFromBand(int axis, double f_lo_hz, double f_hi_hz) const;
};

class WelchAccumulator {
 public:
  WelchAccumulator(int axes, const WelchOptions& options);  // Validate first
  void Add(const Eigen::Vector3d& omega_rad_s);             // needs axes == 3
  void Add(const double* omega_rad_s);
  std::int64_t samples() const { return samples_; }
  int segments() const { return segments_; }
  // Needs at least one full segment (segments() > 0) and f_s > 0.
  PsdResult Result(double sample_rate_hz) const;

 private:
  void ProcessSegment();

  int axes_;
  WelchOptions options_;
  std::vector<double> window_;
  double window_power_ = 0.0;                // U
  std::vector<std::vector<double>> buffer_;  // [axis][L], ring of the last L
  std::int64_t samples_ = 0;
  std::int64_t since_segment_ = 0;  // samples added since the last segment
  int segments_ = 0;
  std::int64_t last_segment_end_ = 0;
  std::vector<std::vector<double>> sum_power_;  // [axis][k], sum |X_k|^2
};

// Convenience for one axis in memory (rad/s).
PsdResult WelchPsd(const std::vector<double>& omega_rad_s,
                   double sample_rate_hz, const WelchOptions& options);

}  // namespace azt

#endif  // AZT_ESTIMATOR_NOISE_PSD_H_
