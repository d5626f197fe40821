// Units of IMU noise parameters (paper section 2.4.3, IEEE 952).
//
// Angle random walk ARW in deg/h/sqrt(Hz) = deg/h * sqrt(s); dividing by 60
// gives deg/sqrt(h). White rate noise sampled at f_s has the per-sample
// standard deviation sigma = ARW * sqrt(f_s) (paper eq. 3 with BW = f_s),
// and its overlapping Allan deviation at tau = 1 s equals ARW.
// Bias instability BI in deg/h is the Allan minimum divided by 0.664
// (flicker floor, IEEE 952). A first-order Gauss-Markov bias of standard
// deviation sigma_GM and correlation time tau_c has an Allan deviation that
// peaks at about 0.62 sigma_GM near tau = 1.9 tau_c.
#ifndef AZT_MODELS_IMU_NOISE_H_
#define AZT_MODELS_IMU_NOISE_H_

#include <cmath>

#include "models/angle.h"

namespace azt {

// Ratio of the flicker-noise Allan floor to the bias instability coefficient:
// sqrt(2 ln 2 / pi) = 0.664 (IEEE 952, annex C).
constexpr double kFlickerAllanFloorFactor = 0.664;
// Peak of the Allan deviation of a first-order Gauss-Markov process relative
// to its standard deviation (at tau ~ 1.89 tau_c).
constexpr double kGaussMarkovAllanPeakFactor = 0.6166;
constexpr double kGaussMarkovAllanPeakTauFactor = 1.89;

// ARW deg/h/sqrt(Hz) -> rad/s/sqrt(Hz) (= rad/sqrt(s)).
constexpr double ArwDegPerHPerSqrtHzToRadPerSqrtS(double arw) {
  return arw * kRadPerDeg / kSecondsPerHour;
}
constexpr double ArwRadPerSqrtSToDegPerHPerSqrtHz(double arw_rad_per_sqrt_s) {
  return arw_rad_per_sqrt_s / kRadPerDeg * kSecondsPerHour;
}
// ARW deg/h/sqrt(Hz) <-> deg/sqrt(h).
constexpr double ArwDegPerHPerSqrtHzToDegPerSqrtH(double arw) {
  return arw / 60.0;
}
constexpr double ArwDegPerSqrtHToDegPerHPerSqrtHz(double arw_deg_per_sqrt_h) {
  return arw_deg_per_sqrt_h * 60.0;
}
// Rate in deg/h <-> rad/s (biases, bias instability).
constexpr double DegPerHToRadPerS(double deg_per_h) {
  return deg_per_h * kRadPerDeg / kSecondsPerHour;
}
constexpr double RadPerSToDegPerH(double rad_per_s) {
  return rad_per_s / kRadPerDeg * kSecondsPerHour;
}
// Per-sample standard deviation (rad/s) of white rate noise at f_s (Hz).
inline double WhiteRateSigmaPerSampleRadPerS(double arw_deg_per_h_per_sqrt_hz,
                                             double rate_hz) {
  return ArwDegPerHPerSqrtHzToRadPerSqrtS(arw_deg_per_h_per_sqrt_hz) *
         std::sqrt(rate_hz);
}
// Accelerometer velocity random walk: mg/sqrt(Hz) -> m/s^2/sqrt(Hz).
constexpr double kStandardGravityMPerS2 = 9.80665;
constexpr double MgToMPerS2(double mg) {
  return mg * 1e-3 * kStandardGravityMPerS2;
}

}  // namespace azt

#endif  // AZT_MODELS_IMU_NOISE_H_
