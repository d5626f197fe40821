#include "estimator/euler/alignment.h"

#include <cmath>

#include "models/conventions.h"
#include "models/earth.h"

namespace azt {

PeriodMeans ComputePeriodMeans(const std::vector<ImuSample>& samples,
                               const StaticPeriod& period) {
  PeriodMeans m;
  const std::size_t end = std::min(period.end, samples.size());
  for (std::size_t k = period.begin; k < end; ++k) {
    m.omega_ib_c_rad_s += samples[k].omega_ib_c_rad_s;
    m.f_ib_c_m_s2 += samples[k].f_ib_c_m_s2;
    ++m.samples;
  }
  if (m.samples > 0) {
    m.omega_ib_c_rad_s /= static_cast<double>(m.samples);
    m.f_ib_c_m_s2 /= static_cast<double>(m.samples);
    m.duration_s = samples[end - 1].time_s - samples[period.begin].time_s;
  }
  return m;
}

double AlignZBias(const PeriodMeans& means) {
  return means.omega_ib_c_rad_s.z();
}

void LevelFromSpecificForce(const Eigen::Vector3d& f_ib_c_m_s2,
                            double* roll_rad, double* pitch_rad) {
  const Eigen::Vector3d f_b = CaseToBody() * f_ib_c_m_s2;
  *pitch_rad = std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));
  *roll_rad = std::atan2(-f_b.y(), -f_b.z());
}

double GyrocompassHeading(const Eigen::Vector3d& omega_ib_c_rad_s,
                          double roll_rad, double pitch_rad) {
  const Eigen::Vector3d omega_b = CaseToBody() * omega_ib_c_rad_s;
  const Eigen::Vector3d w_l = RotY(pitch_rad) * RotX(roll_rad) * omega_b;
  return std::atan2(-w_l.y(), w_l.x());
}

Alignment3d Align3d(const PeriodMeans& means, double latitude_rad,
                    std::optional<double> external_heading_rad) {
  Alignment3d a;
  LevelFromSpecificForce(means.f_ib_c_m_s2, &a.attitude.roll_rad,
                         &a.attitude.pitch_rad);
  if (external_heading_rad) {
    a.attitude.yaw_rad = *external_heading_rad;
  } else {
    a.attitude.yaw_rad = GyrocompassHeading(
        means.omega_ib_c_rad_s, a.attitude.roll_rad, a.attitude.pitch_rad);
    a.gyrocompassed = true;
  }
  const Eigen::Matrix3d C_n_b = EulerToRotation(a.attitude);
  const Eigen::Vector3d omega_ib_b = CaseToBody() * means.omega_ib_c_rad_s;
  a.gyro_bias_b_rad_s =
      omega_ib_b - C_n_b.transpose() * EarthRateNed(latitude_rad);
  return a;
}

}  // namespace azt
