// Gyro residual between two attitude states (docs/conventions.md, issue 5).
//
// n is the local NED frame at the platform's current position; it rotates
// w.r.t. inertial space at omega_in_n = omega_ie_n(phi) + omega_en_n (earth
// rate at the current latitude plus transport rate while the platform moves
// over the ellipsoid; platform_track.h gives the mean over each interval,
// the earth rate alone at a fixed site). Over one interval omega_in_n is
// held at that mean, so C_i_n advances by Exp([omega_in_n]x dt) exactly and
//   C_n_b(k+1) = Exp(-[omega_in_n]x dt) C_n_b(k) dR_b,
// with no commutation error against the body rotation (the navigation
// frame's rotation multiplies from the left, the body's from the right), so
// the predicted body increment is
//   dR_b,pred = C_n_b(k)^T Exp(omega_in_n dt) C_n_b(k+1).
// The residual compares it with the pre-integrated measurement
// (estimator/batch/preintegration.h):
//   r = Log( dR_b,meas(b, s)^T dR_b,pred ) / sigma,
//   sigma = ARW * sqrt(dt)  (rad, per axis; ARW in rad/sqrt(s)),
// valid for intervals of 0.1 s or more (real KVH samples are not white,
// docs/conventions.md). Parameters: q_n_b(k) [4], q_n_b(k+1) [4], b_c [3] rad/s, s [3];
// b_c is the set's constant bias or, with the Gauss-Markov drift model, the
// bias of the interval's segment (bias_drift_factor.h).
// The static variant uses one attitude block at both ends (Ceres does not
// allow a block twice in one residual): the static gyro data then observe
// bias + earth rate in the body frame directly.
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_GYRO_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_GYRO_FACTOR_H_

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/batch/preintegration.h"
#include "models/rotation.h"

namespace azt {
namespace batch {

// r = Log(q_meas^-1 q_k^-1 q_earth q_k1) / sigma.
template <typename T>
void GyroResidual(const PreintegratedRotation& pre,
                  const Eigen::Quaterniond& q_earth, double sqrt_info,
                  const T* q_k_raw, const T* q_k1_raw, const T* bias_raw,
                  const T* scale_raw, T* residual) {
  // Normalised so that the residual ignores the (gauge) norm of q.
  const Eigen::Quaternion<T> q_k =
      Eigen::Map<const Eigen::Quaternion<T>>(q_k_raw).normalized();
  const Eigen::Quaternion<T> q_k1 =
      Eigen::Map<const Eigen::Quaternion<T>>(q_k1_raw).normalized();
  const Eigen::Map<const Vector3<T>> bias_c(bias_raw), scale(scale_raw);
  const Vector3<T> correction =
      pre.d_bias.cast<T>() * (bias_c - pre.bias_lin_c_rad_s.cast<T>()) +
      pre.d_scale.cast<T>() * (scale - pre.scale_lin.cast<T>());
  const Eigen::Quaternion<T> q_meas =
      pre.delta_q_b.cast<T>() * ExpQuaternion(correction);
  const Eigen::Quaternion<T> q_pred =
      q_k.conjugate() * q_earth.cast<T>() * q_k1;
  const Vector3<T> r =
      LogQuaternion(Eigen::Quaternion<T>(q_meas.conjugate() * q_pred));
  for (int i = 0; i < 3; ++i) residual[i] = T(sqrt_info) * r(i);
}

class GyroBetweenFactor {
 public:
  // `pre` must outlive the factor; the problem re-integrates it in place.
  GyroBetweenFactor(const PreintegratedRotation* pre,
                    const Eigen::Vector3d& omega_in_n_rad_s, double sigma_rad)
      : pre_(pre),
        q_earth_(ExpQuaternion(Eigen::Vector3d(omega_in_n_rad_s * pre->dt_s))),
        sqrt_info_(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* q_k, const T* q_k1, const T* bias_c, const T* scale,
                  T* residual) const {
    GyroResidual(*pre_, q_earth_, sqrt_info_, q_k, q_k1, bias_c, scale,
                 residual);
    return true;
  }

  static ceres::CostFunction* Create(const PreintegratedRotation* pre,
                                     const Eigen::Vector3d& omega_in_n_rad_s,
                                     double sigma_rad) {
    return new ceres::AutoDiffCostFunction<GyroBetweenFactor, 3, 4, 4, 3, 3>(
        new GyroBetweenFactor(pre, omega_in_n_rad_s, sigma_rad));
  }

 private:
  const PreintegratedRotation* pre_;
  Eigen::Quaterniond q_earth_;
  double sqrt_info_;
};

class GyroStaticFactor {
 public:
  GyroStaticFactor(const PreintegratedRotation* pre,
                   const Eigen::Vector3d& omega_in_n_rad_s, double sigma_rad)
      : pre_(pre),
        q_earth_(ExpQuaternion(Eigen::Vector3d(omega_in_n_rad_s * pre->dt_s))),
        sqrt_info_(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* q, const T* bias_c, const T* scale,
                  T* residual) const {
    GyroResidual(*pre_, q_earth_, sqrt_info_, q, q, bias_c, scale, residual);
    return true;
  }

  static ceres::CostFunction* Create(const PreintegratedRotation* pre,
                                     const Eigen::Vector3d& omega_in_n_rad_s,
                                     double sigma_rad) {
    return new ceres::AutoDiffCostFunction<GyroStaticFactor, 3, 4, 3, 3>(
        new GyroStaticFactor(pre, omega_in_n_rad_s, sigma_rad));
  }

 private:
  const PreintegratedRotation* pre_;
  Eigen::Quaterniond q_earth_;
  double sqrt_info_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_GYRO_FACTOR_H_
