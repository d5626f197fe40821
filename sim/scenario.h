// Simulation scenario (docs/commands.md): what `azt simulate` reads.
//
// A scenario is a YAML file. Units are in the key names; angles in degrees
// (attitude, site) or gon / mgon (azimuths, station orientations, AC), as
// everywhere at the file edges (docs/conventions.md). Unknown and duplicate
// keys are errors (typos must not be silently ignored); every error names
// file:line:column and what was expected, in the words common to azt's
// YAML files (io/yaml_check.h, docs/formats.md "Errors in YAML files").
//
//   name: vertical shaft HIL            # required
//   seed: 1                             # optional, default 1 (--seed wins)
//   rate_hz: 250                        # required, sample rate
//   site: {latitude_deg: 47.408, longitude_deg: 8.507, height_m: 560}
//   imu:                                # the campaign's imu: keys (3.5)
//     arw_deg_per_h_per_sqrt_hz: 0.55   # white rate noise (paper eq. 3)
//     bias_instability_deg_per_h: 0.025 # BI (Allan floor / 0.664)
//     bias_correlation_time_s: 1000     # > 0: Gauss-Markov; absent: flicker
//     bias_offset_deg_per_h: 2.0        # switch-on offset bound (eq. 4)
//     accel_noise_mg_per_sqrt_hz: 0.12  # accelerometer white noise
//     accel_bias_mg: 0.05               # accelerometer bias, 1 sigma per set
//     gyro_scale_ppm: 0                 # optional, 1 sigma per instrument
//     gyro_misalignment_mrad: 0         # optional, 1 sigma per off-diagonal
//     vibration:                        # optional, only while moving
//       gyro_deg_per_h_per_sqrt_hz: 30  # in-band amplitude spectral density
//       accel_mg_per_sqrt_hz: 1.0
//       band_hz: [5, 50]                # pass band (Butterworth 2nd order)
//     errors: {white: true, bias_instability: true, bias_offset: true,
//              scale: true, misalignment: true, vibration: true,
//              accel_noise: true, accel_bias: true}   # all default true
//   trajectory:
//     smoothing_window_s: 2.0           # moving average (paper 2.4.1); 0: none
//     points:                           # support points, increasing t_s
//       - [0, 0, 0, 0, 0, 0, 45.0]      # [t_s, east_m, north_m, up_m,
//                                       #  roll_deg, pitch_deg, yaw_deg]
//       - {t_s: 70}                     # or a map; missing keys keep the
//       - {t_s: 100, up_m: -27}         #   previous point's value (first: 0)
//     settle:                           # optional: the platform creeps on
//       amplitude_deg: [0.5, 1.5]       #   after each ride: a number or a
//                                       #   range drawn uniformly per ride
//       time_constant_s: 2.0            #   tau > 0
//       random_sign: true               #   default false (always +)
//       # at the start t0 of every static period but the first, the yaw
//       # rate jumps to A / tau and decays: yaw += A (1 - exp(-(t-t0)/tau))
//       # (the offset stays: later attitudes are turned by A too); A drawn
//       # per set and ride (docs/rests.md); readings see the true yaw
//   stations:                           # TPS occupations, true orientations
//     TOP:    {orientation_gon: 37.12345}            # first: known datum
//     BOTTOM: {orientation_gon: 112.5, known: false} # known: default false
//     # known: true|false overrides; sigma_mgon (default 0) for known ones
//   tps:
//     ac_sigma_mgon: 0.5                # AC reading noise, default 0.5
//     zenith_gon: 100                   # V of the readings, default 100
//   imu_to_gap1:
//     offset_gon: 100.4321              # delta (docs/conventions.md), default 100
//     tilt_mgon: 0.0                    # epsilon, default 0
//     estimate_offset: false            # campaign says 'estimate' instead
//     estimate_tilt: false
//   static_periods:                     # at least one; each must lie where
//     - interval: [0, 70]               #   the smoothed trajectory is at rest
//       station: TOP                    # optional: who reads in this period
//       readings:                       # optional, defaults shown
//         count: 4
//         faces: [1, 2]                 # cycled: I, II, I, II
//         spacing_s: 5                  # block centred in the period ...
//         start_s: 10                   # ... or starting t0 + start_s
//         # times_s: [20, 25, 30]       # or explicit times (count follows)
//     - [100, 170]                      # a bare interval: static, no readings
//   sets:                               # or simply  sets: 10
//     count: 10                         # repetitions of the trajectory
//     switch_on: each_set               # each_set: new bias offset per set;
//                                       # once: one offset for all sets
//     time_step_s: 0                    # set k's clock starts at
//     time_origin_s: 0                  #   time_origin_s + k * time_step_s
//   gross_errors:                       # optional: blunders in the TPS data
//     - {set: 4, station: BOTTOM, reading: 2, hz_mgon: 15}
//       # set: 1-based; reading: the K-th reading (1-based, time order) of
//       # that station in that set; hz_mgon is added to its Hz (both
//       # faces alike); recorded in truth.json under gross_errors
//   mistakes:                         # optional: field mistakes written into
//                                     #   the files (sim/mistakes.h), so that
//                                     #   azt process can be tested on them
//     gyro_units: rad_s_as_deg_s      # | deg_s_as_rad_s | delta_as_rate
//     accel_units: m_s2_as_g          # accelerations in m/s^2 under (g)
//     gyro_axis_flip: z               # x | y | z: that gyro column negated
//     tps_degrees: true               # Hz and V written in degrees
//     face_two_unreduced: true        # face-II lines without V and face
//     mislabel:                       # readings written with another station
//       - {set: 1, station: BOTTOM, reading: 2, as: TOP}
//
// Every set repeats the same trajectory with new noise (white, bias
// instability, vibration, AC) and, with switch_on: each_set, a new switch-on
// bias offset and accelerometer bias. Scale factor and misalignment belong
// to the instrument: drawn once per seed, the same in all sets.
#ifndef AZT_SIM_SCENARIO_H_
#define AZT_SIM_SCENARIO_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "models/earth.h"
#include "models/imu_error_model.h"
#include "models/rotation.h"

namespace azt {

// Which error contributions the simulator adds; each can be tested alone.
struct ImuErrorSwitches {
  bool white = true;             // ARW white rate noise
  bool bias_instability = true;  // Gauss-Markov or flicker
  bool bias_offset = true;       // switch-on offset, eq. (4)
  bool scale = true;             // gyro scale factor
  bool misalignment = true;      // gyro axis misalignment
  bool vibration = true;         // band-limited vibration while moving
  bool accel_noise = true;       // accelerometer white noise
  bool accel_bias = true;        // accelerometer bias
};

// Band-limited vibration noise: flat amplitude spectral density inside
// [band_low_hz, band_high_hz], only while the platform moves.
struct VibrationModel {
  double gyro_deg_per_h_per_sqrt_hz = 0.0;
  double accel_mg_per_sqrt_hz = 0.0;
  double band_low_hz = 0.0;
  double band_high_hz = 0.0;
  bool enabled() const {
    return gyro_deg_per_h_per_sqrt_hz > 0.0 || accel_mg_per_sqrt_hz > 0.0;
  }
};

struct ScenarioImu {
  ImuErrorModel model;                  // docs/campaign.md keys (and gyro_scale_ppm)
  double gyro_misalignment_mrad = 0.0;  // 1 sigma of each off-diagonal term
  VibrationModel vibration;
  ImuErrorSwitches errors;
};

// One support point of the trajectory: position in local east-north-up
// metres relative to the site, attitude as z-y-x angles of docs/conventions.md.
struct SupportPoint {
  double t_s = 0.0;
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();
  EulerZyx attitude;  // radians
  int line = 0;       // 1-based line in the scenario file
};

struct PlannedReading {
  double time_s = 0.0;  // scenario time (set clock without its origin)
  int face = 1;
};

struct ScenarioStaticPeriod {
  double t0_s = 0.0;
  double t1_s = 0.0;
  std::string station;  // empty: no readings
  std::vector<PlannedReading> readings;
  int line = 0;
};

struct ScenarioStation {
  std::string name;
  double orientation_rad = 0.0;  // true orientation o_j
  bool known = false;            // given to the campaign as a datum
  double sigma_mgon = 0.0;       // campaign sigma of a known station
};

struct SetRule {
  int count = 1;
  bool new_switch_on_per_set = true;
  double time_origin_s = 0.0;
  double time_step_s = 0.0;
};

// A gross error added to one AC reading (scenario key gross_errors, or
// SimulationOptions::random_gross_error_rad).
struct ScenarioGrossError {
  int set = 1;          // 1-based
  std::string station;  // whose reading
  int reading = 1;      // 1-based, in time order among that station's
  double hz_rad = 0.0;  // added to the Hz reading
  int line = 0;         // in the scenario file (0: not from the file)
};

// Field mistakes written into the simulated files after the simulation
// (scenario key mistakes; applied by sim/mistakes.h). All sets carry the
// file-wide mistakes; a mislabel names its set.
struct ScenarioMislabel {
  int set = 1;          // 1-based
  std::string station;  // whose reading
  int reading = 1;      // 1-based, in time order among that station's
  std::string as;       // the station name written instead
  int line = 0;
};

struct ScenarioMistakes {
  // "", "rad_s_as_deg_s", "deg_s_as_rad_s", "delta_as_rate".
  std::string gyro_units;
  std::string accel_units;  // "", "m_s2_as_g"
  int gyro_axis_flip = -1;  // -1: none; 0, 1, 2: x, y, z
  bool tps_degrees = false;
  bool face_two_unreduced = false;
  std::vector<ScenarioMislabel> mislabel;
  bool any() const {
    return !gyro_units.empty() || !accel_units.empty() ||
           gyro_axis_flip >= 0 || tps_degrees || face_two_unreduced ||
           !mislabel.empty();
  }
};

// First-order settle after each ride (trajectory.settle).
struct SettleModel {
  bool enabled = false;
  double amplitude_min_rad = 0.0;
  double amplitude_max_rad = 0.0;
  double time_constant_s = 0.0;
  bool random_sign = false;
};

struct Scenario {
  std::string name;
  std::string source_file;
  std::uint64_t seed = 1;
  double rate_hz = 0.0;
  GeodeticPosition site;  // radians, metres
  ScenarioImu imu;
  double smoothing_window_s = 0.0;
  std::vector<SupportPoint> points;
  SettleModel settle;
  std::vector<ScenarioStation> stations;
  double ac_sigma_rad = 0.0;
  double zenith_rad = 0.0;
  double delta_rad = 0.0;
  double epsilon_rad = 0.0;
  bool estimate_delta = false;
  bool estimate_epsilon = false;
  std::vector<ScenarioStaticPeriod> static_periods;
  SetRule sets;
  std::vector<ScenarioGrossError> gross_errors;
  ScenarioMistakes mistakes;

  double duration_s() const { return points.back().t_s - points.front().t_s; }
  // Index of the station of that name, or -1.
  int StationIndex(const std::string& name) const;
};

// Reads and validates a scenario file; throws InputError (file:line:col,
// what was expected) on any problem, including a static period in which the
// smoothed trajectory moves.
Scenario LoadScenario(const std::string& path);
// The same from text; file_name is used in messages and as source_file.
Scenario ParseScenario(const std::string& yaml_text,
                       const std::string& file_name);

}  // namespace azt

#endif  // AZT_SIM_SCENARIO_H_
