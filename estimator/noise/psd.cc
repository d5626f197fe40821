#include "estimator/noise/psd.h"

#include <glog/logging.h>

#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "estimator/noise/fft.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {

std::string WelchOptions::Validate() const {
  if (segment_length < 8 || segment_length > (1 << 24)) {
    std::ostringstream e;
    e << "PSD segment length must be in [8, 16777216] samples, got "
      << segment_length;
    return e.str();
  }
  return "";
}

double PsdResult::AmplitudeDegPerHPerSqrtHz(int axis, int k) const {
  return std::sqrt(psd_deg2_per_h2_per_hz[axis][k]);
}

double PsdResult::MeanPsdInBand(int axis, double f_lo_hz,
                                double f_hi_hz) const {
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < frequency_hz.size(); ++k) {
    if (frequency_hz[k] >= f_lo_hz && frequency_hz[k] <= f_hi_hz) {
      sum += psd_deg2_per_h2_per_hz[axis][k];
      ++count;
    }
  }
  return count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

double PsdResult::ArwFromBand(int axis, double f_lo_hz, double f_hi_hz) const {
  return std::sqrt(MeanPsdInBand(axis, f_lo_hz, f_hi_hz) / 2.0);
}

WelchAccumulator::WelchAccumulator(int axes, const WelchOptions& options)
    : axes_(axes), options_(options) {
  const std::string err = options.Validate();
  CHECK(err.empty()) << err;
  CHECK(axes >= 1);
  const int L = options.segment_length;
  window_.resize(L);
  for (int n = 0; n < L; ++n) {
    window_[n] = 0.5 * (1.0 - std::cos(2.0 * kPi * n / L));
    window_power_ += window_[n] * window_[n];
  }
  buffer_.assign(axes, std::vector<double>(L, 0.0));
  sum_power_.assign(axes, std::vector<double>(L / 2 + 1, 0.0));
}

void WelchAccumulator::Add(const Eigen::Vector3d& omega_rad_s) {
  CHECK_EQ(axes_, 3);
  Add(omega_rad_s.data());
}

void WelchAccumulator::Add(const double* omega_rad_s) {
  const int L = options_.segment_length;
  const std::int64_t slot = samples_ % L;
  for (int a = 0; a < axes_; ++a) buffer_[a][slot] = omega_rad_s[a];
  ++samples_;
  ++since_segment_;
  // First segment when L samples are in; then one every L/2 samples.
  if ((segments_ == 0 && samples_ == L) ||
      (segments_ > 0 && since_segment_ == L / 2)) {
    ProcessSegment();
  }
}

void WelchAccumulator::ProcessSegment() {
  const int L = options_.segment_length;
  const std::int64_t start = samples_ - L;  // oldest sample of the segment
  std::vector<std::complex<double>> x(L);
  for (int a = 0; a < axes_; ++a) {
    double mean = 0.0;
    if (options_.remove_segment_mean) {
      for (int n = 0; n < L; ++n) mean += buffer_[a][n];
      mean /= L;
    }
    for (int n = 0; n < L; ++n) {
      const double v = buffer_[a][(start + n) % L] - mean;
      x[n] = std::complex<double>(RadPerSToDegPerH(v) * window_[n], 0.0);
    }
    Fft(&x);
    for (int k = 0; k <= L / 2; ++k) sum_power_[a][k] += std::norm(x[k]);
  }
  ++segments_;
  since_segment_ = 0;
  last_segment_end_ = samples_;
}

PsdResult WelchAccumulator::Result(double sample_rate_hz) const {
  CHECK(segments_ > 0) << "Welch PSD needs at least one full segment";
  CHECK(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz));
  const int L = options_.segment_length;
  PsdResult r;
  r.sample_rate_hz = sample_rate_hz;
  r.segment_length = L;
  r.segments = segments_;
  r.samples = samples_;
  r.unused_samples = samples_ - last_segment_end_;
  r.frequency_hz.resize(L / 2 + 1);
  for (int k = 0; k <= L / 2; ++k) r.frequency_hz[k] = k * sample_rate_hz / L;
  r.psd_deg2_per_h2_per_hz.assign(axes_, std::vector<double>(L / 2 + 1));
  const double scale = 1.0 / (sample_rate_hz * window_power_ * segments_);
  for (int a = 0; a < axes_; ++a) {
    for (int k = 0; k <= L / 2; ++k) {
      const bool edge = (k == 0) || (L % 2 == 0 && k == L / 2);
      r.psd_deg2_per_h2_per_hz[a][k] =
          (edge ? 1.0 : 2.0) * scale * sum_power_[a][k];
    }
  }
  return r;
}

PsdResult WelchPsd(const std::vector<double>& omega_rad_s,
                   double sample_rate_hz, const WelchOptions& options) {
  WelchAccumulator acc(1, options);
  for (double w : omega_rad_s) acc.Add(&w);
  return acc.Result(sample_rate_hz);
}

}  // namespace azt
