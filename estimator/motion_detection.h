// Motion detection (paper 2.3.1): which parts of an IMU log are rests.
// The derivation of every test, alpha and window is in docs/rests.md.
//
// A rest is decided against the IMU's own noise, not against fixed
// thresholds. At rest the mean over T seconds of the gyro output is
// earth rate + bias + noise of sigma_w(T) = ARW / sqrt(T) per axis, the
// mean specific force is gravity + accelerometer bias + noise of
// sigma_f(T) = VRW / sqrt(T); bias, earth rate and gravity are the same in
// every window of a rest, so the *difference* of two window means is
// noise alone (variance sigma^2(1/T_a + 1/T_b)) and its squared norm over
// that variance is chi-square with 3 degrees of freedom. Three stages:
//
//  1. Steady (change test): at every grid point (step_s) the means of the
//     windows [t - T, t) and [t, t + T) (T = window_s) are compared, rate
//     and specific force, at alpha_change. Runs of steady points are the
//     candidates; anything that accelerates, tilts or starts turning
//     interrupts them, horizontally as well as vertically.
//  2. Rest or cruise: a steady candidate may be a ride at constant
//     velocity and attitude (or a constant-rate turn). From the end of the
//     previous rest the motion is dead-reckoned in that rest's frame r
//     (earth-fixed): attitude from the gyro minus the rest's mean rate
//     (rotated into the body, so the earth rate stays right), velocity
//     from the specific force rotated into r minus the rest's mean
//     (gravity, accelerometer bias) and minus the Coriolis term
//     2 omega_ie x v (the Eotvos effect of a fast east-west ride). The
//     candidate is a rest when the velocity and the rate change since
//     the rest both lie within their bounds: noise (4 sigma) plus the
//     errors of this dead reckoning that grow with the angle turned
//     (bias bounds times that angle) and the distance travelled (the
//     level turning by distance / earth radius), plus
//     velocity_threshold_m_s. The first candidate of the log is a rest
//     when its mean rate exceeds the earth rate by at most
//     rotation_threshold_rad_s (the log starts at rest, as for the
//     alignment).
//  3. Settled (edge test): a rest begins only once the rotation has
//     settled into the noise. From each end inwards, the mean over the
//     first T_j in {1, 2, 4, 8} x window_s is tested against the mean of
//     the rest of the rest, rate and specific force, at alpha_settle per
//     test; the rest starts at the first grid point where every test
//     passes (the same backwards for its end). A first-order settle after
//     a ride thus belongs to the ride. What is left of it below the
//     test's limit (up to ~2 mgon) is taken from the decay itself: where
//     the gyro sees the settle well (window means above 6 sigma, seen over
//     two time constants and first-order by a chi-square test), ln of the
//     rate is fitted by a line, and the rest begins where the angle still
//     to come is N_g sqrt(tau / 2), the best trade against the angle
//     random walk of a longer ride. Rests shorter than min_static_s
//     after this are dropped. Where the decay was fitted, the rest also
//     says from where the batch may model it (StaticPeriod::settle_begin,
//     settle_tau_s; docs/rests.md "The settle in the batch").
//
// Noise: the options' densities (from the campaign's imu), else estimated
// from the quietest quarter of the log (EstimateImuNoise).
#ifndef AZT_ESTIMATOR_MOTION_DETECTION_H_
#define AZT_ESTIMATOR_MOTION_DETECTION_H_

#include <array>
#include <string>
#include <vector>

#include "estimator/set_data.h"
#include "io/imu_sample.h"
#include "models/imu_error_model.h"

namespace azt {

// The time constants a fitted settle may have (s): the detection fits
// within them, the batch estimates within them (shorter is a step of the
// angle, longer a drift, neither a settle).
constexpr double kSettleMinTauS = 0.2;
constexpr double kSettleMaxTauS = 20.0;

struct MotionDetectionOptions {
  // The options with the noise and bias bounds of a campaign's imu (ARW,
// accelerometer noise when given; bounds: bias offset + 3 x bias
// instability, 3 x accelerometer bias), keeping what `base` sets.
MotionDetectionOptions MotionOptionsForImu(const MotionDetectionOptions& base,
                                           const ImuErrorModel& imu);

// White-noise densities per axis; <= 0: estimated from the log. The
  // KVH 1750 of the paper: ARW 0.55 deg/h/sqrt(Hz) = 2.67e-6 rad/sqrt(s),
  // accelerometer 0.12 mg/sqrt(Hz) = 1.18e-3 m/s^2/sqrt(s).
  double gyro_noise_rad_per_sqrt_s = 0.0;
  double accel_noise_m_s2_per_sqrt_s = 0.0;
  // Gyro bias instability (BI, rad/s); the bias may wander by about 2 BI
  // within a rest, which the tests of window means allow for. 0: none.
  double gyro_bias_instability_rad_s = 0.0;
  // Bounds of the gyro and accelerometer biases (their switch-on offsets,
  // paper eq. 4), used only for how far the dead reckoning of stage 2 may
  // drift when the platform turns: 3 x 2 deg/h and 3 x 0.05 mg for the
  // KVH 1750.
  double gyro_bias_bound_rad_s = 2.9088821e-5;  // 6 deg/h
  double accel_bias_bound_m_s2 = 1.4709975e-3;  // 0.15 mg
  // Stage 1: 1e-5 per grid point; a 70 s rest holds ~70 independent
  // window pairs, so one rest in ~1400 is split by a false alarm (it then
  // loses a few seconds, see docs/rests.md).
  double alpha_change = 1e-5;
  // Stage 3: 1e-3 per test; a false alarm only moves a rest's edge by one
  // step inward.
  double alpha_settle = 1e-3;
  double window_s = 1.0;  // T: 1 s, the shortest mean in which 1 mg or
                          // 0.01 deg/s stand 8 sigma above the noise
  double step_s = 0.1;    // grid of the tests (edge resolution)
  // A rest begins this far after the grid point at which its start passed
  // the edge test, and ends this far before its settled end (not at the
  // log's own ends). The test resolves an edge to one grid step only, and
  // the samples at the very edge still carry the last of the motion: a
  // gyro rate is the mean over a sample period that straddles the edge.
  // A rotation far below the noise of any test there (on the hand-held
  // scenario 0.33 mgon in the first sample of the rest, 1/2 sigma of one
  // sample's rate) is nevertheless in the batch's rest attitude, whole.
  // One grid step costs 0.2 s of a rest.
  double edge_guard_s = 0.1;
  // Cruise: a steady candidate entered faster than this (plus the bound
  // of the dead reckoning) is a ride at constant velocity. 5 cm/s: far
  // below any lift, trolley or car, far above the 4 sigma velocity noise
  // of a few seconds of acceleration.
  double velocity_threshold_m_s = 0.05;
  // First candidate only: a constant turn faster than this above the
  // earth rate is no rest. 0.02 deg/s = 72 deg/h.
  double rotation_threshold_rad_s = 3.4906585e-4;
  double min_static_s = 5.0;
};

// The options with the noise and bias bounds of a campaign's imu (ARW,
// accelerometer noise when given; bounds: bias offset + 3 x bias
// instability, 3 x accelerometer bias), keeping what `base` sets.
MotionDetectionOptions MotionOptionsForImu(const MotionDetectionOptions& base,
                                           const ImuErrorModel& imu);

// White-noise densities per axis (rad/sqrt(s), m/s^2/sqrt(s)) from the
// quietest part of a log: the differences of consecutive non-overlapping
// window means (window_s) have the covariance 2 sigma^2(T) I at rest; the
// lower quartile of their squared norms over the log, divided by the
// chi-square(3) lower quartile 1.2125 and by 2/T, is the density (rests
// must make up more than a quarter of the log). Both 0 when the log holds
// fewer than 8 windows.
struct ImuNoiseEstimate {
  double gyro_rad_per_sqrt_s = 0.0;
  double accel_m_s2_per_sqrt_s = 0.0;
};
ImuNoiseEstimate EstimateImuNoise(const std::vector<ImuSample>& samples,
                                  double rate_hz, double window_s);

// Static periods of a log (time order, non-overlapping, sample indices
// [begin, end)). rate_hz is the log's rate; it sizes the windows. steady
// (when given): for each rest the steady run of stage 1 it was cut from
// by stage 3, with a steady piece next to it that gave no rest of its own
// (split off by a false alarm of the change test or a short jolt: too
// short, or still settling throughout), and from the fitted settle's
// model begin (settle_begin) where that lies earlier. Between the two the platform
// still settles, or may: that span
// belongs to the ride, but a reading in it is at its station and can be
// tied to the attitude at its own epoch (the batch's knot chain,
// docs/rests.md).
std::vector<StaticPeriod> DetectStaticPeriods(
    const std::vector<ImuSample>& samples, double rate_hz,
    const MotionDetectionOptions& options,
    std::vector<StaticPeriod>* steady = nullptr);

// The stage 3 test on a given period (e.g. a hand-given interval): the
// part of it that has settled. moves is true when a start or end span had
// to be cut (settled_* then say where the rest really begins and ends);
// a period that never settles gives settled = false.
struct SettleCheck {
  bool moves = false;
  bool settled = true;
  StaticPeriod period;  // the settled part (the input when !moves)
};
SettleCheck CheckSettled(const std::vector<ImuSample>& samples,
                         double rate_hz, const StaticPeriod& period,
                         const MotionDetectionOptions& options);

// Static periods from manual intervals [t0, t1] (campaign
// static_intervals, docs/rests.md), with the sample indices they cover.
// An interval with no samples, reversed, or overlapping the previous one
// gives an error message (returns false).
bool StaticPeriodsFromIntervals(const std::vector<ImuSample>& samples,
                                const std::vector<std::array<double, 2>>&
                                    intervals_s,
                                std::vector<StaticPeriod>* periods,
                                std::string* error);

}  // namespace azt

#endif  // AZT_ESTIMATOR_MOTION_DETECTION_H_
