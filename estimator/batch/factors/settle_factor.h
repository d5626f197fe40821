// Residuals of a rest whose start holds a modelled first-order settle
// (docs/rests.md, "The settle in the batch").
//
// Where the motion detection fitted a first-order decay at a rest's start
// (estimator/motion_detection.h, StaticPeriod::settle_*), the batch begins
// the rest at the settle's start t0 and gives it a settle block theta_b
// (3, rad, body frame): the attitude at t is
//   C_n_b(t) = C_n_b_rest Exp(theta_b g(t)),   g(t) = exp(-(t - t0) / tau),
// a rotation about the fixed axis theta_b, so the body rate is exactly
//   omega_b(t) = d(theta_b g) / dt = -(theta_b / tau) g(t)
// and C_n_b_rest is the attitude once the settle has died out (the rest's
// readings, g ~ 0). tau is the detection's fitted time constant (held
// fixed: the batch problem is then linear in theta_b). Each residual is the
// one of the plain rest (gyro_factor.h, static_accel_factor.h,
// ac_factor.h) with the attitude taken at its own epoch:
//  * a static gyro chunk [t_a, t_b]: q(t_a) = q_rest Exp(theta g_a) and
//    q(t_b) = q_rest Exp(theta g_b) at the two ends;
//  * the ride's last interval, which ends at t0: its end attitude is
//    q_rest Exp(theta) (g = 1; g_end in general);
//  * levelling over the rest: the mean specific force against the attitude
//    q_rest Exp(theta gbar), gbar the mean of g over the rest's samples
//    (exact to first order in theta; the error of order |theta|^2 gbar is
//    below 1e-8 rad for the tenths of a degree the settle has left at t0);
//  * an AC reading at t_r: q_rest Exp(theta g(t_r)).
// Derivatives by ceres::AutoDiffCostFunction (checked numerically in
// tests/estimator/batch/settle_model_test.cc).
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_SETTLE_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_SETTLE_FACTOR_H_

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/batch/factors/ac_factor.h"
#include "estimator/batch/factors/gyro_factor.h"
#include "estimator/batch/factors/static_accel_factor.h"
#include "estimator/batch/preintegration.h"
#include "models/rotation.h"

namespace azt {
namespace batch {

// q_rest Exp(theta_b g), as raw x y z w (the layout the plain factors read).
template <typename T>
void SettledAttitude(const T* q_rest_raw, const T* theta_b_raw, double g,
                     T* q_out_raw) {
  const Eigen::Quaternion<T> q_rest =
      Eigen::Map<const Eigen::Quaternion<T>>(q_rest_raw).normalized();
  const Vector3<T> phi_b = Eigen::Map<const Vector3<T>>(theta_b_raw) * T(g);
  const Eigen::Quaternion<T> q = q_rest * ExpQuaternion(phi_b);
  q_out_raw[0] = q.x();
  q_out_raw[1] = q.y();
  q_out_raw[2] = q.z();
  q_out_raw[3] = q.w();
}

// A static gyro chunk of a settled rest. Parameters: q_rest [4],
// theta_b [3], b_c [3], s [3].
class GyroSettleStaticFactor {
 public:
  GyroSettleStaticFactor(const PreintegratedRotation* pre,
                         const Eigen::Vector3d& omega_in_n_rad_s,
                         double sigma_rad, double g_start, double g_end)
      : pre_(pre),
        q_earth_(ExpQuaternion(Eigen::Vector3d(omega_in_n_rad_s * pre->dt_s))),
        sqrt_info_(1.0 / sigma_rad),
        g_start_(g_start),
        g_end_(g_end) {}

  template <typename T>
  bool operator()(const T* q_rest, const T* theta_b, const T* bias_c,
                  const T* scale, T* residual) const {
    T q_a[4], q_b[4];
    SettledAttitude(q_rest, theta_b, g_start_, q_a);
    SettledAttitude(q_rest, theta_b, g_end_, q_b);
    GyroResidual(*pre_, q_earth_, sqrt_info_, q_a, q_b, bias_c, scale,
                 residual);
    return true;
  }

  static ceres::CostFunction* Create(const PreintegratedRotation* pre,
                                     const Eigen::Vector3d& omega_in_n_rad_s,
                                     double sigma_rad, double g_start,
                                     double g_end) {
    return new ceres::AutoDiffCostFunction<GyroSettleStaticFactor, 3, 4, 3, 3,
                                           3>(new GyroSettleStaticFactor(
        pre, omega_in_n_rad_s, sigma_rad, g_start, g_end));
  }

 private:
  const PreintegratedRotation* pre_;
  Eigen::Quaterniond q_earth_;
  double sqrt_info_, g_start_, g_end_;
};

// The ride's interval that ends in a settled rest. Parameters: q_k [4]
// (the last knot), q_rest [4], theta_b [3], b_c [3], s [3].
class GyroIntoSettleFactor {
 public:
  GyroIntoSettleFactor(const PreintegratedRotation* pre,
                       const Eigen::Vector3d& omega_in_n_rad_s,
                       double sigma_rad, double g_end)
      : pre_(pre),
        q_earth_(ExpQuaternion(Eigen::Vector3d(omega_in_n_rad_s * pre->dt_s))),
        sqrt_info_(1.0 / sigma_rad),
        g_end_(g_end) {}

  template <typename T>
  bool operator()(const T* q_k, const T* q_rest, const T* theta_b,
                  const T* bias_c, const T* scale, T* residual) const {
    T q_b[4];
    SettledAttitude(q_rest, theta_b, g_end_, q_b);
    GyroResidual(*pre_, q_earth_, sqrt_info_, q_k, q_b, bias_c, scale,
                 residual);
    return true;
  }

  static ceres::CostFunction* Create(const PreintegratedRotation* pre,
                                     const Eigen::Vector3d& omega_in_n_rad_s,
                                     double sigma_rad, double g_end) {
    return new ceres::AutoDiffCostFunction<GyroIntoSettleFactor, 3, 4, 4, 3, 3,
                                           3>(
        new GyroIntoSettleFactor(pre, omega_in_n_rad_s, sigma_rad, g_end));
  }

 private:
  const PreintegratedRotation* pre_;
  Eigen::Quaterniond q_earth_;
  double sqrt_info_, g_end_;
};

// Levelling of a settled rest. Parameters: q_rest [4], theta_b [3].
class StaticAccelSettleFactor {
 public:
  StaticAccelSettleFactor(const Eigen::Vector3d& f_mean_c_m_s2,
                          double sigma_tilt_rad, double g_mean)
      : plain_(f_mean_c_m_s2, sigma_tilt_rad), g_mean_(g_mean) {}

  template <typename T>
  bool operator()(const T* q_rest, const T* theta_b, T* residual) const {
    T q[4];
    SettledAttitude(q_rest, theta_b, g_mean_, q);
    return plain_(q, residual);
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& f_mean_c_m_s2,
                                     double sigma_tilt_rad, double g_mean) {
    return new ceres::AutoDiffCostFunction<StaticAccelSettleFactor, 2, 4, 3>(
        new StaticAccelSettleFactor(f_mean_c_m_s2, sigma_tilt_rad, g_mean));
  }

 private:
  StaticAccelFactor plain_;
  double g_mean_;
};

// An AC reading in a settled rest, at its own epoch. Parameters:
// q_rest [4], theta_b [3], delta [1], eps [1], o_j [1].
class AcSettleFactor {
 public:
  AcSettleFactor(double hz_rad, double zenith_rad, double sigma_rad, double g)
      : plain_(hz_rad, zenith_rad, sigma_rad), g_(g) {}

  template <typename T>
  bool operator()(const T* q_rest, const T* theta_b, const T* delta,
                  const T* epsilon, const T* orientation, T* residual) const {
    T q[4];
    SettledAttitude(q_rest, theta_b, g_, q);
    return plain_(q, delta, epsilon, orientation, residual);
  }

  static ceres::CostFunction* Create(double hz_rad, double zenith_rad,
                                     double sigma_rad, double g) {
    return new ceres::AutoDiffCostFunction<AcSettleFactor, 1, 4, 3, 1, 1, 1>(
        new AcSettleFactor(hz_rad, zenith_rad, sigma_rad, g));
  }

 private:
  AcFactor plain_;
  double g_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_SETTLE_FACTOR_H_
