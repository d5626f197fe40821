# Tilted turning table (paper section 3.3.2): the IMU tilted by roll -6.5 deg
# and pitch -4.2 deg (7.7 deg together) on a turning table whose axis is
# vertical, tilted THROUGHOUT (alignments, turn and second alignment), turned
# by 360 deg in 35 s. With constant z-y-x roll and pitch this is exactly a
# rotation about the vertical: the body z axis sees cos(roll) cos(pitch) of
# the turn, so a plain 1D z integration misses 400 gon (1 - cos 6.5 cos 4.2)
# = 3.64 gon, the paper's -3.6 gon. Closed loop TS -> TS2. 2 sets.
name: turning table tilted
seed: 5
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
    - [  0, 0, 0, 0, -6.5, -4.2,  20.0]
    - [122, 0, 0, 0, -6.5, -4.2,  20.0]
    - [157, 0, 0, 0, -6.5, -4.2, 380.0]
    - [279, 0, 0, 0, -6.5, -4.2, 380.0]
stations:
  TS:  {orientation_gon: 251.23456, known: true}
  TS2: {orientation_gon: 251.23456, known: false}
imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}
static_periods:
  - {interval: [0, 121], station: TS, readings: {count: 6, spacing_s: 10}}
  - {interval: [158, 279], station: TS2, readings: {count: 6, spacing_s: 10}}
sets: 2
