// What `azt calibrate` writes and prints about a calibration
// (estimator/batch/calibration.h): the calibration file's content
// (io/calibration_file.h), the report text and the JSON (docs/results.md
// style, units in the key names).
#ifndef AZT_ESTIMATOR_REPORT_CALIBRATION_REPORT_H_
#define AZT_ESTIMATOR_REPORT_CALIBRATION_REPORT_H_

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "estimator/batch/calibration.h"
#include "io/calibration_file.h"

namespace azt {

// The calibration file of a result: `header` with where it comes from
// (azt_version, date_utc, source_campaign_name and _file, imu_id) and
// from r delta (gon) and epsilon (mgon), scale (ppm) with sigmas where
// estimated, the covariance in the file's units (mgon, mgon, ppm), the
// variance factor when the adjustment has redundancy.
CalibrationFile MakeCalibrationFile(const batch::CalibrationResult& r,
                                    CalibrationFile header);

// The report: the parameters with sigma (or why one is not determined), the
// correlation matrix, the global test, the rotations and poses, the notes
// and the path the file is written to.
std::string CalibrationReportText(const batch::CalibrationResult& r,
                                  const CalibrationFile& file,
                                  const std::string& campaign_name,
                                  std::size_t sets,
                                  const std::string& calibration_path);

nlohmann::json CalibrationReportJson(const batch::CalibrationResult& r,
                                     const CalibrationFile& file,
                                     const std::string& campaign_name,
                                     const std::string& calibration_path);

}  // namespace azt

#endif  // AZT_ESTIMATOR_REPORT_CALIBRATION_REPORT_H_
