# Vertical shaft with a settle (docs/rests.md): after each ride the car
# creeps on in yaw, first order, tau 2 s, 0.5 .. 1.5 deg of random sign.
# Otherwise the HIL elevator test of the paper (section 3.1).
# 27 m ride of ~30 s between alignments of ~70 s, top-bottom-top; two TPS,
# TOP oriented by resection (known datum), BOTTOM estimated. 10 sets.
name: vertical shaft with settle
seed: 1
rate_hz: 250
site: {latitude_deg: 47.408, longitude_deg: 8.507, height_m: 560}
imu:                                # KVH 1750, observed values of Table 1
  arw_deg_per_h_per_sqrt_hz: 0.55
  bias_instability_deg_per_h: 0.025
  bias_correlation_time_s: 1000
  bias_offset_deg_per_h: 2.0
  accel_noise_mg_per_sqrt_hz: 0.12
  accel_bias_mg: 0.05
trajectory:
  smoothing_window_s: 3.0
  settle: {amplitude_deg: [0.5, 1.5], time_constant_s: 2.0, random_sign: true}
  points:
    #  t_s  east  north   up   roll pitch  yaw
    - [  0,  0.0,  0.0,   0.0, 0.0, 0.0, 41.30]
    - [ 72,  0.0,  0.0,   0.0, 0.0, 0.0, 41.30]   # doors close, ride down
    - [102,  0.0,  0.0, -27.0, 0.0, 0.0, 41.42]   # small turn in the car
    - [174,  0.0,  0.0, -27.0, 0.0, 0.0, 41.42]   # ride up
    - [204,  0.0,  0.0,   0.0, 0.0, 0.0, 41.35]
    - [276,  0.0,  0.0,   0.0, 0.0, 0.0, 41.35]
stations:
  TOP:    {orientation_gon: 37.12345}             # first station: known datum
  BOTTOM: {orientation_gon: 112.87654}            # unknown
tps: {ac_sigma_mgon: 0.5, zenith_gon: 100}
imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}
static_periods:
  - {interval: [0, 70], station: TOP, readings: {count: 4, faces: [1, 2], spacing_s: 8}}
  - {interval: [104, 172], station: BOTTOM, readings: {count: 4, spacing_s: 8}}
  - {interval: [206, 276], station: TOP, readings: {count: 4, spacing_s: 8}}
sets: {count: 10, switch_on: each_set}
