// Stochastic and systematic error model of a gyro/accelerometer triad, in
// the units of the paper and docs/campaign.md (conversions in models/imu_noise.h).
// Shared by the campaign file, the simulator and the estimators.
#ifndef AZT_MODELS_IMU_ERROR_MODEL_H_
#define AZT_MODELS_IMU_ERROR_MODEL_H_

namespace azt {

struct ImuErrorModel {
  // Angle random walk (white rate noise), deg/h/sqrt(Hz).
  double arw_deg_per_h_per_sqrt_hz = 0.55;
  // Bias instability, deg/h (Allan minimum / 0.664).
  double bias_instability_deg_per_h = 0.025;
  // Correlation time of the bias as a Gauss-Markov process, s; <= 0 when
  // not given (the simulator then draws flicker noise).
  double bias_correlation_time_s = 0.0;
  // Bound of the uniform switch-on bias offset, deg/h (paper eq. 4);
  // <= 0 when not given.
  double bias_offset_deg_per_h = 0.0;
  // Accelerometer white noise, mg/sqrt(Hz); <= 0 when not given.
  double accel_noise_mg_per_sqrt_hz = 0.0;
  // Accelerometer bias (1 sigma per axis), mg; <= 0 when not given.
  double accel_bias_mg = 0.0;
  // Gyro scale-factor error (1 sigma), ppm; <= 0 when not given.
  double gyro_scale_ppm = 0.0;
};

}  // namespace azt

#endif  // AZT_MODELS_IMU_ERROR_MODEL_H_
