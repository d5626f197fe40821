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
// a zero derivative is the same, with half the multiplications. Either
// operand may be the constant.
inline double Times(double x, double y) { return x * y; }
template <int N>
ceres::Jet<double, N> Times(double c, const ceres::Jet<double, N>& x) {
  return ceres::Jet<double, N>(
      c * x.a, c * x.v + Eigen::Matrix<double, N, 1>::Constant(0.0 * x.a));
}
template <int N>
ceres::Jet<double, N> Times(const ceres::Jet<double, N>& x, double c) {
  return Times(c, x);
}

// M v for a constant 3x3 M, summed as Eigen sums the lazy product of
// M.cast<T>() and v: m0 v0 + (m1 v1 + m2 v2) per row.
template <typename T>
Vector3<T> ConstantTimes(const Eigen::Matrix3d& M, const Vector3<T>& v) {
  Vector3<T> r;
  for (int i = 0; i < 3; ++i) {
    r(i) = Times(M(i, 0), v(0)) + (Times(M(i, 1), v(1)) + Times(M(i, 2), v(2)));
  }
  return r;
}

// a b where one of them is constant (double), in the order of Eigen's
// generic quaternion product (quat_product) of the cast quaternions.
template <typename A, typename B>
auto QuaternionProduct(const Eigen::Quaternion<A>& a,
                       const Eigen::Quaternion<B>& b) {
  using T = decltype(Times(a.w(), b.w()));
  return Eigen::Quaternion<T>(Times(a.w(), b.w()) - Times(a.x(), b.x()) -
                                  Times(a.y(), b.y()) - Times(a.z(), b.z()),
                              Times(a.w(), b.x()) + Times(a.x(), b.w()) +
                                  Times(a.y(), b.z()) - Times(a.z(), b.y()),
                              Times(a.w(), b.y()) + Times(a.y(), b.w()) +
                                  Times(a.z(), b.x()) - Times(a.x(), b.z()),
                              Times(a.w(), b.z()) + Times(a.z(), b.w()) +
                                  Times(a.x(), b.y()) - Times(a.y(), b.x()));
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
    // same bits as T(c) * x (detail::Times).
    const Vector3<T> correction =
        detail::ConstantTimes(
            pre.d_bias, Vector3<T>(bias_c - pre.bias_lin_c_rad_s.cast<T>())) +
        detail::ConstantTimes(pre.d_scale,
                              Vector3<T>(scale - pre.scale_lin.cast<T>()));
    const Eigen::Quaternion<T> q_meas =
        detail::QuaternionProduct(pre.delta_q_b, ExpQuaternion(correction));
    const Eigen::Quaternion<T> q_pred =
        detail::QuaternionProduct(Eigen::Quaternion<T>(q_k.conjugate()),
                                  q_earth) *
        q_k1;
    const Vector3<T> r =
        LogQuaternion(Eigen::Quaternion<T>(q_meas.conjugate() * q_pred));
    for (int i = 0; i < 3; ++i) residual[i] = detail::Times(sqrt_info, r(i));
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
