// Attitude manifold of the batch adjustment: a unit quaternion q_n_b
// (Eigen order x y z w, models/conventions.h) perturbed on the left by a
// full rotation vector phi_n in the navigation frame,
//   Plus(q, phi) = Exp(phi) * q,   Minus(p, q) = Log(p * q^-1).
// The tangent is the classic INS attitude error (psi angle) in north-east-
// down: its third component is, for a level platform, the heading error.
// Covariances of attitude blocks are therefore directly in NED radians,
// which is what the transfer statistics need. (ceres::EigenQuaternionManifold
// perturbs on the left too, but by half the rotation vector; this one
// avoids the factor 2 in every reported sigma.)
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_SO3_MANIFOLD_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_SO3_MANIFOLD_H_

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "models/rotation.h"

namespace azt {
namespace batch {

class So3LeftManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }

  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override {
    const Eigen::Map<const Eigen::Quaterniond> q(x);
    const Eigen::Map<const Eigen::Vector3d> phi(delta);
    Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
    out = (ExpQuaternion(Eigen::Vector3d(phi)) * q).normalized();
    return true;
  }

  // d Plus / d phi at phi = 0, 4x3 row-major: 1/2 [w I - [v]x ; -v^T].
  bool PlusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Vector3d v(x[0], x[1], x[2]);
    const double w = x[3];
    Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian);
    J.topRows<3>() = 0.5 * (w * Eigen::Matrix3d::Identity() - Skew(v));
    J.row(3) = -0.5 * v.transpose();
    return true;
  }

  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override {
    const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
    Eigen::Map<Eigen::Vector3d> phi(y_minus_x);
    phi = LogQuaternion(Eigen::Quaterniond(qy * qx.conjugate()));
    return true;
  }

  // d Minus(y, x) / d y at y = x, 3x4 row-major: 2 [w I + [v]x , -v].
  bool MinusJacobian(const double* x, double* jacobian) const override {
    const Eigen::Vector3d v(x[0], x[1], x[2]);
    const double w = x[3];
    Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian);
    J.leftCols<3>() = 2.0 * (w * Eigen::Matrix3d::Identity() + Skew(v));
    J.col(3) = -2.0 * v;
    return true;
  }
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_SO3_MANIFOLD_H_
