// Residuals of a rest whose start holds a modelled first-order settle
// (docs/rests.md, "The settle in the batch").
//
// Where the motion detection fitted a first-order decay at a rest's start
// (estimator/motion_detection.h, StaticPeriod::settle_*), the batch begins
// the rest at t0, where the fitted decay begins, and gives it a settle
// block theta_b (3, rad, body frame) and a time constant tau (1, s): the
// attitude at t is
//   C_n_b(t) = C_n_b_rest Exp(theta_b g(t)),   g(t) = exp(-(t - t0) / tau),
// a rotation about the fixed axis theta_b, so the body rate is exactly
//   omega_b(t) = d(theta_b g) / dt = -(theta_b / tau) g(t)
// and C_n_b_rest is the attitude once the settle has died out (the rest's
// readings, g ~ 0). tau starts at the detection's fit and is estimated
// with theta (a nonlinear pair; a tau <= 0 makes the residual invalid, so
// the solver's step is refused). Each residual is the one of the plain
// rest (gyro_factor.h, static_accel_factor.h, ac_factor.h) with the
// attitude taken at its own epoch, s seconds after t0:
//  * a static gyro chunk [s_a, s_b]: q(s_a) = q_rest Exp(theta g(s_a)) and
//    q(s_b) = q_rest Exp(theta g(s_b)) at the two ends;
//  * the ride's last interval, which ends at t0: its end attitude is
//    q_rest Exp(theta) (g = 1; g(s_end) in general);
//  * levelling over the rest: the mean specific force against the attitude
//    q_rest Exp(theta gbar), gbar the mean of g over the rest's samples at
//    the detection's tau, held (exact for a settle about the vertical,
//    which leaves the specific force in the body frame as it is; for a
//    tilted axis the error is of order |theta|^2 gbar / 2, a tilt of a few
//    1e-6 rad for a degree left at t0, and gbar's change with tau is
//    gbar dtau / tau);
//  * an AC reading at s_r: q_rest Exp(theta g(s_r)).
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

// g(s) = exp(-s / tau) for s seconds after the settle's start; false for a
// tau <= 0 (the residual is then invalid).
template <typename T>
bool SettleG(double s, const T* tau_s, T* g) {
  if (!(tau_s[0] > T(0.0))) return false;
  *g = s == 0.0 ? T(1.0) : exp(-T(s) / tau_s[0]);
  return true;
}

// q_rest Exp(theta_b g), as raw x y z w (the layout the plain factors read).
template <typename T>
void SettledAttitude(const T* q_rest_raw, const T* theta_b_raw, const T& g,
                     T* q_out_raw) {
  const Eigen::Quaternion<T> q_rest =
      Eigen::Map<const Eigen::Quaternion<T>>(q_rest_raw).normalized();
  const Vector3<T> phi_b = Eigen::Map<const Vector3<T>>(theta_b_raw) * g;
  const Eigen::Quaternion<T> q = q_rest * ExpQuaternion(phi_b);
  q_out_raw[0] = q.x();
  q_out_raw[1] = q.y();
  q_out_raw[2] = q.z();
  q_out_raw[3] = q.w();
}

// A static gyro chunk of a settled rest, s_a .. s_b seconds after the
// settle's start. Parameters: q_rest [4], theta_b [3], tau [1], b_c [3],
// s [3].
class GyroSettleStaticFactor {
 public:
  GyroSettleStaticFactor(const PreintegratedRotation* pre,
                         const Eigen::Vector3d& omega_in_n_rad_s,
                         double sigma_rad, double s_start, double s_end)
      : pre_(pre),
        q_earth_(ExpQuaternion(Eigen::Vector3d(omega_in_n_rad_s * pre->dt_s))),
        sqrt_info_(1.0 / sigma_rad),
        s_start_(s_start),
        s_end_(s_end) {}

  template <typename T>
  bool operator()(const T* q_rest, const T* theta_b, const T* tau_s,
                  const T* bias_c, const T* scale, T* residual) const {
    T g_a, g_b;
    if (!SettleG(s_start_, tau_s, &g_a) || !SettleG(s_end_, tau_s, &g_b))
      return false;
    T q_a[4], q_b[4];
    SettledAttitude(q_rest, theta_b, g_a, q_a);
    SettledAttitude(q_rest, theta_b, g_b, q_b);
    GyroResidual(*pre_, q_earth_, sqrt_info_, q_a, q_b, bias_c, scale,
                 residual);
    return true;
  }

  static ceres::CostFunction* Create(const PreintegratedRotation* pre,
                                     const Eigen::Vector3d& omega_in_n_rad_s,
                                     double sigma_rad, double s_start,
                                     double s_end) {
    return new ceres::AutoDiffCostFunction<GyroSettleStaticFactor, 3, 4, 3, 1,
                                           3, 3>(new GyroSettleStaticFactor(
        pre, omega_in_n_rad_s, sigma_rad, s_start, s_end));
  }

 private:
  const PreintegratedRotation* pre_;
  Eigen::Quaterniond q_earth_;
  double sqrt_info_, s_start_, s_end_;
};

// The ride's interval that ends in a settled rest, s_end seconds after the
// settle's start (0 where the rest begins at the settle's start).
// Parameters: q_k [4] (the last knot), q_rest [4], theta_b [3], tau [1],
// b_c [3], s [3].
class GyroIntoSettleFactor {
 public:
  GyroIntoSettleFactor(const PreintegratedRotation* pre,
                       const Eigen::Vector3d& omega_in_n_rad_s,
                       double sigma_rad, double s_end)
      : pre_(pre),
        q_earth_(ExpQuaternion(Eigen::Vector3d(omega_in_n_rad_s * pre->dt_s))),
        sqrt_info_(1.0 / sigma_rad),
        s_end_(s_end) {}

  template <typename T>
  bool operator()(const T* q_k, const T* q_rest, const T* theta_b,
                  const T* tau_s, const T* bias_c, const T* scale,
                  T* residual) const {
    T g_b;
    if (!SettleG(s_end_, tau_s, &g_b)) return false;
    T q_b[4];
    SettledAttitude(q_rest, theta_b, g_b, q_b);
    GyroResidual(*pre_, q_earth_, sqrt_info_, q_k, q_b, bias_c, scale,
                 residual);
    return true;
  }

  static ceres::CostFunction* Create(const PreintegratedRotation* pre,
                                     const Eigen::Vector3d& omega_in_n_rad_s,
                                     double sigma_rad, double s_end) {
    return new ceres::AutoDiffCostFunction<GyroIntoSettleFactor, 3, 4, 4, 3, 1,
                                           3, 3>(
        new GyroIntoSettleFactor(pre, omega_in_n_rad_s, sigma_rad, s_end));
  }

 private:
  const PreintegratedRotation* pre_;
  Eigen::Quaterniond q_earth_;
  double sqrt_info_, s_end_;
};

// Levelling of a settled rest, gbar held (see above). Parameters:
// q_rest [4], theta_b [3].
class StaticAccelSettleFactor {
 public:
  StaticAccelSettleFactor(const Eigen::Vector3d& f_mean_c_m_s2,
                          double sigma_tilt_rad, double g_mean)
      : plain_(f_mean_c_m_s2, sigma_tilt_rad), g_mean_(g_mean) {}

  template <typename T>
  bool operator()(const T* q_rest, const T* theta_b, T* residual) const {
    T q[4];
    SettledAttitude(q_rest, theta_b, T(g_mean_), q);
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

// An AC reading in a settled rest, at its own epoch, s_r seconds after the
// settle's start. Parameters: q_rest [4], theta_b [3], tau [1], delta [1],
// eps [1], o_j [1].
class AcSettleFactor {
 public:
  AcSettleFactor(double hz_rad, double zenith_rad, double sigma_rad,
                 double s_reading)
      : plain_(hz_rad, zenith_rad, sigma_rad), s_reading_(s_reading) {}

  template <typename T>
  bool operator()(const T* q_rest, const T* theta_b, const T* tau_s,
                  const T* delta, const T* epsilon, const T* orientation,
                  T* residual) const {
    T g;
    if (!SettleG(s_reading_, tau_s, &g)) return false;
    T q[4];
    SettledAttitude(q_rest, theta_b, g, q);
    return plain_(q, delta, epsilon, orientation, residual);
  }

  static ceres::CostFunction* Create(double hz_rad, double zenith_rad,
                                     double sigma_rad, double s_reading) {
    return new ceres::AutoDiffCostFunction<AcSettleFactor, 1, 4, 3, 1, 1, 1,
                                           1>(
        new AcSettleFactor(hz_rad, zenith_rad, sigma_rad, s_reading));
  }

 private:
  AcFactor plain_;
  double s_reading_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_SETTLE_FACTOR_H_
