// One IMU epoch as the readers deliver it and the writers take it: case
// frame c (models/conventions.h, after the imu.axes remap), SI units.
#ifndef AZT_IO_IMU_SAMPLE_H_
#define AZT_IO_IMU_SAMPLE_H_

#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace azt {

// KVH 1750 status byte of a sample whose gyros and accelerometers are all
// valid (0x77).
constexpr int kKvhStatusValid = 0x77;

struct ImuSample {
  double time_s = 0.0;                 // on the log's time scale (docs/conventions.md)
  Eigen::Vector3d omega_ib_c_rad_s = Eigen::Vector3d::Zero();  // gyro rate
  Eigen::Vector3d f_ib_c_m_s2 = Eigen::Vector3d::Zero();  // specific force
  float temperature_c = std::numeric_limits<float>::quiet_NaN();
  std::int16_t status = -1;    // -1 when the log has no status
  std::int16_t sequence = -1;  // 0..127 (CSV) or 0..255 (binary), -1 absent
};

}  // namespace azt

#endif  // AZT_IO_IMU_SAMPLE_H_
