// Synthetic IMU logs for the estimator tests, straight from the models:
// piecewise-constant Euler-angle rates and vertical acceleration, the
// inverse of paper eq. (1) plus the earth rate for the gyros, gravity for
// the accelerometers. The rate of sample k is that of the interval
// [t_k, t_k+1) and the attitude that of t_k, which is what the Euler
// method assumes, so a noise-free log is integrated back without
// discretisation error when the segment boundaries lie on the sample grid.
#ifndef AZT_TESTS_ESTIMATOR_SYNTHETIC_H_
#define AZT_TESTS_ESTIMATOR_SYNTHETIC_H_

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "io/imu_sample.h"
#include "models/conventions.h"
#include "models/earth.h"
#include "models/rotation.h"

namespace azt {
namespace test {

struct Segment {
  double duration_s = 0.0;
  // d/dt (roll, pitch, yaw), rad/s.
  Eigen::Vector3d euler_rate_rad_s = Eigen::Vector3d::Zero();
  double accel_up_m_s2 = 0.0;
};

struct SyntheticLog {
  std::vector<ImuSample> samples;
  std::vector<EulerZyx> truth;  // attitude at each sample time
};

inline Segment Rest(double duration_s) {
  Segment s;
  s.duration_s = duration_s;
  return s;
}
inline Segment Turn(double duration_s, const Eigen::Vector3d& rate) {
  Segment s;
  s.duration_s = duration_s;
  s.euler_rate_rad_s = rate;
  return s;
}
inline Segment Lift(double duration_s, double accel_up_m_s2) {
  Segment s;
  s.duration_s = duration_s;
  s.accel_up_m_s2 = accel_up_m_s2;
  return s;
}

// white_sigma_rad_s: per-sample gyro noise; bias_c: constant gyro bias;
// accel_sigma_m_s2: per-sample accelerometer noise.
inline SyntheticLog MakeLog(const EulerZyx& start,
                            const std::vector<Segment>& segments,
                            double rate_hz, double latitude_rad,
                            double white_sigma_rad_s = 0.0,
                            const Eigen::Vector3d& bias_c_rad_s =
                                Eigen::Vector3d::Zero(),
                            unsigned seed = 1, double g_m_s2 = 9.806,
                            double accel_sigma_m_s2 = 0.0) {
  SyntheticLog log;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 1.0 / rate_hz;
  Eigen::Vector3d angles(start.roll_rad, start.pitch_rad, start.yaw_rad);
  const Eigen::Vector3d omega_ie_n = EarthRateNed(latitude_rad);
  long k = 0;
  for (const Segment& seg : segments) {
    const long steps = std::lround(seg.duration_s * rate_hz);
    for (long j = 0; j < steps; ++j, ++k) {
      const Eigen::Matrix3d C_n_b =
          EulerToRotation(angles(0), angles(1), angles(2));
      const Eigen::Vector3d omega_ib_b =
          EulerRateMatrixInverse(angles(0), angles(1)) * seg.euler_rate_rad_s +
          C_n_b.transpose() * omega_ie_n;
      const Eigen::Vector3d f_n(0.0, 0.0, -seg.accel_up_m_s2 - g_m_s2);
      ImuSample s;
      s.time_s = static_cast<double>(k) * dt;
      s.omega_ib_c_rad_s = CaseToBody() * omega_ib_b + bias_c_rad_s;
      if (white_sigma_rad_s > 0.0) {
        s.omega_ib_c_rad_s +=
            white_sigma_rad_s * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      }
      s.f_ib_c_m_s2 = CaseToBody() * (C_n_b.transpose() * f_n);
      if (accel_sigma_m_s2 > 0.0) {
        s.f_ib_c_m_s2 +=
            accel_sigma_m_s2 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      }
      s.status = 0x77;
      log.samples.push_back(s);
      EulerZyx e;
      e.roll_rad = angles(0);
      e.pitch_rad = angles(1);
      e.yaw_rad = angles(2);
      log.truth.push_back(e);
      angles += seg.euler_rate_rad_s * dt;
    }
  }
  return log;
}

}  // namespace test
}  // namespace azt

#endif  // AZT_TESTS_ESTIMATOR_SYNTHETIC_H_
