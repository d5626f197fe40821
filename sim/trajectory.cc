#include "sim/trajectory.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "models/conventions.h"

namespace azt {

Trajectory::Trajectory(const Scenario& scenario)
    : window_s_(scenario.smoothing_window_s),
      rate_hz_(scenario.rate_hz),
      site_(scenario.site) {
  CHECK_GE(scenario.points.size(), 2u);
  CHECK_GT(rate_hz_, 0.0);
  for (const SupportPoint& p : scenario.points) {
    t_s_.push_back(p.t_s);
    TrajectoryCoordinates y;
    y << p.enu_m, p.attitude.roll_rad, p.attitude.pitch_rad, p.attitude.yaw_rad;
    y_.push_back(y);
  }
  const double span_s = t_s_.back() - t_s_.front();
  num_samples_ =
      static_cast<std::size_t>(std::floor(span_s * rate_hz_ + 1e-9)) + 1;
  site_ecef_m_ = GeodeticToEcef(site_);
  // Columns: east, north, up unit vectors in ECEF.
  const double sl = std::sin(site_.latitude_rad),
               cl = std::cos(site_.latitude_rad);
  const double so = std::sin(site_.longitude_rad),
               co = std::cos(site_.longitude_rad);
  C_e_l_ << -so, -sl * co, cl * co,  //
      co, -sl * so, cl * so,         //
      0.0, cl, sl;
}

std::size_t Trajectory::UpperIndex(double t_s, std::size_t* hint) const {
  if (hint == nullptr) {
    return static_cast<std::size_t>(
        std::upper_bound(t_s_.begin(), t_s_.end(), t_s) - t_s_.begin());
  }
  // The same index found by walking from the previous one (times of a
  // sampler move by a fraction of a segment from call to call).
  const std::size_t n = t_s_.size();
  std::size_t j = std::min(*hint, n);
  while (j < n && t_s_[j] <= t_s) ++j;
  while (j > 0 && t_s_[j - 1] > t_s) --j;
  *hint = j;
  return j;
}

std::size_t Trajectory::Segment(double t_s, std::size_t* hint) const {
  // Largest i with t_i <= t, clamped to [0, n - 2].
  const std::size_t j = UpperIndex(t_s, hint);
  const std::size_t i = j == 0 ? 0 : j - 1;
  return std::min(i, t_s_.size() - 2);
}

TrajectoryCoordinates Trajectory::Interpolated(double t_s) const {
  return Interpolated(t_s, nullptr);
}

TrajectoryCoordinates Trajectory::Interpolated(double t_s,
                                               std::size_t* hint) const {
  if (t_s <= t_s_.front()) return y_.front();
  if (t_s >= t_s_.back()) return y_.back();
  const std::size_t i = Segment(t_s, hint);
  const double u = (t_s - t_s_[i]) / (t_s_[i + 1] - t_s_[i]);
  TrajectoryCoordinates y;
  for (int c = 0; c < 6; ++c) {
    // Equal end values give that value exactly.
    y[c] = y_[i][c] == y_[i + 1][c] ? y_[i][c]
                                    : y_[i][c] + u * (y_[i + 1][c] - y_[i][c]);
  }
  return y;
}

TrajectoryCoordinates Trajectory::Integral(double a_s, double b_s,
                                           std::size_t* hint) const {
  TrajectoryCoordinates sum = TrajectoryCoordinates::Zero();
  double a = a_s;
  if (a < t_s_.front()) {
    const double e = std::min(b_s, t_s_.front());
    sum += (e - a) * y_.front();
    a = e;
  }
  if (a >= b_s) return sum;
  std::size_t i = Segment(a, hint);
  std::size_t segment_hint = i;  // the ends lie in segment i or later
  while (i + 1 < t_s_.size() && t_s_[i] < b_s) {
    const double lo = std::max(a, t_s_[i]);
    const double hi = std::min(b_s, t_s_[i + 1]);
    if (hi > lo) {
      sum += 0.5 * (hi - lo) *
             (Interpolated(lo, &segment_hint) + Interpolated(hi, &segment_hint));
    }
    ++i;
  }
  if (b_s > t_s_.back()) sum += (b_s - std::max(a, t_s_.back())) * y_.back();
  return sum;
}

TrajectoryCoordinates Trajectory::Smoothed(double t_s) const {
  return Smoothed(t_s, nullptr);
}

TrajectoryCoordinates Trajectory::Smoothed(double t_s,
                                           SmoothingHints* hints) const {
  std::size_t* const hint_a = hints != nullptr ? &hints->a : nullptr;
  std::size_t* const hint_b = hints != nullptr ? &hints->b : nullptr;
  if (!(window_s_ > 0.0)) return Interpolated(t_s, hint_a);
  const double a = t_s - 0.5 * window_s_, b = t_s + 0.5 * window_s_;
  // Coordinates constant over the window return the constant exactly.
  const TrajectoryCoordinates ya = Interpolated(a, hint_a),
                              yb = Interpolated(b, hint_b);
  TrajectoryCoordinates constant = (ya.array() == yb.array()).cast<double>();
  // The support points in (a, b): from the first t_i > a to the first
  // t_i >= b.
  const std::size_t first = UpperIndex(a, hint_a);
  std::size_t last = first;
  while (last < t_s_.size() && t_s_[last] < b) ++last;
  for (std::size_t i = first; i < last; ++i) {
    for (int c = 0; c < 6; ++c) {
      if (y_[i][c] != ya[c]) constant[c] = 0.0;
    }
  }
  // All constant (a rest): the integral would be overwritten everywhere.
  if ((constant.array() != 0.0).all()) return ya;
  TrajectoryCoordinates s = Integral(a, b, hint_a) / window_s_;
  for (int c = 0; c < 6; ++c) {
    if (constant[c] != 0.0) s[c] = ya[c];
  }
  return s;
}

bool Trajectory::IsAtRest(double t0_s, double t1_s, double* moving_at_s) const {
  const double half = window_s_ > 0.0 ? 0.5 * window_s_ : 0.0;
  const double a = t0_s - half, b = t1_s + half;
  const TrajectoryCoordinates ya = Interpolated(a);
  std::vector<double> probes = {b};
  for (double t : t_s_) {
    if (t > a && t < b) probes.push_back(t);
  }
  std::sort(probes.begin(), probes.end());
  for (double t : probes) {
    if (Interpolated(t) != ya) {
      // The interpolant leaves ya somewhere before t; report that knot.
      *moving_at_s = std::clamp(t - half, t0_s, t1_s);
      return false;
    }
  }
  return true;
}

double Trajectory::SettleYawRad(double t_s) const {
  double yaw = 0.0;
  for (const SettleEvent& e : settles_) {
    if (t_s > e.t0_s) {
      yaw += e.amplitude_rad * -std::expm1(-(t_s - e.t0_s) / e.time_constant_s);
    }
  }
  return yaw;
}

TrajectoryState Trajectory::At(double t_s) const {
  return At(t_s, nullptr);
}

TrajectoryState Trajectory::At(double t_s, SmoothingHints* hints) const {
  const double h = 1.0 / rate_hz_;
  TrajectoryCoordinates s0 = Smoothed(t_s, hints);
  TrajectoryCoordinates sp = Smoothed(t_s + h, hints);
  TrajectoryCoordinates sm = Smoothed(t_s - h, hints);
  if (!settles_.empty()) {
    s0[5] += SettleYawRad(t_s);
    sp[5] += SettleYawRad(t_s + h);
    sm[5] += SettleYawRad(t_s - h);
  }
  return StateFrom(t_s, s0, sp, sm);
}

TrajectoryState Trajectory::StateFrom(double t_s,
                                      const TrajectoryCoordinates& s0,
                                      const TrajectoryCoordinates& sp,
                                      const TrajectoryCoordinates& sm) const {
  const double h = 1.0 / rate_hz_;
  const TrajectoryCoordinates ds = (sp - sm) / (2.0 * h);
  const TrajectoryCoordinates dds = (sp - 2.0 * s0 + sm) / (h * h);

  TrajectoryState x;
  x.t_s = t_s;
  x.p_l_m = s0.head<3>();
  // ENU -> NED.
  x.v_n_m_s = Eigen::Vector3d(ds[1], ds[0], -ds[2]);
  x.a_n_m_s2 = Eigen::Vector3d(dds[1], dds[0], -dds[2]);
  if (x.p_l_m.isZero(0.0)) {
    x.position = site_;
  } else {
    x.position = EcefToGeodetic(site_ecef_m_ + C_e_l_ * x.p_l_m);
  }
  x.attitude.roll_rad = s0[3];
  x.attitude.pitch_rad = s0[4];
  x.attitude.yaw_rad = s0[5];
  x.euler_rate_rad_s = ds.tail<3>();
  x.C_n_b = EulerToRotation(x.attitude);
  x.omega_nb_b_rad_s =
      EulerRateMatrixInverse(x.attitude.roll_rad, x.attitude.pitch_rad) *
      x.euler_rate_rad_s;
  x.omega_ie_n_rad_s = EarthRateNed(x.position.latitude_rad);
  x.omega_en_n_rad_s = TransportRateNed(
      x.position.latitude_rad, x.position.height_m, x.v_n_m_s[0], x.v_n_m_s[1]);
  const Eigen::Matrix3d C_b_n = x.C_n_b.transpose();
  x.omega_ib_b_rad_s =
      x.omega_nb_b_rad_s + C_b_n * (x.omega_ie_n_rad_s + x.omega_en_n_rad_s);
  x.g_n_m_s2 = NormalGravityNed(x.position.latitude_rad, x.position.height_m);
  const Eigen::Vector3d coriolis_n =
      (2.0 * x.omega_ie_n_rad_s + x.omega_en_n_rad_s).cross(x.v_n_m_s);
  x.f_ib_b_m_s2 = C_b_n * (x.a_n_m_s2 + coriolis_n - x.g_n_m_s2);
  const Eigen::Matrix3d C_c_b = CaseToBody();
  x.omega_ib_c_rad_s = C_c_b * x.omega_ib_b_rad_s;
  x.f_ib_c_m_s2 = C_c_b * x.f_ib_b_m_s2;
  return x;
}

}  // namespace azt

namespace azt {

namespace {
bool SameBits(const TrajectoryCoordinates& x, const TrajectoryCoordinates& y) {
  return std::memcmp(x.data(), y.data(), sizeof(double) * 6) == 0;
}
}  // namespace

TrajectorySampler::TrajectorySampler(const Trajectory& traj) : traj_(traj) {
  const std::vector<double>& t = traj.t_s_;
  const std::size_t n = t.size();
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && SameBits(traj.y_[j + 1], traj.y_[i])) ++j;
    if (j > i || i == 0 || i + 1 == n) {
      const double inf = std::numeric_limits<double>::infinity();
      rests_.push_back({i == 0 ? -inf : t[i], j + 1 == n ? inf : t[j],
                        traj.y_[i]});
    }
    i = j + 1;
  }
}

TrajectoryCoordinates TrajectorySampler::Smoothed(double t_s) {
  if (!(traj_.window_s_ > 0.0)) return traj_.Smoothed(t_s, &hints_);
  // The window's ends as Trajectory::Smoothed computes them.
  const double a = t_s - 0.5 * traj_.window_s_;
  const double b = t_s + 0.5 * traj_.window_s_;
  std::size_t& r = rest_hint_;
  while (r + 1 < rests_.size() && rests_[r].hi_s < a) ++r;
  while (r > 0 && rests_[r].lo_s > a) --r;
  if (!rests_.empty() && rests_[r].lo_s <= a && b <= rests_[r].hi_s) {
    return rests_[r].y;
  }
  return traj_.Smoothed(t_s, &hints_);
}

TrajectoryState TrajectorySampler::At(double t_s) {
  const double h = 1.0 / traj_.rate_hz_;
  TrajectoryCoordinates s0 = Smoothed(t_s);
  TrajectoryCoordinates sp = Smoothed(t_s + h);
  TrajectoryCoordinates sm = Smoothed(t_s - h);
  if (!traj_.settles_.empty()) {
    s0[5] += traj_.SettleYawRad(t_s);
    sp[5] += traj_.SettleYawRad(t_s + h);
    sm[5] += traj_.SettleYawRad(t_s - h);
  }
  // At rest the three evaluations are equal, the differences zero, and the
  // state is that of the last sample at the same rest (a function of s0).
  const bool rest = SameBits(s0, sp) && SameBits(s0, sm);
  if (rest && have_rest_ && SameBits(s0, rest_s_)) {
    rest_state_.t_s = t_s;
    return rest_state_;
  }
  TrajectoryState x = traj_.StateFrom(t_s, s0, sp, sm);
  if (rest) {
    have_rest_ = true;
    rest_s_ = s0;
    rest_state_ = x;
  }
  return x;
}

}  // namespace azt
