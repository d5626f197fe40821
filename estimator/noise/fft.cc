#include "estimator/noise/fft.h"

#include <cmath>
#include <utility>

#include "models/angle.h"

namespace azt {
namespace {

using Complex = std::complex<double>;

// Radix-2, length a power of two; sign -1 forward, +1 backward (unscaled).
void Radix2(std::vector<Complex>* data, int sign) {
  std::vector<Complex>& a = *data;
  const std::size_t n = a.size();
  if (n < 2) return;
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  // Twiddles for the largest stage; stage of length len uses every
  // (n/len)-th of them.
  std::vector<Complex> w(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const double angle = sign * 2.0 * kPi * double(k) / double(n);
    w[k] = Complex(std::cos(angle), std::sin(angle));
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2, stride = n / len;
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const Complex t = w[k * stride] * a[i + k + half];
        a[i + k + half] = a[i + k] - t;
        a[i + k] += t;
      }
    }
  }
}

void Bluestein(std::vector<Complex>* data, int sign) {
  std::vector<Complex>& x = *data;
  const std::size_t n = x.size();
  const std::size_t m = NextPowerOfTwo(2 * n - 1);
  // chirp_k = exp(sign i pi k^2 / n), k^2 taken mod 2n.
  std::vector<Complex> chirp(n);
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned long long k2 =
        (static_cast<unsigned long long>(k) * k) % (2ull * n);
    const double angle = sign * kPi * double(k2) / double(n);
    chirp[k] = Complex(std::cos(angle), std::sin(angle));
  }
  std::vector<Complex> a(m, Complex(0.0, 0.0)), b(m, Complex(0.0, 0.0));
  for (std::size_t k = 0; k < n; ++k) a[k] = x[k] * chirp[k];
  b[0] = std::conj(chirp[0]);
  for (std::size_t k = 1; k < n; ++k) b[k] = b[m - k] = std::conj(chirp[k]);
  Radix2(&a, -1);
  Radix2(&b, -1);
  for (std::size_t k = 0; k < m; ++k) a[k] *= b[k];
  Radix2(&a, +1);
  const double inv_m = 1.0 / double(m);
  for (std::size_t k = 0; k < n; ++k) x[k] = a[k] * inv_m * chirp[k];
}

void Transform(std::vector<Complex>* data, int sign) {
  if (data->size() < 2) return;
  if (IsPowerOfTwo(data->size())) {
    Radix2(data, sign);
  } else {
    Bluestein(data, sign);
  }
}

}  // namespace

bool IsPowerOfTwo(std::size_t n) { return n != 0 && (n & (n - 1)) == 0; }

std::size_t NextPowerOfTwo(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

void Fft(std::vector<Complex>* data) { Transform(data, -1); }

void InverseFft(std::vector<Complex>* data) {
  Transform(data, +1);
  const double inv_n = 1.0 / double(data->size());
  for (Complex& c : *data) c *= inv_n;
}

}  // namespace azt
