// Gyro noise generators for the estimator tests (the simulator in sim/ is
// the end-to-end oracle; these keep the estimator tests self-contained).
// All rates in rad/s, seeded std::mt19937_64, so results are reproducible.
#ifndef AZT_TESTS_ESTIMATOR_NOISE_NOISE_GENERATORS_H_
#define AZT_TESTS_ESTIMATOR_NOISE_NOISE_GENERATORS_H_

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "estimator/noise/fft.h"
#include "models/imu_noise.h"

namespace azt {
namespace test {

// White rate noise of ARW (deg/h/sqrt(Hz)) at f_s: per-sample sigma =
// ARW sqrt(f_s) (docs/conventions.md, paper eq. 3 with BW = f_s).
inline std::vector<double> WhiteRateNoise(std::size_t n, double rate_hz,
                                          double arw_deg_per_h_per_sqrt_hz,
                                          std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma =
      WhiteRateSigmaPerSampleRadPerS(arw_deg_per_h_per_sqrt_hz, rate_hz);
  std::vector<double> x(n);
  for (double& v : x) v = sigma * normal(*rng);
  return x;
}

// First-order Gauss-Markov rate, stationary, standard deviation sigma and
// correlation time T, exact discretisation x_{k+1} = phi x_k +
// sqrt(1 - phi^2) sigma w_k, phi = exp(-dt / T).
inline std::vector<double> GaussMarkovRate(std::size_t n, double rate_hz,
                                           double sigma_deg_per_h,
                                           double correlation_time_s,
                                           std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma = DegPerHToRadPerS(sigma_deg_per_h);
  const double phi = std::exp(-1.0 / (rate_hz * correlation_time_s));
  const double drive = sigma * std::sqrt(1.0 - phi * phi);
  std::vector<double> x(n);
  double v = sigma * normal(*rng);
  for (double& out : x) {
    out = v;
    v = phi * v + drive * normal(*rng);
  }
  return x;
}

// Flicker (1/f) rate noise of bias instability B (deg/h): Kasdin's
// fractional integration (1 - z^-1)^(-1/2) of white noise of per-sample
// sigma B, h_0 = 1, h_k = h_{k-1} (k - 1/2) / k (Kasdin 1995, alpha = 1).
// One-sided PSD 2 B^2 / (f_s |2 sin(pi f / f_s)|) ~ B^2 / (pi f), the IEEE
// 952 flicker rate spectrum whose Allan floor is 0.664 B. Linear
// convolution via the FFT of estimator/noise/fft.h.
inline std::vector<double> FlickerRate(std::size_t n, double bi_deg_per_h,
                                       std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t m = NextPowerOfTwo(2 * n);
  std::vector<std::complex<double>> h(m), w(m);
  double hk = 1.0;
  const double sigma = DegPerHToRadPerS(bi_deg_per_h);
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) hk *= (double(k) - 0.5) / double(k);
    h[k] = hk;
    w[k] = sigma * normal(*rng);
  }
  Fft(&h);
  Fft(&w);
  for (std::size_t k = 0; k < m; ++k) w[k] *= h[k];
  InverseFft(&w);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = w[k].real();
  return x;
}

inline void AddTo(const std::vector<double>& a, std::vector<double>* b) {
  for (std::size_t i = 0; i < b->size(); ++i) (*b)[i] += a[i];
}

}  // namespace test
}  // namespace azt

#endif  // AZT_TESTS_ESTIMATOR_NOISE_NOISE_GENERATORS_H_
