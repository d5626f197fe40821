// Static alignment (paper 2.3.2), done once per set on its first static
// period; no re-alignment later in the set.
//
// 1D: the z-gyro bias is the mean static z rate of the case frame, earth
// rotation included (the level platform's z axis sees w_ie sin(phi) then).
//
// 3D: with the mean specific force f_b = C_b_c mean(f_c) of the period,
// at rest f_b = C_b_n (0, 0, -g) = g (sin chi, -sin eta cos chi,
// -cos eta cos chi), so
//   pitch chi = atan2(f_x, sqrt(f_y^2 + f_z^2)),  roll eta = atan2(-f_y, -f_z)
// (Jekeli 2001, 6.2). Heading from an external azimuth (docs/conventions.md: Hz + o_j =
// heading + delta, so heading = Hz + o_j - delta for a level platform), or
// without one by gyrocompassing: the mean rate levelled by roll and pitch,
// w_l = Ry(chi) Rx(eta) omega_b, is Rz(-alpha) omega_ie_n =
// (w cos(phi) cos(alpha), -w cos(phi) sin(alpha), .), so alpha =
// atan2(-w_l,y, w_l,x); the gyro bias then enters the heading (a bias of b
// horizontal gives b / (w cos phi) rad), which is why the external azimuth
// is preferred. The gyro bias is the mean rate minus the earth rate mapped
// into the body, b_b = mean(omega_b) - C_b_n omega_ie_n.
#ifndef AZT_ESTIMATOR_EULER_ALIGNMENT_H_
#define AZT_ESTIMATOR_EULER_ALIGNMENT_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "estimator/set_data.h"
#include "io/imu_sample.h"
#include "models/rotation.h"

namespace azt {

// Means over one static period (case frame, SI).
struct PeriodMeans {
  Eigen::Vector3d omega_ib_c_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_ib_c_m_s2 = Eigen::Vector3d::Zero();
  std::size_t samples = 0;
  double duration_s = 0.0;
};
PeriodMeans ComputePeriodMeans(const std::vector<ImuSample>& samples,
                               const StaticPeriod& period);

// 1D: bias of the case z gyro (rad/s), earth rotation included.
double AlignZBias(const PeriodMeans& means);

// Roll and pitch (rad) of the body frame from the mean specific force.
void LevelFromSpecificForce(const Eigen::Vector3d& f_ib_c_m_s2,
                            double* roll_rad, double* pitch_rad);

// Gyrocompass heading (rad) from the mean rate and roll, pitch.
double GyrocompassHeading(const Eigen::Vector3d& omega_ib_c_rad_s,
                          double roll_rad, double pitch_rad);

struct Alignment3d {
  EulerZyx attitude;                                   // b in n
  Eigen::Vector3d gyro_bias_b_rad_s = Eigen::Vector3d::Zero();
  bool gyrocompassed = false;
};

// 3D alignment; external_heading_rad is the platform heading from an
// external azimuth, or nullopt for gyrocompassing.
Alignment3d Align3d(const PeriodMeans& means, double latitude_rad,
                    std::optional<double> external_heading_rad);

}  // namespace azt

#endif  // AZT_ESTIMATOR_EULER_ALIGNMENT_H_
