// The simulator of paper section 2.4: from a scenario to the files of a
// campaign (docs/commands.md `azt simulate`):
//   setNN_imu.csv   canonical KVH CSV (io/log_writer.h), true output of
//                   sim/trajectory.h plus the errors of sim/imu_errors.h;
//   setNN_tps.txt   AC readings (docs/formats.md), both faces, from the GAP1 model
//                   (models/ac_observation.h) at the TRUE attitude of the
//                   reading time: Hz = A - o_station wrapped to [0, 400) gon,
//                   plus N(0, sigma_AC) noise;
//   campaign.yaml   docs/campaign.md, ready for `azt process`;
//   truth.json      true station orientations, delta, epsilon, transfers,
//                   drawn bias offsets and scale factors, static intervals,
//                   the gross errors added to readings (gross_errors).
// All files are written atomically; the same seed gives the same bytes.
#ifndef AZT_SIM_SIMULATOR_H_
#define AZT_SIM_SIMULATOR_H_

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/imu_sample.h"
#include "io/tps_reading.h"
#include "sim/imu_errors.h"
#include "sim/scenario.h"
#include "sim/trajectory.h"

namespace azt {

struct SimulationOptions {
  std::optional<std::uint64_t> seed;  // overrides the scenario's seed
  std::optional<int> sets;            // overrides the scenario's set count
  std::string out_dir;                // created if needed; "" with !write_files
  bool write_files = true;
  bool keep_samples = false;  // fill SimulatedSet::samples
  // Adds this Hz error to ONE reading drawn uniformly from all readings of
  // all sets (its own random stream: every other byte stays as without
  // it), in addition to the scenario's gross_errors.
  std::optional<double> random_gross_error_rad;
  // Called now and then with the fraction done (0..1), e.g. a progress bar.
  std::function<void(double)> progress;
};

// A true transfer between consecutive static periods with readings.
struct TrueTransfer {
  int set = 0;           // 1-based
  std::string from, to;  // stations
  int from_period = 0;   // 1-based static period index
  int to_period = 0;
  double orientation_offset_rad = 0.0;  // o_to - o_from wrapped (-pi, pi]
};

// A gross error as added to a reading (truth.json gross_errors).
struct InjectedGrossError {
  int set = 0;           // 1-based
  std::string set_name;  // set01, ...
  std::string station;
  int reading = 0;       // 1-based among the station's readings in the set
  double time_s = 0.0;   // reading time as written in the TPS file
  double hz_rad = 0.0;   // added to Hz
};

struct SimulatedSet {
  std::string name;                // set01, ...
  std::string imu_file, tps_file;  // names relative to out_dir
  double time_origin_s = 0.0;      // added to scenario time in the files
  std::vector<std::pair<double, double>> static_intervals_s;  // file times
  DrawnImuErrors drawn;
  std::vector<TpsReading> readings;  // as written (face I values, time_s)
  std::vector<ImuSample> samples;    // only with keep_samples
  long num_samples = 0;
};

struct SimulationResult {
  std::uint64_t seed = 0;
  std::vector<SimulatedSet> sets;
  std::vector<TrueTransfer> transfers;
  std::vector<InjectedGrossError> gross_errors;  // in set and time order
  std::string campaign_yaml;  // content (also written when write_files)
  // Rest position of each observed station, local east-north-up metres from
  // the site, as written to campaign.yaml (empty: all at the site).
  std::map<std::string, Eigen::Vector3d> station_enu_m;
  std::string truth_json;
  long total_samples = 0;
};

// Runs the scenario. Throws InputError for a bad option or an unwritable
// output folder; CHECK-fails only on programming errors.
// The true trajectory of set `set` (0-based) for that seed: the
// scenario's, with the settles of trajectory.settle drawn for that set.
Trajectory SetTrajectory(const Scenario& scenario, std::uint64_t seed, int set);

SimulationResult Simulate(const Scenario& scenario,
                          const SimulationOptions& options);

}  // namespace azt

#endif  // AZT_SIM_SIMULATOR_H_
