// Calibration of the IMU-to-GAP1 misalignment (delta, epsilon; docs/conventions.md, 2)
// and the gyro scale factors s_x, s_y, s_z (case axes; omega_measured =
// (1 + s) omega_true + bias) from a calibration campaign: `azt calibrate`.
//
// It is the batch adjustment (problem.h) with delta, epsilon and the scale
// factors estimated without prior, whatever the campaign says for them.
// What determines what (and what a campaign must therefore contain):
//  * delta: Hz + o_j = heading + delta needs an absolute heading, and the
//    only one an IMU has is gyrocompassing: the horizontal earth rate
//    Omega cos(phi) seen in the static periods. A known station o_j is
//    required (else delta and all o_j share a null direction), and static
//    periods at several headings (e.g. 4 positions 90 deg apart) separate
//    the horizontal gyro biases from the earth rate. Expect
//      sigma_delta ~ ARW / (Omega cos(phi) sqrt(T_static / 2)),
//    e.g. KVH 1750 (2.67e-6 rad/sqrt(s)) at 47.4 deg, 1400 s of statics:
//    2.1e-3 rad = 0.13 gon; a tactical-grade IMU is no north finder.
//  * epsilon: at V = 100 gon and level, dA/d(eps) = 0 (docs/conventions.md: A = beta +
//    arccos(-cot V e_U / |e_h|)); it is seen through tilts of the platform
//    towards the line of sight (dA/d(eps) ~ tilt angle) or zenith angles
//    away from 100 gon (dA/d(eps) ~ cot V).
//  * s_i: the rotation error s_i * integral(omega_i dt) over a ride between
//    static periods, checked by the AC readings (heading) and the
//    accelerometers (roll, pitch) afterwards: large rotations about each
//    axis are needed (z: turning table; x: rolled over; y: turned while on
//    its side). Both turning directions separate s from the bias.
// Observability policy: a scale axis whose largest rotation between two
// static periods is below `min_axis_rotation_rad` is fixed at 0 with a
// message naming the axis and the rotation it needs; after the adjustment
// a parameter whose sigma exceeds its bound (max_epsilon_sigma_rad,
// max_scale_sigma) is fixed and the adjustment repeated; epsilon fixed by
// the batch's rank check gets a message with the tilts and zenith angles
// the poses had. No known station with readings: InputError.
#ifndef AZT_ESTIMATOR_BATCH_CALIBRATION_H_
#define AZT_ESTIMATOR_BATCH_CALIBRATION_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/set_data.h"

namespace azt {
namespace batch {

struct CalibrationOptions {
  BatchOptions batch;  // its delta / epsilon / scale settings are overridden
  // A scale axis needs a rotation of at least this between two static
  // periods (1 rad = 63.7 gon; a 360 deg turn gives 6.3 rad).
  double min_axis_rotation_rad = 1.0;
  // Beyond these a-posteriori sigmas a parameter counts as not determined:
  // 100 mgon of eps changes a reading at 7 deg tilt by ~12 mgon; 1000 ppm
  // of scale is ten times a FOG's data-sheet scale-factor error.
  double max_epsilon_sigma_rad = 100.0 * 3.14159265358979323846 / 200000.0;
  double max_scale_sigma = 1e-3;
};

// A static period with AC readings, as the calibration saw it.
struct CalibrationPose {
  std::string set;
  int period = -1;  // 0-based
  int readings = 0;
  double tilt_rad = 0.0;  // angle of the body z axis from the vertical
  double zenith_min_rad = 0.0, zenith_max_rad = 0.0;
};

struct CalibrationResult {
  BatchResult batch;  // the final adjustment
  bool delta_estimated = false, epsilon_estimated = false;
  std::array<bool, 3> scale_estimated = {false, false, false};
  double delta_rad = 0.0, delta_sigma_rad = 0.0;
  double epsilon_rad = 0.0, epsilon_sigma_rad = 0.0;
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_sigma = Eigen::Vector3d::Zero();
  // Covariance of the estimated ones, in the order delta, epsilon,
  // gyro_scale_x, _y, _z (names as in `parameters`; rad, rad, 1).
  std::vector<std::string> parameters;
  Eigen::MatrixXd covariance;
  Eigen::MatrixXd Correlation() const;
  // Largest rotation about each case axis between two static periods.
  Eigen::Vector3d max_ride_rotation_rad = Eigen::Vector3d::Zero();
  std::vector<CalibrationPose> poses;
  std::vector<std::string> messages;  // overrides, fixed parameters
};

// Throws InputError (file = campaign name) when the campaign cannot
// calibrate (no known station with readings, delta undetermined, ...).
CalibrationResult RunCalibration(const CampaignData& campaign,
                                 const CalibrationOptions& options);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_CALIBRATION_H_
