#include "estimator/batch/preintegration.h"

#include <glog/logging.h>

#include <cmath>

#include "models/conventions.h"
#include "models/rotation.h"

namespace azt {
namespace batch {

double SampleDtS(const std::vector<ImuSample>& samples, std::size_t i,
                 double rate_hz) {
  if (i + 1 < samples.size()) return samples[i + 1].time_s - samples[i].time_s;
  return 1.0 / rate_hz;
}

Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi) {
  const double t_sq = phi.squaredNorm();
  const Eigen::Matrix3d K = Skew(phi);
  if (t_sq < 1e-10) {
    // Taylor series; the next terms are O(t^3) < 1e-15.
    return Eigen::Matrix3d::Identity() - 0.5 * K + (1.0 / 6.0) * K * K;
  }
  const double t = std::sqrt(t_sq);
  return Eigen::Matrix3d::Identity() - ((1.0 - std::cos(t)) / t_sq) * K +
         ((t - std::sin(t)) / (t_sq * t)) * K * K;
}

void ExpAndRightJacobianSO3(const Eigen::Vector3d& phi, Eigen::Matrix3d* exp,
                            Eigen::Matrix3d* jr) {
  const double t_sq = phi.squaredNorm();
  const Eigen::Matrix3d K = Skew(phi);
  if (t_sq < 1e-10) {
    *exp = Eigen::Matrix3d::Identity() + K + 0.5 * K * K;
    *jr = Eigen::Matrix3d::Identity() - 0.5 * K + (1.0 / 6.0) * K * K;
    return;
  }
  const double t = std::sqrt(t_sq);
  const double sin_t = std::sin(t);
  const double cos_t = std::cos(t);
  *exp = Eigen::Matrix3d::Identity() + (sin_t / t) * K +
         ((1.0 - cos_t) / t_sq) * K * K;
  *jr = Eigen::Matrix3d::Identity() - ((1.0 - cos_t) / t_sq) * K +
        ((t - sin_t) / (t_sq * t)) * K * K;
}

PreintegratedRotation Preintegrate(const std::vector<ImuSample>& samples,
                                   std::size_t begin, std::size_t end,
                                   double rate_hz,
                                   const Eigen::Vector3d& bias_c_rad_s,
                                   const Eigen::Vector3d& scale) {
  CHECK_LE(begin, end);
  CHECK_LE(end, samples.size());
  PreintegratedRotation p;
  p.begin = begin;
  p.end = end;
  p.bias_lin_c_rad_s = bias_c_rad_s;
  p.scale_lin = scale;
  const Eigen::Matrix3d C_b_c = CaseToBody();
  const Eigen::Vector3d inv_one_plus_s =
      (Eigen::Vector3d::Ones() + scale).cwiseInverse();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = begin; i < end; ++i) {
    const double dt = SampleDtS(samples, i, rate_hz);
    const Eigen::Vector3d omega_c = (samples[i].omega_ib_c_rad_s - bias_c_rad_s)
                                        .cwiseProduct(inv_one_plus_s);
    const Eigen::Vector3d phi_b = C_b_c * omega_c * dt;
    Eigen::Matrix3d dR, Jr;
    ExpAndRightJacobianSO3(phi_b, &dR, &Jr);
    // d phi_b / d b_c = -dt C_b_c diag(1/(1+s));
    // d phi_b / d s   = -dt C_b_c diag(omega_c / (1+s)).
    const Eigen::Matrix3d dphi_db =
        -dt * C_b_c * inv_one_plus_s.asDiagonal().toDenseMatrix();
    const Eigen::Matrix3d dphi_ds =
        -dt * C_b_c *
        omega_c.cwiseProduct(inv_one_plus_s).asDiagonal().toDenseMatrix();
    p.d_bias = dR.transpose() * p.d_bias + Jr * dphi_db;
    p.d_scale = dR.transpose() * p.d_scale + Jr * dphi_ds;
    R = R * dR;
    p.dt_s += dt;
  }
  // Re-orthonormalise through the quaternion (products of ~1e4 Rodrigues
  // matrices drift by ~1e-13).
  p.delta_q_b = RotationToQuaternion(Matrix3<double>(R)).normalized();
  return p;
}

}  // namespace batch
}  // namespace azt
