# Horizontal transfer on a trolley (paper section 3.2.1): 25 m forth and
# back along the comparator bench in ~80 s between ~120 s alignments, one
# TPS. Closed loop: the end occupation TS2 is in truth the same set-up as
# TS (docs/campaign.md), so its estimated offset is the misclosure. 5 sets.
name: trolley
seed: 2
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
    - [  0,  0.0, 0.0, 0.0,  0.00,  0.00, 90.00]
    - [122,  0.0, 0.0, 0.0,  0.00,  0.00, 90.00]
    - [131,  6.0, 0.0, 0.0,  0.15, -0.10, 90.05]   # bench joints: small tilts
    - [141, 12.5, 0.0, 0.0, -0.10,  0.12, 89.97]
    - [151, 19.0, 0.0, 0.0,  0.12, -0.08, 90.04]
    - [160, 25.0, 0.0, 0.0,  0.00,  0.00, 90.00]
    - [164, 25.0, 0.0, 0.0,  0.00,  0.00, 90.00]   # stop, push back
    - [173, 19.0, 0.0, 0.0, -0.12,  0.10, 89.96]
    - [183, 12.5, 0.0, 0.0,  0.10, -0.12, 90.03]
    - [193,  6.0, 0.0, 0.0, -0.15,  0.08, 89.98]
    - [202,  0.0, 0.0, 0.0,  0.00,  0.00, 90.00]
    - [324,  0.0, 0.0, 0.0,  0.00,  0.00, 90.00]
stations:
  TS:  {orientation_gon: 251.23456, known: true}
  TS2: {orientation_gon: 251.23456, known: false}   # same set-up as TS
imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}
static_periods:
  - {interval: [0, 121], station: TS, readings: {count: 6, spacing_s: 10}}
  - {interval: [203, 324], station: TS2, readings: {count: 6, spacing_s: 10}}
sets: 5
