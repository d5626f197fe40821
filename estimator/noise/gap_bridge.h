// Equal spacing for the noise analysis of a log with lost samples: the
// Allan deviation and the PSD (estimator/noise/allan.h, psd.h) need one
// rate per nominal interval. The samples missing before each row are
// counted as the readers count them (io/imu_log.h ImuLogStatistics:
// ObserveSequence with a sequence counter, the counter periods lost when
// the time step spans half a period or more; ObserveTimeStep without
// one), so that the count bridged equals the log's missing_samples; they
// are bridged by linear interpolation between the neighbouring rates.
#ifndef AZT_ESTIMATOR_NOISE_GAP_BRIDGE_H_
#define AZT_ESTIMATOR_NOISE_GAP_BRIDGE_H_

#include <Eigen/Core>

#include "io/imu_log.h"
#include "io/imu_sample.h"

namespace azt {

// The samples a log lost before each of its rows, row by row.
class SequenceGapCounter {
 public:
  // counter_modulus: 128 (KVH CSV) or 256 (binary). nominal_rate_hz > 0
  // turns time steps into sample steps (gaps longer than the counter's
  // period; logs without a counter); 0: the counter alone.
  SequenceGapCounter(int counter_modulus, double nominal_rate_hz);
  // Missing samples between the previous row given here and s (0 for the
  // first row).
  long MissingBefore(const ImuSample& s);

 private:
  ImuLogStatistics counter_;
  double nominal_rate_hz_;
  long rows_ = 0;
  double previous_time_s_ = 0.0;
};

// The `missing` rates between the rates before and after a gap, linearly
// interpolated, each passed to push(const Eigen::Vector3d&) in order.
template <typename Push>
void BridgeGap(const Eigen::Vector3d& before_rad_s,
               const Eigen::Vector3d& after_rad_s, long missing, Push&& push) {
  for (long j = 1; j <= missing; ++j) {
    const double a = double(j) / double(missing + 1);
    push(((1.0 - a) * before_rad_s + a * after_rad_s).eval());
  }
}

}  // namespace azt

#endif  // AZT_ESTIMATOR_NOISE_GAP_BRIDGE_H_
