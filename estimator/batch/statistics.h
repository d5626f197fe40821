// Distribution functions for the adjustment tests (global test, Baarda's
// data snooping). Written here to keep the estimator free of a statistics
// library: the regularised incomplete gamma function by its series and
// continued fraction (Abramowitz & Stegun 6.5.29, 6.5.31), quantiles by a
// Wilson-Hilferty (chi^2) or zero start and safeguarded Newton iteration.
#ifndef AZT_ESTIMATOR_BATCH_STATISTICS_H_
#define AZT_ESTIMATOR_BATCH_STATISTICS_H_

namespace azt {
namespace batch {

// Regularised lower incomplete gamma P(a, x), a > 0, x >= 0.
double RegularizedGammaP(double a, double x);

// Chi-square CDF with dof degrees of freedom.
double ChiSquareCdf(double x, double dof);

// Quantile: the x with ChiSquareCdf(x, dof) = p, 0 < p < 1, dof > 0.
// Relative accuracy 1e-12.
double ChiSquareQuantile(double p, double dof);

// Standard normal CDF and its quantile (accuracy 1e-12).
double NormalCdf(double x);
double NormalQuantile(double p);

// Baarda's non-centrality of the w-test: delta0 = z(1 - alpha0/2) + z(beta)
// (alpha0 = 0.001, beta = 0.80 give 3.29 + 0.84 = 4.13).
double BaardaNonCentrality(double alpha0, double beta);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_STATISTICS_H_
