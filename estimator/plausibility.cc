#include "estimator/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "io/errors.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

std::string Where(const AcObservation& a) {
  return a.source_file + ":" + std::to_string(a.source_line);
}

std::string Span(const SetData& s, const StaticPeriod& p) {
  return "t = " + StrPrintf("%.2f", p.t0_s) + " .. " +
         StrPrintf("%.2f", p.t1_s) + " s (" + s.imu_file + ")";
}

// Rest numbers are 1-based in messages, as in the report.
std::string RestName(const SetData& s, int period) {
  return "rest " + std::to_string(period + 1) + " of set " + s.name;
}

// --- IMU at rest -----------------------------------------------------------

// Switch-on bias bound assumed when the campaign gives none
// (imu.bias_offset_deg_per_h absent): 5 deg/h per axis, generous for a
// navigation-grade FOG (the KVH 1750 stays well inside it); the earth rate
// (15.04 deg/h) is still told apart from every unit mistake (factors of
// 57 or of the sample rate).
constexpr double kDefaultBiasBoundDegPerH = 5.0;
// Accelerometer bias assumed when imu.accel_bias_mg is absent: 1 mg, 1 sigma.
constexpr double kDefaultAccelBiasMg = 1.0;
// Noise allowance, in sigmas of the mean of the rest. Real KVH logs are not
// white at the sample level (per-sample sigma 1.1-2 x ARW sqrt(f_s)), so the
// ARW is doubled; 6 sigma of a normal has a two-sided probability of 2e-9,
// so a clean rest never trips on noise.
constexpr double kNoiseSigmas = 6.0;
constexpr double kNonWhiteFactor = 2.0;
// A ratio |measured| / expected beyond this factor (either way) is a unit
// or format mistake, not an instrument error: the smallest such mistake
// (deg/s vs rad/s, m/s^2 vs g) is a factor of 9.8.
constexpr double kUnitRatio = 4.0;
// Smallest allowance for |f| at rest, as a fraction of gravity (20 mg).
constexpr double kAccelFloor = 0.02;
// Rests shorter than this are not tested (their mean is too noisy to
// separate a bias from the earth rate).
constexpr double kMinRestS = 2.0;

std::string GyroCause(double ratio, double rate_hz) {
  auto near = [](double r, double target) {
    return std::fabs(std::log(r / target)) < std::log(1.5);
  };
  const double deg = 180.0 / kPi;
  if (near(ratio, 1.0 / deg)) {
    return "the log holds rad/s under a (deg/s) header (a factor 1/57.3): "
           "fix the header, or write the rates in deg/s";
  }
  if (near(ratio, deg)) {
    return "the log holds deg/s where rad/s are expected (a factor 57.3): "
           "fix the header or the rotation format";
  }
  if (rate_hz > 0.0 && near(ratio, 1.0 / rate_hz)) {
    return "the log holds delta angles (per sample) read as rates (a factor "
           "1/" +
           StrPrintf("%g", rate_hz) +
           " Hz): set imu.rotation_format: delta, or "
           "write rates";
  }
  if (rate_hz > 0.0 && near(ratio, rate_hz)) {
    return "the log holds rates read as delta angles (a factor " +
           StrPrintf("%g", rate_hz) + " Hz): set imu.rotation_format: rate";
  }
  return "a unit or format mistake in the gyro columns (header, "
         "imu.rotation_format) or a broken gyro";
}

// 1b. Rate along the measured up direction against omega_ie sin(phi): a
// flipped gyro or accelerometer axis, or a wrong site latitude. True when
// it fired.
bool CheckUpComponent(const SetData& s, const StaticPeriod& sp,
                      const Eigen::Vector3d& omega_c,
                      const Eigen::Vector3d& f_c, double f_norm,
                      double latitude, double rate_tol_rad_s,
                      std::vector<Finding>* findings) {
  const double omega_ie = kEarthRateRadPerS;
  const Eigen::Vector3d up_c = f_c / f_norm;
  const double omega_up = omega_c.dot(up_c);
  const double expected_up = omega_ie * std::sin(latitude);
  if (!(std::fabs(omega_up - expected_up) > rate_tol_rad_s)) return false;
  // A reversed sign (a flipped axis: every heading is wrong) rejects
  // the model; any other misfit (a large bias on the up axis, a
  // latitude off by some degrees) is a warning. The sign can be told
  // only where the up component exceeds twice the allowance.
  const bool flipped =
      std::fabs(omega_up + expected_up) <= rate_tol_rad_s &&
      std::fabs(expected_up) > 2.0 * rate_tol_rad_s;
  findings->push_back(
      {flipped ? FindingSeverity::kModelRejected : FindingSeverity::kWarning,
       "gyro_up_component", s.name, "", Span(s, sp),
       "the rate about the measured up direction (from the "
       "accelerometers) is " +
           StrPrintf("%.4g", RadPerSToDegPerH(omega_up)) +
           " deg/h, the earth rate gives omega_ie sin(latitude) = " +
           StrPrintf("%.4g", RadPerSToDegPerH(expected_up)) +
           " deg/h at latitude " + StrPrintf("%.4f", RadToDeg(latitude)) +
           " deg (allowed +- " +
           StrPrintf("%.3g", RadPerSToDegPerH(rate_tol_rad_s)) + " deg/h): " +
           (flipped ? "the sign is reversed: likely a flipped gyro or "
                      "accelerometer axis (check imu.axes and the "
                      "log's axis signs)"
                    : "likely a wrong site latitude, a flipped or "
                      "swapped axis (imu.axes), or a bias beyond the "
                      "campaign's bound") +
           "; fix the campaign's site or imu.axes"});
  return true;
}

void CheckImuAtRest(const PlausibilityContext& ctx, const SetData& s,
                    std::vector<Finding>* findings) {
  const double omega_ie = kEarthRateRadPerS;
  const double latitude = ctx.site.latitude_rad;
  const double bias_bound_deg_per_h = ctx.imu.bias_offset_deg_per_h > 0.0
                                          ? ctx.imu.bias_offset_deg_per_h
                                          : kDefaultBiasBoundDegPerH;
  // |b| <= sqrt(3) x bound (uniform per axis), plus three times the bias
  // instability for the slow drift on top of the switch-on offset.
  const double bias_norm_rad_s =
      std::sqrt(3.0) *
      DegPerHToRadPerS(bias_bound_deg_per_h +
                       3.0 * ctx.imu.bias_instability_deg_per_h);
  const double arw_rad_sqrt_s =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(ctx.imu.arw_deg_per_h_per_sqrt_hz);
  const double accel_bias_m_s2 = MgToMPerS2(
      ctx.imu.accel_bias_mg > 0.0 ? ctx.imu.accel_bias_mg : kDefaultAccelBiasMg);
  // accel_noise in mg/sqrt(Hz) = mg sqrt(s); default 0.12 (paper Table 1)
  // when absent.
  const double accel_noise_m_s2_sqrt_s = MgToMPerS2(
      ctx.imu.accel_noise_mg_per_sqrt_hz > 0.0
          ? ctx.imu.accel_noise_mg_per_sqrt_hz
          : 0.12);
  const double gamma_m_s2 = NormalGravityMPerS2(latitude, ctx.site.height_m);

  bool rate_done = false, up_done = false, accel_done = false;
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const StaticPeriod& sp = s.static_periods[p];
    const double duration_s = sp.t1_s - sp.t0_s;
    if (!(duration_s >= kMinRestS) || sp.end <= sp.begin ||
        sp.end > s.samples.size())
      continue;
    Eigen::Vector3d omega_c = Eigen::Vector3d::Zero();
    Eigen::Vector3d f_c = Eigen::Vector3d::Zero();
    for (std::size_t i = sp.begin; i < sp.end; ++i) {
      omega_c += s.samples[i].omega_ib_c_rad_s;
      f_c += s.samples[i].f_ib_c_m_s2;
    }
    const double n = static_cast<double>(sp.end - sp.begin);
    omega_c /= n;
    f_c /= n;
    if (!(omega_c.allFinite() && f_c.allFinite())) continue;
    // Noise of a mean over the rest: sigma = ARW / sqrt(T) per axis; the
    // norm of a 3-vector of such noise stays below sqrt(3) k sigma.
    const double noise_rad_s = kNoiseSigmas * kNonWhiteFactor *
                               std::sqrt(3.0) * arw_rad_sqrt_s /
                               std::sqrt(duration_s);
    const double rate_tol_rad_s = bias_norm_rad_s + noise_rad_s;
    const double f_norm = f_c.norm();

    // 2. Specific force against normal gravity.
    // The allowance: bias and noise as the campaign states them, plus 1 mg
    // for gravity anomalies and the model, but at least kAccelFloor of
    // gravity: real accelerometers carry switch-on offsets and scale
    // errors of several mg that the campaign's accel_bias_mg (a stability)
    // does not state (the KVH 1750 record of the tests reads 6 mg low).
    const double f_tol_m_s2 = std::max(
        kAccelFloor * gamma_m_s2,
        3.0 * std::sqrt(3.0) * accel_bias_m_s2 +
            kNoiseSigmas * std::sqrt(3.0) * accel_noise_m_s2_sqrt_s /
                std::sqrt(duration_s) +
            1e-3 * gamma_m_s2);
    if (!accel_done && std::fabs(f_norm - gamma_m_s2) > f_tol_m_s2) {
      accel_done = true;
      const double ratio = f_norm / gamma_m_s2;
      std::string msg =
          "the accelerometers read |f| = " + StrPrintf("%.4f", f_norm) +
          " m/s^2 at rest, normal gravity "
          "here is " +
          StrPrintf("%.4f", gamma_m_s2) + " m/s^2 (allowed +- " +
          StrPrintf("%.4f", f_tol_m_s2) +
          " m/s^2 for imu.accel_bias_mg and noise)";
      if (ratio > kUnitRatio || ratio < 1.0 / kUnitRatio) {
        throw InputError(
            s.imu_file, 0,
            "set " + s.name + ", " + Span(s, sp) + ": " + msg + ", a factor " +
                StrPrintf("%.3g", ratio) +
                ": the accelerations are in the wrong unit (m/s^2 under a "
                "(g) header, or g under m/s^2); fix the header or the values");
      }
      findings->push_back(
          {FindingSeverity::kWarning, "accel_at_rest", s.name, "",
           Span(s, sp),
           msg + ": an accelerometer scale or unit mistake, a wrong site "
                 "height, or the platform was not at rest; check the log and "
                 "the static intervals"});
    }

    // 1a. Rate norm against the earth rate.
    const double omega_norm = omega_c.norm();
    if (!rate_done && std::fabs(omega_norm - omega_ie) > rate_tol_rad_s) {
      rate_done = true;
      const double ratio = omega_norm / omega_ie;
      const std::string msg =
          "the gyros read |omega| = " +
          StrPrintf("%.4g", RadPerSToDegPerH(omega_norm)) +
          " deg/h at rest, the earth rate is 15.04 deg/h (allowed +- " +
          StrPrintf("%.3g", RadPerSToDegPerH(rate_tol_rad_s)) +
          " deg/h for the switch-on bias bound " +
          StrPrintf("%g", bias_bound_deg_per_h) + " deg/h per axis and noise)";
      if (ratio > kUnitRatio || ratio < 1.0 / kUnitRatio) {
        throw InputError(s.imu_file, 0,
                         "set " + s.name + ", " + Span(s, sp) + ": " + msg +
                             ", a factor " + StrPrintf("%.3g", ratio) +
                             ": likely " + GyroCause(ratio, s.rate_hz));
      }
      // A warning: the Euler methods estimate the bias freely; the batch's
      // bias prior (sigma = bound / sqrt(3)) is then too tight.
      findings->push_back(
          {FindingSeverity::kWarning, "gyro_rate_at_rest", s.name, "",
           Span(s, sp),
           msg + ": a gyro bias beyond imu.bias_offset_deg_per_h (raise it if "
                 "the instrument's data sheet allows), a scale or unit "
                 "mistake, or the platform turned during the rest"});
    }

    if (!up_done && f_norm > 0.5 * gamma_m_s2 && !rate_done) {
      up_done = CheckUpComponent(s, sp, omega_c, f_c, f_norm, latitude,
                                 rate_tol_rad_s, findings);
    }
  }
}

// --- TPS readings -----------------------------------------------------------

// Face I and face II of one set-up differ by exactly 200 gon in Hz; the
// tolerance for "about 200 gon" (and for the 180 of degrees) is 1 gon,
// thousands of sigma_AC but far from any other plausible difference.
constexpr double kFaceTolRad = kRadPerGon * 1.0;
// Zenith angles of one station in one rest agree to pointing precision
// (mgon); a difference beyond 1 gon is a mistake.
constexpr double kZenithTolRad = kRadPerGon * 1.0;
// Face-I zenith angles farther than this from 100 gon are no
// autocollimation set-up (the simulator's scenarios allow 50 .. 150 gon).
constexpr double kZenithRangeGon = 50.0;
// A reading farther than this many sigma_AC from the mean of its rest is a
// blunder. The deviation from the mean of n readings has sigma below
// sigma_AC, so 10 sigma_AC has a probability < 1e-20 per reading on clean
// data.
constexpr double kSpreadSigmas = 10.0;

void CheckStationRest(const PlausibilityContext& ctx, const SetData& s,
                      int period, const std::vector<const AcObservation*>& r,
                      std::vector<Finding>* findings) {
  const AcObservation& first = *r.front();
  const std::string who = "station " + first.station + " in " +
                          RestName(s, period) + " (" +
                          Span(s, s.static_periods[period]) + ")";
  // Face II not reduced: two readings about 200 gon apart.
  for (const AcObservation* a : r) {
    const double d = WrapRadSymmetric(a->hz_rad - first.hz_rad);
    if (std::fabs(std::fabs(d) - kPi) < kFaceTolRad) {
      const bool no_face_column = a->face == 1 && first.face == 1;
      throw InputError(
          a->source_file, a->source_line,
          "Hz " + StrPrintf("%.5f", RadToGon(a->hz_rad)) + " gon differs by " +
              StrPrintf("%.4f", RadToGon(std::fabs(d))) + " gon from Hz " +
              StrPrintf("%.5f", RadToGon(first.hz_rad)) + " gon at " +
              Where(first) + " (" + who + "): a face-II reading not reduced" +
              (no_face_column
                   ? " - both are read as face I (no V/face columns, or face "
                     "1 written): add the columns 'v_gon face' (V > 200 gon "
                     "and 2 for face II) or reduce Hz_II - 200 gon"
                   : ": give face II readings with their face column (2) and "
                     "V > 200 gon, or reduce them to face I"));
    }
  }
  // Degrees written as gon: face I and (reduced) face II 20 gon apart in Hz
  // (180 instead of 200), or 40 gon apart in V (400 - 360).
  std::vector<double> hz1, hz2, v1, v2;
  const AcObservation* first2 = nullptr;
  for (const AcObservation* a : r) {
    (a->face == 2 ? hz2 : hz1).push_back(a->hz_rad);
    (a->face == 2 ? v2 : v1).push_back(a->v_rad);
    if (a->face == 2 && first2 == nullptr) first2 = a;
  }
  if (!hz1.empty() && !hz2.empty()) {
    const double dhz =
        WrapRadSymmetric(CircularMeanRad(hz1) - CircularMeanRad(hz2));
    const double dv = CircularMeanRad(v1) - CircularMeanRad(v2);
    const bool hz_deg = std::fabs(std::fabs(dhz) - GonToRad(20.0)) < kFaceTolRad;
    const bool v_deg = std::fabs(std::fabs(dv) - GonToRad(40.0)) < kFaceTolRad;
    if (hz_deg || v_deg) {
      throw InputError(
          first2->source_file, first2->source_line,
          "face I and face II of " + who + " differ by " +
              StrPrintf("%.4f", RadToGon(std::fabs(dhz))) + " gon in Hz and " +
              StrPrintf("%.4f", RadToGon(std::fabs(dv))) +
              " gon in V after the reduction by 200 / 400 gon: the angles "
              "are in degrees (faces 180 deg apart) written into a gon file; "
              "convert them to gon (x 400/360)");
    }
  }
  // Autocollimation on the GAP1 needs a near-horizontal line of sight:
  // with the prism's edge tilted by epsilon the Hz error grows with
  // cot(V) (models/ac_observation.h); a face-I V outside 100 +- 50 gon is no
  // autocollimation set-up the model was made for.
  for (const AcObservation* a : r) {
    if (std::fabs(a->v_rad - GonToRad(100.0)) > GonToRad(kZenithRangeGon)) {
      findings->push_back(
          {FindingSeverity::kWarning, "tps_zenith", s.name, first.station,
           Where(*a),
           "V " + StrPrintf("%.4f", RadToGon(a->v_rad)) + " gon (face I) of " +
               who +
               " is far from the horizontal line of sight of autocollimation "
               "(100 +- " +
               StrPrintf("%g", kZenithRangeGon) +
               " gon): likely a mistyped V or a reading of another target; "
               "check the file"});
      break;
    }
  }
  // Zenith angles (face I after reduction) of one rest agree.
  {
    double vmin = first.v_rad, vmax = first.v_rad;
    const AcObservation* vmax_at = &first;
    for (const AcObservation* a : r) {
      vmin = std::min(vmin, a->v_rad);
      if (a->v_rad > vmax) vmax = a->v_rad, vmax_at = a;
    }
    if (vmax - vmin > kZenithTolRad) {
      findings->push_back(
          {FindingSeverity::kWarning, "tps_zenith_spread", s.name,
           first.station, Where(*vmax_at),
           "the zenith angles of " + who + " spread " +
               StrPrintf("%.4f", RadToGon(vmax - vmin)) +
               " gon (face I after reduction): one set-up pointing at a "
               "resting prism reads one V to mgon; likely a mistyped V, a "
               "face-II V not reduced, or a reading of another target; check "
               "the file"});
    }
  }
  // Spread of Hz beyond sigma_AC.
  if (r.size() >= 2 && ctx.ac_sigma_rad > 0.0) {
    std::vector<double> hz;
    for (const AcObservation* a : r) hz.push_back(a->hz_rad);
    const double mean = CircularMeanRad(hz);
    double worst = 0.0;
    const AcObservation* worst_at = nullptr;
    for (const AcObservation* a : r) {
      const double d = std::fabs(WrapRadSymmetric(a->hz_rad - mean));
      if (d > worst) worst = d, worst_at = a;
    }
    if (worst > kSpreadSigmas * ctx.ac_sigma_rad) {
      findings->push_back(
          {FindingSeverity::kWarning, "tps_hz_spread", s.name, first.station,
           Where(*worst_at),
           "Hz " + StrPrintf("%.5f", RadToGon(worst_at->hz_rad)) +
               " gon lies " + StrPrintf("%.2f", RadToMgon(worst)) +
               " mgon from the mean of the " + std::to_string(r.size()) +
               " readings of " + who + ", " +
               StrPrintf("%.1f", worst / ctx.ac_sigma_rad) +
               " x tps.ac_sigma_mgon: a blunder (mistyped reading, another "
               "target, the platform touched) or a too small ac_sigma_mgon; "
               "the batch method tests each reading, the Euler methods "
               "average it in - check or remove the reading"});
    }
  }
}

void CheckTps(const PlausibilityContext& ctx, const SetData& s,
              std::vector<Finding>* findings) {
  std::map<int, std::vector<const AcObservation*>> by_period;
  for (const AcObservation& a : s.ac) {
    if (a.period >= 0 && a.period < static_cast<int>(s.static_periods.size()))
      by_period[a.period].push_back(&a);
  }
  for (const auto& [period, readings] : by_period) {
    std::map<std::string, std::vector<const AcObservation*>> by_station;
    std::vector<std::string> order;
    for (const AcObservation* a : readings) {
      if (!by_station.count(a->station)) order.push_back(a->station);
      by_station[a->station].push_back(a);
    }
    if (by_station.size() > 1) {
      // The minority station (fewest readings; of equals the later one) is
      // the likely mislabel.
      std::string minority = order.front();
      for (const std::string& st : order)
        if (by_station[st].size() <= by_station[minority].size()) minority = st;
      std::string listing;
      for (const std::string& st : order) {
        if (!listing.empty()) listing += ", ";
        listing += st + " (" + std::to_string(by_station[st].size()) +
                   " from " + Where(*by_station[st].front()) + ")";
      }
      const AcObservation& bad = *by_station[minority].front();
      throw InputError(
          bad.source_file, bad.source_line,
          RestName(s, period) + " (" + Span(s, s.static_periods[period]) +
              ") holds readings of " + std::to_string(by_station.size()) +
              " stations: " + listing +
              "; one rest is one occupation by one station: likely a reading "
              "labelled with the wrong station (here " + minority +
              "): fix its station name, or give static_intervals that "
              "separate the occupations");
    }
    CheckStationRest(ctx, s, period, by_station[order.front()], findings);
  }
}

}  // namespace

std::vector<Finding> CheckSetPlausibility(const PlausibilityContext& context,
                                          const SetData& set) {
  std::vector<Finding> findings;
  CheckImuAtRest(context, set, &findings);
  CheckTps(context, set, &findings);
  return findings;
}

std::string NoRestCause(const PlausibilityContext& context,
                        const SetData& set) {
  if (set.samples.empty()) return "";
  // The median of |f| over the whole log: robust to the rides, which
  // change |f| by a few percent at most.
  std::vector<double> f_norm;
  f_norm.reserve(set.samples.size());
  for (const ImuSample& x : set.samples) f_norm.push_back(x.f_ib_c_m_s2.norm());
  std::nth_element(f_norm.begin(), f_norm.begin() + f_norm.size() / 2,
                   f_norm.end());
  const double median_m_s2 = f_norm[f_norm.size() / 2];
  const double gamma_m_s2 = NormalGravityMPerS2(context.site.latitude_rad,
                                                context.site.height_m);
  const double ratio = median_m_s2 / gamma_m_s2;
  if (!(ratio > kUnitRatio || ratio < 1.0 / kUnitRatio)) return "";
  return "the accelerometers read |f| = " + StrPrintf("%.4g", median_m_s2) +
         " m/s^2 (median over the log), normal gravity is " +
         StrPrintf("%.4f", gamma_m_s2) + " m/s^2, a factor " +
         StrPrintf("%.3g", ratio) +
         ": the accelerations are in the wrong unit (m/s^2 under a (g) "
         "header, or g under m/s^2), so no sample looks at rest; fix the "
         "header or the values";
}

void CheckDatum(const CampaignData& campaign, const std::string& campaign_path,
                int stations_line) {
  for (const StationPrior& s : campaign.stations)
    if (s.known) return;
  std::string names;
  for (const StationPrior& s : campaign.stations)
    names += (names.empty() ? "" : ", ") + s.name;
  throw InputError(
      campaign_path, stations_line,
      "no station is known (stations: " + names +
          "): the transfers give orientation differences only, every "
          "orientation would float; give orientation_gon (and sigma_mgon) "
          "of at least one station, e.g. TOP: {orientation_gon: 37.12345}");
}

std::vector<Finding> CheckKnownStationTransfers(const CampaignData& campaign,
                                                const ProcessResult& result) {
  // alpha = 0.001 two-sided: the normal quantile 3.29.
  constexpr double kZCritical = 3.29;
  std::map<std::string, const StationPrior*> known;
  for (const StationPrior& s : campaign.stations)
    if (s.known) known[s.name] = &s;
  std::vector<Finding> findings;
  for (const TransferResult& t : result.transfers) {
    if (t.from == t.to || !known.count(t.from) || !known.count(t.to)) continue;
    const StationPrior& a = *known[t.from];
    const StationPrior& b = *known[t.to];
    const double expected = WrapRadSymmetric(b.orientation_rad - a.orientation_rad);
    const double misfit = WrapRadSymmetric(t.orientation_offset_rad - expected);
    const double sigma = std::sqrt(t.sigma_rad * t.sigma_rad +
                                   a.sigma_rad * a.sigma_rad +
                                   b.sigma_rad * b.sigma_rad);
    if (!(sigma > 0.0)) continue;
    const double z = misfit / sigma;
    if (std::fabs(z) <= kZCritical) continue;
    findings.push_back(
        {FindingSeverity::kWarning, "datum_consistency", t.set, t.to,
         "t = " + StrPrintf("%.2f", t.t_from_s) + " .. " +
             StrPrintf("%.2f", t.t_to_s) + " s",
         "the transfer " + t.from + " -> " + t.to + " of set " + t.set +
             " measures " +
             StrPrintf("%.2f", RadToMgon(t.orientation_offset_rad)) +
             " mgon, the known orientations give " +
             StrPrintf("%.2f", RadToMgon(expected)) + " mgon: misfit " +
             StrPrintf("%.2f", RadToMgon(misfit)) +
             " mgon = " + StrPrintf("%.1f", z) +
             " sigma (> 3.29, alpha 0.001): one of the known orientations "
             "is wrong (another network, a typo, an old value) or its "
             "sigma_mgon too small; check orientation_gon of " +
             t.from + " and " + t.to});
  }
  return findings;
}

std::vector<Finding> CheckReferenceTargets(
    const std::vector<ReferenceAzimuth>& references,
    const ProcessResult& result) {
  constexpr double kZCritical = 3.29;  // alpha = 0.001, two-sided
  std::vector<Finding> findings;
  for (const ReferenceAzimuth& ref : references) {
    const StationResult* st = nullptr;
    for (const StationResult& s : result.stations)
      if (s.name == ref.station) st = &s;
    if (st == nullptr || !st->determined) continue;
    const double sigma_o_rad = std::max(
        st->sigma_rad,
        RescaledSigmaRad(result, st->sigma_rad, st->sigma_rescaled_rad));
    const double sigma_rad =
        std::sqrt(sigma_o_rad * sigma_o_rad + ref.hz_sigma_rad * ref.hz_sigma_rad +
                  ref.azimuth_sigma_rad * ref.azimuth_sigma_rad);
    const double azimuth_measured_rad =
        WrapRad0To2Pi(st->orientation_rad + ref.hz_rad);
    const double misfit_rad =
        WrapRadSymmetric(azimuth_measured_rad - ref.azimuth_rad);
    // Floor 0.01 mgon: the rounding of 5-decimal gon values, so that a
    // fixed datum with exact reading and azimuth still gives a finite z.
    const double z = misfit_rad / std::max(sigma_rad, MgonToRad(0.01));
    if (std::fabs(z) <= kZCritical) continue;
    const double misfit_gon = RadToGon(misfit_rad);
    std::string cause;
    if (std::fabs(std::fabs(misfit_gon) - 200.0) < 1.0) {
      cause = "a misfit of about 200 gon: the reference Hz is a face-II "
              "reading not reduced to face I (subtract 200 gon)";
    } else if (std::fabs(misfit_gon) > 1.0) {
      cause = "a misfit of more than 1 gon: another target was pointed at, "
              "the reference names the wrong point, or the station's "
              "orientation is wrong (check the datum)";
    } else {
      cause = "a misfit of a few mgon: a grid bearing given for the azimuth "
              "(correct it for the meridian convergence), the target's "
              "coordinates, a sigma too small, or the datum";
    }
    findings.push_back(
        {FindingSeverity::kWarning, "reference_target", "", ref.station,
         ref.where,
         "station " + ref.station + ": orientation " +
             StrPrintf("%.5f", RadToGon(st->orientation_rad)) +
             " gon + reference "
             "Hz " +
             StrPrintf("%.5f", RadToGon(ref.hz_rad)) + " gon to " + ref.target +
             " gives the azimuth " +
             StrPrintf("%.5f", RadToGon(azimuth_measured_rad)) +
             " gon, the network gives " +
             StrPrintf("%.5f", RadToGon(ref.azimuth_rad)) + " gon: misfit " +
             StrPrintf("%.2f", RadToMgon(misfit_rad)) +
             " mgon = " + StrPrintf("%.1f", z) +
             " sigma (> 3.29, alpha 0.001); likely cause: " + cause});
  }
  return findings;
}

}  // namespace azt
