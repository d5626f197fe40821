// Prior on a parameter vector (issue 5, "priors"): r = (x - x0) ./ sigma.
// Used for the switch-on bias (uniform in [-D0, D0] per axis, paper eq. 4:
// sigma = D0 / sqrt(3)), the gyro scale factors (IMU model, ppm), the
// IMU-to-GAP1 misalignment from a calibration and weighted station datums.
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_PRIOR_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_PRIOR_FACTOR_H_

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>

namespace azt {
namespace batch {

template <int N>
class PriorFactor {
 public:
  PriorFactor(const Eigen::Matrix<double, N, 1>& x0,
              const Eigen::Matrix<double, N, 1>& sigma)
      : x0_(x0), sqrt_info_(sigma.cwiseInverse()) {}

  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (int i = 0; i < N; ++i) {
      residual[i] = T(sqrt_info_(i)) * (x[i] - T(x0_(i)));
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Matrix<double, N, 1>& x0,
                                     const Eigen::Matrix<double, N, 1>& sigma) {
    return new ceres::AutoDiffCostFunction<PriorFactor<N>, N, N>(
        new PriorFactor<N>(x0, sigma));
  }

 private:
  Eigen::Matrix<double, N, 1> x0_;
  Eigen::Matrix<double, N, 1> sqrt_info_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_PRIOR_FACTOR_H_
