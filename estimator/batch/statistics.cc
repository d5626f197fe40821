#include "estimator/batch/statistics.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace azt {
namespace batch {
namespace {

constexpr int kMaxIterations = 10000000;
constexpr double kEps = 1e-16;

// Series: P(a,x) = e^-x x^a / Gamma(a+1) sum_n x^n / ((a+1)...(a+n)).
double GammaPSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction of Q(a,x) = 1 - P(a,x), modified Lentz.
double GammaQContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  CHECK_GT(a, 0.0);
  if (!(x > 0.0)) return 0.0;
  if (x < a + 1.0) return GammaPSeries(a, x);
  return 1.0 - GammaQContinuedFraction(a, x);
}

double ChiSquareCdf(double x, double dof) {
  return RegularizedGammaP(0.5 * dof, 0.5 * x);
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  CHECK(p > 0.0 && p < 1.0) << p;
  double lo = -40.0, hi = 40.0, x = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double f = NormalCdf(x) - p;
    if (f < 0)
      lo = x;
    else
      hi = x;
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
    double next = x - f / pdf;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) < 1e-13 * std::max(1.0, std::abs(x))) return next;
    x = next;
  }
  return x;
}

double ChiSquareQuantile(double p, double dof) {
  CHECK(p > 0.0 && p < 1.0) << p;
  CHECK_GT(dof, 0.0);
  // Wilson-Hilferty start: (chi2/k)^(1/3) is nearly normal with mean
  // 1 - 2/(9k) and variance 2/(9k).
  const double z = NormalQuantile(p);
  const double h = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::max(1.0 - h + z * std::sqrt(h), 1e-3), 3);
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  const double k2 = 0.5 * dof;
  for (int i = 0; i < 500; ++i) {
    const double f = ChiSquareCdf(x, dof) - p;
    if (f < 0)
      lo = x;
    else
      hi = x;
    const double log_pdf = (k2 - 1.0) * std::log(x) - 0.5 * x -
                           k2 * std::log(2.0) - std::lgamma(k2);
    double next = x - f / std::exp(log_pdf);
    if (!(next > lo && next < hi)) {
      next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * x;
    }
    if (std::abs(next - x) < 1e-12 * x) return next;
    x = next;
  }
  return x;
}

double BaardaNonCentrality(double alpha0, double beta) {
  return NormalQuantile(1.0 - 0.5 * alpha0) + NormalQuantile(beta);
}

}  // namespace batch
}  // namespace azt
