#include "estimator/euler/transfer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "estimator/batch/platform_track.h"
#include "estimator/euler/alignment.h"
#include "estimator/euler/euler_integration.h"
#include "io/errors.h"
#include "io/text_format.h"
#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

const StationPrior* FindStation(const CampaignData& c, const std::string& n) {
  for (const StationPrior& s : c.stations) {
    if (s.name == n) return &s;
  }
  return nullptr;
}

// An angle in mgon with one decimal, for messages.
std::string MgonText(double rad) { return StrPrintf("%.1f", RadToMgon(rad)); }

// Azimuth of the line of sight in autocollimation for the attitude, per the
// method (see transfer.h).
double LineOfSightAzimuth(Method method, const EulerZyx& attitude,
                          double delta_rad, double epsilon_rad,
                          double zenith_rad) {
  if (method == Method::kEuler3d) {
    double a;
    if (AutocollimationAzimuth(EulerToRotation(attitude), delta_rad,
                               epsilon_rad, zenith_rad, &a)) {
      return a;
    }
  }
  return attitude.yaw_rad + delta_rad;
}

// Heading for which the line of sight of the GAP1 model has azimuth
// target_rad at the given roll and pitch (Newton on yaw; dA/dyaw = 1 when
// level, close to 1 for a few degrees of tilt).
double HeadingFromAzimuth(double target_rad, double roll_rad, double pitch_rad,
                          double delta_rad, double epsilon_rad,
                          double zenith_rad) {
  EulerZyx e;
  e.roll_rad = roll_rad;
  e.pitch_rad = pitch_rad;
  e.yaw_rad = target_rad - delta_rad;
  for (int it = 0; it < 5; ++it) {
    const double a = LineOfSightAzimuth(Method::kEuler3d, e, delta_rad,
                                        epsilon_rad, zenith_rad);
    const double d = AngleDifferenceRad(a, target_rad);
    e.yaw_rad -= d;
    if (std::abs(d) < 1e-13) break;
  }
  return e.yaw_rad;
}

}  // namespace

std::vector<Occupation> FindOccupations(const SetData& set) {
  std::vector<Occupation> occ;
  std::map<std::pair<int, std::string>, std::size_t> index;
  for (std::size_t i = 0; i < set.ac.size(); ++i) {
    const AcObservation& o = set.ac[i];
    if (o.period < 0 ||
        o.period >= static_cast<int>(set.static_periods.size())) {
      throw InputError(o.source_file, o.source_line,
                       "reading of station " + o.station +
                           " at t = " + std::to_string(o.time_s) +
                           " s lies outside every static period of set " +
                           set.name);
    }
    const auto key = std::make_pair(o.period, o.station);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, occ.size()).first;
      Occupation n;
      n.station = o.station;
      n.period = o.period;
      occ.push_back(n);
    }
    occ[it->second].readings.push_back(static_cast<int>(i));
  }
  for (Occupation& o : occ) {
    double sum = 0.0;
    for (int i : o.readings) sum += set.ac[i].time_s;
    o.mean_time_s = sum / static_cast<double>(o.readings.size());
  }
  std::stable_sort(occ.begin(), occ.end(),
                   [](const Occupation& a, const Occupation& b) {
                     return a.mean_time_s < b.mean_time_s;
                   });
  return occ;
}

double TransferSigmaRad(double arw_deg_per_h_per_sqrt_hz, double t_from_s,
                        double t_to_s, double alignment_t0_s,
                        double alignment_t1_s, double ac_sigma_rad, int n_from,
                        int n_to) {
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(arw_deg_per_h_per_sqrt_hz);
  const double q = arw * arw;
  const double lo = std::min(t_from_s, t_to_s), hi = std::max(t_from_s, t_to_s);
  const double t = hi - lo;
  double var = q * t;
  const double t_al = alignment_t1_s - alignment_t0_s;
  if (t_al > 0.0) {
    const double overlap = std::max(
        0.0, std::min(hi, alignment_t1_s) - std::max(lo, alignment_t0_s));
    var += q * (t * t - 2.0 * t * overlap) / t_al;
  }
  if (n_from > 0) var += ac_sigma_rad * ac_sigma_rad / n_from;
  if (n_to > 0) var += ac_sigma_rad * ac_sigma_rad / n_to;
  return std::sqrt(var);
}

Eigen::MatrixXd TransferCovarianceRad2(
    double arw_deg_per_h_per_sqrt_hz, double alignment_t0_s,
    double alignment_t1_s, double ac_sigma_rad,
    const std::vector<TransferResult>& transfers) {
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(arw_deg_per_h_per_sqrt_hz);
  const double q = arw * arw;
  const double t_al = alignment_t1_s - alignment_t0_s;
  const auto overlap = [](double a0, double a1, double b0, double b1) {
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  };
  const std::size_t n = transfers.size();
  std::vector<double> lo(n), hi(n), len(n), in_al(n);
  for (std::size_t k = 0; k < n; ++k) {
    lo[k] = std::min(transfers[k].t_from_s, transfers[k].t_to_s);
    hi[k] = std::max(transfers[k].t_from_s, transfers[k].t_to_s);
    len[k] = hi[k] - lo[k];
    in_al[k] = overlap(lo[k], hi[k], alignment_t0_s, alignment_t1_s);
  }
  // Sign of occupation (period, station) in transfer k: +1 from, -1 to.
  const auto sign = [&](std::size_t k, int period, const std::string& st) {
    const TransferResult& t = transfers[k];
    double s = 0.0;
    if (t.from_period == period && t.from == st) s += 1.0;
    if (t.to_period == period && t.to == st) s -= 1.0;
    return s;
  };
  const double var_ac = ac_sigma_rad * ac_sigma_rad;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t m = k; m < n; ++m) {
      double v = overlap(lo[k], hi[k], lo[m], hi[m]);
      if (t_al > 0.0) {
        v += (len[k] * len[m] - len[k] * in_al[m] - len[m] * in_al[k]) / t_al;
      }
      v *= q;
      // The occupations of transfer k, each with its reading count.
      const TransferResult& tk = transfers[k];
      const std::pair<int, const std::string*> occ_k[2] = {
          {tk.from_period, &tk.from}, {tk.to_period, &tk.to}};
      const int n_k[2] = {tk.readings_from, tk.readings_to};
      for (int e = 0; e < 2; ++e) {
        if (n_k[e] <= 0) continue;
        v += sign(k, occ_k[e].first, *occ_k[e].second) *
             sign(m, occ_k[e].first, *occ_k[e].second) * var_ac / n_k[e];
      }
      c(k, m) = v;
      c(m, k) = v;
    }
  }
  return c;
}

double GaussMarkovDoubleIntegral(double tau_s, double a_s, double b_s,
                                 double c_s, double d_s) {
  const auto g = [tau_s](double u) {
    return tau_s * tau_s * std::exp(-std::abs(u) / tau_s) +
           tau_s * std::abs(u);
  };
  return g(b_s - c_s) - g(a_s - c_s) - g(b_s - d_s) + g(a_s - d_s);
}

TransferNoise TransferNoiseOf(const CampaignData& campaign) {
  TransferNoise n;
  n.arw_deg_per_h_per_sqrt_hz = campaign.imu.arw_deg_per_h_per_sqrt_hz;
  n.ac_sigma_rad = campaign.ac_sigma_rad;
  n.gyro_scale_ppm = campaign.imu.gyro_scale_ppm;
  n.bias_instability_deg_per_h = campaign.imu.bias_instability_deg_per_h;
  n.bias_correlation_time_s = campaign.imu.bias_correlation_time_s;
  return n;
}

double TransferScaleCovarianceRad2(const TransferNoise& noise,
                                   const TransferResult& a,
                                   const TransferResult& b) {
  if (!(noise.gyro_scale_ppm > 0.0)) return 0.0;
  const double s = noise.gyro_scale_ppm * 1e-6;
  return s * s * a.heading_change_rad * b.heading_change_rad;
}

Eigen::MatrixXd TransferCovarianceRad2(
    const TransferNoise& noise, double alignment_t0_s, double alignment_t1_s,
    const std::vector<TransferResult>& transfers) {
  Eigen::MatrixXd c = TransferCovarianceRad2(
      noise.arw_deg_per_h_per_sqrt_hz, alignment_t0_s, alignment_t1_s,
      noise.ac_sigma_rad, transfers);
  const std::size_t n = transfers.size();
  // Bias instability (see the header): sigma_GM from BI as the simulator
  // and the batch (0.664 / 0.6166); flicker: 0.664 BI, lag-independent.
  if (noise.bias_instability_deg_per_h > 0.0) {
    const double bi = DegPerHToRadPerS(noise.bias_instability_deg_per_h);
    const double tau = noise.bias_correlation_time_s;
    const double sigma = tau > 0.0 ? bi * 0.664 / 0.6166 : bi * 0.664;
    const double t_al = alignment_t1_s - alignment_t0_s;
    std::vector<double> len(n);
    for (std::size_t k = 0; k < n; ++k)
      len[k] = transfers[k].t_to_s - transfers[k].t_from_s;
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t m = 0; m < n; ++m) {
        double v;
        if (tau > 0.0 && t_al > 0.0) {
          const TransferResult& a = transfers[k];
          const TransferResult& b = transfers[m];
          v = GaussMarkovDoubleIntegral(tau, a.t_from_s, a.t_to_s,
                                        b.t_from_s, b.t_to_s) -
              len[m] / t_al *
                  GaussMarkovDoubleIntegral(tau, a.t_from_s, a.t_to_s,
                                            alignment_t0_s, alignment_t1_s) -
              len[k] / t_al *
                  GaussMarkovDoubleIntegral(tau, b.t_from_s, b.t_to_s,
                                            alignment_t0_s, alignment_t1_s) +
              len[k] * len[m] / (t_al * t_al) *
                  GaussMarkovDoubleIntegral(tau, alignment_t0_s,
                                            alignment_t1_s, alignment_t0_s,
                                            alignment_t1_s);
        } else {
          v = len[k] * len[m] * (k == m ? 2.0 : 1.0);
        }
        c(k, m) += sigma * sigma * v;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t m = 0; m < n; ++m)
      c(k, m) += TransferScaleCovarianceRad2(noise, transfers[k], transfers[m]);
  return c;
}

namespace {

// The set's rests as the report lists them: span, means, the readings
// and stations of each.
std::vector<StaticPeriodReport> StaticPeriodReports(
    const SetData& set, const std::vector<Occupation>& occ) {
  std::vector<StaticPeriodReport> reports;
  for (std::size_t p = 0; p < set.static_periods.size(); ++p) {
    const PeriodMeans m =
        ComputePeriodMeans(set.samples, set.static_periods[p]);
    StaticPeriodReport rep;
    rep.t0_s = set.static_periods[p].t0_s;
    rep.t1_s = set.static_periods[p].t1_s;
    rep.samples = m.samples;
    rep.mean_omega_ib_c_rad_s = m.omega_ib_c_rad_s;
    rep.mean_f_ib_c_m_s2 = m.f_ib_c_m_s2;
    for (const Occupation& o : occ) {
      if (o.period == static_cast<int>(p)) {
        rep.readings += static_cast<int>(o.readings.size());
        rep.stations.push_back(o.station);
      }
    }
    reports.push_back(rep);
  }
  return reports;
}

// Alignment on the first static period (its means `al`), then the
// integration of the whole set: 1-D from the z-gyro bias, 3-D from the
// alignment (heading by the external azimuth of the first occupation when
// it is there at a known station with delta known, else gyrocompassing).
// Both in the local-level frame of the platform's current position (the
// batch adjustment's track of the rests' positions, euler_integration.h),
// so every occupation's orientation refers to the local north of its own
// station.
HeadingTrack AlignAndIntegrate(const CampaignData& campaign,
                               const SetData& set,
                               const std::vector<Occupation>& occ,
                               Method method, const PeriodMeans& al,
                               AlignmentReport* alignment) {
  const StaticPeriod& first = set.static_periods.front();
  const batch::PlatformTrack platform(
      set, batch::StaticPeriodPositions(campaign, set));
  const NavigationRateFn nav_rate = [&platform](double t0_s, double t1_s) {
    return platform.MeanOmegaInNed(t0_s, t1_s);
  };
  const double lat = platform.StaticPosition(0).latitude_rad;
  alignment->period = 0;
  alignment->duration_s = al.duration_s;
  if (method == Method::kEuler1d) {
    const double bz = AlignZBias(al);
    alignment->gyro_bias_c_rad_s = Eigen::Vector3d(0.0, 0.0, bz);
    // 1D has no absolute heading; it starts at 0 and only differences count.
    return IntegrateHeading1d(set.samples, first.begin, bz, 0.0, nav_rate);
  }
  std::optional<double> heading;
  const Occupation& o0 = occ.front();
  const StationPrior* s0 = FindStation(campaign, o0.station);
  if (o0.period == 0 && s0->known && campaign.delta_rad) {
    double roll, pitch;
    LevelFromSpecificForce(al.f_ib_c_m_s2, &roll, &pitch);
    std::vector<double> h;
    for (int i : o0.readings) {
      const AcObservation& a = set.ac[i];
      h.push_back(HeadingFromAzimuth(a.hz_rad + s0->orientation_rad, roll,
                                     pitch, campaign.delta_rad.value_or(0.0),
                                     campaign.epsilon_rad.value_or(0.0),
                                     a.v_rad));
    }
    heading = CircularMeanRad(h);
    alignment->heading_source =
        "external azimuth (station " + o0.station + ")";
  } else {
    alignment->heading_source = "gyrocompassing";
  }
  const Alignment3d a3 = Align3d(al, lat, heading);
  alignment->roll_rad = a3.attitude.roll_rad;
  alignment->pitch_rad = a3.attitude.pitch_rad;
  alignment->heading_rad = WrapRad0To2Pi(a3.attitude.yaw_rad);
  alignment->gyro_bias_c_rad_s = CaseToBody() * a3.gyro_bias_b_rad_s;
  return IntegrateAttitude3d(set.samples, first.begin, a3.gyro_bias_b_rad_s,
                             a3.attitude, nav_rate);
}

// Readings of one occupation must agree (model test, issue 11): each o_i
// deviates from their mean by the AC noise and the heading's random walk
// between the readings, sigma_d^2 <= sigma_AC^2 + q span. A deviation
// beyond 10 sigma_d (the stop rule's |w| > 10, docs/model-tests.md) is no
// noise: readings in degrees, face II not reduced, two stations under one
// name. Deviations are taken from the medoid (the reading closest to all
// others), so that one blunder does not drag the centre: one reading
// beyond is a blunder (warning: the Euler methods keep it, its transfers
// are tested in the combination; the batch removes it), two or more are a
// systematic error of the occupation (model rejected).
void CheckOccupationSpread(const CampaignData& campaign, const SetData& set,
                           const Occupation& occ, const std::vector<double>& oi,
                           std::vector<Finding>* findings) {
  if (oi.size() < 2) return;
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(campaign.imu.arw_deg_per_h_per_sqrt_hz);
  double t_lo = set.ac[occ.readings.front()].time_s, t_hi = t_lo;
  for (int i : occ.readings) {
    t_lo = std::min(t_lo, set.ac[i].time_s);
    t_hi = std::max(t_hi, set.ac[i].time_s);
  }
  const double sigma_d =
      std::sqrt(campaign.ac_sigma_rad * campaign.ac_sigma_rad +
                arw * arw * (t_hi - t_lo));
  std::size_t medoid = 0;
  double best = -1.0;
  for (std::size_t a = 0; a < oi.size(); ++a) {
    double sum = 0.0;
    for (std::size_t b = 0; b < oi.size(); ++b)
      sum += std::abs(AngleDifferenceRad(oi[a], oi[b]));
    if (best < 0.0 || sum < best) best = sum, medoid = a;
  }
  double worst = 0.0;
  std::size_t worst_i = 0;
  int beyond = 0;
  for (std::size_t i = 0; i < oi.size(); ++i) {
    const double d = std::abs(AngleDifferenceRad(oi[i], oi[medoid]));
    if (d > 10.0 * sigma_d) ++beyond;
    if (d > worst) worst = d, worst_i = i;
  }
  if (!(sigma_d > 0.0 && beyond > 0)) return;
  const AcObservation& a = set.ac[occ.readings[worst_i]];
  Finding f;
  f.severity = beyond >= 2 ? FindingSeverity::kModelRejected
                           : FindingSeverity::kWarning;
  f.check = "occupation_spread";
  f.set = set.name;
  f.station = occ.station;
  f.where = a.source_file.empty()
                ? "rest " + std::to_string(occ.period + 1)
                : a.source_file + ":" + std::to_string(a.source_line);
  f.message =
      std::to_string(beyond) + " of the " + std::to_string(oi.size()) +
      " readings of station " + occ.station + " in rest " +
      std::to_string(occ.period + 1) + " deviate by up to " +
      MgonText(worst) + " mgon from the others (expected <= 10 x " +
      MgonText(sigma_d) + " mgon)" +
      (beyond >= 2
           ? ": the occupation is inconsistent; likely causes: units "
             "(Hz/V in degrees instead of gon), face reduction (face-II "
             "readings not reduced, Hz off by 200 gon), two stations "
             "under one name"
           : ": a blunder in this reading; the Euler methods keep it "
             "(its transfers are tested below), the batch method "
             "removes it by data snooping");
  findings->push_back(f);
}

// The transfer between each two consecutive occupations, from their
// orientations o_rad on the set's integration.
std::vector<TransferResult> TransfersBetween(const SetData& set,
                                             const std::vector<Occupation>& occ,
                                             const std::vector<double>& o_rad,
                                             const HeadingTrack& track) {
  std::vector<TransferResult> transfers;
  for (std::size_t j = 0; j + 1 < occ.size(); ++j) {
    TransferResult t;
    t.set = set.name;
    t.from = occ[j].station;
    t.to = occ[j + 1].station;
    t.from_period = occ[j].period;
    t.to_period = occ[j + 1].period;
    t.t_from_s = occ[j].mean_time_s;
    t.t_to_s = occ[j + 1].mean_time_s;
    t.readings_from = static_cast<int>(occ[j].readings.size());
    t.readings_to = static_cast<int>(occ[j + 1].readings.size());
    t.heading_change_rad =
        track.HeadingAt(t.t_to_s) - track.HeadingAt(t.t_from_s);
    t.orientation_offset_rad = WrapRadSymmetric(o_rad[j + 1] - o_rad[j]);
    transfers.push_back(t);
  }
  return transfers;
}

// What ProcessSet refuses before any integration: a set without a rest,
// a reading of a station not in the campaign.
void CheckSetInputs(const CampaignData& campaign, const SetData& set,
                    const std::string& file) {
  if (set.static_periods.empty()) {
    throw InputError(file, 0,
                     "set " + set.name +
                         ": no static period found in the IMU log "
                         "(give static_intervals or check the "
                         "motion-detection thresholds)");
  }
  for (const AcObservation& o : set.ac) {
    if (FindStation(campaign, o.station) == nullptr) {
      throw InputError(o.source_file, o.source_line,
                       "station '" + o.station +
                           "' is not listed under 'stations' of campaign " +
                           campaign.name);
    }
  }
}

}  // namespace

SetResult ProcessSet(const CampaignData& campaign, const SetData& set,
                     const TransferOptions& options) {
  if (options.method == Method::kBatch) {
    throw std::invalid_argument("ProcessSet: the Euler baseline has no batch");
  }
  const std::string& file = set.imu_file.empty() ? set.name : set.imu_file;
  SetResult r;
  r.name = set.name;
  r.rate_hz = set.rate_hz;
  r.samples = set.samples.size();
  CheckSetInputs(campaign, set, file);
  const std::vector<Occupation> occ = FindOccupations(set);
  r.static_periods = StaticPeriodReports(set, occ);

  // Alignment, once, on the first static period.
  const StaticPeriod& first = set.static_periods.front();
  const PeriodMeans al = ComputePeriodMeans(set.samples, first);
  if (!(al.duration_s >= options.min_alignment_s)) {
    throw InputError(file, 0,
                     "set " + set.name + ": the first static period [" +
                         std::to_string(first.t0_s) + ", " +
                         std::to_string(first.t1_s) + "] s lasts " +
                         std::to_string(al.duration_s) +
                         " s, too short for the alignment (expected at least " +
                         std::to_string(options.min_alignment_s) + " s)");
  }
  if (occ.size() < 2) {
    throw InputError(file, 0,
                     "set " + set.name + ": " + std::to_string(occ.size()) +
                         " static period(s) with AC readings; a transfer "
                         "needs at least two");
  }
  const double delta_rad = campaign.delta_rad.value_or(0.0);
  const double epsilon_rad = campaign.epsilon_rad.value_or(0.0);
  const HeadingTrack track = AlignAndIntegrate(campaign, set, occ,
                                               options.method, al,
                                               &r.alignment);

  // Orientation of each occupation on the set's own integration.
  std::vector<double> o_rad(occ.size());
  for (std::size_t j = 0; j < occ.size(); ++j) {
    std::vector<double> oi;
    for (int i : occ[j].readings) {
      const AcObservation& a = set.ac[i];
      const EulerZyx att = track.AttitudeAt(a.time_s);
      oi.push_back(LineOfSightAzimuth(options.method, att, delta_rad,
                                      epsilon_rad, a.v_rad) -
                   a.hz_rad);
    }
    o_rad[j] = CircularMeanRad(oi);
    CheckOccupationSpread(campaign, set, occ[j], oi, &r.findings);
  }
  r.transfers = TransfersBetween(set, occ, o_rad, track);
  // The complete a priori covariance (header): ARW, AC, bias instability,
  // scale factor; each transfer's sigma is its diagonal.
  r.transfer_covariance_rad2 = TransferCovarianceRad2(
      TransferNoiseOf(campaign), set.samples[first.begin].time_s,
      set.samples[first.end - 1].time_s, r.transfers);
  for (std::size_t k = 0; k < r.transfers.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    r.transfers[k].sigma_rad =
        std::sqrt(std::max(0.0, r.transfer_covariance_rad2(i, i)));
  }
  r.loops = FindLoops(r.transfers, r.transfer_covariance_rad2);
  const std::size_t step = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(set.rate_hz / 10.0)));
  for (std::size_t k = 0; k < track.time_s.size(); k += step) {
    r.track_time_s.push_back(track.time_s[k]);
    r.track_heading_rad.push_back(track.heading_rad[k]);
  }
  r.ok = true;
  return r;
}

std::vector<LoopMisclosure> FindLoops(const std::vector<TransferResult>& t,
                                      const Eigen::MatrixXd& covariance_rad2) {
  const bool have_cov =
      covariance_rad2.rows() == static_cast<Eigen::Index>(t.size()) &&
      covariance_rad2.cols() == static_cast<Eigen::Index>(t.size());
  std::vector<LoopMisclosure> loops;
  std::size_t i = 0;
  while (i < t.size()) {
    double sum = 0.0, var = 0.0;
    bool closed = false;
    std::size_t j = i;
    for (; j < t.size(); ++j) {
      if (j > i && t[j].from != t[j - 1].to) break;
      sum += t[j].orientation_offset_rad;
      var += t[j].sigma_rad * t[j].sigma_rad;
      if (t[j].to == t[i].from) {
        closed = true;
        break;
      }
    }
    if (closed) {
      LoopMisclosure l;
      l.set = t[i].set;
      for (std::size_t k = i; k <= j; ++k) l.stations.push_back(t[k].from);
      l.stations.push_back(t[j].to);
      l.misclosure_rad = WrapRadSymmetric(sum);
      if (have_cov) {
        const Eigen::Index a = static_cast<Eigen::Index>(i);
        const Eigen::Index len = static_cast<Eigen::Index>(j - i + 1);
        var = covariance_rad2.block(a, a, len, len).sum();
      }
      l.sigma_rad = std::sqrt(std::max(0.0, var));
      loops.push_back(l);
      i = j + 1;
    } else {
      ++i;
    }
  }
  return loops;
}

}  // namespace azt
