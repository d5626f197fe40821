// The numbers the figures of `azt process --out` and `azt montecarlo --out`
// show (apps/azt/plots.cc writes them as gnuplot data and scripts): the
// orientation-offset residuals of a direction with the flags of the model
// tests, and the histogram of Monte Carlo errors with its normal curves.
//
// The flags are not tested again here: they are the library's
// (estimator/combination_tests.h, TransferResult::flagged), the same as in
// report.txt and result.json. The residuals are taken to the mean of the
// unflagged transfers of the direction, so that a flagged transfer stands
// out; the report's DirectionSummary (pipeline.h) is the mean of all of them.
#ifndef AZT_ESTIMATOR_REPORT_PLOT_DATA_H_
#define AZT_ESTIMATOR_REPORT_PLOT_DATA_H_

#include <string>
#include <vector>

#include "estimator/result.h"

namespace azt {

// The transfers of one direction (Fig. 5 right).
struct DirectionResiduals {
  double mean_rad = 0.0;  // of the unflagged transfers
  double sd_mgon = 0.0;   // empirical, n - 1, of the unflagged transfers
  int accepted = 0;       // unflagged transfers
  // Per transfer, in the order given: offset minus mean_rad (mgon), the
  // library's w (NaN where untestable) and its flag.
  std::vector<double> residual_mgon, w;
  std::vector<bool> flagged;
};

// The transfers of r from `from` to `to`, in result order.
std::vector<const TransferResult*> TransfersOfDirection(
    const ProcessResult& r, const std::string& from, const std::string& to);

// Residuals of the transfers' orientation offsets. reference_rad: a value
// near their mean (the direction's reported mean), so that the arithmetic
// mean is free of the 0/400 gon wrap.
DirectionResiduals ComputeDirectionResiduals(
    const std::vector<const TransferResult*>& transfers, double reference_rad);

// Closed loops of the same path ("A-B-A"), in order of first appearance
// (Fig. 7: one series per path).
struct LoopPath {
  std::string path;
  std::vector<const LoopMisclosure*> loops;
};
std::vector<LoopPath> LoopsByPath(const std::vector<LoopMisclosure>& loops);

// Mean and empirical SD (n - 1; 0 for fewer than two) of misclosures: per
// path in the loops plot, over all loops in the report's summary.
struct MisclosureStats {
  int count = 0;
  double mean_rad = 0.0;
  double sd_rad = 0.0;
};
MisclosureStats ComputeMisclosureStats(
    const std::vector<const LoopMisclosure*>& loops);

// Density of the standard normal distribution at z, and of N(mean, sd^2)
// at x (sd > 0).
double StandardNormalPdf(double z);
double NormalPdf(double x, double mean, double sd);

// Histogram of errors (Monte Carlo, mgon) over a range that holds every
// error and +-3.5 sigma of both normal curves, N(0, sigma_predicted) and
// N(mean, sd) (a curve with sigma 0 is left out), in sqrt(n) bins, 5 to 50.
struct ErrorHistogram {
  double low_mgon = 0.0;
  double high_mgon = 0.0;
  double bin_width_mgon = 0.0;
  std::vector<int> counts;
};
// errors_mgon must not be empty.
ErrorHistogram MakeErrorHistogram(const std::vector<double>& errors_mgon,
                                  double mean_mgon, double sd_mgon,
                                  double sigma_predicted_mgon);

// The normal density N(mean, sd^2) at x scaled to the histogram's counts per
// bin (n * width * pdf); NaN when sd is not positive.
double ExpectedCountPerBin(const ErrorHistogram& h, int n, double x,
                           double mean, double sd);

}  // namespace azt

#endif  // AZT_ESTIMATOR_REPORT_PLOT_DATA_H_
