// First-order Gauss-Markov gyro bias drift (issue 5, "optionally a
// Gauss-Markov bias drift at the knots when the IMU model has BI and a
// correlation time").
//
// Model (per case axis, rad/s): the gyro bias of a set is
//   b(t) = b0 + x(t),
// b0 the switch-on offset (prior: uniform in [-D0, D0], sigma D0 / sqrt(3);
// paper eq. 4) and x a stationary first-order Gauss-Markov process
//   dx/dt = -x / tau_c + w,   E[x^2] = sigma_GM^2,
// tau_c = imu.bias_correlation_time_s and sigma_GM = BI * 0.664 / 0.6166
// (the mapping of the simulator, sim/imu_errors.h: the GM Allan deviation
// peaks at 0.6166 sigma_GM, put at the IEEE 952 flicker floor 0.664 BI).
// Its exact discretisation over dt (Maybeck 1979, sec. 4.9; Gelb 1974,
// table 3.8-1) is
//   x_{k+1} = phi x_k + v_k,  phi = exp(-dt / tau_c),
//   v_k ~ N(0, sigma_d^2),    sigma_d^2 = sigma_GM^2 (1 - exp(-2 dt / tau_c)).
// The batch adjustment holds the bias constant over bias segments of a few
// seconds (the segment value is the process at the segment's mid time;
// problem.h argues the spacing) and links consecutive segments with the
// residual
//   r = ((b_{k+1} - b0) - phi (b_k - b0)) / sigma_d          (3 residuals),
// and the first segment with the stationary start
//   r = (b_1 - b0) / sigma_GM                                (3 residuals).
// Units: biases in rad/s (case frame), dt and tau_c in s.
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_BIAS_DRIFT_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_BIAS_DRIFT_FACTOR_H_

#include <ceres/autodiff_cost_function.h>
#include <glog/logging.h>

#include <cmath>

#include "models/imu_noise.h"

namespace azt {
namespace batch {

// sigma_GM / BI = 0.664 / 0.6166 (as sim/imu_errors.h).
inline double GaussMarkovSigmaPerBiasInstability() {
  return kFlickerAllanFloorFactor / kGaussMarkovAllanPeakFactor;
}

// phi and sigma_d of the exact discrete GM step (expm1 for dt << tau_c).
struct GaussMarkovStep {
  double phi = 1.0;
  double sigma_rad_s = 0.0;
};
inline GaussMarkovStep DiscreteGaussMarkov(double sigma_gm_rad_s,
                                           double tau_c_s, double dt_s) {
  CHECK_GT(tau_c_s, 0.0);
  CHECK_GE(dt_s, 0.0);
  GaussMarkovStep s;
  s.phi = std::exp(-dt_s / tau_c_s);
  s.sigma_rad_s = sigma_gm_rad_s * std::sqrt(-std::expm1(-2.0 * dt_s / tau_c_s));
  return s;
}

// Between two bias segments: parameters b_k [3], b_{k+1} [3], b0 [3].
class GaussMarkovBiasFactor {
 public:
  GaussMarkovBiasFactor(double phi, double sigma_rad_s)
      : phi_(phi), sqrt_info_(1.0 / sigma_rad_s) {}

  template <typename T>
  bool operator()(const T* b_k, const T* b_k1, const T* b0,
                  T* residual) const {
    for (int i = 0; i < 3; ++i) {
      residual[i] =
          T(sqrt_info_) * ((b_k1[i] - b0[i]) - T(phi_) * (b_k[i] - b0[i]));
    }
    return true;
  }

  static ceres::CostFunction* Create(const GaussMarkovStep& step) {
    CHECK_GT(step.sigma_rad_s, 0.0);
    return new ceres::AutoDiffCostFunction<GaussMarkovBiasFactor, 3, 3, 3, 3>(
        new GaussMarkovBiasFactor(step.phi, step.sigma_rad_s));
  }

 private:
  double phi_;
  double sqrt_info_;
};

// Stationary start of the first segment: parameters b_1 [3], b0 [3].
class GaussMarkovStartFactor {
 public:
  explicit GaussMarkovStartFactor(double sigma_gm_rad_s)
      : sqrt_info_(1.0 / sigma_gm_rad_s) {}

  template <typename T>
  bool operator()(const T* b_1, const T* b0, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = T(sqrt_info_) * (b_1[i] - b0[i]);
    return true;
  }

  static ceres::CostFunction* Create(double sigma_gm_rad_s) {
    CHECK_GT(sigma_gm_rad_s, 0.0);
    return new ceres::AutoDiffCostFunction<GaussMarkovStartFactor, 3, 3, 3>(
        new GaussMarkovStartFactor(sigma_gm_rad_s));
  }

 private:
  double sqrt_info_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_BIAS_DRIFT_FACTOR_H_
