#include "estimator/rest_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "estimator/chi_square.h"

namespace azt {

std::vector<RestCheckResult> CheckRests(const SetData& set,
                                        const MotionDetectionOptions& motion,
                                        const RestCheckOptions& options) {
  std::vector<RestCheckResult> out;
  const auto& s = set.samples;
  if (s.size() < 2 || !(set.rate_hz > 0.0)) return out;
  double noise = motion.gyro_noise_rad_per_sqrt_s;
  if (!(noise > 0.0)) {
    noise = EstimateImuNoise(s, set.rate_hz, options.chunk_s).gyro_rad_per_sqrt_s;
  }
  if (!(noise > 0.0)) return out;  // a log too short to know its noise
  const double var_w = noise * noise * set.rate_hz;  // per sample, per axis
  const double var_bias = 4.0 * motion.gyro_bias_instability_rad_s *
                          motion.gyro_bias_instability_rad_s;
  const std::size_t m = static_cast<std::size_t>(
      std::max(2.0, std::round(options.chunk_s * set.rate_hz)));
  for (std::size_t p = 0; p < set.static_periods.size(); ++p) {
    const StaticPeriod& q = set.static_periods[p];
    const std::size_t b = q.begin, e = std::min(q.end, s.size());
    if (e <= b) continue;
    const std::size_t chunks = (e - b) / m;
    if (chunks < 3) continue;  // too short to test
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (std::size_t k = b; k < e; ++k) total += s[k].omega_ib_c_rad_s;
    const double n_all = static_cast<double>(e - b);
    const double q_chunk =
        ChiSquareQuantile(1.0 - options.alpha / static_cast<double>(chunks), 3.0);
    RestCheckResult r;
    r.period = static_cast<int>(p);
    r.threshold = q_chunk;
    bool moved = false;
    for (std::size_t c = 0; c < chunks; ++c) {
      // The last chunk takes the remainder.
      const std::size_t cb = b + c * m;
      const std::size_t ce = c + 1 == chunks ? e : cb + m;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t k = cb; k < ce; ++k) sum += s[k].omega_ib_c_rad_s;
      const double n_c = static_cast<double>(ce - cb);
      const double n_r = n_all - n_c;
      const Eigen::Vector3d d = sum / n_c - (total - sum) / n_r;
      const double chi2 =
          d.squaredNorm() / (var_w * (1.0 / n_c + 1.0 / n_r) + var_bias);
      r.max_chi2 = std::max(r.max_chi2, chi2);
      if (chi2 > q_chunk) {
        if (!moved) r.t0_s = s[cb].time_s;
        r.t1_s = s[ce - 1].time_s;
        moved = true;
      }
    }
    if (moved) out.push_back(r);
  }
  return out;
}

void AddRestCheckFindings(const CampaignData& data,
                          const MotionDetectionOptions& motion,
                          const RestCheckOptions& options,
                          std::vector<Finding>* findings) {
  // One family over the whole campaign: the campaign's alpha is split
  // over all its rests (Bonferroni), so that a clean campaign of any size
  // is rejected by this test with probability at most options.alpha.
  std::size_t rests = 0;
  for (const SetData& set : data.sets) rests += set.static_periods.size();
  RestCheckOptions per_rest = options;
  per_rest.alpha = options.alpha / static_cast<double>(std::max<std::size_t>(1, rests));
  char buf[640];
  for (const SetData& set : data.sets) {
    for (const RestCheckResult& r : CheckRests(set, motion, per_rest)) {
      const StaticPeriod& p = set.static_periods[static_cast<std::size_t>(r.period)];
      Finding f;
      f.severity = FindingSeverity::kModelRejected;
      f.check = "rest_motion";
      f.set = set.name;
      std::snprintf(buf, sizeof(buf), "t = %.2f .. %.2f s (%s)", r.t0_s,
                    r.t1_s, set.imu_file.c_str());
      f.where = buf;
      std::snprintf(
          buf, sizeof(buf),
          "rest %d [%.2f, %.2f] s still turns between %.2f and %.2f s: a 1 s "
          "mean rate differs from the rest's by chi2 = %.1f (3 dof, limit "
          "%.1f at alpha %.0e over the campaign's %zu rests); the rest is "
          "modelled as one "
          "attitude, so the turn goes into the transfer. Likely cause: the "
          "platform settles or creeps after the ride, or a hand-given "
          "static interval includes motion; fix: let the rest start later "
          "(static_intervals: auto, or a later t0)",
          r.period + 1, p.t0_s, p.t1_s, r.t0_s, r.t1_s, r.max_chi2,
          r.threshold, options.alpha, rests);
      f.message = buf;
      findings->push_back(std::move(f));
    }
  }
}

}  // namespace azt
