// Calibration file (docs/campaign.md `calibration: calib.yaml`, written by
// `azt calibrate`): the IMU-to-GAP1 misalignment delta, epsilon and the
// gyro scale factors with their sigmas and joint covariance, in the units
// of the file edges (delta gon, its sigma mgon; epsilon mgon; scale ppm of
// the case axes x fwd, y left, z up, omega_measured = (1 + s) omega_true).
// A parameter the calibration could not determine is null.
//
//   # (comments: what made the file)
//   format: azt-calibration/1
//   azt_version: "0.1.0"
//   date_utc: "2026-12-13T14:05:00Z"
//   source_campaign: {name: "calibration", file: "cal/campaign.yaml"}
//   imu: {id: "KVH 1750 SN 1234"}          # optional
//   imu_to_gap1_offset_gon: 100.43195      # delta, or null
//   imu_to_gap1_offset_sigma_mgon: 84.1
//   imu_to_gap1_tilt_mgon: 14.2            # epsilon, or null
//   imu_to_gap1_tilt_sigma_mgon: 1.9
//   gyro_scale_ppm: [101.3, -35.0, 57.2]   # x, y, z; null where undetermined
//   gyro_scale_sigma_ppm: [8.8, 9.1, 1.1]
//   covariance:                            # of the non-null parameters
//     parameters: [delta, epsilon, gyro_scale_x, gyro_scale_y, gyro_scale_z]
//     units: [mgon, mgon, ppm, ppm, ppm]
//     matrix: [[...], ...]                 # mgon^2, mgon ppm, ppm^2
//   variance_factor: 1.03                  # optional, of the calibration
//
// LoadCalibrationFile refuses with an InputError naming the file, the line
// and what was expected: YAML syntax, unknown or duplicate keys, a wrong
// format tag, values that are not numbers (or null), a sigma that is not
// > 0 for a given value (or given for a null one), a covariance whose
// parameters / units are not those of the non-null values in the order
// above, a matrix of the wrong size, not symmetric, not positive definite,
// or whose diagonal disagrees with the sigmas (relative 1e-4).
#ifndef AZT_IO_CALIBRATION_FILE_H_
#define AZT_IO_CALIBRATION_FILE_H_

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace azt {

struct CalibrationFile {
  std::string path;  // when read: the file
  std::string azt_version;
  std::string date_utc;
  std::string source_campaign_name;
  std::string source_campaign_file;
  std::string imu_id;  // empty: none
  std::optional<double> delta_gon;
  double delta_sigma_mgon = 0.0;
  std::optional<double> epsilon_mgon;
  double epsilon_sigma_mgon = 0.0;
  std::array<std::optional<double>, 3> scale_ppm;
  std::array<double, 3> scale_sigma_ppm = {0.0, 0.0, 0.0};
  // Of the non-null parameters in the order delta, epsilon, scale x, y, z;
  // units mgon, mgon, ppm, ppm, ppm.
  Eigen::MatrixXd covariance;
  std::optional<double> variance_factor;

  // Names of the non-null parameters (the covariance order).
  std::vector<std::string> Parameters() const;
  std::vector<std::string> Units() const;
};

// The documented YAML text of a calibration (covariance must match).
std::string FormatCalibrationFile(const CalibrationFile& calibration);
// Writes it atomically.
void WriteCalibrationFile(const std::string& path,
                          const CalibrationFile& calibration);
// Reads and validates; throws InputError.
CalibrationFile LoadCalibrationFile(const std::string& path);

}  // namespace azt

#endif  // AZT_IO_CALIBRATION_FILE_H_
