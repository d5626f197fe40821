# Hand-held horizontal transfer (paper section 3.2.2): 25 m forth and back in
# ~60 s, the platform held by hand with roll/pitch wobble of a few degrees
# and a turn of 180 deg at the far end (undone at the start), between ~120 s
# level alignments. Closed loop with one TPS: TS known, TS2 the same set-up
# occupied again. 6 sets.
name: hand held
seed: 3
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
  smoothing_window_s: 0.8
  points:
    #  t_s   east  north  up    roll  pitch    yaw
    - [  0,   0.0, 0.0,  0.00,  0.0,  0.0,   90.0]
    - [121,   0.0, 0.0,  0.00,  0.0,  0.0,   90.0]   # lift
    - [123,   0.5, 0.0,  0.40,  2.5, -1.5,   91.5]
    - [125,   2.5, 0.0,  0.45, -3.0,  2.0,   88.0]
    - [127,   4.5, 0.0,  0.38,  2.0,  3.0,   92.0]
    - [129,   6.5, 0.0,  0.44, -2.5, -2.5,   89.0]
    - [131,   8.5, 0.0,  0.40,  3.5,  1.0,   91.0]
    - [133,  10.5, 0.0,  0.46, -2.0, -3.0,   88.5]
    - [135,  12.5, 0.0,  0.39,  2.5,  2.5,   92.5]
    - [137,  14.5, 0.0,  0.43, -3.0, -1.0,   89.5]
    - [139,  16.5, 0.0,  0.41,  2.0,  3.5,   90.5]
    - [141,  18.5, 0.0,  0.45, -2.5, -2.0,   88.0]
    - [143,  20.5, 0.0,  0.38,  3.0,  1.5,   91.5]
    - [145,  22.5, 0.0,  0.44, -2.0, -2.5,   89.0]
    - [147,  24.5, 0.0,  0.40,  2.5,  2.0,   90.0]
    - [148,  25.0, 0.0,  0.42,  0.0,  0.0,   90.0]   # turn around
    - [153,  25.0, 0.0,  0.42,  1.5, -1.0,  270.0]
    - [155,  23.0, 0.0,  0.40, -2.5,  2.5,  268.0]
    - [157,  21.0, 0.0,  0.45,  3.0, -2.0,  272.0]
    - [159,  19.0, 0.0,  0.39, -2.0,  3.0,  269.5]
    - [161,  17.0, 0.0,  0.44,  2.5, -3.0,  271.0]
    - [163,  15.0, 0.0,  0.41, -3.5,  1.5,  268.5]
    - [165,  13.0, 0.0,  0.46,  2.0, -2.5,  272.5]
    - [167,  11.0, 0.0,  0.38, -2.5,  2.0,  269.0]
    - [169,   9.0, 0.0,  0.43,  3.0, -1.5,  271.5]
    - [171,   7.0, 0.0,  0.40, -2.0,  3.0,  268.0]
    - [173,   5.0, 0.0,  0.45,  2.5, -2.0,  270.5]
    - [175,   3.0, 0.0,  0.41, -3.0,  2.5,  271.0]
    - [177,   1.0, 0.0,  0.42,  2.0, -1.0,  270.0]
    - [178,   0.0, 0.0,  0.42,  0.0,  0.0,  270.0]   # turn back, put down
    - [181,   0.0, 0.0,  0.00,  0.0,  0.0,   90.0]
    - [302,   0.0, 0.0,  0.00,  0.0,  0.0,   90.0]
stations:
  TS:  {orientation_gon: 251.23456, known: true}
  TS2: {orientation_gon: 251.23456, known: false}   # same set-up as TS
imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}
static_periods:
  - {interval: [0, 120.5], station: TS, readings: {count: 6, spacing_s: 10}}
  - {interval: [181.5, 302], station: TS2, readings: {count: 6, spacing_s: 10}}
sets: 6
