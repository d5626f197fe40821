// Integration of the gyro rates by the Euler method at the log's rate
// (paper 2.3.3; Atkinson 1989): x_{k+1} = x_k + xdot(x_k, omega_k) dt_k,
// dt_k = t_{k+1} - t_k.
//
// 1D: per case axis, theta_{k+1} = theta_k + (omega_k - b) dt_k. The heading
// (clockwise, about the down axis) is minus the angle about the case z (up)
// axis: heading = heading_0 - theta_z.
//
// 3D: Euler-angle kinematics of paper eq. (1) (Jekeli 2001, p. 112, with
// the (3,3) entry cos(eta) sec(chi)):
//   d/dt (eta, chi, alpha) = E(eta, chi) omega_nb_b,
//   omega_nb_b = C_b_c omega_ib_c - b_b - C_b_n omega_ie_n,
// C_b_n from the current angles, omega_ie_n at the site latitude (the
// transport rate of a platform moving metres in a minute, < 1e-9 rad/s, is
// neglected). Angles are not wrapped, so the yaw track is continuous.
#ifndef AZT_ESTIMATOR_EULER_EULER_INTEGRATION_H_
#define AZT_ESTIMATOR_EULER_EULER_INTEGRATION_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "io/imu_sample.h"
#include "models/rotation.h"

namespace azt {

// Integrated heading (rad, continuous) at the sample times from sample
// `begin` on, with the 3D roll and pitch alongside (0 for 1D).
struct HeadingTrack {
  std::vector<double> time_s;
  std::vector<double> heading_rad;
  std::vector<double> roll_rad;
  std::vector<double> pitch_rad;

  // Linear interpolation in time; clamped at the ends.
  double HeadingAt(double t_s) const;
  EulerZyx AttitudeAt(double t_s) const;
};

// 1D: integrates the case z rate minus bias_z from sample begin on, heading
// starting at heading0_rad.
HeadingTrack IntegrateHeading1d(const std::vector<ImuSample>& samples,
                                std::size_t begin, double bias_z_c_rad_s,
                                double heading0_rad);

// 1D angle (rad) of each case axis from sample begin to sample end (the
// per-axis Euler integral of omega - bias).
Eigen::Vector3d IntegrateAxes1d(const std::vector<ImuSample>& samples,
                                std::size_t begin, std::size_t end,
                                const Eigen::Vector3d& bias_c_rad_s);

// 3D: integrates eq. (1) from sample begin on, starting at attitude0.
HeadingTrack IntegrateAttitude3d(const std::vector<ImuSample>& samples,
                                 std::size_t begin,
                                 const Eigen::Vector3d& gyro_bias_b_rad_s,
                                 const EulerZyx& attitude0,
                                 double latitude_rad);

}  // namespace azt

#endif  // AZT_ESTIMATOR_EULER_EULER_INTEGRATION_H_
