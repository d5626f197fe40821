// Exact pre-integration of gyro samples on SO(3) between two attitude
// states of the batch adjustment.
//
// Gyro model (case frame c, per axis, IEEE 952 / paper section 2.4.3):
//   omega_meas_c = (1 + s) .* omega_ib_c + b_c + n,
// s the scale-factor errors (unitless), b_c the bias (rad/s), n white noise
// of spectral density ARW. The corrected body rate of sample i is
//   omega_ib_b,i = C_b_c ((omega_meas_c,i - b_c) ./ (1 + s)),
// held constant over [t_i, t_i+1) (rectangle rule; the KVH output is the
// mean rate over its sample period). The body rotation relative to inertial
// space from sample `begin` to sample `end` is then exactly
//   dR_b = prod_{i=begin}^{end-1} Exp(omega_ib_b,i dt_i)
// (Forster et al. 2017, eq. 33, without the gravity/velocity parts).
//
// Re-linearisation: bias and scale move during the adjustment. With the
// right-perturbation Jacobians (Forster eq. 44-45)
//   dR_b(b, s) ~= dR_b(b0, s0) Exp(J_b (b - b0) + J_s (s - s0)),
//   J <- Exp(phi_i)^T J + Jr(phi_i) d phi_i / d(theta),
// with Jr the right Jacobian of SO(3), the first-order error is of the order
// |J dtheta|^2 / 2; the problem re-integrates when |J dtheta| exceeds
// BatchOptions::reintegrate_threshold_rad (1e-6 rad: error < 1e-12 rad).
#ifndef AZT_ESTIMATOR_BATCH_PREINTEGRATION_H_
#define AZT_ESTIMATOR_BATCH_PREINTEGRATION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "io/imu_sample.h"

namespace azt {
namespace batch {

struct PreintegratedRotation {
  std::size_t begin = 0;  // first sample used
  std::size_t end = 0;    // one past the last sample used
  double dt_s = 0.0;      // t(end) - t(begin)
  Eigen::Quaterniond delta_q_b = Eigen::Quaterniond::Identity();
  // Right-perturbation Jacobians of Log(dR) w.r.t. the case-frame bias
  // (rad per rad/s) and the scale factors (rad per unit).
  Eigen::Matrix3d d_bias = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_scale = Eigen::Matrix3d::Zero();
  // Linearisation point.
  Eigen::Vector3d bias_lin_c_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_lin = Eigen::Vector3d::Zero();

  // Rotation vector J_b (b - b0) + J_s (s - s0) of the first-order update.
  Eigen::Vector3d Correction(const Eigen::Vector3d& bias_c_rad_s,
                             const Eigen::Vector3d& scale) const {
    return d_bias * (bias_c_rad_s - bias_lin_c_rad_s) +
           d_scale * (scale - scale_lin);
  }
};

// Duration of sample i: t_{i+1} - t_i, for the last sample of the log the
// nominal period 1 / rate_hz.
double SampleDtS(const std::vector<ImuSample>& samples, std::size_t i,
                 double rate_hz);

// Integrates samples [begin, end) at the linearisation point (bias, scale).
// Requires begin <= end <= samples.size().
PreintegratedRotation Preintegrate(const std::vector<ImuSample>& samples,
                                   std::size_t begin, std::size_t end,
                                   double rate_hz,
                                   const Eigen::Vector3d& bias_c_rad_s,
                                   const Eigen::Vector3d& scale);

// Right Jacobian of SO(3): Jr(phi) = I - (1 - cos t)/t^2 [phi]x
// + (t - sin t)/t^3 [phi]x^2, t = |phi| (Chirikjian 2011; Forster eq. 8).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi);

// ExpSO3(phi) and RightJacobianSO3(phi) with the angle, its sine and
// cosine computed once for both (Preintegrate: one sincos per sample
// instead of two); each matrix by its own function's expression, so the
// same bits.
void ExpAndRightJacobianSO3(const Eigen::Vector3d& phi, Eigen::Matrix3d* exp,
                            Eigen::Matrix3d* jr);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_PREINTEGRATION_H_
