// Scenario texts for the simulator tests.
#ifndef AZT_TESTS_SIM_SIM_TEST_UTIL_H_
#define AZT_TESTS_SIM_SIM_TEST_UTIL_H_

#include <string>

namespace azt {
namespace test {

constexpr const char* kAllErrorsOff =
    "{white: false, bias_instability: false, bias_offset: false, "
    "scale: false, misalignment: false, vibration: false, "
    "accel_noise: false, accel_bias: false}";

// A scenario with every IMU error switched off unless `errors` says
// otherwise; `points` and `periods` are YAML list items (one per line,
// indented by 4 spaces), `extra` adds top-level keys.
inline std::string ScenarioText(const std::string& points,
                                const std::string& periods,
                                const std::string& errors = kAllErrorsOff,
                                const std::string& extra = "",
                                double window_s = 2.0, double rate_hz = 250.0) {
  return "name: test\n"
         "seed: 11\n"
         "rate_hz: " +
         std::to_string(rate_hz) +
         "\n"
         "site: {latitude_deg: 47.408, longitude_deg: 8.507, height_m: 560}\n"
         "imu:\n"
         "  arw_deg_per_h_per_sqrt_hz: 0.55\n"
         "  bias_instability_deg_per_h: 0.025\n"
         "  bias_correlation_time_s: 1000\n"
         "  bias_offset_deg_per_h: 2.0\n"
         "  accel_noise_mg_per_sqrt_hz: 0.12\n"
         "  accel_bias_mg: 0.05\n"
         "  gyro_scale_ppm: 100\n"
         "  gyro_misalignment_mrad: 0.5\n"
         "  vibration: {gyro_deg_per_h_per_sqrt_hz: 20, accel_mg_per_sqrt_hz: "
         "1, band_hz: [5, 50]}\n"
         "  errors: " +
         errors +
         "\n"
         "trajectory:\n"
         "  smoothing_window_s: " +
         std::to_string(window_s) +
         "\n"
         "  points:\n" +
         points +
         "stations:\n"
         "  A: {orientation_gon: 37.12345}\n"
         "  B: {orientation_gon: 112.87654}\n"
         "imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}\n"
         "static_periods:\n" +
         periods + extra;
}

// Level, at rest for 60 s, heading 41.3 deg.
inline std::string StaticLevelScenario(const std::string& extra = "") {
  return ScenarioText(
      "    - [0, 0, 0, 0, 0, 0, 41.3]\n"
      "    - [60, 0, 0, 0, 0, 0, 41.3]\n",
      "  - {interval: [0, 60], station: A}\n", kAllErrorsOff, extra);
}

}  // namespace test
}  // namespace azt

#endif  // AZT_TESTS_SIM_SIM_TEST_UTIL_H_
