// azt conventions, stated once for the whole code base.
//
// Units
//   Inside the code: SI units and radians. Gon (400 gon = 360 deg), degrees
//   and mgon appear only at file and report edges; every variable names its
//   unit (azimuth_rad, latitude_deg, sigma_mgon).
//
// Frames (a variable v_x is expressed in frame x; C_a_b maps b to a:
// v_a = C_a_b * v_b; omega_ab_c is the rate of frame b relative to frame a,
// expressed in c)
//   i  inertial frame.
//   e  earth-fixed frame (WGS84 ECEF).
//   n  navigation frame: local level north-east-down (NED) at the platform.
//   l  local level east-north-up (ENU); used only for scenario positions
//      and the autocollimation geometry of docs/conventions.md.
//   c  IMU case frame: the sensor case axes after the imu.axes remap,
//      x forward, y left, z up (upright and level the accelerometer z reads
//      about +1 g). Gyro and accelerometer samples live in this frame.
//   b  body frame forward-right-down: the case axes with y and z negated,
//      C_b_c = diag(1, -1, -1). Attitude angles refer to this frame.
//
// Attitude
//   Aerospace z-y-x Euler angles of b in n: yaw alpha (heading, clockwise
//   from north), pitch chi (positive with x pointing up), roll eta
//   (positive with the right side down). With Jekeli's frame rotations
//   R1, R2, R3 (R1(t) = [1 0 0; 0 cos t sin t; 0 -sin t cos t]),
//     C_n_b = R3(-alpha) R2(-chi) R1(-eta)
//   (paper eq. 2 corrected: the seed's last factor R3 must read R1), i.e.
//   the active rotations Rz(alpha) Ry(chi) Rx(eta).
//   The heading of the platform is the azimuth of the horizontal projection
//   of body x; for z-y-x angles this is exactly alpha.
//
// Quaternions
//   Eigen::Quaternion stores [x y z w]; ceres::EigenQuaternionManifold
//   matches that order. A quaternion q_n_b maps b to n like C_n_b.
//
// Azimuths and station orientations
//   Azimuth, Hz and heading: clockwise from north. Station orientation o_j:
//   azimuth = Hz + o_j (mod 400 gon). Orientation offset of a transfer
//   A -> B: o_B - o_A wrapped to (-200, 200] gon.
//
// Earth
//   WGS84 through GeographicLib, normal gravity. Earth rate in NED:
//   omega_ie_n = w (cos phi, 0, -sin phi), w = 7.292115e-5 rad/s.
//
// Time
//   Seconds on the IMU log's own time scale (docs/conventions.md).
#ifndef AZT_MODELS_CONVENTIONS_H_
#define AZT_MODELS_CONVENTIONS_H_

#include <Eigen/Core>

namespace azt {

// Rotation from the case frame c (x fwd, y left, z up) to the body frame b
// (x fwd, y right, z down). It is its own inverse.
inline Eigen::Matrix3d CaseToBody() {
  return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
}

}  // namespace azt

#endif  // AZT_MODELS_CONVENTIONS_H_
