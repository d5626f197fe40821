// Statistics of the adjustment tests (global test, Baarda's data
// snooping). The distribution functions themselves (regularised incomplete
// gamma, chi-square CDF and quantile, normal CDF and quantile) live in
// estimator/stats/chi_square.h, shared with the Allan-deviation intervals; this
// header adds what only the adjustment needs.
#ifndef AZT_ESTIMATOR_STATS_BAARDA_H_
#define AZT_ESTIMATOR_STATS_BAARDA_H_

#include "estimator/stats/chi_square.h"

namespace azt {
namespace batch {

// Baarda's non-centrality of the w-test: delta0 = z(1 - alpha0/2) + z(beta)
// (alpha0 = 0.001, beta = 0.80 give 3.29 + 0.84 = 4.13; Baarda 1968).
double BaardaNonCentrality(double alpha0, double beta);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_STATS_BAARDA_H_
