// Integration of the gyro rates by the Euler method at the log's rate
// (paper 2.3.3; Atkinson 1989): x_{k+1} = x_k + xdot(x_k, omega_k) dt_k,
// dt_k = t_{k+1} - t_k.
//
// 1D: per case axis, theta_{k+1} = theta_k + (omega_k - b) dt_k. The heading
// (clockwise, about the down axis) is minus the angle about the case z (up)
// axis: heading = heading_0 - theta_z.
//
// 3D: the attitude kinematics of paper eq. (1) (Jekeli 2001, p. 112, with
// the (3,3) entry cos(eta) sec(chi)):
//   d/dt (eta, chi, alpha) = E(eta, chi) omega_nb_b,
//   omega_nb_b = C_b_c omega_ib_c - b_b - C_b_n omega_in_n,
// integrated per sample on the rotation itself rather than by an Euler
// step of the angles: with the rate of sample k held over [t_k, t_k+1)
// (the KVH output is the mean rate over its sample period; the batch's
// pre-integration makes the same assumption)
//   C_n_b(k+1) = Exp(-omega_in_n dt) C_n_b(k) Exp(omega_ib_b,k dt),
// omega_ib_b,k = C_b_c omega_ib_c,k - b_b, and the angles taken from
// C_n_b(k+1) (yaw kept continuous). This is exact for rates held over the
// step: dC/dt = C [omega_ib_b x] - [omega_in_n x] C, the frame's rotation
// multiplies from the left and the body's from the right, and the two
// commute (platform_track.h). The Euler step of
// the angles, angles += E omega_nb_b dt, has a first-order error wherever
// roll, pitch and yaw change together: on the hand-held scenario's wobble
// (a few degrees of roll and pitch at 0.5 Hz, a 180 deg turn) noise free
// 1.88, 0.94 and 0.47 mgon at 125, 250 and 500 Hz (test
// EulerOracleScenarios.OneDErrorIsTheTiltProjection); the exact step leaves
// < 0.01 mgon. On a level platform the two agree: the bundled shaft
// example moves by < 1e-6 mgon. omega_in_n = omega_ie_n + omega_en_n is
// the rate of the local-level (NED) frame at the platform's current
// position: the earth rate at its latitude plus the transport rate of its
// ride (estimator/batch/platform_track.h, the same track as the batch
// adjustment's). Over a ride only the integral of omega_en_n matters; its
// down component -dlambda sin(phi) is the meridian convergence (500 m
// east-west at 47 deg: 5.3 mgon of heading), so the heading at every rest
// refers to the local north of that rest's position, as the batch's and
// the simulator's do. A platform that moves metres in a minute has
// omega_en < 1e-9 rad/s, and where the rests' positions are not known (a
// fixed site) omega_in_n is the site's earth rate, as before.
//
// 1D with the frame's rate: the z-gyro bias b_z of the alignment holds the
// vertical earth rate at the alignment's position, so the level heading
// rate is psi_dot = -(omega_z - b_z + w_D(t) - w_D(0)), w_D the down
// component of omega_in_n now and at the alignment (zero on a fixed site).
// Angles are not wrapped, so the yaw track is continuous.
#ifndef AZT_ESTIMATOR_EULER_EULER_INTEGRATION_H_
#define AZT_ESTIMATOR_EULER_EULER_INTEGRATION_H_

#include <cstddef>
#include <functional>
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

// The mean rate of the navigation frame, omega_in_n (rad/s, NED), over
// [t0_s, t1_s] (batch::PlatformTrack::MeanOmegaInNed).
using NavigationRateFn =
    std::function<Eigen::Vector3d(double t0_s, double t1_s)>;

// 1D: integrates the case z rate minus bias_z from sample begin on, heading
// starting at heading0_rad. With nav_rate, the down component of the
// frame's rate less its value at sample begin is taken off too (header).
HeadingTrack IntegrateHeading1d(const std::vector<ImuSample>& samples,
                                std::size_t begin, double bias_z_c_rad_s,
                                double heading0_rad,
                                const NavigationRateFn& nav_rate = {});

// 1D angle (rad) of each case axis from sample begin to sample end (the
// per-axis Euler integral of omega - bias).
Eigen::Vector3d IntegrateAxes1d(const std::vector<ImuSample>& samples,
                                std::size_t begin, std::size_t end,
                                const Eigen::Vector3d& bias_c_rad_s);

// 3D: integrates eq. (1) from sample begin on, starting at attitude0, on a
// fixed site (the earth rate at latitude_rad). Every sample is integrated;
// the track holds every record_step-th of them (begin, begin + step, ...),
// with the values the full track has there.
HeadingTrack IntegrateAttitude3d(const std::vector<ImuSample>& samples,
                                 std::size_t begin,
                                 const Eigen::Vector3d& gyro_bias_b_rad_s,
                                 const EulerZyx& attitude0, double latitude_rad,
                                 std::size_t record_step = 1);
// The same with the navigation frame's rate omega_in_n of each step.
HeadingTrack IntegrateAttitude3d(const std::vector<ImuSample>& samples,
                                 std::size_t begin,
                                 const Eigen::Vector3d& gyro_bias_b_rad_s,
                                 const EulerZyx& attitude0,
                                 const NavigationRateFn& nav_rate,
                                 std::size_t record_step = 1);

}  // namespace azt

#endif  // AZT_ESTIMATOR_EULER_EULER_INTEGRATION_H_
