#include "estimator/motion_detection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "estimator/stats/chi_square.h"
#include "io/huge_pages.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "models/rotation.h"

namespace azt {
namespace {

// Densities below these are taken as these (noise-free synthetic logs):
// 1e-9 rad/sqrt(s) = 2e-4 deg/h/sqrt(Hz), 1e-8 m/s^2/sqrt(s) = 1e-6
// mg/sqrt(Hz); far below any real IMU, far above rounding.
constexpr double kMinGyroNoise = 1e-9;
constexpr double kMinAccelNoise = 1e-8;
constexpr double kEarthRadiusM = 6.371e6;
constexpr double kGravityMS2 = 9.81;

// Prefix sums of rate and specific force for O(1) window means.
struct Sums {
  std::vector<Eigen::Vector3d> w, f;
  explicit Sums(const std::vector<ImuSample>& s) {
    // The two sums are independent: on a long log the specific force's is
    // built on a second thread (each the same additions in the same order
    // as on one, so the same bits). Reserved here, so that no push_back
    // allocates (or throws) on the thread.
    w.reserve(s.size() + 1);
    f.reserve(s.size() + 1);
    AdviseHugePagesOfCapacity(w);
    AdviseHugePagesOfCapacity(f);
    constexpr std::size_t kThreadedSamples = 1u << 17;
    if (s.size() >= kThreadedSamples &&
        std::thread::hardware_concurrency() >= 2) {
      std::thread second([&]() { Prefix(s, &ImuSample::f_ib_c_m_s2, &f); });
      Prefix(s, &ImuSample::omega_ib_c_rad_s, &w);
      second.join();
    } else {
      Prefix(s, &ImuSample::omega_ib_c_rad_s, &w);
      Prefix(s, &ImuSample::f_ib_c_m_s2, &f);
    }
  }
  static void Prefix(const std::vector<ImuSample>& s,
                     Eigen::Vector3d ImuSample::*member,
                     std::vector<Eigen::Vector3d>* sum) {
    sum->push_back(Eigen::Vector3d::Zero());
    for (const ImuSample& x : s) sum->push_back(sum->back() + x.*member);
  }
  Eigen::Vector3d W(std::size_t a, std::size_t b) const {
    return (w[b] - w[a]) / static_cast<double>(b - a);
  }
  Eigen::Vector3d F(std::size_t a, std::size_t b) const {
    return (f[b] - f[a]) / static_cast<double>(b - a);
  }
};

// EstimateImuNoise on the prefix sums of the log.
ImuNoiseEstimate NoiseFromSums(const Sums& sums, double rate_hz,
                               double window_s);

// Everything the three stages share.
struct Context {
  const std::vector<ImuSample>& samples;
  Sums sums;
  double rate_hz;
  std::size_t m;     // window samples
  std::size_t step;  // grid step samples
  double var_w;      // per-sample variance of one gyro axis, (rad/s)^2
  double var_f;      // per-sample variance of one accel axis, (m/s^2)^2
  // Bias wander between two windows of a rest, per axis, (rad/s)^2: (2 BI)^2
  // (the Allan floor 0.664 BI is the SD of half the difference of adjacent
  // means; windows far apart in a long rest differ more, 2 BI covers a
  // Gauss-Markov bias over its correlation time).
  double var_bias_w;
  const MotionDetectionOptions& o;
  Context(const std::vector<ImuSample>& s, double rate,
          const MotionDetectionOptions& opt)
      : samples(s), sums(s), rate_hz(rate), o(opt) {
    m = static_cast<std::size_t>(
        std::max(2.0, std::round(opt.window_s * rate)));
    step = static_cast<std::size_t>(
        std::max(1.0, std::round(opt.step_s * rate)));
    double nw = opt.gyro_noise_rad_per_sqrt_s;
    double nf = opt.accel_noise_m_s2_per_sqrt_s;
    if (!(nw > 0.0) || !(nf > 0.0)) {
      const ImuNoiseEstimate e = NoiseFromSums(sums, rate, opt.window_s);
      if (!(nw > 0.0)) nw = e.gyro_rad_per_sqrt_s;
      if (!(nf > 0.0)) nf = e.accel_m_s2_per_sqrt_s;
    }
    nw = std::max(nw, kMinGyroNoise);
    nf = std::max(nf, kMinAccelNoise);
    // A density N (per sqrt(s)) is a per-sample sigma of N sqrt(rate).
    var_w = nw * nw * rate;
    var_f = nf * nf * rate;
    var_bias_w = 4.0 * opt.gyro_bias_instability_rad_s *
                 opt.gyro_bias_instability_rad_s;
  }
  // Chi-square(3) statistics of the difference of the means of [a0, a1)
  // and [b0, b1): |d|^2 / (var (1/n_a + 1/n_b)).
  bool SameMeans(std::size_t a0, std::size_t a1, std::size_t b0,
                 std::size_t b1, double quantile) const {
    const double inv_n = 1.0 / static_cast<double>(a1 - a0) +
                         1.0 / static_cast<double>(b1 - b0);
    const double chi_w = (sums.W(a0, a1) - sums.W(b0, b1)).squaredNorm() /
                         (var_w * inv_n + var_bias_w);
    const double chi_f =
        (sums.F(a0, a1) - sums.F(b0, b1)).squaredNorm() / (var_f * inv_n);
    return chi_w <= quantile && chi_f <= quantile;
  }
};

// Stage 3, start side: the first grid point s >= b at which the mean over
// the first T_j (1, 2, 4, 8 windows) equals the mean of [s + T_j, e), for
// every T_j that leaves at least as much behind it, and goes on doing so
// for the next kConfirmWindows windows (a single pass can be luck: the
// noise of one window cancelling what is left of a settle). Returns e
// when none.
constexpr std::size_t kConfirmWindows = 2;
// The longest T_j.
constexpr std::size_t kLongestEdgeWindows = 8;

bool StartPasses(const Context& c, std::size_t s, std::size_t e, double q) {
  for (std::size_t mult = 1; mult <= kLongestEdgeWindows; mult *= 2) {
    const std::size_t mj = mult * c.m;
    if (s + 2 * mj > e) break;
    if (!c.SameMeans(s, s + mj, s + mj, e, q)) return false;
  }
  return true;
}

bool EndPasses(const Context& c, std::size_t b, std::size_t t, double q) {
  for (std::size_t mult = 1; mult <= kLongestEdgeWindows; mult *= 2) {
    const std::size_t mj = mult * c.m;
    if (t < b + 2 * mj) break;
    if (!c.SameMeans(t - mj, t, b, t - mj, q)) return false;
  }
  return true;
}

std::size_t SettledStart(const Context& c, std::size_t b, std::size_t e,
                         double q) {
  const std::size_t confirm = kConfirmWindows * c.m;
  std::size_t run = e;
  for (std::size_t s = b; s + 2 * c.m <= e; s += c.step) {
    if (!StartPasses(c, s, e, q)) {
      run = e;
      continue;
    }
    if (run == e) run = s;
    if (s - run >= confirm) return run;
  }
  return run;
}

// The same from the end backwards: one past the last settled sample.
std::size_t SettledEnd(const Context& c, std::size_t b, std::size_t e,
                       double q) {
  const std::size_t confirm = kConfirmWindows * c.m;
  std::size_t run = b;
  for (std::size_t t = e; t >= b + 2 * c.m;) {
    if (!EndPasses(c, b, t, q)) {
      run = b;
    } else {
      if (run == b) run = t;
      if (run - t >= confirm) return run;
    }
    if (t < b + 2 * c.m + c.step) break;
    t -= c.step;
  }
  return run;
}

// Where a rest after a settle should begin: the decay is fitted where the
// gyro sees it well, and the ride takes the part of it that is not worth
// leaving in the rest.
//
// From the rest's settled start `pass` (the edge test's), the window
// means of the rate in the lookback [from, pass), less the rest's mean
// rate over [pass, e), are projected on the direction u of the largest of
// them that the decay reaches walking back from the pass (its window: the
// peak, where the settle began; the ride before it, whose rates may be
// far larger, is where the windows stop growing along u). After the peak,
// where u . r stands above 6 sigma of a window mean, ln(u . r) is fitted
// by a straight line in time, weights (u . r)^2 (its variance is
// sigma^2 / (u . r)^2): r(t) = r_pass exp(-(t - pass) / tau). The angle
// still to come at t is r(t) tau. Leaving R in the rest is a model error
// of R; moving M seconds more into the ride leaves R exp(-M / tau) and
// costs the angle random walk N_g^2 M (carried honestly by the gyro):
// R^2 exp(-2 M / tau) + N_g^2 M is smallest where what is left is
// N_g sqrt(tau / 2) (0.17 mgon for the KVH 1750 and tau = 2 s; N_g
// cancels from the margin, M = (tau / 2) ln(2 R^2 / (N_g^2 tau))).
// Returns the new start (>= pass), or pass when there is no first-order
// decay to fit: fewer than kMinFitSpanS of windows above 6 sigma, a fit
// rejected by its chi-square at alpha_settle, tau outside [kSettleMinTauS,
// kSettleMaxTauS], or a decay seen over less than two time constants (the
// smoothed end of a ride's turn; on the bundled clean scenarios nothing
// moves).
constexpr double kLookbackS = 20.0;
constexpr double kMinFitSpanS = 1.0;

// The fitted settle, for the batch's settle model (StaticPeriod::settle_*).
struct SettleFit {
  std::size_t start = 0;         // the rest's start (the trade above)
  std::size_t model_begin = 0;   // where the batch may begin the rest
  double tau_s = 0.0;            // 0: no first-order decay fitted
};

// Where the batch may begin a rest whose start holds the fitted decay
// (docs/rests.md, "The settle in the batch"; the batch estimates the
// decay's angle and time constant, so the fit only has to say where the
// model holds). It must be
//  * where the fit was tested: from the first window in the fit (k_first),
//    the decay is first-order at alpha_settle;
//  * where the platform no longer accelerates: the specific force of every
//    window from there to the pass equals the rest's (the change test's
//    quantile on the accelerometers alone), so the levelling holds.
// Returns the pass when no sample qualifies.
std::size_t SettleModelBegin(const Context& c, std::size_t k_first,
                             std::size_t pass, std::size_t e) {
  const std::size_t begin = std::min(k_first, pass);
  // The specific force steady from `begin` to the pass.
  const double q = ChiSquareQuantile(1.0 - c.o.alpha_change, 3.0);
  const Eigen::Vector3d f_rest = c.sums.F(pass, e);
  const double inv_n = 1.0 / static_cast<double>(c.m) +
                       1.0 / static_cast<double>(e - pass);
  std::size_t steady_from = pass;
  for (std::size_t k = pass; k >= begin + c.step && k >= c.step;) {
    k -= c.step;
    const double chi_f =
        (c.sums.F(k, k + c.m) - f_rest).squaredNorm() / (c.var_f * inv_n);
    if (chi_f > q) break;
    steady_from = k;
  }
  return std::max(begin, steady_from);
}

SettleFit FittedSettle(const Context& c, std::size_t from, std::size_t pass,
                       std::size_t e) {
  SettleFit fit;
  fit.start = pass;
  fit.model_begin = pass;
  if (pass < from + 2 * c.m || e <= pass + c.m) return fit;
  const Eigen::Vector3d rest = c.sums.W(pass, e);
  const double sigma_win = std::sqrt(c.var_w / static_cast<double>(c.m));
  // The peak, walking back from the pass: the first window whose rate
  // (less the rest's) stands above 6 sigma gives the direction u; further
  // back, while the decay lasts, the windows grow along u (u follows the
  // largest). The walk stops where a window falls 6 sigma below the
  // largest along u or leaves u's line by 6 sigma: there the ride ended
  // or turned about another axis (a turn that stopped, a tilt), and the
  // ride's own, larger rates do not count as the settle.
  std::size_t peak = pass;
  double peak_norm = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (std::size_t k = pass + c.step; k >= from + c.step;) {
    k -= c.step;
    const Eigen::Vector3d w = c.sums.W(k, k + c.m) - rest;
    if (peak_norm == 0.0) {
      if (w.norm() > 6.0 * sigma_win) {
        peak = k;
        peak_norm = w.norm();
        u = w / peak_norm;
      }
      continue;
    }
    const double along = u.dot(w);
    if (along < peak_norm - 6.0 * sigma_win ||
        (w - along * u).norm() > 6.0 * sigma_win)
      break;
    if (along > peak_norm) {
      peak = k;
      peak_norm = w.norm();
      u = w / peak_norm;
    }
  }
  if (!(peak_norm > 0.0) || peak + c.m > pass) return fit;
  double sw = 0, st = 0, sy = 0, stt = 0, sty = 0, t_first = 0, t_last = 0;
  int points = 0;
  std::size_t k_first = pass;
  std::vector<double> fit_t, fit_y;
  for (std::size_t k = peak + c.m; k + c.m <= pass + c.m; k += c.step) {
    const double y = u.dot(c.sums.W(k, k + c.m) - rest);
    if (!(y > 6.0 * sigma_win)) continue;
    // Seconds from the pass to the window's centre.
    const double t =
        (static_cast<double>(k) + 0.5 * static_cast<double>(c.m) -
         static_cast<double>(pass)) /
        c.rate_hz;
    if (points == 0) {
      t_first = t;
      k_first = k;
    }
    t_last = t;
    const double w = y * y, ly = std::log(y);
    sw += w;
    st += w * t;
    sy += w * ly;
    stt += w * t * t;
    sty += w * t * ly;
    fit_t.push_back(t);
    fit_y.push_back(y);
    ++points;
  }
  const double det = sw * stt - st * st;
  if (points < 3 || t_last - t_first < kMinFitSpanS || !(det > 0.0)) {
    return fit;
  }
  const double slope = (sw * sty - st * sy) / det;  // -1 / tau
  const double ln_r_pass = (sy - slope * st) / sw;
  if (!(slope < 0.0)) return fit;
  // Is it a first-order decay? The windows overlap (m / step of them per
  // independent one), so the weighted residual sum over them, divided by
  // m / step, is about chi-square with (independent windows - 2) dof.
  double chi2 = 0.0;
  for (std::size_t i = 0; i < fit_t.size(); ++i) {
    const double r = std::log(fit_y[i]) - (ln_r_pass + slope * fit_t[i]);
    chi2 += fit_y[i] * fit_y[i] / (sigma_win * sigma_win) * r * r;
  }
  const double overlap =
      static_cast<double>(c.m) / static_cast<double>(c.step);
  const double independent =
      std::max(3.0, static_cast<double>(points) / overlap);
  if (chi2 / overlap >
      ChiSquareQuantile(1.0 - c.o.alpha_settle, independent - 2.0)) {
    return fit;
  }
  const double tau_s = -1.0 / slope;
  if (tau_s < kSettleMinTauS || tau_s > kSettleMaxTauS) return fit;
  // Seen over two time constants at least (the rate falling by e^2 = 7.4
  // within the fit): the smoothed end of a ride's turn is no settle.
  if (t_last - t_first < 2.0 * tau_s) return fit;
  const double noise = std::sqrt(c.var_w / c.rate_hz);  // N_g, rad/sqrt(s)
  const double left_rad = noise * std::sqrt(0.5 * tau_s);
  // r(t) tau = left  <=>  t = (ln(left / tau) - ln r_pass) / slope.
  const double t_s = (std::log(left_rad / tau_s) - ln_r_pass) / slope;
  if (!(t_s > 0.0)) return fit;
  fit.start = std::min(
      e, pass + static_cast<std::size_t>(std::lround(t_s * c.rate_hz)));
  fit.model_begin = SettleModelBegin(c, k_first, pass, e);
  if (fit.model_begin < fit.start) fit.tau_s = tau_s;
  return fit;
}

// Stage 3 on [b, e): start, end, start again (the first start is tested
// against a mean that may still hold an unsettled end). false when
// nothing settled is left. settle (when given): the fitted decay at the
// start for the batch's settle model (tau 0: none).
bool Settle(const Context& c, std::size_t* b, std::size_t* e,
            SettleFit* settle = nullptr) {
  if (settle != nullptr) *settle = SettleFit();
  const double q = ChiSquareQuantile(1.0 - c.o.alpha_settle, 3.0);
  std::size_t bb = *b, ee = *e;
  bb = SettledStart(c, bb, ee, q);
  if (bb >= ee) return false;
  ee = SettledEnd(c, bb, ee, q);
  if (ee <= bb) return false;
  bb = SettledStart(c, *b, ee, q);
  if (bb >= ee) return false;
  // A settle the change test could not see (the edge moved by more than
  // half a window, Delta; on clean rests it moves by 0 .. 0.3 s): a
  // first-order decay needs about 1.3 tau from where the change test stops seeing it (rate ~18 sigma of a window
  // mean) to where the edge test passes (~5 sigma), so Delta ~ 1.3 tau,
  // and the angle still to come at the pass (~1.7 mgon for the KVH 1750
  // and tau = 2 s) falls by exp(-1.3) = 0.27 over one more Delta. At a
  // rest's start (after a ride) the decay fitted where the gyro sees it
  // well decides the start instead (FittedSettle: what is left is
  // independent of how early the noise let the edge test pass); where
  // there is nothing to fit, the margin Delta is added. On a clean rest
  // Delta is 0 and nothing changes.
  const std::size_t delta_b = bb - *b, delta_e = *e - ee;
  const std::size_t trigger = c.m / 2;
  const std::size_t lookback =
      static_cast<std::size_t>(std::lround(kLookbackS * c.rate_hz));
  // (Not at the log's own ends: no ride before or after them.)
  if (*b > 0) {
    const std::size_t from = *b > lookback ? *b - lookback : 0;
    const SettleFit fit = FittedSettle(c, from, bb, ee);
    if (fit.start > bb) {
      bb = fit.start;
      if (settle != nullptr) *settle = fit;
    } else if (delta_b > trigger) {
      bb += delta_b;
    }
  }
  if (delta_e > trigger && *e < c.samples.size()) {
    ee = ee > delta_e ? ee - delta_e : 0;
  }
  if (ee <= bb) return false;
  *b = bb;
  *e = ee;
  return true;
}

StaticPeriod MakePeriod(const std::vector<ImuSample>& s, std::size_t b,
                        std::size_t e) {
  StaticPeriod p;
  p.begin = b;
  p.end = e;
  p.t0_s = s[b].time_s;
  p.t1_s = s[e - 1].time_s;
  return p;
}

// Stage 2: dead reckoning in the frame r of the last rest (see the
// header), with the bound of its own error.
class DeadReckoning {
 public:
  DeadReckoning(const Context& c, std::size_t rest_b, std::size_t rest_e)
      : c_(c), k_(rest_e - 1) {
    w_ref_ = c.sums.W(rest_b, rest_e);
    f_ref_ = c.sums.F(rest_b, rest_e);
    n_ref_ = static_cast<double>(rest_e - rest_b);
    // 6 sigma of the difference of two samples' rates (3 axes).
    jump_noise_rad_s_ = 6.0 * std::sqrt(2.0 * 3.0 * c.var_w);
  }
  // Integrates up to sample index k_end.
  void Advance(std::size_t k_end) {
    const auto& s = c_.samples;
    for (; k_ + 1 < k_end && k_ + 1 < s.size(); ++k_) {
      const double dt = s[k_ + 1].time_s - s[k_].time_s;
      // Trapezoid: whether a sample's rate belongs to the interval before
      // or after it is not known; a jump of the rate between samples
      // beyond their noise (6 sigma) makes that half-step ambiguity an
      // attitude error of up to |jump| dt (counted in full).
      const Eigen::Vector3d w_mid =
          0.5 * (s[k_].omega_ib_c_rad_s + s[k_ + 1].omega_ib_c_rad_s);
      const double jump =
          (s[k_ + 1].omega_ib_c_rad_s - s[k_].omega_ib_c_rad_s).norm();
      if (jump > jump_noise_rad_s_) gyro_tilt_rad_ += jump * dt;
      const Eigen::Vector3d w_rb_b = w_mid - C_r_b_.transpose() * w_ref_;
      C_r_b_ = C_r_b_ * ExpSO3<double>(w_rb_b * dt);
      const Eigen::Vector3d a_r = C_r_b_ * s[k_ + 1].f_ib_c_m_s2 - f_ref_ -
                                  2.0 * w_ref_.cross(v_r_m_s_);
      v_r_m_s_ += a_r * dt;
      const double speed = v_r_m_s_.norm();
      distance_m_ += speed * dt;
      const double cos_t =
          std::clamp(0.5 * (C_r_b_.trace() - 1.0), -1.0, 1.0);
      theta_rad_ = std::acos(cos_t);
      // |(I - C) b| <= theta |b|: the bias part of the reference rate (or
      // force) is wrong by at most that once the platform turned theta.
      // The bias also wanders (by ~2 BI) from its mean over the rest.
      gyro_tilt_rad_ += (theta_rad_ * c_.o.gyro_bias_bound_rad_s +
                         2.0 * c_.o.gyro_bias_instability_rad_s) *
                        dt;
      const double tilt = gyro_tilt_rad_ + distance_m_ / kEarthRadiusM;
      v_bound_m_s_ += (kGravityMS2 * tilt +
                       theta_rad_ * c_.o.accel_bias_bound_m_s2 +
                       2.0 * c_.o.gyro_bias_bound_rad_s * speed) *
                      dt;
      elapsed_s_ += dt;
    }
  }
  // After Advance(b): was the change test unsteady for at most 3 windows
  // (`unsteady_samples`, between the steady runs), with the attitude back
  // within 4 sigma of the angle random walk since the rest (1.2 mgon over
  // 3 s for the KVH 1750) and the velocity within its threshold?
  // - The time since the rest is longer than the unsteady gap where the
  //   edge test took the noise next to a false alarm off both pieces
  //   (seen: 5.7 s for a gap of 0.01 s); it may reach the edge test's
  //   longest window on either side.
  // - The angle is compared at the change test's resolution, one window
  //   at least: a false alarm is a noise excursion of its windows, which
  //   a gap of a fraction of a window holds too (seen: 4.1 sigma of the
  //   angle random walk over a 0.2 s gap).
  bool SameAttitude(std::size_t b, std::size_t unsteady_samples) const {
    const double sw = std::sqrt(c_.var_w / c_.rate_hz);
    const double window_s = static_cast<double>(c_.m) / c_.rate_hz;
    return unsteady_samples <= 3 * c_.m &&
           elapsed_s_ <= (3.0 + 2.0 * kLongestEdgeWindows) * window_s &&
           b < c_.samples.size() &&
           theta_rad_ <= 4.0 * sw * std::sqrt(std::max(elapsed_s_, window_s)) &&
           v_r_m_s_.norm() <= c_.o.velocity_threshold_m_s;
  }

  // Is the steady candidate [b, e) (reached by Advance(b)) a rest?
  bool IsRest(std::size_t b, std::size_t e) const {
    const double sw = std::sqrt(c_.var_w / c_.rate_hz);  // rad/sqrt(s)
    const double sf = std::sqrt(c_.var_f / c_.rate_hz);
    const double t = elapsed_s_;
    // 4 sigma of the velocity random walk, and of the ramp that the angle
    // random walk's tilt adds (g sigma_w t^1.5 / sqrt(3)).
    const double v_noise =
        4.0 * (sf * std::sqrt(t) + kGravityMS2 * sw * t * std::sqrt(t / 3.0));
    if (v_r_m_s_.norm() >
        c_.o.velocity_threshold_m_s + v_bound_m_s_ + v_noise) {
      return false;
    }
    // Rate of the candidate against the reference's, rotated: they differ
    // by the bias change (I - C^T) b and noise.
    const double n = static_cast<double>(e - b);
    const double q = ChiSquareQuantile(1.0 - c_.o.alpha_change, 3.0);
    const double rate_noise =
        std::sqrt(q * c_.var_w * (1.0 / n + 1.0 / n_ref_));
    const Eigen::Vector3d d =
        c_.sums.W(b, e) - C_r_b_.transpose() * w_ref_;
    // The dead-reckoned attitude error (tilt, below) turns the reference
    // rate by as much.
    const double att_err_rad = gyro_tilt_rad_ + 4.0 * sw * std::sqrt(t);
    if (d.norm() > rate_noise +
                       std::min(theta_rad_, 2.0) * c_.o.gyro_bias_bound_rad_s +
                       2.0 * std::sqrt(3.0) * c_.o.gyro_bias_instability_rad_s +
                       att_err_rad * w_ref_.norm()) {
      return false;
    }
    // Specific force likewise (a steady acceleration is no rest): they
    // differ by the accelerometer bias change, the dead-reckoned tilt
    // error and noise.
    const double force_noise =
        std::sqrt(q * c_.var_f * (1.0 / n + 1.0 / n_ref_));
    const double tilt = gyro_tilt_rad_ + distance_m_ / kEarthRadiusM +
                        4.0 * sw * std::sqrt(t);
    const Eigen::Vector3d df =
        c_.sums.F(b, e) - C_r_b_.transpose() * f_ref_;
    return df.norm() <=
           force_noise +
               std::min(theta_rad_, 2.0) * c_.o.accel_bias_bound_m_s2 +
               kGravityMS2 * tilt;
  }

 private:
  const Context& c_;
  std::size_t k_;
  Eigen::Vector3d w_ref_, f_ref_;
  double n_ref_ = 1.0;
  double jump_noise_rad_s_ = 0.0;
  Eigen::Matrix3d C_r_b_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_r_m_s_ = Eigen::Vector3d::Zero();
  double distance_m_ = 0.0, theta_rad_ = 0.0, gyro_tilt_rad_ = 0.0;
  double v_bound_m_s_ = 0.0, elapsed_s_ = 0.0;
};

}  // namespace

MotionDetectionOptions MotionOptionsForImu(const MotionDetectionOptions& base,
                                           const ImuErrorModel& imu) {
  MotionDetectionOptions o = base;
  if (!(o.gyro_noise_rad_per_sqrt_s > 0.0) &&
      imu.arw_deg_per_h_per_sqrt_hz > 0.0) {
    o.gyro_noise_rad_per_sqrt_s =
        ArwDegPerHPerSqrtHzToRadPerSqrtS(imu.arw_deg_per_h_per_sqrt_hz);
  }
  if (!(o.accel_noise_m_s2_per_sqrt_s > 0.0) &&
      imu.accel_noise_mg_per_sqrt_hz > 0.0) {
    // mg/sqrt(Hz) is the same number per sqrt(s).
    o.accel_noise_m_s2_per_sqrt_s = MgToMPerS2(imu.accel_noise_mg_per_sqrt_hz);
  }
  if (imu.bias_instability_deg_per_h > 0.0) {
    o.gyro_bias_instability_rad_s =
        DegPerHToRadPerS(imu.bias_instability_deg_per_h);
  }
  if (imu.bias_offset_deg_per_h > 0.0) {
    o.gyro_bias_bound_rad_s =
        DegPerHToRadPerS(imu.bias_offset_deg_per_h +
                         3.0 * std::max(0.0, imu.bias_instability_deg_per_h));
  }
  if (imu.accel_bias_mg > 0.0) {
    o.accel_bias_bound_m_s2 = MgToMPerS2(3.0 * imu.accel_bias_mg);
  }
  return o;
}

ImuNoiseEstimate EstimateImuNoise(const std::vector<ImuSample>& samples,
                                  double rate_hz, double window_s) {
  const std::size_t m = static_cast<std::size_t>(
      std::max(2.0, std::round(window_s * rate_hz)));
  if (samples.size() / m < 8 || !(rate_hz > 0.0)) return ImuNoiseEstimate();
  return NoiseFromSums(Sums(samples), rate_hz, window_s);
}

namespace {

ImuNoiseEstimate NoiseFromSums(const Sums& sums, double rate_hz,
                               double window_s) {
  ImuNoiseEstimate out;
  const std::size_t m = static_cast<std::size_t>(
      std::max(2.0, std::round(window_s * rate_hz)));
  const std::size_t windows = (sums.w.size() - 1) / m;
  if (windows < 8 || !(rate_hz > 0.0)) return out;
  std::vector<double> dw, df;
  for (std::size_t i = 0; i + 1 < windows; ++i) {
    const std::size_t a = i * m, b = a + m, e = b + m;
    dw.push_back((sums.W(b, e) - sums.W(a, b)).squaredNorm());
    df.push_back((sums.F(b, e) - sums.F(a, b)).squaredNorm());
  }
  // Lower quartile of chi-square(3) times 2 sigma^2(T): 1.2125.
  constexpr double kChi3LowerQuartile = 1.2125;
  const double t_s = static_cast<double>(m) / rate_hz;
  auto density = [&](std::vector<double>& d) {
    std::nth_element(d.begin(), d.begin() + d.size() / 4, d.end());
    const double var_t = d[d.size() / 4] / (2.0 * kChi3LowerQuartile);
    return std::sqrt(var_t * t_s);
  };
  out.gyro_rad_per_sqrt_s = density(dw);
  out.accel_m_s2_per_sqrt_s = density(df);
  return out;
}

}  // namespace

std::vector<StaticPeriod> DetectStaticPeriods(
    const std::vector<ImuSample>& samples, double rate_hz,
    const MotionDetectionOptions& options,
    std::vector<StaticPeriod>* steady) {
  if (steady != nullptr) steady->clear();
  const std::size_t n = samples.size();
  if (n < 2 || !(rate_hz > 0.0)) return {};
  const Context c(samples, rate_hz, options);
  const std::size_t m = c.m;
  if (n < 2 * m) return {};
  const std::size_t min_samples = static_cast<std::size_t>(
      std::max(1.0, std::ceil(options.min_static_s * rate_hz)));
  const std::size_t guard = static_cast<std::size_t>(
      std::max(0.0, std::round(options.edge_guard_s * rate_hz)));

  // Stage 1: steady grid points, and their runs as sample ranges: a run of
  // steady points k_a .. k_b covers [k_a - m, k_b + m).
  const double q_change = ChiSquareQuantile(1.0 - options.alpha_change, 3.0);
  std::vector<std::pair<std::size_t, std::size_t>> candidates;
  std::size_t run_a = 0, last = 0;
  bool in_run = false;
  for (std::size_t k = m; k + m <= n; k += c.step) {
    const bool steady = c.SameMeans(k - m, k, k, k + m, q_change);
    if (steady && !in_run) {
      run_a = k;
      in_run = true;
    }
    if (!steady && in_run) {
      candidates.emplace_back(run_a - m, last + m);
      in_run = false;
    }
    if (steady) last = k;
  }
  if (in_run) {
    // A run reaching the end of the log covers it to the last sample.
    candidates.emplace_back(run_a - m, last + m + c.step >= n ? n : last + m);
  }
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    candidates[i].first =
        std::max(candidates[i].first, candidates[i - 1].second);
  }

  // Stage 2 and 3.
  std::vector<StaticPeriod> periods;
  std::unique_ptr<DeadReckoning> dr;
  std::size_t rest_e0 = 0;  // end of the last rest's steady run
  // A steady candidate that gives no rest but touches the next one (a
  // false alarm of the change test, or a short jolt, split one steady
  // run, and the piece before the split still held the settle) joins that
  // rest's steady run: a reading in it is at the rest's station, in the
  // settle, and is tied to the attitude at its own epoch. Likewise a
  // piece right after a rest joins the rest's run.
  std::size_t pending_b0 = n;  // n: none
  std::size_t pending_e0 = 0;
  auto drop = [&](std::size_t b0, std::size_t e0) {
    // A steady piece that touches the last rest's run is no unsteady gap.
    if (!periods.empty() && b0 <= rest_e0) rest_e0 = std::max(rest_e0, e0);
    if (steady != nullptr && !steady->empty() && b0 <= steady->back().end) {
      steady->back() = MakePeriod(samples, steady->back().begin,
                                  std::max(e0, steady->back().end));
      return;
    }
    if (pending_b0 < n && b0 <= pending_e0) {
      pending_e0 = std::max(pending_e0, e0);  // (pending_b0 stays)
    } else {
      pending_b0 = b0;
      pending_e0 = e0;
    }
  };
  for (const auto& [b0, e0] : candidates) {
    if (e0 <= b0 || e0 - b0 < min_samples) {
      drop(b0, e0);
      continue;  // too short to be a rest; a cruise integrates through it
    }
    std::size_t b = b0, e = e0;
    SettleFit fit;
    const bool settled = Settle(c, &b, &e, &fit);
    // The edge guard (MotionDetectionOptions::edge_guard_s), not at the
    // log's own ends.
    if (settled && b0 > 0) b += guard;
    if (settled && e0 < n) e = e > guard ? e - guard : 0;
    if (!settled || e <= b || e - b < min_samples) {
      drop(b0, e0);
      continue;
    }
    bool rest;
    if (!dr) {
      rest = c.sums.W(b, e).norm() - kEarthRateRadPerS <=
             options.rotation_threshold_rad_s;
    } else {
      dr->Advance(b);
      rest = dr->IsRest(b, e);
    }
    if (!rest) {
      pending_b0 = n;  // a cruise: nothing before it belongs to a rest
      continue;
    }
    if (dr && !periods.empty() &&
        dr->SameAttitude(b, b0 > rest_e0 ? b0 - rest_e0 : 0)) {
      // A short unsteady gap (a false alarm of the change test, or a jolt
      // that came back) after which the platform is where and as it was,
      // within the angle noise of the gap: one rest.
      StaticPeriod& last_p = periods.back();
      const StaticPeriod merged = MakePeriod(samples, last_p.begin, e);
      last_p.end = merged.end;  // (its start and settle stay)
      last_p.t1_s = merged.t1_s;
      dr = std::make_unique<DeadReckoning>(c, last_p.begin, e);
      if (steady != nullptr) {
        steady->back() = MakePeriod(samples, steady->back().begin, e0);
      }
      rest_e0 = e0;
      pending_b0 = n;
      continue;
    }
    periods.push_back(MakePeriod(samples, b, e));
    if (fit.tau_s > 0.0 && fit.model_begin < b) {
      periods.back().settle_begin = fit.model_begin;
      periods.back().settle_tau_s = fit.tau_s;
    }
    if (steady != nullptr) {
      // From the fitted settle's model begin on, where that is earlier:
      // the platform turns there as the first-order decay the fit tested.
      const bool joins = pending_b0 < n && pending_e0 >= b0;
      std::size_t from = joins ? pending_b0 : b0;
      if (periods.back().settle_tau_s > 0.0)
        from = std::min(from, periods.back().settle_begin);
      steady->push_back(MakePeriod(samples, from, e0));
    }
    pending_b0 = n;
    rest_e0 = e0;
    dr = std::make_unique<DeadReckoning>(c, b, e);
  }
  return periods;
}

SettleCheck CheckSettled(const std::vector<ImuSample>& samples,
                         double rate_hz, const StaticPeriod& period,
                         const MotionDetectionOptions& options) {
  SettleCheck out;
  out.period = period;
  if (period.end > samples.size() || period.end <= period.begin ||
      !(rate_hz > 0.0)) {
    return out;
  }
  const Context c(samples, rate_hz, options);
  if (period.end - period.begin < 2 * c.m) return out;  // too short to test
  std::size_t b = period.begin, e = period.end;
  if (!Settle(c, &b, &e)) {
    out.moves = true;
    out.settled = false;
    return out;
  }
  if (b != period.begin || e != period.end) {
    out.moves = true;
    out.period = MakePeriod(samples, b, e);
  }
  return out;
}
bool StaticPeriodsFromIntervals(
    const std::vector<ImuSample>& samples,
    const std::vector<std::array<double, 2>>& intervals_s,
    std::vector<StaticPeriod>* periods, std::string* error) {
  periods->clear();
  char buf[200];
  double last_t1 = -1e300;
  for (std::size_t i = 0; i < intervals_s.size(); ++i) {
    const double t0 = intervals_s[i][0], t1 = intervals_s[i][1];
    if (!(std::isfinite(t0) && std::isfinite(t1) && t1 > t0)) {
      std::snprintf(buf, sizeof(buf),
                    "static interval %zu [%g, %g]: expected t0 < t1", i + 1,
                    t0, t1);
      *error = buf;
      return false;
    }
    if (t0 < last_t1) {
      std::snprintf(buf, sizeof(buf),
                    "static interval %zu [%g, %g] overlaps the previous one",
                    i + 1, t0, t1);
      *error = buf;
      return false;
    }
    last_t1 = t1;
    const auto lo = std::lower_bound(
        samples.begin(), samples.end(), t0,
        [](const ImuSample& s, double t) { return s.time_s < t; });
    const auto hi = std::upper_bound(
        samples.begin(), samples.end(), t1,
        [](double t, const ImuSample& s) { return t < s.time_s; });
    if (hi <= lo) {
      std::snprintf(buf, sizeof(buf),
                    "static interval %zu [%g, %g] s holds no IMU sample", i + 1,
                    t0, t1);
      *error = buf;
      return false;
    }
    StaticPeriod p;
    p.begin = static_cast<std::size_t>(lo - samples.begin());
    p.end = static_cast<std::size_t>(hi - samples.begin());
    p.t0_s = samples[p.begin].time_s;
    p.t1_s = samples[p.end - 1].time_s;
    periods->push_back(p);
  }
  return true;
}

}  // namespace azt
