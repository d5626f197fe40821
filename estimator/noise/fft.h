// Discrete Fourier transform of any length, written for the Welch PSD
// (estimator/noise/psd.h); no FFT library is a dependency.
//
//   X_k = sum_{n=0}^{L-1} x_n exp(-2 pi i k n / L),   k = 0..L-1
//   x_n = (1/L) sum_k X_k exp(+2 pi i k n / L)          (inverse)
//
// Powers of two: iterative radix-2 decimation in time (bit-reversal
// permutation, then log2 L butterfly stages) with twiddles cos/sin computed
// directly per index (no recurrence, so the error stays ~eps log L).
// Other lengths: Bluestein's chirp-z identity kn = (k^2 + n^2 - (k-n)^2)/2
// turns the DFT into a convolution with the chirp exp(i pi k^2 / L), done
// with radix-2 transforms of length >= 2L - 1 (k^2 is reduced mod 2L before
// the trigonometric call, so the chirp stays accurate for large L).
#ifndef AZT_ESTIMATOR_NOISE_FFT_H_
#define AZT_ESTIMATOR_NOISE_FFT_H_

#include <complex>
#include <cstddef>
#include <vector>

namespace azt {

bool IsPowerOfTwo(std::size_t n);
std::size_t NextPowerOfTwo(std::size_t n);

// In place; any length >= 1.
void Fft(std::vector<std::complex<double>>* data);
void InverseFft(std::vector<std::complex<double>>* data);  // includes 1/L

}  // namespace azt

#endif  // AZT_ESTIMATOR_NOISE_FFT_H_
