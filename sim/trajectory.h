// True trajectory of a scenario and the error-free IMU output along it
// (paper sections 2.4.1 and 2.4.2).
//
// Generation (paper 2.4.1): the six coordinates (east, north, up in metres
// relative to the site; roll, pitch, yaw in radians, docs/conventions.md) are linearly
// interpolated between the support points and held constant before the
// first and after the last one; the result f is smoothed by a centred
// moving average of window W,
//   s(t) = (1/W) * integral_{t - W/2}^{t + W/2} f(u) du,
// evaluated exactly (f is piecewise linear). s is C1: s'(t) = (f(t + W/2) -
// f(t - W/2)) / W is continuous; s'' is piecewise constant (bounded). Where f
// is constant over the whole window s returns that constant bit for bit, so
// static periods are exactly at rest.
//
// Differentiation (paper 2.4.2), at sample spacing h = 1 / rate_hz, by
// central differences (exact for the piecewise-quadratic s away from its
// breakpoints t_i +- W/2):
//   Euler rates  d/dt(eta, chi, alpha) = (s(t + h) - s(t - h)) / (2h)
//   velocity     v_l = (p(t + h) - p(t - h)) / (2h)   (east-north-up)
//   acceleration a_l = (p(t + h) - 2 p(t) + p(t - h)) / h^2.
// Body rates by the inverse of eq. (1) (Jekeli 2001, p. 112):
//   omega_nb_b = E^-1(eta, chi) * d/dt(eta, chi, alpha).
// Gyro output (docs/conventions.md: rate w.r.t. inertial space, earth rotation included):
//   omega_ib_b = omega_nb_b + C_b_n (omega_ie_n + omega_en_n),
// omega_ie_n = w (cos phi, 0, -sin phi) at the current latitude and the
// transport rate omega_en_n from the horizontal velocity (Jekeli eq. 4.76).
// Specific force (navigation equation in n, Jekeli 2001 eq. 4.88 solved for
// f):
//   f_b = C_b_n (a_n + (2 omega_ie_n + omega_en_n) x v_n - g_n),
// g_n the WGS84 normal gravity at the current latitude and height (so at
// rest and level the case z axis reads +|g|). The Coriolis term vanishes at
// rest. The current geodetic position comes from the local east-north-up
// offset through ECEF (exact, GeographicLib). Samples are converted to the
// case frame c with C_c_b = CaseToBody() (its own inverse).
#ifndef AZT_SIM_TRAJECTORY_H_
#define AZT_SIM_TRAJECTORY_H_

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "models/earth.h"
#include "models/rotation.h"
#include "sim/scenario.h"

namespace azt {

// Everything true about the platform at one instant.
struct TrajectoryState {
  double t_s = 0.0;
  Eigen::Vector3d p_l_m = Eigen::Vector3d::Zero();     // east, north, up
  Eigen::Vector3d v_n_m_s = Eigen::Vector3d::Zero();   // NED
  Eigen::Vector3d a_n_m_s2 = Eigen::Vector3d::Zero();  // NED
  GeodeticPosition position;
  EulerZyx attitude;
  Eigen::Vector3d euler_rate_rad_s =
      Eigen::Vector3d::Zero();  // roll, pitch, yaw
  Eigen::Matrix3d C_n_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_nb_b_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_ie_n_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_en_n_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_ib_b_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d g_n_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_ib_b_m_s2 = Eigen::Vector3d::Zero();
  // What an error-free IMU outputs (case frame c).
  Eigen::Vector3d omega_ib_c_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_ib_c_m_s2 = Eigen::Vector3d::Zero();
};

// A first-order settle of the yaw after a ride (scenario trajectory.settle):
// for t > t0_s, yaw += amplitude (1 - exp(-(t - t0) / tau)).
struct SettleEvent {
  double t0_s = 0.0;
  double amplitude_rad = 0.0;
  double time_constant_s = 1.0;
};

// Six smoothed coordinates: east, north, up (m), roll, pitch, yaw (rad).
using TrajectoryCoordinates = Eigen::Matrix<double, 6, 1>;

class TrajectorySampler;

class Trajectory {
 public:
  // Uses the scenario's support points, smoothing window, site and rate.
  explicit Trajectory(const Scenario& scenario);

  // Linear interpolation of the support points (held constant outside).
  TrajectoryCoordinates Interpolated(double t_s) const;
  // The smoothed trajectory s(t).
  TrajectoryCoordinates Smoothed(double t_s) const;
  // Full state by central differences at the sample spacing, of the
  // smoothed trajectory plus the settles.
  TrajectoryState At(double t_s) const;

  // The settles of one set (replacing any before); see SettleEvent.
  void SetSettles(std::vector<SettleEvent> settles) {
    settles_ = std::move(settles);
  }
  // Yaw added by the settles at t.
  double SettleYawRad(double t_s) const;

  // True when s is exactly constant on [t0, t1]: the interpolant is constant
  // on [t0 - W/2, t1 + W/2]. Otherwise *moving_at_s is a time where it moves.
  bool IsAtRest(double t0_s, double t1_s, double* moving_at_s) const;

  // Samples at t_k = k / rate_hz, k = 0 .. num_samples() - 1, covering the
  // support points' time span.
  std::size_t num_samples() const { return num_samples_; }
  double SampleTime(std::size_t k) const {
    return static_cast<double>(k) / rate_hz_;
  }
  double rate_hz() const { return rate_hz_; }

 private:
  friend class TrajectorySampler;
  // Where the last searches of the support points ended (a sampler's
  // walk from them gives the binary search's index; nullptr: search).
  struct SmoothingHints {
    std::size_t a = 0, b = 0;
  };
  // Number of support times <= t (std::upper_bound).
  std::size_t UpperIndex(double t_s, std::size_t* hint) const;
  // Index i of the segment [t_i, t_{i+1}] containing t (clamped).
  std::size_t Segment(double t_s, std::size_t* hint) const;
  TrajectoryCoordinates Interpolated(double t_s, std::size_t* hint) const;
  // Integral of the interpolant over [a, b] for all coordinates.
  TrajectoryCoordinates Integral(double a_s, double b_s,
                                 std::size_t* hint) const;
  TrajectoryCoordinates Smoothed(double t_s, SmoothingHints* hints) const;
  TrajectoryState At(double t_s, SmoothingHints* hints) const;
  // The state from the smoothed coordinates at t and t +- h.
  TrajectoryState StateFrom(double t_s, const TrajectoryCoordinates& s0,
                            const TrajectoryCoordinates& sp,
                            const TrajectoryCoordinates& sm) const;

  std::vector<double> t_s_;
  std::vector<TrajectoryCoordinates> y_;
  std::vector<SettleEvent> settles_;
  double window_s_ = 0.0;
  double rate_hz_ = 0.0;
  std::size_t num_samples_ = 0;
  GeodeticPosition site_;
  Eigen::Vector3d site_ecef_m_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d C_e_l_ = Eigen::Matrix3d::Identity();  // ENU -> ECEF
};

// Trajectory::At for the samples of a set in time order, bit for bit the
// same states, faster: the support points are found by walking from the
// previous sample's instead of by binary search, a window that is at rest
// in every coordinate skips the integral (its value would be replaced by
// the constant), a window inside a run of equal support points gives that
// point's coordinates without any search, and at rest (the three
// evaluations equal) the state of the previous sample at the same rest is
// reused, t_s apart. Any order of times works; increasing times are the
// fast case. One per thread.
class TrajectorySampler {
 public:
  explicit TrajectorySampler(const Trajectory& traj);
  TrajectoryState At(double t_s);

 private:
  // Trajectory::Smoothed: the constant itself where the window lies in a
  // run of support points with the same bits in all six coordinates.
  TrajectoryCoordinates Smoothed(double t_s);
  // Runs of support points equal bit for bit: [lo, hi] (infinite where a
  // run holds the first or last point: the interpolant is held there).
  struct Rest {
    double lo_s, hi_s;
    TrajectoryCoordinates y;
  };
  std::vector<Rest> rests_;
  std::size_t rest_hint_ = 0;

  const Trajectory& traj_;
  Trajectory::SmoothingHints hints_;
  bool have_rest_ = false;
  TrajectoryCoordinates rest_s_ = TrajectoryCoordinates::Zero();
  TrajectoryState rest_state_;
};

}  // namespace azt

#endif  // AZT_SIM_TRAJECTORY_H_
