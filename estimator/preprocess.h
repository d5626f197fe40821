// Preprocessing of an IMU log before motion detection and integration
// (paper 2.3): outlier removal by a threshold on the change of angular rate
// between subsequent epochs, and an optional zero-phase low-pass filter.
#ifndef AZT_ESTIMATOR_PREPROCESS_H_
#define AZT_ESTIMATOR_PREPROCESS_H_

#include <cstddef>
#include <string>
#include <vector>

#include "estimator/result.h"
#include "io/imu_sample.h"

namespace azt {

struct PreprocessOptions {
  // A gyro sample whose rate differs on any axis by more than this from the
  // last good sample is an outlier (rad/s); <= 0 disables. The default
  // (0.5 rad/s between epochs, i.e. 125 rad/s^2 at 250 Hz) is far beyond
  // the dynamics of a platform carried by hand and far beyond the KVH 1750
  // white noise (per-sample sigma 4e-5 rad/s at 250 Hz).
  double max_rate_step_rad_s = 0.5;
  // Corner frequency of the optional low-pass filter (Hz); <= 0: no filter.
  double lowpass_corner_hz = 0.0;
};

// Replaces outliers in place and, if asked, low-pass filters the gyro and
// accelerometer channels. Returns what was done.
//
// Outliers: sample k is flagged when |omega_k - omega_ref| > threshold on
// any axis, omega_ref the last unflagged sample (so a single spike flags
// one sample, not two). Flagged samples (gyro and accelerometer) are
// replaced by linear interpolation in time between the neighbouring good
// samples (held constant at the ends of the log).
//
// Low-pass: 2nd-order Butterworth (bilinear transform with pre-warping) run
// forward and backward (zero phase; the magnitude response is the square
// of the 2nd-order one, -6 dB at the corner). The filter starts in the
// steady state of the first sample, so a constant signal passes unchanged
// and the integral of a rate (the heading change) is preserved.
PreprocessReport Preprocess(const PreprocessOptions& options, double rate_hz,
                            std::vector<ImuSample>* samples);

// Zero-phase 2nd-order Butterworth of one channel (exposed for tests).
std::vector<double> ZeroPhaseButterworth2(const std::vector<double>& x,
                                          double corner_hz, double rate_hz);

}  // namespace azt

#endif  // AZT_ESTIMATOR_PREPROCESS_H_
