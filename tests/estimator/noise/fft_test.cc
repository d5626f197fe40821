#include "estimator/noise/fft.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "models/angle.h"

namespace azt {
namespace {

using Complex = std::complex<double>;

// Round-off of an O(L log L) transform relative to the input norm; the naive
// O(L^2) reference adds its own ~L eps.
constexpr double kFftRelTol = 1e-11;

std::vector<Complex> NaiveDft(const std::vector<Complex>& x) {
  const std::size_t n = x.size();
  std::vector<Complex> X(n);
  for (std::size_t k = 0; k < n; ++k) {
    Complex s(0.0, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const double a = -2.0 * kPi * double((k * j) % n) / double(n);
      s += x[j] * Complex(std::cos(a), std::sin(a));
    }
    X[k] = s;
  }
  return X;
}

std::vector<Complex> Random(std::size_t n, std::mt19937_64* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Complex> x(n);
  for (auto& v : x) v = Complex(g(*rng), g(*rng));
  return x;
}

double Norm(const std::vector<Complex>& x) {
  double s = 0.0;
  for (const auto& v : x) s += std::norm(v);
  return std::sqrt(s);
}

TEST(Fft, MatchesNaiveDftForPowerOfTwoAndOtherLengths) {
  std::mt19937_64 rng(1);
  for (std::size_t n :
       {1u, 2u, 4u, 8u, 64u, 1024u, 3u, 7u, 100u, 250u, 1000u, 1023u}) {
    const auto x = Random(n, &rng);
    auto X = x;
    Fft(&X);
    const auto ref = NaiveDft(x);
    double err = 0.0;
    for (std::size_t k = 0; k < n; ++k) err += std::norm(X[k] - ref[k]);
    EXPECT_LT(std::sqrt(err), kFftRelTol * Norm(ref) + 1e-300) << "n " << n;
  }
}

TEST(Fft, InverseRoundTripAndParseval) {
  std::mt19937_64 rng(2);
  for (std::size_t n : {512u, 4096u, 4000u, 997u}) {
    const auto x = Random(n, &rng);
    auto X = x;
    Fft(&X);
    // Parseval: sum |X|^2 = n sum |x|^2.
    EXPECT_NEAR(Norm(X) * Norm(X), n * Norm(x) * Norm(x),
                kFftRelTol * n * Norm(x) * Norm(x));
    InverseFft(&X);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(std::abs(X[k] - x[k]), 0.0, kFftRelTol * Norm(x));
    }
  }
}

TEST(Fft, SinusoidOnABinGivesTwoLines) {
  const std::size_t n = 256;
  std::vector<Complex> x(n);
  for (std::size_t j = 0; j < n; ++j) x[j] = std::cos(2.0 * kPi * 10.0 * j / n);
  Fft(&x);
  for (std::size_t k = 0; k < n; ++k) {
    const double expected = (k == 10 || k == n - 10) ? n / 2.0 : 0.0;
    EXPECT_NEAR(std::abs(x[k]), expected, 1e-10);
  }
}

}  // namespace
}  // namespace azt
