// The figures of `azt process`, `azt allan` and `azt montecarlo` with
// --out DIR (issue 6; the paper's Figs. 3-7). Each figure is a data file
// the tool writes (<name>.dat, plain columns described in its '#' header),
// a gnuplot script (<name>.gp) and, when gnuplot is installed, <name>.png
// and <name>.svg (io/gnuplot.h: all written atomically, no image when
// gnuplot fails). Units at this edge: gon and mgon for angles (process:
// or deg and arcsec with --units deg), s for time,
// deg/h for gyro rates, Hz for frequency.
//
//   process:    heading      integrated heading of each set, all overlaid
//                            (Fig. 5 left)
//               offsets      orientation-offset residuals per set and
//                            direction with +-sigma bars, flagged ones
//                            marked (Fig. 5 right)
//               loops        closed-loop misclosures per set with +-sigma
//                            (Fig. 7), when the sets have loops
//   allan:      allan        Allan deviation of x, y, z with confidence
//                            bands (Fig. 3); allan_x/_y/_z one axis each
//                            with its ARW and BI read-outs
//               psd          Welch PSD per axis (Fig. 4), with --psd
//   montecarlo: montecarlo_<method>  histogram of the errors with the
//                            normal curves of the predicted sigma and of
//                            the empirical mean/SD
#ifndef AZT_APPS_AZT_PLOTS_H_
#define AZT_APPS_AZT_PLOTS_H_

#include <string>
#include <vector>

#include "estimator/noise/allan.h"
#include "estimator/report/process_report.h"
#include "estimator/noise/psd.h"
#include "estimator/result.h"
#include "io/gnuplot.h"
#include "sim/monte_carlo.h"

namespace azt {
namespace cli {

// Flag bits of a transfer in offsets.dat. The flags are the library's
// (estimator/combination_tests.h), the same as in report.txt and
// result.json: one family of transfer and loop tests at family-wise
// alpha 5 %, CombinationCritical.
constexpr int kFlagResidualTest = 1;  // flagged by the transfer w-test
constexpr int kFlagDataSnooping = 2;  // a reading of it removed (batch)

// Creates the output folder (and its parents); InputError when it cannot.
void MakeOutputFolder(const std::string& dir);

// Angles in `units` (gon/mgon by default, or deg/arcsec: --units).
std::vector<PlotResult> WriteProcessPlots(
    const std::string& dir, const ProcessResult& r,
    const AngleFormat& units = AngleFormat(ReportUnits::kGon));

// confidence_level: of the intervals in r (AllanOptions). psd may be null
// (no PSD plot); band: where the PSD's white level is read.
std::vector<PlotResult> WriteAllanPlots(
    const std::string& dir, const std::string& log_name, const AllanResult& r,
    double confidence_level, const PsdResult* psd, double psd_band_low_hz,
    double psd_band_high_hz);

std::vector<PlotResult> WriteMonteCarloPlots(const std::string& dir,
                                             const std::string& scenario_name,
                                             const MonteCarloResult& r);

// Tells on stderr where the images went, or the note of the first plot
// without one (e.g. gnuplot not installed: the data files are still there).
void ReportPlots(const std::string& verb, const std::string& dir,
                 const std::vector<PlotResult>& plots);

}  // namespace cli
}  // namespace azt

#endif  // AZT_APPS_AZT_PLOTS_H_
