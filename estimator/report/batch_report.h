// The batch adjustment in the shape of the pipeline's results
// (estimator/result.h), and its docs/results.md extras for `azt process --method
// batch`: variance_factor, global_test {statistic, quantile, passed},
// outliers [{set, observation, w}], covariance {parameters, units, matrix}.
// Gon, mgon, deg/h and ppm appear only here, at the edge.
#ifndef AZT_ESTIMATOR_REPORT_BATCH_REPORT_H_
#define AZT_ESTIMATOR_REPORT_BATCH_REPORT_H_

#include <nlohmann/json.hpp>

#include "estimator/batch/problem.h"
#include "estimator/result.h"
#include "estimator/set_data.h"

namespace azt {
namespace batch {

// method = kBatch; per set its static periods and transfers; transfers,
// stations (joint adjustment), loop misclosures (consecutive transfers of a
// set that return to their first station, with sigma from the per-ride
// covariance) and the per-direction summary.
ProcessResult BatchToProcessResult(const CampaignData& data,
                                   const BatchResult& result);

// The batch-only keys of docs/results.md plus diagnostics (AC redundancy numbers,
// w-tests, MDBs, calibration, per-set biases, messages). Covariance
// matrix entries are in unit_i * unit_j of the named units: angles in
// mgon, biases in deg/h, scale factors in ppm. Stations and calibration
// come from the joint adjustment, transfers from the per-ride ones; the
// cross terms between the two (separate adjustments) are reported as 0.
nlohmann::json BatchExtrasToJson(const BatchResult& result);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_REPORT_BATCH_REPORT_H_
