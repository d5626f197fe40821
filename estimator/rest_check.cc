#include "estimator/rest_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "estimator/stats/chi_square.h"
#include "models/conventions.h"

namespace azt {
namespace {

// Per-sample gyro white-noise variance (rad^2/s^2 per axis) of a set: the
// campaign imu's ARW, else estimated from the log; 0 when unknown.
double GyroSampleVariance(const SetData& set,
                          const MotionDetectionOptions& motion,
                          double chunk_s) {
  double noise = motion.gyro_noise_rad_per_sqrt_s;
  if (!(noise > 0.0)) {
    noise = EstimateImuNoise(set.samples, set.rate_hz, chunk_s)
                .gyro_rad_per_sqrt_s;
  }
  return noise > 0.0 ? noise * noise * set.rate_hz : 0.0;
}

Eigen::Vector3d RateSum(const std::vector<ImuSample>& s, std::size_t b,
                        std::size_t e) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = b; k < e; ++k) sum += s[k].omega_ib_c_rad_s;
  return sum;
}

// chi2 of the chunk [cb, ce) against the rest [b, e) without it (total:
// the rest's RateSum).
double ChunkChi2(const std::vector<ImuSample>& s, std::size_t b,
                 std::size_t e, const Eigen::Vector3d& total, std::size_t cb,
                 std::size_t ce, double var_w, double var_bias) {
  const Eigen::Vector3d sum = RateSum(s, cb, ce);
  const double n_c = static_cast<double>(ce - cb);
  const double n_r = static_cast<double>(e - b) - n_c;
  const Eigen::Vector3d d = sum / n_c - (total - sum) / n_r;
  return d.squaredNorm() / (var_w * (1.0 / n_c + 1.0 / n_r) + var_bias);
}

// A finding of the rest checks about the log span [t0, t1] of a set,
// located by that span and the set's IMU file.
Finding SpanFinding(FindingSeverity severity, const char* check,
                    const SetData& set, double t0_s, double t1_s) {
  Finding f;
  f.severity = severity;
  f.check = check;
  f.set = set.name;
  char buf[640];
  std::snprintf(buf, sizeof(buf), "t = %.2f .. %.2f s (%s)", t0_s, t1_s,
                set.imu_file.c_str());
  f.where = buf;
  return f;
}

// The samples with the batch's settle model taken out of the rate of
// each modelled rest (the model's mean body rate over [t_i, t_i + dt_i],
// in case axes); the others as they are.
std::vector<ImuSample> WithoutSettleRates(const SetData& set) {
  std::vector<ImuSample> out = set.samples;
  const double dt_nominal = 1.0 / set.rate_hz;
  for (const StaticPeriod& q : set.static_periods) {
    if (!q.settle_modelled || !(q.settle_tau_s > 0.0)) continue;
    const Eigen::Vector3d theta_c = CaseToBody().transpose() *
                                    q.settle_theta_b_rad;
    const double t0 = set.samples[q.begin].time_s;
    const std::size_t e = std::min(q.end, out.size());
    for (std::size_t i = q.begin; i < e; ++i) {
      const double dt = i + 1 < set.samples.size()
                            ? set.samples[i + 1].time_s - set.samples[i].time_s
                            : dt_nominal;
      if (!(dt > 0.0)) continue;
      const double ta = set.samples[i].time_s - t0;
      const double ga = std::exp(-ta / q.settle_tau_s);
      const double gb = std::exp(-(ta + dt) / q.settle_tau_s);
      out[i].omega_ib_c_rad_s -= theta_c * ((gb - ga) / dt);
    }
  }
  return out;
}

bool AnySettleModelled(const SetData& set) {
  for (const StaticPeriod& q : set.static_periods)
    if (q.settle_modelled) return true;
  return false;
}

}  // namespace

std::vector<RestCheckResult> CheckRests(const SetData& set,
                                        const MotionDetectionOptions& motion,
                                        const RestCheckOptions& options) {
  std::vector<RestCheckResult> out;
  if (set.samples.size() < 2 || !(set.rate_hz > 0.0)) return out;
  std::vector<ImuSample> corrected;
  if (AnySettleModelled(set)) corrected = WithoutSettleRates(set);
  const auto& s = corrected.empty() ? set.samples : corrected;
  const double var_w = GyroSampleVariance(set, motion, options.chunk_s);
  if (!(var_w > 0.0)) return out;  // a log too short to know its noise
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
    const Eigen::Vector3d total = RateSum(s, b, e);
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
      const double chi2 = ChunkChi2(s, b, e, total, cb, ce, var_w, var_bias);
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
      Finding f = SpanFinding(FindingSeverity::kModelRejected, "rest_motion",
                              set, r.t0_s, r.t1_s);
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

namespace {

// Moves the turning chunks at one edge of the rest [*b, *e) (at_start:
// its start) into the ride; returns the samples moved, [from, to).
std::pair<std::size_t, std::size_t> MoveOneEdge(
    const std::vector<ImuSample>& s, std::size_t m, std::size_t keep,
    double q_edge, double var_w, double var_bias, bool at_start,
    std::size_t* b, std::size_t* e) {
  const std::size_t b0 = *b, e0 = *e;
  while (*e - *b >= keep + m) {
    const std::size_t cb = at_start ? *b : *e - m;
    const std::size_t ce = cb + m;
    const Eigen::Vector3d total = RateSum(s, *b, *e);
    if (ChunkChi2(s, *b, *e, total, cb, ce, var_w, var_bias) <= q_edge) break;
    if (at_start) {
      *b = ce;
    } else {
      *e = cb;
    }
  }
  return at_start ? std::make_pair(b0, *b) : std::make_pair(*e, e0);
}

}  // namespace

std::vector<KnotMove> MoveTurningEdges(CampaignData* data,
                                       const MotionDetectionOptions& motion,
                                       const RestCheckOptions& options) {
  std::vector<KnotMove> out;
  std::size_t rests = 0;
  for (const SetData& set : data->sets) rests += set.static_periods.size();
  if (rests == 0) return out;
  const double q_edge = ChiSquareQuantile(
      1.0 - options.alpha / (2.0 * static_cast<double>(rests)), 3.0);
  const double var_bias = 4.0 * motion.gyro_bias_instability_rad_s *
                          motion.gyro_bias_instability_rad_s;
  for (std::size_t si = 0; si < data->sets.size(); ++si) {
    SetData& set = data->sets[si];
    const auto& s = set.samples;
    if (s.size() < 2 || !(set.rate_hz > 0.0)) continue;
    const double var_w = GyroSampleVariance(set, motion, options.chunk_s);
    if (!(var_w > 0.0)) continue;
    const std::size_t m = static_cast<std::size_t>(
        std::max(2.0, std::round(options.chunk_s * set.rate_hz)));
    const std::size_t keep = std::max<std::size_t>(
        3 * m, static_cast<std::size_t>(
                   std::ceil(motion.min_static_s * set.rate_hz)));
    const std::size_t P = set.static_periods.size();
    for (std::size_t p = 0; p < P; ++p) {
      StaticPeriod& q = set.static_periods[p];
      std::size_t b = q.begin, e = std::min(q.end, s.size());
      for (int edge = 0; edge < 2; ++edge) {
        const bool at_start = edge == 0;
        if ((at_start && p == 0) || (!at_start && p + 1 == P)) continue;
        const auto [from, to] = MoveOneEdge(s, m, keep, q_edge, var_w,
                                            var_bias, at_start, &b, &e);
        if (to <= from) continue;
        KnotMove k;
        k.set = set.name;
        k.set_index = static_cast<int>(si);
        k.period = static_cast<int>(p);
        k.at_start = at_start;
        k.begin = from;
        k.end = to;
        k.t0_s = s[from].time_s;
        k.t1_s = s[to - 1].time_s;
        k.duration_s = static_cast<double>(to - from) / set.rate_hz;
        out.push_back(k);
      }
      q.begin = b;
      q.end = e;
      q.t0_s = s[b].time_s;
      q.t1_s = s[e - 1].time_s;
    }
  }
  return out;
}

void ApplyKnotMoves(const std::vector<KnotMove>& moves, CampaignData* data) {
  for (const KnotMove& k : moves) {
    if (k.set_index < 0 ||
        k.set_index >= static_cast<int>(data->sets.size()))
      continue;
    SetData& set = data->sets[static_cast<std::size_t>(k.set_index)];
    if (k.period < 0 ||
        k.period >= static_cast<int>(set.static_periods.size()))
      continue;
    StaticPeriod& q = set.static_periods[static_cast<std::size_t>(k.period)];
    if (k.at_start) {
      q.begin = std::max(q.begin, k.end);
    } else {
      q.end = std::min(q.end, k.begin);
    }
    q.t0_s = set.samples[q.begin].time_s;
    q.t1_s = set.samples[q.end - 1].time_s;
  }
}

void AddKnotFindings(const CampaignData& data,
                     const std::vector<KnotMove>& moves,
                     std::vector<Finding>* findings) {
  char buf[640];
  for (const KnotMove& k : moves) {
    const SetData& set = data.sets.at(static_cast<std::size_t>(k.set_index));
    int readings = 0;
    for (const AcObservation& a : set.ac) {
      readings += a.period == k.period && a.time_s >= k.t0_s &&
                  a.time_s <= k.t1_s;
    }
    Finding f = SpanFinding(
        readings > 0 ? FindingSeverity::kWarning : FindingSeverity::kNote,
        "rest_knots", set, k.t0_s, k.t1_s);
    std::snprintf(
        buf, sizeof(buf),
        "rest %d still turns at its %s: %.2f s (t = %.2f .. %.2f s) moved "
        "into the ride (knot chain: carried by the gyro, not modelled as "
        "the rest's one attitude)%s",
        k.period + 1, k.at_start ? "start" : "end", k.duration_s, k.t0_s,
        k.t1_s,
        readings > 0 ? "; readings in the moved span are tied to the "
                       "attitude at their own epoch, so their time stamps "
                       "matter: check the TPS clock"
                     : "");
    f.message = buf;
    if (readings > 0) {
      f.message += " (" + std::to_string(readings) + " reading(s))";
    }
    findings->push_back(std::move(f));
  }
}

}  // namespace azt

namespace azt {

void ApplySettles(const std::vector<RestSettle>& settles, CampaignData* data) {
  for (const RestSettle& r : settles) {
    if (r.set_index < 0 ||
        r.set_index >= static_cast<int>(data->sets.size()))
      continue;
    SetData& set = data->sets[static_cast<std::size_t>(r.set_index)];
    if (r.period < 0 ||
        r.period >= static_cast<int>(set.static_periods.size()))
      continue;
    StaticPeriod& q = set.static_periods[static_cast<std::size_t>(r.period)];
    if (r.begin >= q.end || r.begin >= set.samples.size()) continue;
    q.begin = r.begin;
    q.t0_s = set.samples[r.begin].time_s;
    q.settle_begin = r.begin;
    q.settle_tau_s = r.tau_s;
    q.settle_modelled = true;
    q.settle_theta_b_rad = r.theta_b_rad;
  }
}

}  // namespace azt
