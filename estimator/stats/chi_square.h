// Chi-square and normal distribution functions for confidence intervals
// (Allan deviation; the global test and data snooping of the batch
// adjustment, estimator/stats/baarda.h). Implemented
// here from their definitions; no statistics library is a dependency.
//
//   P(a, x) = gamma(a, x) / Gamma(a), the regularised lower incomplete gamma
//     function, by its power series for x < a + 1 and by the continued
//     fraction of Q = 1 - P (modified Lentz) otherwise (Abramowitz & Stegun
//     6.5.29 and 6.5.31); relative accuracy ~1e-14.
//   chi-square CDF with nu (real, > 0) degrees of freedom: F(x) = P(nu/2, x/2).
//   Quantiles by safeguarded Newton iteration on the CDF, started from the
//   Wilson-Hilferty approximation
//     chi2_p(nu) ~ nu (1 - 2/(9 nu) + z_p sqrt(2/(9 nu)))^3,
//   so they are exact to ~1e-12 for every nu, not only for large nu.
#ifndef AZT_ESTIMATOR_STATS_CHI_SQUARE_H_
#define AZT_ESTIMATOR_STATS_CHI_SQUARE_H_

namespace azt {

// Regularised lower incomplete gamma P(a, x); a > 0, x >= 0.
double RegularizedGammaP(double a, double x);

// Standard normal CDF and its inverse (p in (0, 1)).
double NormalCdf(double z);
double NormalQuantile(double p);

// Chi-square CDF and quantile with nu > 0 degrees of freedom (nu real).
double ChiSquareCdf(double x, double nu);
double ChiSquareQuantile(double p, double nu);

// The Wilson-Hilferty approximation alone (for comparison in tests).
double ChiSquareQuantileWilsonHilferty(double p, double nu);

}  // namespace azt

#endif  // AZT_ESTIMATOR_STATS_CHI_SQUARE_H_
