# Level turning table (paper section 3.3.1): ~120 s alignment with AC
# readings, a 360 deg turn in 35 s, a second alignment. Closed loop: TS2 is
# the same TPS set-up as TS. 5 sets.
name: turning table level
seed: 4
rate_hz: 250
site: {latitude_deg: 47.408, longitude_deg: 8.507, height_m: 560}
imu:
  arw_deg_per_h_per_sqrt_hz: 0.55
  bias_instability_deg_per_h: 0.025
  bias_correlation_time_s: 1000
  bias_offset_deg_per_h: 2.0
  accel_noise_mg_per_sqrt_hz: 0.12
  accel_bias_mg: 0.05
trajectory:
  smoothing_window_s: 2.0
  points:
    - [  0, 0, 0, 0, 0.0, 0.0,  20.0]
    - [122, 0, 0, 0, 0.0, 0.0,  20.0]
    - [157, 0, 0, 0, 0.0, 0.0, 380.0]   # 360 deg in 35 s (yaw is not wrapped)
    - [279, 0, 0, 0, 0.0, 0.0, 380.0]
stations:
  TS:  {orientation_gon: 251.23456, known: true}
  TS2: {orientation_gon: 251.23456, known: false}
imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}
static_periods:
  - {interval: [0, 121], station: TS, readings: {count: 6, spacing_s: 10}}
  - {interval: [158, 279], station: TS2, readings: {count: 6, spacing_s: 10}}
sets: 5
