# Earth-rotation test (paper section 3.4): level alignment with AC readings,
# tilted by roll -6.5 deg, pitch -4.2 deg for 250 s (a static period WITHOUT
# readings), back level and read again. The tilt changes the share of earth
# rotation the z gyro sees, which a plain 1D integration turns into an
# azimuth error. Tilting out and back follows the same path, so the true
# transfer is the closed loop TS -> TS2 = 0. 1 set.
# The paper does not give the heading; the error of a 1D integration is
# -int (omega_z,tilted - omega_z,level) dt and depends on where the tilt
# points. Heading 157 deg gives +26 mgon noise free (paper: 27.8 mgon
# measured, 26.7 mgon simulated); tests/sim/euler_oracle_test.cc checks it.
name: earth rotation
seed: 6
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
    - [  0, 0, 0, 0,  0.0,  0.0, 157.0]
    - [122, 0, 0, 0,  0.0,  0.0, 157.0]
    - [127, 0, 0, 0, -6.5, -4.2, 157.0]   # tilt in 5 s
    - [379, 0, 0, 0, -6.5, -4.2, 157.0]
    - [384, 0, 0, 0,  0.0,  0.0, 157.0]   # back level
    - [506, 0, 0, 0,  0.0,  0.0, 157.0]
stations:
  TS:  {orientation_gon: 251.23456, known: true}
  TS2: {orientation_gon: 251.23456, known: false}
imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}
static_periods:
  - {interval: [0, 121], station: TS, readings: {count: 6, spacing_s: 10}}
  - [128, 378]                           # tilted, at rest, no readings
  - {interval: [385, 506], station: TS2, readings: {count: 6, spacing_s: 10}}
sets: 1
