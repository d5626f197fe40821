// Joint prior on the calibration parameters from a calibration file
// (azt calibrate): delta, epsilon (rad) and the gyro scale factors s_x,
// s_y, s_z (dimensionless), with their full covariance Sigma.
//
//   r = L^-1 (x_g - x0_g),   Sigma = L L^T (Cholesky),
//
// x_g the k <= 5 parameters the file gives, in the order delta, epsilon,
// s_x, s_y, s_z; r^T r = (x - x0)^T Sigma^-1 (x - x0), the weighted prior
// of a least-squares adjustment with correlated pseudo-observations
// (e.g. Niemeier, Ausgleichungsrechnung, 2008, ch. 4). The delta
// difference is wrapped to (-pi, pi] so that 0/400 gon cannot enter.
// Linear, so the Jacobians are the constant columns of L^-1: analytic.
// Parameter blocks: delta (1), epsilon (1), scale (3).
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_CALIBRATION_PRIOR_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_CALIBRATION_PRIOR_FACTOR_H_

#include <ceres/cost_function.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace azt {
namespace batch {

class CalibrationPriorFactor : public ceres::CostFunction {
 public:
  // `index` names, for each row of x0 / sigma, the parameter: 0 delta,
  // 1 epsilon, 2 + i scale axis i. sigma must be positive definite.
  CalibrationPriorFactor(std::vector<int> index, const Eigen::VectorXd& x0,
                         const Eigen::MatrixXd& sigma)
      : index_(std::move(index)), x0_(x0) {
    const int k = static_cast<int>(index_.size());
    CHECK_EQ(x0.size(), k);
    CHECK_EQ(sigma.rows(), k);
    CHECK_EQ(sigma.cols(), k);
    Eigen::LLT<Eigen::MatrixXd> llt(sigma);
    CHECK(llt.info() == Eigen::Success) << "prior covariance not PD";
    const Eigen::MatrixXd L = llt.matrixL();
    sqrt_info_ =
        L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(k, k));
    set_num_residuals(k);
    mutable_parameter_block_sizes()->assign({1, 1, 3});
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int k = static_cast<int>(index_.size());
    Eigen::VectorXd d(k);
    for (int j = 0; j < k; ++j) {
      const int p = index_[j];
      const double x = p == 0   ? parameters[0][0]
                       : p == 1 ? parameters[1][0]
                                : parameters[2][p - 2];
      d(j) = x - x0_(j);
      if (p == 0) d(j) = std::remainder(d(j), 2.0 * M_PI);
    }
    Eigen::Map<Eigen::VectorXd>(residuals, k) = sqrt_info_ * d;
    if (jacobians == nullptr) return true;
    const int sizes[3] = {1, 1, 3};
    for (int b = 0; b < 3; ++b) {
      if (jacobians[b] == nullptr) continue;
      // Row-major k x sizes[b].
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                               Eigen::RowMajor>>
          J(jacobians[b], k, sizes[b]);
      J.setZero();
      for (int j = 0; j < k; ++j) {
        const int p = index_[j];
        const int block = p < 2 ? p : 2;
        if (block != b) continue;
        J.col(p < 2 ? 0 : p - 2) = sqrt_info_.col(j);
      }
    }
    return true;
  }

 private:
  std::vector<int> index_;
  Eigen::VectorXd x0_;
  Eigen::MatrixXd sqrt_info_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_CALIBRATION_PRIOR_FACTOR_H_
