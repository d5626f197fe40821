// Autocollimation residual (docs/conventions.md): the TPS reading Hz (reduced to face I)
// plus the station orientation o_j is the azimuth of the line of sight in
// autocollimation, A_pred = AutocollimationAzimuth(C_n_b, delta, eps, V)
// (models/ac_observation.h). The residual, angle-wrapped so that the
// 0/400 gon boundary does no harm, is
//   r = wrap(Hz + o_j - A_pred) / sigma_AC          (unitless).
// Parameters: q_n_b [4] of the static period, delta [1], eps [1], o_j [1]
// (rad). The functor fails (Ceres rejects the step) where no sight line at
// this V can be perpendicular to the edge.
#ifndef AZT_ESTIMATOR_BATCH_FACTORS_AC_FACTOR_H_
#define AZT_ESTIMATOR_BATCH_FACTORS_AC_FACTOR_H_

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "models/ac_observation.h"
#include "models/angle.h"

namespace azt {
namespace batch {

class AcFactor {
 public:
  AcFactor(double hz_rad, double zenith_rad, double sigma_rad)
      : hz_rad_(hz_rad), zenith_rad_(zenith_rad), sqrt_info_(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* q_raw, const T* delta, const T* epsilon,
                  const T* orientation, T* residual) const {
    // Normalised so that the residual ignores the (gauge) norm of q.
    const Matrix3<T> C_n_b = Eigen::Map<const Eigen::Quaternion<T>>(q_raw)
                                 .normalized()
                                 .toRotationMatrix();
    T azimuth;
    if (!AutocollimationAzimuth(C_n_b, delta[0], epsilon[0], T(zenith_rad_),
                                &azimuth)) {
      return false;
    }
    residual[0] = T(sqrt_info_) *
                  AngleDifferenceRad(T(hz_rad_) + orientation[0], azimuth);
    return true;
  }

  static ceres::CostFunction* Create(double hz_rad, double zenith_rad,
                                     double sigma_rad) {
    return new ceres::AutoDiffCostFunction<AcFactor, 1, 4, 1, 1, 1>(
        new AcFactor(hz_rad, zenith_rad, sigma_rad));
  }

 private:
  double hz_rad_, zenith_rad_, sqrt_info_;
};

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_FACTORS_AC_FACTOR_H_
