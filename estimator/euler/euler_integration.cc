#include "estimator/euler/euler_integration.h"

#include <algorithm>

#include "models/angle.h"
#include "models/conventions.h"
#include "models/earth.h"

namespace azt {
namespace {

// Index i with time_s[i] <= t < time_s[i+1], and the weight of i+1.
bool Bracket(const std::vector<double>& time_s, double t, std::size_t* i,
             double* w) {
  if (time_s.empty()) return false;
  if (t <= time_s.front()) {
    *i = 0;
    *w = 0.0;
    return true;
  }
  if (t >= time_s.back()) {
    *i = time_s.size() - 1;
    *w = 0.0;
    return true;
  }
  const auto it = std::upper_bound(time_s.begin(), time_s.end(), t);
  *i = static_cast<std::size_t>(it - time_s.begin()) - 1;
  const double span = time_s[*i + 1] - time_s[*i];
  *w = span > 0.0 ? (t - time_s[*i]) / span : 0.0;
  return true;
}

double Lerp(const std::vector<double>& v, std::size_t i, double w) {
  return w == 0.0 ? v[i] : (1.0 - w) * v[i] + w * v[i + 1];
}

}  // namespace

double HeadingTrack::HeadingAt(double t_s) const {
  std::size_t i;
  double w;
  if (!Bracket(time_s, t_s, &i, &w)) return 0.0;
  return Lerp(heading_rad, i, w);
}

EulerZyx HeadingTrack::AttitudeAt(double t_s) const {
  EulerZyx e;
  std::size_t i;
  double w;
  if (!Bracket(time_s, t_s, &i, &w)) return e;
  e.roll_rad = Lerp(roll_rad, i, w);
  e.pitch_rad = Lerp(pitch_rad, i, w);
  e.yaw_rad = Lerp(heading_rad, i, w);
  return e;
}

HeadingTrack IntegrateHeading1d(const std::vector<ImuSample>& samples,
                                std::size_t begin, double bias_z_c_rad_s,
                                double heading0_rad,
                                const NavigationRateFn& nav_rate) {
  HeadingTrack track;
  if (begin >= samples.size()) return track;
  const std::size_t n = samples.size() - begin;
  track.time_s.resize(n);
  track.heading_rad.resize(n);
  track.roll_rad.assign(n, 0.0);
  track.pitch_rad.assign(n, 0.0);
  double heading = heading0_rad;
  const double t_begin_s = samples[begin].time_s;
  const double w_down0_rad_s =
      nav_rate ? nav_rate(t_begin_s, t_begin_s).z() : 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const ImuSample& s = samples[begin + j];
    track.time_s[j] = s.time_s;
    track.heading_rad[j] = heading;
    if (j + 1 < n) {
      const double t1_s = samples[begin + j + 1].time_s;
      const double dt = t1_s - s.time_s;
      const double frame_rad_s =
          nav_rate ? nav_rate(s.time_s, t1_s).z() - w_down0_rad_s : 0.0;
      heading -= (s.omega_ib_c_rad_s.z() - bias_z_c_rad_s + frame_rad_s) * dt;
    }
  }
  return track;
}

Eigen::Vector3d IntegrateAxes1d(const std::vector<ImuSample>& samples,
                                std::size_t begin, std::size_t end,
                                const Eigen::Vector3d& bias_c_rad_s) {
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();
  end = std::min(end, samples.size());
  for (std::size_t k = begin; k + 1 < end; ++k) {
    const double dt = samples[k + 1].time_s - samples[k].time_s;
    theta += (samples[k].omega_ib_c_rad_s - bias_c_rad_s) * dt;
  }
  return theta;
}

namespace {

// IntegrateAttitude3d with any callable for the frame's rate (a lambda is
// inlined; the per-sample arithmetic is the same for every caller).
template <typename NavigationRate>
HeadingTrack Attitude3d(const std::vector<ImuSample>& samples,
                        std::size_t begin,
                        const Eigen::Vector3d& gyro_bias_b_rad_s,
                        const EulerZyx& attitude0,
                        const NavigationRate& nav_rate,
                        std::size_t record_step) {
  HeadingTrack track;
  if (begin >= samples.size()) return track;
  const std::size_t n = samples.size() - begin;
  const std::size_t step = std::max<std::size_t>(1, record_step);
  const std::size_t records = (n + step - 1) / step;
  track.time_s.resize(records);
  track.heading_rad.resize(records);
  track.roll_rad.resize(records);
  track.pitch_rad.resize(records);
  const Eigen::Matrix3d C_b_c = CaseToBody();
  Eigen::Vector3d angles(attitude0.roll_rad, attitude0.pitch_rad,
                         attitude0.yaw_rad);
  NavigationFrameSteps frame_steps;
  for (std::size_t j = 0, next_record = 0, r = 0; j < n; ++j) {
    const ImuSample& s = samples[begin + j];
    if (j == next_record) {
      track.time_s[r] = s.time_s;
      track.roll_rad[r] = angles(0);
      track.pitch_rad[r] = angles(1);
      track.heading_rad[r] = angles(2);
      ++r;
      next_record += step;
    }
    if (j + 1 < n) {
      // One sample's step, exact for rates held over [t_k, t_k+1) (header).
      const double t1_s = samples[begin + j + 1].time_s;
      const double dt = t1_s - s.time_s;
      const Eigen::Vector3d omega_in_n = nav_rate(s.time_s, t1_s);
      const Eigen::Vector3d omega_ib_b =
          C_b_c * s.omega_ib_c_rad_s - gyro_bias_b_rad_s;
      const Eigen::Matrix3d C_n_b =
          frame_steps.Of(omega_in_n, dt) *
          EulerToRotation(angles(0), angles(1), angles(2)) *
          ExpSO3(Eigen::Vector3d(omega_ib_b * dt));
      const EulerZyx e = RotationToEuler(C_n_b);
      angles(0) = e.roll_rad;
      angles(1) = e.pitch_rad;
      angles(2) += WrapRadSymmetric(e.yaw_rad - angles(2));  // continuous
    }
  }
  return track;
}

}  // namespace

HeadingTrack IntegrateAttitude3d(const std::vector<ImuSample>& samples,
                                 std::size_t begin,
                                 const Eigen::Vector3d& gyro_bias_b_rad_s,
                                 const EulerZyx& attitude0, double latitude_rad,
                                 std::size_t record_step) {
  const Eigen::Vector3d omega_ie_n = EarthRateNed(latitude_rad);
  return Attitude3d(
      samples, begin, gyro_bias_b_rad_s, attitude0,
      [&omega_ie_n](double, double) { return omega_ie_n; }, record_step);
}

HeadingTrack IntegrateAttitude3d(const std::vector<ImuSample>& samples,
                                 std::size_t begin,
                                 const Eigen::Vector3d& gyro_bias_b_rad_s,
                                 const EulerZyx& attitude0,
                                 const NavigationRateFn& nav_rate,
                                 std::size_t record_step) {
  return Attitude3d(samples, begin, gyro_bias_b_rad_s, attitude0, nav_rate,
                    record_step);
}

}  // namespace azt
