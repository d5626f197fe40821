// Model tests of the Euler methods (issue 11; docs/model-tests.md): the
// w-tests of the transfers in the station combination and of the loop
// misclosures, with flagged transfers removed one at a time.
//
// TRANSFER W-TEST. In the combination (estimator/pipeline.h) the transfers
// l with covariance C (transfers of one set are correlated: they share the
// alignment bias and the readings of a common occupation, transfer.h) give
// residuals v = A dx - l with cofactor Q_vv = C - A Q_xx A^T. With
// P = C^-1 the correlated w-test of transfer i is
//   w_i = (P v)_i / sqrt((P Q_vv P)_ii)
// (standard normal without a gross error in transfer i; for a diagonal C
// it is Baarda's v_i / (sigma_i sqrt(r_i))). Its redundancy
// r_i = (P Q_vv P)_ii / P_ii is 0 for a transfer that alone reaches a
// station: such a transfer (and its station) is untestable, reported as
// such (r_i < kMinTestableRedundancy = 1e-3, far above the rounding of
// ~1e-15 and far below the r ~ 0.5 of any controlled transfer).
//
// FAMILY. The transfer and loop tests are one family with family-wise
// alpha_fw = 5 %: each runs at the Sidak level
// alpha = 1 - (1 - alpha_fw)^(1 / n_tests), critical value
// k = N^-1(1 - alpha / 2) (10 sets top-bottom-top: 20 transfers + 10
// loops, alpha = 0.171 %, k = 3.14).
//
// REMOVAL. (Not where another transfer has the same |w|: with one loop as
// the only redundancy the tests cannot tell which transfer is wrong; the
// loop test reports it.) The transfer of largest |w| above k is flagged,
// listed, removed
// and the combination repeated, one at a time, until none is left above k
// (a warning per flagged transfer: the result stands without it). The
// stop rule of the batch's data snooping (batch/model_tests.h), for
// transfers, ends the removal and rejects the model (exit status 3) when
// more than max(2, 10 % of the transfers) would be removed (two: a blunder
// in the readings of one occupation corrupts both transfers that touch
// it), or when after a removal the largest |w| is still above 10 in a set
// that lost a transfer, and its transfer shares no occupation with the
// removed one.
//
// LOOPS. A misclosure m of a loop A -> B -> A with its sigma (transfer.h)
// gives w = m / sigma, flagged beyond k (a warning); beyond 10 with no
// transfer of its set flagged it is a model error (exit status 3):
// face-II readings not reduced (-200 gon), a unit error, a wrong station.
#ifndef AZT_ESTIMATOR_COMBINATION_TESTS_H_
#define AZT_ESTIMATOR_COMBINATION_TESTS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/result.h"
#include "estimator/set_data.h"

namespace azt {

constexpr double kMinTestableRedundancy = 1e-3;

struct TransferTests {
  double alpha_family = 0.05;
  double alpha_test = 0.0;
  double critical = 0.0;
  int tests = 0;
  // Per transfer (indices of the input): final w (or the w it was removed
  // with), whether it could be tested, flagged and removed.
  std::vector<double> w;
  std::vector<bool> tested, flagged;
  std::vector<std::size_t> removal_order;
  std::vector<StationResult> stations;  // combination without the flagged
  bool stopped = false;
  std::string stop_message;
  std::size_t stop_transfer = 0;  // the transfer the removal stopped at
};

// The critical |w| of the family: Sidak over `tests` tests at family-wise
// alpha_family, k = N^-1(1 - alpha / 2).
double CombinationCritical(int tests, double alpha_family = 0.05);
// The same for a processed campaign: its transfers and loops form the
// family (the report's and the plots' flags use this one value).
double CombinationCritical(const ProcessResult& result);

// w = misclosure / sigma of every loop (campaign list and per set),
// flagged beyond `critical`.
void FlagLoops(double critical, ProcessResult* result);

// The w-tests and the removal above over `transfers` with their joint
// covariance (rad^2); `loops` counts into the family.
TransferTests TestTransfers(const std::vector<StationPrior>& stations,
                            const std::vector<TransferResult>& transfers,
                            const Eigen::MatrixXd& covariance_rad2,
                            int loops, double alpha_family = 0.05);

// TestTransfers on result->transfers, then: w and flags written into the
// transfers (campaign and per set) and loops, stations from the
// combination without the flagged transfers, and the findings (flagged
// transfers, loops, untestable stations, the stop rule).
void TestAndCombineTransfers(const std::vector<StationPrior>& stations,
                             const Eigen::MatrixXd& covariance_rad2,
                             ProcessResult* result);

}  // namespace azt

#endif  // AZT_ESTIMATOR_COMBINATION_TESTS_H_
