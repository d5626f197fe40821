#include "estimator/stats/chi_square.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/angle.h"

namespace azt {
namespace {

constexpr double kEps = 1e-15;

// Terms needed by the series and the continued fraction: near x ~ a the
// series terms fall like exp(-n^2 / (2a)), so reaching kEps takes about
// sqrt(2 a ln(1/kEps)) = 8.3 sqrt(a) terms (a = dof/2 ~ 1e5 for the global
// test of a large adjustment: ~ 3000); the continued fraction needs
// O(sqrt(a)) as well. 1000 + 20 sqrt(a) covers both with margin.
int MaxIterations(double a) {
  return 1000 + static_cast<int>(20.0 * std::sqrt(std::min(a, 1e12)));
}

// Power series: P(a,x) = e^{-x} x^a / Gamma(a+1) * sum_n x^n / ((a+1)..(a+n)).
double GammaPSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  const int max_iterations = MaxIterations(a);
  for (int n = 1; n < max_iterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for Q(a,x) = 1 - P(a,x) (modified Lentz).
double GammaQContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  const int max_iterations = MaxIterations(a);
  for (int i = 1; i < max_iterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  CHECK(a > 0.0) << "RegularizedGammaP needs a > 0, got " << a;
  if (!(x > 0.0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (x < a + 1.0) return GammaPSeries(a, x);
  return 1.0 - GammaQContinuedFraction(a, x);
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  CHECK(p > 0.0 && p < 1.0) << "NormalQuantile needs p in (0,1), got " << p;
  // Newton on Phi(z) = p from a logistic start; Phi' = phi is cheap and the
  // iteration converges in a few steps for p in [1e-300, 1 - 1e-16].
  double z = std::log(p / (1.0 - p)) * 0.6;
  for (int i = 0; i < 100; ++i) {
    const double f = NormalCdf(z) - p;
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
    if (pdf < 1e-300) {
      z += (f > 0.0 ? -1.0 : 1.0);  // far tail: walk in
      continue;
    }
    double step = f / pdf;
    step = std::clamp(step, -1.0, 1.0);
    z -= step;
    if (std::fabs(step) < 1e-14 * std::max(1.0, std::fabs(z))) break;
  }
  return z;
}

double ChiSquareCdf(double x, double nu) {
  CHECK(nu > 0.0) << "ChiSquareCdf needs nu > 0, got " << nu;
  return RegularizedGammaP(0.5 * nu, 0.5 * x);
}

double ChiSquareQuantileWilsonHilferty(double p, double nu) {
  const double z = NormalQuantile(p);
  const double h = 2.0 / (9.0 * nu);
  const double c = 1.0 - h + z * std::sqrt(h);
  return nu * c * c * c;
}

double ChiSquareQuantile(double p, double nu) {
  CHECK(p > 0.0 && p < 1.0) << "ChiSquareQuantile needs p in (0,1), got " << p;
  CHECK(nu > 0.0) << "ChiSquareQuantile needs nu > 0, got " << nu;
  // Bracket [lo, hi] with F(lo) < p < F(hi), then Newton steps that stay in
  // the bracket (bisection otherwise).
  double lo = 0.0;
  double hi = std::max(1.0, nu);
  while (ChiSquareCdf(hi, nu) < p) {
    lo = hi;
    hi *= 2.0;
  }
  double x = ChiSquareQuantileWilsonHilferty(p, nu);
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  const double a = 0.5 * nu;
  for (int i = 0; i < 200; ++i) {
    const double f = ChiSquareCdf(x, nu) - p;
    if (f < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    // Density of chi-square: x^{a-1} e^{-x/2} / (2^a Gamma(a)).
    const double log_pdf =
        (a - 1.0) * std::log(x) - 0.5 * x - a * std::log(2.0) - std::lgamma(a);
    const double pdf = std::exp(log_pdf);
    double next = (pdf > 0.0 && std::isfinite(pdf)) ? x - f / pdf : lo - 1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 1e-14 * x || hi - lo <= 1e-15 * hi) {
      x = next;
      break;
    }
    x = next;
  }
  return x;
}

}  // namespace azt
