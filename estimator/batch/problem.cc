// The batch adjustment's entry points (problem.h): the checks of the
// input, the joint adjustment's spec, RunBatchOnRests as named steps and
// the knot chain of RunBatch. The steps live in the files listed in
// adjustment.h.
#include "estimator/batch/problem.h"

#include <chrono>
#include <functional>
#include <future>
#include <sstream>
#include <thread>

#include "estimator/batch/adjustment.h"
#include "estimator/batch/factors/bias_drift_factor.h"
#include "estimator/batch/settle.h"
#include "estimator/stats/baarda.h"
#include "estimator/stats/chi_square.h"
#include "estimator/motion_detection.h"
#include "estimator/rest_check.h"
#include "io/errors.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {

Eigen::MatrixXd CovarianceReport::Correlation() const {
  const Eigen::VectorXd d = matrix.diagonal().cwiseMax(0.0).cwiseSqrt();
  Eigen::MatrixXd c = matrix;
  for (int i = 0; i < c.rows(); ++i)
    for (int j = 0; j < c.cols(); ++j)
      c(i, j) = (d(i) > 0 && d(j) > 0) ? matrix(i, j) / (d(i) * d(j)) : 0.0;
  return c;
}

namespace {

using detail::Refuse;
using detail::Spec;

void ValidateSet(const CampaignData& c, const SetData& s) {
  const std::string file = s.name.empty() ? "set" : s.name;
  if (!(s.rate_hz > 0.0)) throw InputError(file, 0, "IMU rate must be > 0 Hz");
  if (s.static_periods.empty())
    throw InputError(file, 0,
                     "the batch adjustment needs at least one static period");
  std::size_t prev_end = 0;
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const StaticPeriod& sp = s.static_periods[p];
    if (!(sp.begin + 2 <= sp.end && sp.end <= s.samples.size() &&
          sp.begin >= prev_end)) {
      std::ostringstream m;
      m << "static period " << p + 1 << " [" << sp.t0_s << ", " << sp.t1_s
        << "] s: expected >= 2 samples, in time order and inside the log";
      throw InputError(file, 0, m.str());
    }
    prev_end = sp.end;
  }
  for (std::size_t k = 0; k < s.ac.size(); ++k) {
    const AcObservation& a = s.ac[k];
    if (a.period < 0 || a.period >= static_cast<int>(s.static_periods.size())) {
      throw InputError(
          a.source_file.empty() ? file : a.source_file, a.source_line,
          "AC reading not tied to a static period of set " + s.name);
    }
    bool listed = false;
    for (const auto& st : c.stations) listed |= st.name == a.station;
    if (!listed) {
      throw InputError(
          a.source_file.empty() ? file : a.source_file, a.source_line,
          "station '" + a.station + "' is not listed under stations");
    }
  }
}


// The options and sets the adjustment can use at all.
void CheckInput(const CampaignData& c, const BatchOptions& opt) {
  if (c.sets.empty()) Refuse(c, "the campaign has no sets");
  if (!(opt.knot_spacing_s >= 0.1 - 1e-12) ||
      !(opt.static_chunk_s >= 0.1 - 1e-12)) {
    Refuse(c,
           "knot spacing and static chunks must be >= 0.1 s (ARW weighting, "
           "docs/conventions.md)");
  }
  for (const auto& s : c.sets) ValidateSet(c, s);
}

// The scale factors of the joint adjustment by the scale mode.
void JointScale(const CampaignData& c, const BatchOptions& opt, Spec* joint,
                BatchResult* res) {
  switch (opt.scale_mode) {
    case ScaleMode::kAuto:
      joint->estimate_scale = c.imu.gyro_scale_ppm > 0.0;
      joint->scale_prior_sigma =
          Eigen::Vector3d::Constant(c.imu.gyro_scale_ppm * 1e-6);
      if (!joint->estimate_scale &&
          !(opt.calibration_prior &&
            (opt.calibration_prior->scale[0] || opt.calibration_prior->scale[1] ||
             opt.calibration_prior->scale[2])))
        res->messages.push_back(
            "gyro scale factors fixed at 0: the IMU model gives no prior");
      break;
    case ScaleMode::kFixed:
      joint->estimate_scale = false;
      break;
    case ScaleMode::kFree:
      joint->estimate_scale = true;
      break;
  }
  joint->scale_fixed = opt.scale_axis_fixed;
}

// A calibration file: its parameters are estimated with its joint prior.
void JointCalibrationPrior(const CampaignData& c, const BatchOptions& opt,
                           Spec* joint) {
  if (!opt.calibration_prior) return;
  const CalibrationPrior& p = *opt.calibration_prior;
  if (p.covariance.rows() != p.size() || p.covariance.cols() != p.size()) {
    Refuse(c, "calibration prior: covariance size does not match");
  }
  joint->prior = &p;
  if (p.delta_rad) {
    joint->estimate_delta = true;
    joint->delta0_rad = *p.delta_rad;
    joint->delta_prior_sigma_rad = 0.0;
  }
  if (p.epsilon_rad) {
    joint->estimate_epsilon = true;
    joint->epsilon0_rad = *p.epsilon_rad;
    joint->epsilon_prior_sigma_rad = 0.0;
  }
  bool any_scale = false;
  for (int i = 0; i < 3; ++i) any_scale |= p.scale[i].has_value();
  if (any_scale) {
    joint->estimate_scale = true;
    joint->scale_prior_sigma.setZero();
    for (int i = 0; i < 3; ++i) {
      joint->scale0(i) = p.scale[i].value_or(0.0);
      joint->scale_fixed[i] = !p.scale[i].has_value();
    }
  }
}

// What the joint adjustment of all sets solves for: delta and epsilon
// (estimated, weighted or fixed), the scale factors, a calibration file.
Spec JointSpec(const CampaignData& c, const BatchOptions& opt,
               BatchResult* res) {
  Spec joint;
  for (int i = 0; i < static_cast<int>(c.sets.size()); ++i)
    joint.sets.push_back(i);
  joint.estimate_delta =
      !c.delta_rad.has_value() || opt.delta_prior_sigma_rad > 0.0;
  joint.delta0_rad = c.delta_rad.value_or(0.0);
  joint.delta_prior_sigma_rad = c.delta_rad ? opt.delta_prior_sigma_rad : 0.0;
  joint.estimate_epsilon =
      !c.epsilon_rad.has_value() || opt.epsilon_prior_sigma_rad > 0.0;
  joint.epsilon0_rad = c.epsilon_rad.value_or(0.0);
  joint.epsilon_prior_sigma_rad =
      c.epsilon_rad ? opt.epsilon_prior_sigma_rad : 0.0;
  JointScale(c, opt, &joint, res);
  JointCalibrationPrior(c, opt, &joint);
  return joint;
}

// Structural observability: stations without readings are noted; delta
// 'estimate' without any known station read is refused (delta and all
// orientations would share one null direction).
void CheckStructuralObservability(const CampaignData& c,
                                  const BatchOptions& opt, BatchResult* res) {
  bool any_known_read = false;
  for (const auto& st : c.stations) {
    int n = 0;
    for (const auto& s : c.sets)
      for (const auto& a : s.ac) n += a.station == st.name;
    if (n == 0) {
      res->messages.push_back("station " + st.name +
                              " has no readings: not estimated");
    }
    any_known_read |= st.known && n > 0;
  }
  const bool delta_from_file =
      opt.calibration_prior && opt.calibration_prior->delta_rad;
  if (!c.delta_rad.has_value() && !any_known_read && !delta_from_file) {
    Refuse(c,
           "imu_to_gap1_offset_gon is 'estimate' but no station with a known "
           "orientation has readings: delta and the station orientations share "
           "one "
           "unobservable rotation (o_j + c, delta + c); give delta or a known "
           "station");
  }
}

// The joint adjustment and the per-ride transfers on the campaign's rests
// as they are (RunBatch applies the knot chain first).
BatchResult RunBatchOnRests(const CampaignData& c, const BatchOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  BatchResult res;
  CheckInput(c, opt);
  if (UsesBiasDrift(c, opt)) {
    std::ostringstream m;
    m << "gyro bias: Gauss-Markov drift (tau_c " << c.imu.bias_correlation_time_s
      << " s, BI " << c.imu.bias_instability_deg_per_h
      << " deg/h) on bias segments of " << BiasDriftSegmentS(c.imu, opt)
      << " s";
    res.messages.push_back(m.str());
  }
  Spec joint = JointSpec(c, opt, &res);
  CheckStructuralObservability(c, opt, &res);

  // Occupations whose readings contradict each other (model_tests.h).
  res.inconsistent_occupations = FindInconsistentOccupations(c);
  for (const InconsistentOccupation& io : res.inconsistent_occupations)
    for (int k : io.excluded) joint.excluded.insert({io.set_index, k});

  // The per-ride adjustment needs the joint one's spec, not its solution:
  // on a second core it is solved beside the joint adjustment from the
  // spec that one starts with, and again after it only where data
  // snooping or the variance components changed that spec (two
  // adjustments in memory at once).
  std::future<detail::PerRideSolve> early;
  if (opt.per_ride_transfers && opt.per_ride_beside_joint &&
      std::thread::hardware_concurrency() >= 2) {
    early = std::async(std::launch::async, detail::SolvePerRide, std::cref(c),
                       std::cref(opt), joint);
  }

  // Joint adjustment with iterative data snooping.
  for (const auto& s : c.sets) res.ac_readings += static_cast<int>(s.ac.size());
  const double k_crit = NormalQuantile(1.0 - 0.5 * opt.alpha0_snooping);
  std::unique_ptr<detail::Adjustment> adj =
      detail::SolveWithSnooping(c, opt, k_crit, &joint, &res);
  if (opt.variance_components)
    detail::EstimateVarianceComponents(c, opt, &joint, &adj, &res);

  // Joint results, model tests (groups, lost occupations), transfers.
  detail::ExtractJointResults(c, opt, *adj, &res);
  res.settles = detail::ExtractSettles(*adj);
  res.w_critical = k_crit;
  const std::map<std::string, double> per_group =
      detail::RunJointModelTests(c, opt, joint, *adj, &res);
  if (opt.heading_tracks) detail::HeadingTracks(c, &early, &res);
  if (opt.per_ride_transfers)
    detail::PerRideTransfers(c, opt, joint, per_group, &early, &res);
  res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start)
          .count();
  return res;
}

}  // namespace

bool ParseBiasDrift(const std::string& text, BiasDrift* out) {
  if (text == "auto") {
    *out = BiasDrift::kAuto;
  } else if (text == "constant") {
    *out = BiasDrift::kConstant;
  } else if (text == "gauss_markov") {
    *out = BiasDrift::kGaussMarkov;
  } else {
    return false;
  }
  return true;
}

const char* BiasDriftName(BiasDrift b) {
  switch (b) {
    case BiasDrift::kAuto:
      return "auto";
    case BiasDrift::kConstant:
      return "constant";
    case BiasDrift::kGaussMarkov:
      return "gauss_markov";
  }
  return "?";
}

bool UsesBiasDrift(const CampaignData& c, const BatchOptions& opt) {
  const bool has_model = c.imu.bias_instability_deg_per_h > 0.0 &&
                         c.imu.bias_correlation_time_s > 0.0;
  switch (opt.bias_drift) {
    case BiasDrift::kAuto:
      return has_model;
    case BiasDrift::kConstant:
      return false;
    case BiasDrift::kGaussMarkov:
      if (!has_model) {
        detail::Refuse(c,
               "bias_drift: gauss_markov needs imu.bias_instability_deg_per_h "
               "> 0 and imu.bias_correlation_time_s > 0");
      }
      return true;
  }
  return false;
}

double BiasDriftSegmentS(const ImuErrorModel& imu, const BatchOptions& opt) {
  if (opt.bias_drift_spacing_s > 0.0) return opt.bias_drift_spacing_s;
  const double tau_s = imu.bias_correlation_time_s;
  const double sigma_gm = GaussMarkovSigmaPerBiasInstability() *
                          DegPerHToRadPerS(imu.bias_instability_deg_per_h);
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(imu.arw_deg_per_h_per_sqrt_hz);
  double spacing = tau_s / 30.0;
  if (sigma_gm > 0.0 && arw > 0.0)
    spacing = std::min(spacing, arw * std::sqrt(0.06 * tau_s) / sigma_gm);
  return std::clamp(spacing, 1.0, 10.0);
}

BatchResult RunBatch(const CampaignData& c, const BatchOptions& opt) {
  if (!opt.knot_chain && !opt.settle_model) return RunBatchOnRests(c, opt);
  CampaignData knotted = c;
  return RunBatchOnRestsMoved(&knotted, opt);
}

BatchResult RunBatchOnRestsMoved(CampaignData* c, const BatchOptions& opt) {
  // The knot chain (docs/rests.md): the rest check's chunk test on the
  // rests' edges. Its statistic is that of the static gyro residuals
  // (rate - bias - earth rate, chunk against the rest of the rest: bias
  // and earth rate cancel), so it does not depend on the solve and the
  // adjustment is solved once, on the shortened rests.
  std::vector<KnotMove> moves;
  if (opt.knot_chain) {
    RestCheckOptions edge;
    edge.alpha = opt.knot_chain_alpha;
    edge.chunk_s = opt.static_chunk_s;
    moves = MoveTurningEdges(
        c, MotionOptionsForImu(MotionDetectionOptions(), c->imu), edge);
  }
  // The settle model (settle.h): the rests with a fitted settle begin at
  // its start (after the knot chain, which tests the detected rests).
  const std::vector<RestSettle> planned =
      opt.settle_model ? detail::PlanSettles(moves, c)
                       : std::vector<RestSettle>();
  BatchResult res = RunBatchOnRests(*c, opt);
  for (RestSettle& r : res.settles) {
    for (const RestSettle& p : planned)
      if (p.set_index == r.set_index && p.period == r.period)
        r.detected_t0_s = p.detected_t0_s;
    std::ostringstream m;
    m << "settle model: set " << r.set << ", rest " << r.period + 1
      << " begins at t = " << r.t0_s << " s (" << r.detected_t0_s - r.t0_s
      << " s before the detected start), tau " << r.tau_s << " +- "
      << r.tau_sigma_s << " s, settle angle "
      << RadToMgon(r.theta_b_rad.norm()) << " mgon";
    res.messages.push_back(m.str());
  }
  for (const KnotMove& k : moves) {
    std::ostringstream m;
    m << "knot chain: set " << k.set << ", rest " << k.period + 1 << ": "
      << k.duration_s << " s at its " << (k.at_start ? "start" : "end")
      << " (t = " << k.t0_s << " .. " << k.t1_s
      << " s) still turned and was moved into the ride";
    res.messages.push_back(m.str());
  }
  res.knots = moves;
  return res;
}

}  // namespace batch
}  // namespace azt
