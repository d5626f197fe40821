#include "estimator/motion_detection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "models/earth.h"

namespace azt {
namespace {

// Runs of true in `stat` as [begin, end) sample ranges, after dropping the
// runs shorter than min_samples and trimming margin samples on both sides.
std::vector<StaticPeriod> Runs(const std::vector<ImuSample>& samples,
                               const std::vector<char>& stat,
                               std::size_t min_samples, std::size_t margin) {
  std::vector<StaticPeriod> periods;
  const std::size_t n = stat.size();
  std::size_t k = 0;
  while (k < n) {
    if (!stat[k]) {
      ++k;
      continue;
    }
    std::size_t b = k;
    while (k < n && stat[k]) ++k;
    std::size_t e = k;
    // Trim only at ends that touch motion, not at the log's edges.
    if (b > 0) b += margin;
    if (e < n) e = e > margin ? e - margin : 0;
    if (e > b && e - b >= min_samples) {
      StaticPeriod p;
      p.begin = b;
      p.end = e;
      p.t0_s = samples[b].time_s;
      p.t1_s = samples[e - 1].time_s;
      periods.push_back(p);
    }
  }
  return periods;
}

// Translation criterion with per-segment drift handling. a = |f| - g_ref,
// its centred window mean a_w; quiet where |a_w| <= accel_threshold. The
// velocity is integrated (trapezoid) through the accelerating parts and
// carried through the quiet ones; a quiet segment entered with |v| <=
// velocity_threshold is at rest and sets v back to 0 (so the velocity
// random walk of the accelerometers never adds up over a rest), one
// entered faster is a cruise (constant velocity, moving).
std::vector<char> TranslationStatic(const std::vector<ImuSample>& s,
                                    double g_ref, std::size_t half,
                                    const MotionDetectionOptions& o) {
  const std::size_t n = s.size();
  std::vector<double> a(n);
  for (std::size_t k = 0; k < n; ++k) a[k] = s[k].f_ib_c_m_s2.norm() - g_ref;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + a[k];
  std::vector<char> stat(n, 0);
  double v = 0.0;
  bool in_quiet = false, quiet_at_rest = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double dt = s[k].time_s - s[k - 1].time_s;
      v += 0.5 * (a[k - 1] + a[k]) * dt;
    }
    const std::size_t b = k >= half ? k - half : 0;
    const std::size_t e = std::min(n, k + half + 1);
    const double a_w = (prefix[e] - prefix[b]) / static_cast<double>(e - b);
    const bool quiet = std::abs(a_w) <= o.accel_threshold_m_s2;
    if (quiet && !in_quiet) {
      quiet_at_rest = std::abs(v) <= o.velocity_threshold_m_s;
    }
    in_quiet = quiet;
    if (quiet && quiet_at_rest) {
      v = 0.0;
      stat[k] = 1;
    }
  }
  return stat;
}

}  // namespace

std::vector<StaticPeriod> DetectStaticPeriods(
    const std::vector<ImuSample>& samples, double rate_hz,
    const MotionDetectionOptions& options) {
  const std::size_t n = samples.size();
  if (n < 2 || !(rate_hz > 0.0)) return {};
  const std::size_t min_samples = static_cast<std::size_t>(
      std::max(1.0, std::ceil(options.min_static_s * rate_hz)));
  const std::size_t margin = static_cast<std::size_t>(
      std::max(0.0, std::round(options.edge_margin_s * rate_hz)));

  const std::size_t half = static_cast<std::size_t>(
      std::max(1.0, std::round(0.5 * options.rate_window_s * rate_hz)));
  std::vector<char> rot_static(n, 1);
  if (options.use_rotation) {
    // Prefix sums of the rate for O(1) window means.
    std::vector<Eigen::Vector3d> prefix(n + 1, Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < n; ++k) {
      prefix[k + 1] = prefix[k] + samples[k].omega_ib_c_rad_s;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t b = k >= half ? k - half : 0;
      const std::size_t e = std::min(n, k + half + 1);
      const Eigen::Vector3d mean =
          (prefix[e] - prefix[b]) / static_cast<double>(e - b);
      rot_static[k] =
          mean.norm() - kEarthRateRadPerS <= options.rotation_threshold_rad_s;
    }
  }

  std::vector<char> stat = rot_static;
  if (options.use_velocity) {
    std::vector<double> norms(n);
    for (std::size_t k = 0; k < n; ++k) norms[k] = samples[k].f_ib_c_m_s2.norm();
    std::nth_element(norms.begin(), norms.begin() + n / 2, norms.end());
    const double g_ref = norms[n / 2];
    const std::vector<char> trans =
        TranslationStatic(samples, g_ref, half, options);
    for (std::size_t k = 0; k < n; ++k) stat[k] = stat[k] && trans[k];
  }
  return Runs(samples, stat, min_samples, margin);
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
