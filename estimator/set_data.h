// What the estimators (Euler baseline and batch adjustment) take in: the
// campaign's data after reading, with static periods found and every
// autocollimation reading tied to the static period that contains it.
// Built from a Campaign by the processing pipeline, or directly by tests.
#ifndef AZT_ESTIMATOR_SET_DATA_H_
#define AZT_ESTIMATOR_SET_DATA_H_

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/imu_sample.h"
#include "models/earth.h"
#include "models/imu_error_model.h"

namespace azt {

// A period in which the platform is at rest (readings or not).
struct StaticPeriod {
  double t0_s = 0.0;
  double t1_s = 0.0;
  std::size_t begin = 0;  // first sample index
  std::size_t end = 0;    // one past the last sample index
  // A first-order settle the motion detection fitted at this rest's start
  // (docs/rests.md, "The settle in the batch"): the decay is first-order
  // from sample settle_begin (< begin) on, with time constant settle_tau_s
  // (the detection's fit; the batch's estimate once it modelled the
  // settle); 0: none. Every method models the rest from `begin`; the batch may
  // begin it at settle_begin with the decay modelled.
  std::size_t settle_begin = 0;
  double settle_tau_s = 0.0;
  // The batch's settle model of this rest: begin is then settle_begin and
  // the attitude is C_n_b_rest Exp(theta_b exp(-(t - t0_s) / tau)), so the
  // body rate is -(theta_b / tau) exp(-(t - t0_s) / tau) (rad, body axes).
  bool settle_modelled = false;
  Eigen::Vector3d settle_theta_b_rad = Eigen::Vector3d::Zero();
};

// One AC reading, face I, tied to a static period of its set.
struct AcObservation {
  std::string station;
  double time_s = 0.0;  // IMU time scale, tps_time_offset_s applied
  double hz_rad = 0.0;
  double v_rad = 0.0;
  int face = 1;          // as read
  int period = -1;       // index into SetData::static_periods
  std::string source_file;
  int source_line = 0;
};

struct SetData {
  std::string name;
  std::string imu_file;            // where the samples came from (messages)
  std::vector<ImuSample> samples;  // case frame, SI
  double rate_hz = 0.0;            // measured
  std::vector<StaticPeriod> static_periods;
  std::vector<AcObservation> ac;   // in time order
  // Where the platform rests in each static period (one per period), when
  // the caller knows it; empty: from the stations' positions (see
  // estimator/batch/platform_track.h), else the campaign site.
  std::vector<GeodeticPosition> static_positions;
};

struct StationPrior {
  std::string name;
  bool known = false;            // orientation given in the campaign
  double orientation_rad = 0.0;  // when known
  double sigma_rad = 0.0;        // 0: fixed datum
};

// The whole input of a campaign adjustment.
struct CampaignData {
  std::string name;
  GeodeticPosition site;
  ImuErrorModel imu;
  double ac_sigma_rad = 0.0;
  std::optional<double> delta_rad;    // IMU-to-GAP1 offset; nullopt: estimate
  std::optional<double> epsilon_rad;  // edge tilt; nullopt: estimate
  std::vector<StationPrior> stations;
  // Where the platform rests when a station reads it (the station's
  // orientation refers to the local north there); a station not listed
  // rests at the site.
  std::map<std::string, GeodeticPosition> station_positions;
  std::vector<SetData> sets;
};

}  // namespace azt

#endif  // AZT_ESTIMATOR_SET_DATA_H_
