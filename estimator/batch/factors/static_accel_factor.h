// Levelling residual of a static period (issue 5, "static epochs").
//
// At rest the accelerometers measure the specific force f = -g, i.e.
// f_n = (0, 0, -g) in north-east-down, so in the case frame
//   f_c,pred = C_c_b C_n_b^T (0, 0, -g),   C_c_b = diag(1, -1, -1).
// Only its direction carries attitude information (the magnitude tests the
// accelerometer scale, not the attitude), so the residual is the tilt
// between the measured mean direction u_c = mean(f_c) / |mean(f_c)| and
// the predicted unit vector p_c, in two axes e1, e2 perpendicular to u_c:
//   r = (e1 . p_c, e2 . p_c) / sigma_tilt          (rad),
//   sigma_tilt = sqrt(N_a^2 / T + b_a^2) / |mean(f_c)|,
// N_a the accelerometer white noise (m/s^2/sqrt(Hz)), T the period length
// and b_a an accelerometer-bias floor (m/s^2): the bias is common to all
// periods of a set and does not average down. Fixes roll and pitch; blind
// to heading. Parameter: q_n_b [4].
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_STATIC_ACCEL_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_STATIC_ACCEL_FACTOR_H_

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "models/rotation.h"

namespace azt {
namespace batch {

class StaticAccelFactor {
 public:
  StaticAccelFactor(const Eigen::Vector3d& f_mean_c_m_s2, double sigma_tilt_rad)
      : sqrt_info_(1.0 / sigma_tilt_rad) {
    const Eigen::Vector3d u = f_mean_c_m_s2.normalized();
    // Any unit vector not parallel to u starts the perpendicular basis.
    const Eigen::Vector3d a = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                    : Eigen::Vector3d::UnitY();
    e1_c_ = u.cross(a).normalized();
    e2_c_ = u.cross(e1_c_);
  }

  template <typename T>
  bool operator()(const T* q_raw, T* residual) const {
    const Eigen::Quaternion<T> q_n_b =
        Eigen::Map<const Eigen::Quaternion<T>>(q_raw).normalized();
    // C_n_b^T (0, 0, -1): the up direction in body axes.
    const Vector3<T> up_b = q_n_b.conjugate() * Vector3<T>(T(0), T(0), T(-1));
    const Vector3<T> p_c(up_b(0), -up_b(1), -up_b(2));
    residual[0] = T(sqrt_info_) * e1_c_.cast<T>().dot(p_c);
    residual[1] = T(sqrt_info_) * e2_c_.cast<T>().dot(p_c);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& f_mean_c_m_s2,
                                     double sigma_tilt_rad) {
    return new ceres::AutoDiffCostFunction<StaticAccelFactor, 2, 4>(
        new StaticAccelFactor(f_mean_c_m_s2, sigma_tilt_rad));
  }

 private:
  Eigen::Vector3d e1_c_, e2_c_;
  double sqrt_info_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_STATIC_ACCEL_FACTOR_H_
