# One hour static at 250 Hz with the KVH 1750 values of the paper's Table 1
# (ARW 0.55 deg/h/sqrt(Hz), BI 0.025 deg/h as a Gauss-Markov process with
# tau_c = 1000 s near the Allan minimum), for noise validation with
# `azt allan`. Two AC readings only, as the campaign format wants a TPS file.
name: static 1 h
seed: 7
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
  smoothing_window_s: 0
  points:
    - [   0, 0, 0, 0, 0, 0, 20.0]
    - [3600, 0, 0, 0, 0, 0, 20.0]
stations:
  TS: {orientation_gon: 251.23456}
static_periods:
  - {interval: [0, 3600], station: TS, readings: {count: 2, spacing_s: 10, start_s: 10}}
sets: 1
