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
#include <ceres/jet.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <type_traits>

#include "estimator/batch/preintegration.h"
#include "models/rotation.h"

namespace azt {
namespace batch {

namespace detail {

// c x for a constant c, in the bits of ceres::Jet's product of the
// constant Jet T(c) (no derivative part) and x, which is
// (c x.a, c x.v + 0 x.a): the zero term is kept, so that even the sign of
// a zero derivative is the same, with half the multiplications.
inline double TimesConstant(double c, double x) { return c * x; }
template <int N>
ceres::Jet<double, N> TimesConstant(double c, const ceres::Jet<double, N>& x) {
  return ceres::Jet<double, N>(
      c * x.a, c * x.v + Eigen::Matrix<double, N, 1>::Constant(0.0 * x.a));
}

// M v for a constant 3x3 M, summed as Eigen sums the lazy product of
// M.cast<T>() and v: m0 v0 + (m1 v1 + m2 v2) per row.
template <typename T>
Vector3<T> ConstantTimes(const Eigen::Matrix3d& M, const Vector3<T>& v) {
  Vector3<T> r;
  for (int i = 0; i < 3; ++i) {
    r(i) = TimesConstant(M(i, 0), v(0)) +
           (TimesConstant(M(i, 1), v(1)) + TimesConstant(M(i, 2), v(2)));
  }
  return r;
}

// a b with a constant a (left) or b (right), in the order of Eigen's
// generic quaternion product (quat_product) of the cast quaternion.
template <typename T>
Eigen::Quaternion<T> ConstantTimes(const Eigen::Quaterniond& a,
                                   const Eigen::Quaternion<T>& b) {
  return Eigen::Quaternion<T>(
      TimesConstant(a.w(), b.w()) - TimesConstant(a.x(), b.x()) -
          TimesConstant(a.y(), b.y()) - TimesConstant(a.z(), b.z()),
      TimesConstant(a.w(), b.x()) + TimesConstant(a.x(), b.w()) +
          TimesConstant(a.y(), b.z()) - TimesConstant(a.z(), b.y()),
      TimesConstant(a.w(), b.y()) + TimesConstant(a.y(), b.w()) +
          TimesConstant(a.z(), b.x()) - TimesConstant(a.x(), b.z()),
      TimesConstant(a.w(), b.z()) + TimesConstant(a.z(), b.w()) +
          TimesConstant(a.x(), b.y()) - TimesConstant(a.y(), b.x()));
}
template <typename T>
Eigen::Quaternion<T> TimesConstant(const Eigen::Quaternion<T>& a,
                                   const Eigen::Quaterniond& b) {
  return Eigen::Quaternion<T>(
      TimesConstant(b.w(), a.w()) - TimesConstant(b.x(), a.x()) -
          TimesConstant(b.y(), a.y()) - TimesConstant(b.z(), a.z()),
      TimesConstant(b.x(), a.w()) + TimesConstant(b.w(), a.x()) +
          TimesConstant(b.z(), a.y()) - TimesConstant(b.y(), a.z()),
      TimesConstant(b.y(), a.w()) + TimesConstant(b.w(), a.y()) +
          TimesConstant(b.x(), a.z()) - TimesConstant(b.z(), a.x()),
      TimesConstant(b.z(), a.w()) + TimesConstant(b.w(), a.z()) +
          TimesConstant(b.y(), a.x()) - TimesConstant(b.x(), a.y()));
}

}  // namespace detail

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
  if constexpr (std::is_same_v<T, double>) {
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
  } else {
    // Jets: the constants' products without their zero derivatives, the
    // same bits as T(c) * x (detail::TimesConstant).
    const Vector3<T> correction =
        detail::ConstantTimes(
            pre.d_bias, Vector3<T>(bias_c - pre.bias_lin_c_rad_s.cast<T>())) +
        detail::ConstantTimes(pre.d_scale,
                              Vector3<T>(scale - pre.scale_lin.cast<T>()));
    const Eigen::Quaternion<T> q_meas =
        detail::ConstantTimes(pre.delta_q_b, ExpQuaternion(correction));
    const Eigen::Quaternion<T> q_pred =
        detail::TimesConstant(q_k.conjugate(), q_earth) * q_k1;
    const Vector3<T> r =
        LogQuaternion(Eigen::Quaternion<T>(q_meas.conjugate() * q_pred));
    for (int i = 0; i < 3; ++i)
      residual[i] = detail::TimesConstant(sqrt_info, r(i));
  }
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
