// Motion detection (paper 2.3.1): which parts of an IMU log are static.
//
// Two criteria, a sample is moving if either says so:
//  - Translation (vertical transfers, the paper's criterion): the vertical
//    acceleration a = |f| - g_ref (g_ref the median of |f| over the log,
//    which absorbs the accelerometer bias and any gravity-model error;
//    |f| is insensitive to tilt) is integrated once to the vertical
//    velocity v. Drift is handled per segment: the log splits into
//    accelerating parts (|window mean of a| > accel_threshold_m_s2) and
//    quiet ones; v is integrated through the accelerating parts, and a
//    quiet segment entered with |v| <= velocity_threshold_m_s is a rest
//    that sets v back to zero, one entered faster a cruise at constant
//    velocity (moving). So only the few seconds of each acceleration
//    integrate accelerometer noise (0.12 mg/sqrt(Hz) gives 3 mm/s over
//    5 s, where a whole 5 min log would give 2 cm/s), and the log must
//    start at rest (the paper's alignment).
//  - Rotation (turning table, tilting; no translation): the gyro rate is
//    averaged over a centred window of rate_window_s (which takes the ARW
//    per-sample noise down by sqrt(window samples): 0.55 deg/h at 1 s for
//    the KVH 1750), and the magnitude of the earth rate is removed:
//    moving where |mean omega| - w_ie > rotation_threshold_rad_s. The bias
//    offset (a few deg/h) stays far below the default threshold.
// Static runs shorter than min_static_s are dropped, and edge_margin_s is
// trimmed from both ends of each run (the smoothed start and stop of a
// motion lie below any threshold for a moment).
#ifndef AZT_ESTIMATOR_MOTION_DETECTION_H_
#define AZT_ESTIMATOR_MOTION_DETECTION_H_

#include <array>
#include <string>
#include <vector>

#include "estimator/set_data.h"
#include "io/imu_sample.h"

namespace azt {

struct MotionDetectionOptions {
  bool use_velocity = true;
  // 5 cm/s: the velocity random walk of the KVH 1750 accelerometers
  // (0.12 mg/sqrt(Hz) = 1.2 mm/s/sqrt(s)) over a 30 s ride is 6.5 mm/s, so
  // a rest is never taken for a cruise (8 sigma; at 2 cm/s one ride in a
  // few hundred was), while lifts and trolleys cruise far faster.
  double velocity_threshold_m_s = 0.05;
  // 1 mg: ten times the 1 s mean of the KVH 1750 accelerometer noise, a
  // thirtieth of a lift's 0.3 m/s^2.
  double accel_threshold_m_s2 = 0.0098;
  bool use_rotation = true;
  // 0.02 deg/s = 72 deg/h: five times the earth rate, 40 times the 1 s noise.
  double rotation_threshold_rad_s = 3.4906585e-4;
  double rate_window_s = 1.0;
  double min_static_s = 5.0;
  double edge_margin_s = 0.5;
};

// Static periods of a log (time order, non-overlapping, sample indices
// [begin, end)). rate_hz is the log's rate; it sizes the windows.
std::vector<StaticPeriod> DetectStaticPeriods(
    const std::vector<ImuSample>& samples, double rate_hz,
    const MotionDetectionOptions& options);

// Static periods from manual intervals [t0, t1] (campaign
// static_intervals, SPEC 3.5), with the sample indices they cover. An
// interval with no samples, reversed, or overlapping the previous one
// gives an error message (returns false).
bool StaticPeriodsFromIntervals(const std::vector<ImuSample>& samples,
                                const std::vector<std::array<double, 2>>&
                                    intervals_s,
                                std::vector<StaticPeriod>* periods,
                                std::string* error);

}  // namespace azt

#endif  // AZT_ESTIMATOR_MOTION_DETECTION_H_
