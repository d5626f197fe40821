#include "estimator/batch/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "io/errors.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {

Eigen::MatrixXd CalibrationResult::Correlation() const {
  CovarianceReport r;
  r.matrix = covariance;
  return r.Correlation();
}

namespace {

[[noreturn]] void Refuse(const CampaignData& c, const std::string& what) {
  throw InputError(c.name.empty() ? "campaign" : c.name, 0, what);
}

// Largest |integral of (omega_c - omega_rest_c) dt| per case axis over the
// rides between consecutive static periods, omega_rest_c the mean rate of
// the static period before the ride (bias + earth rate). This is the
// rotation a scale error s_i turns into an attitude error s_i * angle.
Eigen::Vector3d MaxRideRotation(const CampaignData& c) {
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (const SetData& s : c.sets) {
    for (std::size_t p = 0; p + 1 < s.static_periods.size(); ++p) {
      const StaticPeriod& a = s.static_periods[p];
      const StaticPeriod& b = s.static_periods[p + 1];
      if (!(a.end > a.begin && b.begin >= a.end && b.begin <= s.samples.size()))
        continue;
      Eigen::Vector3d rest = Eigen::Vector3d::Zero();
      for (std::size_t i = a.begin; i < a.end; ++i)
        rest += s.samples[i].omega_ib_c_rad_s;
      rest /= static_cast<double>(a.end - a.begin);
      Eigen::Vector3d angle = Eigen::Vector3d::Zero();
      const double dt = 1.0 / s.rate_hz;
      for (std::size_t i = a.end; i < b.begin; ++i)
        angle += (s.samples[i].omega_ib_c_rad_s - rest) * dt;
      best = best.cwiseMax(angle.cwiseAbs());
    }
  }
  return best;
}

std::vector<CalibrationPose> Poses(const CampaignData& c,
                                   const BatchResult& r) {
  std::vector<CalibrationPose> out;
  for (std::size_t si = 0; si < c.sets.size() && si < r.sets.size(); ++si) {
    const SetData& s = c.sets[si];
    for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
      CalibrationPose pose;
      pose.set = s.name;
      pose.period = static_cast<int>(p);
      pose.zenith_min_rad = std::numeric_limits<double>::infinity();
      pose.zenith_max_rad = -std::numeric_limits<double>::infinity();
      for (const AcObservation& a : s.ac) {
        if (a.period != static_cast<int>(p)) continue;
        ++pose.readings;
        pose.zenith_min_rad = std::min(pose.zenith_min_rad, a.v_rad);
        pose.zenith_max_rad = std::max(pose.zenith_max_rad, a.v_rad);
      }
      if (pose.readings == 0) continue;
      if (p < r.sets[si].static_attitudes.size()) {
        const EulerZyx& e = r.sets[si].static_attitudes[p];
        pose.tilt_rad = std::acos(std::clamp(
            std::cos(e.roll_rad) * std::cos(e.pitch_rad), -1.0, 1.0));
      }
      out.push_back(pose);
    }
  }
  return out;
}

std::string EpsilonAdvice(const std::vector<CalibrationPose>& poses) {
  double tilt = 0.0, vmin = kPi, vmax = 0.0;
  for (const auto& p : poses) {
    tilt = std::max(tilt, p.tilt_rad);
    vmin = std::min(vmin, p.zenith_min_rad);
    vmax = std::max(vmax, p.zenith_max_rad);
  }
  return "the " + std::to_string(poses.size()) +
         " poses with AC readings are tilted by at most " +
         StrPrintf("%.3f", RadToGon(tilt)) +
         " gon and sighted at V = " + StrPrintf("%.3f", RadToGon(vmin)) + ".." +
         StrPrintf("%.3f", RadToGon(vmax)) +
         " gon; epsilon needs readings with the platform tilted by a few "
         "degrees towards and away from the line of sight, or zenith angles "
         "away from 100 gon";
}

const char* AxisAdvice(int axis) {
  switch (axis) {
    case 0:
      return "roll the platform over about its x axis (360 deg)";
    case 1:
      return "turn the platform about its y axis (e.g. 360 deg on the "
             "turning table while lying on its side)";
    default:
      return "turn the platform on the turning table (360 deg, both "
             "directions)";
  }
}

// azt calibrate needs a known station with readings: delta = Hz + o -
// heading is undetermined without one.
void CheckKnownStationRead(const CampaignData& c) {
  bool known_read = false;
  std::string known_names;
  for (const StationPrior& st : c.stations) {
    if (!st.known) continue;
    known_names += (known_names.empty() ? "" : ", ") + st.name;
    for (const SetData& s : c.sets)
      for (const AcObservation& a : s.ac) known_read |= a.station == st.name;
  }
  if (!known_read) {
    Refuse(c,
           "azt calibrate needs at least one station with a known "
           "orientation (stations: NAME: {orientation_gon: ...}) that has AC "
           "readings: delta = Hz + o - heading is undetermined without one" +
               (known_names.empty()
                    ? std::string(" (no station is known)")
                    : " (known but without readings: " + known_names + ")"));
  }
}

// Notes on the campaign's values that azt calibrate does not use.
void NoteReplacedValues(const CampaignData& c, CalibrationResult& out) {
  if (c.delta_rad) {
    out.messages.push_back(
        "imu_to_gap1_offset_gon " + StrPrintf("%.5f", RadToGon(*c.delta_rad)) +
        " gon of the campaign is not used: azt calibrate estimates delta");
  }
  if (c.epsilon_rad && *c.epsilon_rad != 0.0) {
    out.messages.push_back(
        "imu_to_gap1_tilt_mgon " +
        StrPrintf("%.3f", RadToMgon(*c.epsilon_rad)) +
        " mgon of the campaign is not used: azt calibrate estimates epsilon");
  }
  if (c.imu.gyro_scale_ppm > 0.0) {
    out.messages.push_back(
        "imu.gyro_scale_ppm (prior) is not used: azt calibrate estimates the "
        "scale factors without prior");
  }
}

// The batch options of a calibration: delta, epsilon and the scale factors
// free, no transfers; an axis without a large rotation keeps its scale
// factor at 0.
BatchOptions CalibrationBatchOptions(const CampaignData& c,
                                     const CalibrationOptions& options,
                                     CalibrationResult& out) {
  BatchOptions opt = options.batch;
  opt.scale_mode = ScaleMode::kFree;
  opt.delta_prior_sigma_rad = 0.0;
  opt.epsilon_prior_sigma_rad = 0.0;
  opt.calibration_prior.reset();
  opt.per_ride_transfers = false;
  opt.scale_axis_fixed = {false, false, false};

  out.max_ride_rotation_rad = MaxRideRotation(c);
  for (int i = 0; i < 3; ++i) {
    if (out.max_ride_rotation_rad(i) < options.min_axis_rotation_rad) {
      opt.scale_axis_fixed[i] = true;
      out.messages.push_back(
          std::string("gyro scale ") + "xyz"[i] +
          " not determined, fixed at 0 ppm: the largest rotation about the "
          "IMU " +
          "xyz"[i] + " axis between two static periods is " +
          StrPrintf("%.2f", RadToGon(out.max_ride_rotation_rad(i))) +
          " gon (at least " +
          StrPrintf("%.1f", RadToGon(options.min_axis_rotation_rad)) +
          " gon needed): " + AxisAdvice(i) +
          ", with static periods before and after");
    }
  }
  if (opt.scale_axis_fixed[0] && opt.scale_axis_fixed[1] &&
      opt.scale_axis_fixed[2]) {
    opt.scale_mode = ScaleMode::kFixed;
  }

  return opt;
}

// The adjustment, repeated with epsilon or a scale factor fixed at 0 while
// one is estimated to worse than the options allow.
BatchResult SolveFixingUndetermined(CampaignData& c,
                                    const CalibrationOptions& options,
                                    BatchOptions& opt,
                                    CalibrationResult& out) {
  BatchResult r;
  for (int attempt = 0; attempt < 8; ++attempt) {
    r = RunBatch(c, opt);
    bool again = false;
    if (r.epsilon_estimated &&
        !(r.epsilon_sigma_rad <= options.max_epsilon_sigma_rad)) {
      out.messages.push_back(
          "epsilon not determined (sigma " +
          StrPrintf("%.1f", RadToMgon(r.epsilon_sigma_rad)) + " mgon > " +
          StrPrintf("%.1f", RadToMgon(options.max_epsilon_sigma_rad)) +
          " mgon), fixed at 0 mgon: " + EpsilonAdvice(Poses(c, r)));
      c.epsilon_rad = 0.0;
      again = true;
    }
    for (int i = 0; i < 3 && r.scale_estimated; ++i) {
      if (r.scale_axis_estimated[i] &&
          !(r.scale_sigma(i) <= options.max_scale_sigma)) {
        out.messages.push_back(
            std::string("gyro scale ") + "xyz"[i] + " not determined (sigma " +
            StrPrintf("%.0f", r.scale_sigma(i) * 1e6) + " ppm > " +
            StrPrintf("%.0f", options.max_scale_sigma * 1e6) +
            " ppm), fixed at 0 ppm: " + AxisAdvice(i));
        opt.scale_axis_fixed[i] = true;
        again = true;
      }
    }
    if (opt.scale_axis_fixed[0] && opt.scale_axis_fixed[1] &&
        opt.scale_axis_fixed[2]) {
      opt.scale_mode = ScaleMode::kFixed;
    }
    if (!again) break;
  }
  return r;
}

// The poses, the notes on what stayed fixed, and the estimates.
void CopyEstimates(const CampaignData& c, const BatchOptions& opt,
                   const BatchResult& r, CalibrationResult& out) {
  out.poses = Poses(c, r);
  if (!r.epsilon_estimated && !c.epsilon_rad) {
    out.messages.push_back("epsilon not observable, fixed at 0 mgon: " +
                           EpsilonAdvice(out.poses));
  }
  if (!r.scale_estimated && opt.scale_mode != ScaleMode::kFixed) {
    out.messages.push_back(
        "the gyro scale factors could not be determined together (rank "
        "deficient); all fixed at 0 ppm");
  }
  for (const std::string& m : r.messages) out.messages.push_back(m);

  out.delta_estimated = r.delta_estimated;
  out.delta_rad = r.delta_rad;
  out.delta_sigma_rad = r.delta_sigma_rad;
  out.epsilon_estimated = r.epsilon_estimated;
  out.epsilon_rad = r.epsilon_rad;
  out.epsilon_sigma_rad = r.epsilon_sigma_rad;
  out.scale = r.scale;
  for (int i = 0; i < 3; ++i) {
    out.scale_estimated[i] = r.scale_estimated && r.scale_axis_estimated[i];
    out.scale_sigma(i) = out.scale_estimated[i] ? r.scale_sigma(i) : 0.0;
  }
}

// Covariance of the calibration parameters out of the joint one.
void CalibrationCovariance(const BatchResult& r, CalibrationResult& out) {
  std::vector<int> idx;
  const char* wanted[] = {"delta", "epsilon", "gyro_scale_x", "gyro_scale_y",
                          "gyro_scale_z"};
  for (const char* w : wanted) {
    for (std::size_t k = 0; k < r.covariance.parameters.size(); ++k) {
      if (r.covariance.parameters[k] == w) {
        out.parameters.push_back(w);
        idx.push_back(static_cast<int>(k));
      }
    }
  }
  const int n = static_cast<int>(idx.size());
  out.covariance.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      out.covariance(i, j) = r.covariance.matrix(idx[i], idx[j]);
}

}  // namespace

CalibrationResult RunCalibration(const CampaignData& campaign,
                                 const CalibrationOptions& options) {
  CalibrationResult out;
  CampaignData c = campaign;
  if (c.sets.empty()) Refuse(c, "the calibration campaign has no sets");
  CheckKnownStationRead(c);
  NoteReplacedValues(c, out);
  c.delta_rad.reset();
  c.epsilon_rad.reset();
  BatchOptions opt = CalibrationBatchOptions(c, options, out);
  BatchResult r = SolveFixingUndetermined(c, options, opt, out);
  CopyEstimates(c, opt, r, out);
  CalibrationCovariance(r, out);
  out.batch = std::move(r);
  return out;
}

}  // namespace batch
}  // namespace azt
