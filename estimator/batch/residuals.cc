// Initial values of the campaign parameters, the parameter blocks (each
// registered with its kind, parameters.h) and the residual blocks of one
// adjustment (adjustment.h).
#include <ceres/loss_function.h>

#include <cmath>
#include <string>

#include "estimator/batch/factors/ac_factor.h"
#include "estimator/batch/adjustment.h"
#include "estimator/batch/factors/bias_drift_factor.h"
#include "estimator/batch/factors/calibration_prior_factor.h"
#include "estimator/batch/factors/gyro_factor.h"
#include "estimator/batch/factors/prior_factor.h"
#include "estimator/batch/factors/so3_manifold.h"
#include "estimator/batch/factors/static_accel_factor.h"
#include "estimator/batch/settle.h"
#include "estimator/motion_detection.h"
#include "io/errors.h"
#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {
namespace detail {

void InitialCalibration(const CampaignData& c, const Spec& spec,
                        Adjustment* adj_out) {
  Adjustment& adj = *adj_out;
  adj.delta = spec.delta0_rad;
  adj.epsilon = spec.epsilon0_rad;
  for (int i = 0; i < 3; ++i) adj.scale[i] = spec.scale0(i);

  // Station parameters and their initial values.
  if (!spec.per_occupation) {
    for (int si : spec.sets) {
      const SetData& s = c.sets[si];
      for (std::size_t k = 0; k < s.ac.size(); ++k) {
        if (!spec.Used(si, static_cast<int>(k))) continue;
        const StationPrior* st = FindStation(c, s.ac[k].station);
        if (!adj.station_values.count(st->name)) {
          adj.station_values[st->name] = st->known ? st->orientation_rad : 0.0;
          adj.station_init[st->name] = st->known;
        }
      }
    }
  }

  // delta initial value when estimated: gyrocompass heading of the first
  // static period with a reading at a known station.
  if (spec.estimate_delta && !(spec.prior && spec.prior->delta_rad)) {
    bool found = false;
    for (int si : spec.sets) {
      const SetData& s = c.sets[si];
      for (std::size_t k = 0; k < s.ac.size() && !found; ++k) {
        const StationPrior* st = FindStation(c, s.ac[k].station);
        if (!spec.Used(si, static_cast<int>(k)) || !st->known) continue;
        const double h =
            GyrocompassHeading(s, s.static_periods[s.ac[k].period]);
        adj.delta = WrapRadSymmetric(s.ac[k].hz_rad + st->orientation_rad - h);
        found = true;
      }
      if (found) break;
    }
  }
}

void InitialOrientations(const CampaignData& c, const Spec& spec,
                         Adjustment* adj_out) {
  Adjustment& adj = *adj_out;
  for (auto& sbp : adj.sets) {
    SetBlocks& sb = *sbp;
    const SetData& s = *sb.data;
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      if (!spec.Used(sb.set_index, static_cast<int>(k))) continue;
      const AcObservation& a = s.ac[k];
      double azimuth = 0.0;
      const Eigen::Matrix3d Cq =
          ToQuat(sb.q[sb.ac_state[k]]).toRotationMatrix();
      if (!AutocollimationAzimuth(Cq, adj.delta, adj.epsilon, a.v_rad,
                                  &azimuth)) {
        throw InputError(
            a.source_file.empty() ? s.name : a.source_file, a.source_line,
            "zenith angle of the AC reading cannot meet the prism edge");
      }
      const double o = WrapRadSymmetric(azimuth - a.hz_rad);
      if (spec.per_occupation) {
        if (!adj.occupation.count({sb.set_index, a.period})) {
          const StationPrior* st = FindStation(c, a.station);
          const bool gauge = spec.IsGauge({sb.set_index, a.period},
                                          adj.occupation.empty());
          adj.occupation[{sb.set_index, a.period}] =
              (gauge && st->known) ? st->orientation_rad : o;
        }
      } else if (!adj.station_init[a.station]) {
        adj.station_values[a.station] = o;
        adj.station_init[a.station] = true;
      }
    }
  }
}

namespace {

// Adds a block to the problem; a variable one is registered with its tag.
class BlockAdder {
 public:
  BlockAdder(ceres::Problem* problem, Adjustment* adj)
      : problem_(problem), adj_(adj) {}
  void Add(double* v, int size, const std::string& name, bool selected,
           bool constant, ceres::Manifold* manifold, int group,
           const ParameterTag& tag) {
    problem_->AddParameterBlock(v, size, manifold);
    if (constant) {
      problem_->SetParameterBlockConstant(v);
      return;
    }
    adj_->params.Add({v, manifold ? manifold->TangentSize() : size, name,
                      selected, group},
                     tag);
  }
  // Bounds on component k of a variable block.
  void Bound(double* v, int k, double lower, double upper) {
    problem_->SetParameterLowerBound(v, k, lower);
    problem_->SetParameterUpperBound(v, k, upper);
  }

 private:
  ceres::Problem* problem_;
  Adjustment* adj_;
};

ParameterTag Tag(ParameterKind kind, int set = -1, int index = -1) {
  ParameterTag t;
  t.kind = kind;
  t.set = set;
  t.index = index;
  return t;
}

// Scale: a subset manifold holds the fixed case axes (azt calibrate).
void AddScaleBlock(const Spec& spec, BlockAdder* add, Adjustment* adj) {
  adj->scale_axes.clear();
  std::vector<int> scale_fixed_axes;
  for (int i = 0; i < 3; ++i) {
    if (spec.scale_fixed[i]) {
      scale_fixed_axes.push_back(i);
    } else {
      adj->scale_axes.push_back(i);
    }
  }
  const bool scale_variable = spec.estimate_scale && !adj->scale_axes.empty();
  if (scale_variable && !scale_fixed_axes.empty()) {
    adj->scale_manifold =
        std::make_unique<ceres::SubsetManifold>(3, scale_fixed_axes);
  }
  if (!scale_variable) adj->scale_axes.clear();
  add->Add(adj->scale.data(), 3, "gyro_scale", true, !scale_variable,
           adj->scale_manifold.get(), -1, Tag(ParameterKind::kGyroScale));
}

// Orientations: one per occupation (the gauges fixed, Spec::gauges) or
// one per station (known: fixed, or weighted by its prior).
void AddOrientationBlocks(const CampaignData& c, const Spec& spec,
                          ceres::Problem* problem, BlockAdder* add,
                          Adjustment* adj) {
  if (spec.per_occupation) {
    bool first = true;
    for (auto& [key, value] : adj->occupation) {
      const SetData& s = c.sets[key.first];
      std::string station;
      for (const auto& a : s.ac)
        if (a.period == key.second) station = a.station;
      ParameterTag tag = Tag(ParameterKind::kOccupation, key.first);
      tag.station = station;
      tag.period = key.second;
      const bool gauge = spec.IsGauge(key, first);
      add->Add(&value, 1,
               "o_" + station + "@" + std::to_string(key.second + 1), true,
               gauge, nullptr, -1, tag);
      first = false;
    }
    return;
  }
  for (auto& [name, value] : adj->station_values) {
    const StationPrior* st = FindStation(c, name);
    ParameterTag tag = Tag(ParameterKind::kStation);
    tag.station = name;
    add->Add(&value, 1, "o_" + name, true,
             st->known && !(st->sigma_rad > 0.0), nullptr, -1, tag);
    if (st->known && st->sigma_rad > 0.0) {
      adj->residual_ids.push_back(problem->AddResidualBlock(
          PriorFactor<1>::Create(
              Eigen::Matrix<double, 1, 1>(st->orientation_rad),
              Eigen::Matrix<double, 1, 1>(st->sigma_rad)),
          nullptr, &value));
    }
  }
}

// A set's bias, bias segments and attitudes (rests and knots with readings
// selected).
void AddSetBlocks(BlockAdder* add, SetBlocks* sbp) {
  static So3LeftManifold so3;
  SetBlocks& sb = *sbp;
  const std::string sn = sb.data->name;
  const int si = sb.set_index;
  add->Add(sb.bias.data(), 3, "bias_" + sn, true, false, nullptr, si,
           Tag(ParameterKind::kGyroBias, si));
  for (std::size_t k = 0; k < sb.bias_nodes.size(); ++k) {
    add->Add(sb.bias_nodes[k].data(), 3,
             "bias_drift_" + sn + "#" + std::to_string(k), false, false,
             nullptr, si,
             Tag(ParameterKind::kBiasDrift, si, static_cast<int>(k)));
  }
  std::vector<bool> is_static(sb.q.size(), false);
  for (int st : sb.period_state) is_static[st] = true;
  for (int st : sb.ac_state) is_static[st] = true;  // knots with readings
  for (std::size_t k = 0; k < sb.q.size(); ++k) {
    add->Add(sb.q[k].data(), 4, "attitude_" + sn + "#" + std::to_string(k),
             is_static[k], false, &so3, si,
             Tag(ParameterKind::kAttitude, si, static_cast<int>(k)));
  }
  for (std::size_t p = 0; p < sb.period_settle.size(); ++p) {
    const int block = sb.period_settle[p];
    if (block < 0) continue;
    add->Add(sb.settle_theta[block].data(), 3,
             "settle_" + sn + "#" + std::to_string(p + 1), true, false,
             nullptr, si, Tag(ParameterKind::kSettle, si, static_cast<int>(p)));
    add->Add(&sb.settle_tau_s[block], 1,
             "settle_tau_" + sn + "#" + std::to_string(p + 1), true, false,
             nullptr, si,
             Tag(ParameterKind::kSettleTau, si, static_cast<int>(p)));
    // tau within the range the detection fits (motion_detection.h).
    add->Bound(&sb.settle_tau_s[block], 0, kSettleMinTauS, kSettleMaxTauS);
  }
}

// Priors of the calibration: delta, epsilon around the campaign's values,
// a calibration file's joint prior, the IMU model's scale prior.
void AddCalibrationPriors(const Spec& spec, ceres::Problem* problem,
                          Adjustment* adj) {
  auto& ids = adj->residual_ids;
  if (spec.estimate_delta && spec.delta_prior_sigma_rad > 0.0) {
    ids.push_back(problem->AddResidualBlock(
        PriorFactor<1>::Create(
            Eigen::Matrix<double, 1, 1>(spec.delta0_rad),
            Eigen::Matrix<double, 1, 1>(spec.delta_prior_sigma_rad)),
        nullptr, &adj->delta));
  }
  if (spec.estimate_epsilon && spec.epsilon_prior_sigma_rad > 0.0) {
    ids.push_back(problem->AddResidualBlock(
        PriorFactor<1>::Create(
            Eigen::Matrix<double, 1, 1>(spec.epsilon0_rad),
            Eigen::Matrix<double, 1, 1>(spec.epsilon_prior_sigma_rad)),
        nullptr, &adj->epsilon));
  }
  if (spec.prior != nullptr && spec.prior->size() > 0) {
    const CalibrationPrior& p = *spec.prior;
    std::vector<int> index;
    std::vector<double> x0;
    if (p.delta_rad) index.push_back(0), x0.push_back(*p.delta_rad);
    if (p.epsilon_rad) index.push_back(1), x0.push_back(*p.epsilon_rad);
    for (int i = 0; i < 3; ++i)
      if (p.scale[i]) index.push_back(2 + i), x0.push_back(*p.scale[i]);
    ids.push_back(problem->AddResidualBlock(
        new CalibrationPriorFactor(
            index, Eigen::Map<const Eigen::VectorXd>(x0.data(), x0.size()),
            p.covariance),
        nullptr, &adj->delta, &adj->epsilon, adj->scale.data()));
  }
  const bool scale_variable = adj->params.IsVariable(adj->scale.data());
  if (scale_variable && (spec.scale_prior_sigma.array() > 0.0).all()) {
    ids.push_back(problem->AddResidualBlock(
        PriorFactor<3>::Create(spec.scale0, spec.scale_prior_sigma), nullptr,
        adj->scale.data()));
  }
}

// The bias prior (switch-on bound) and the Gauss-Markov chain of a set.
void AddBiasResiduals(const CampaignData& c, const Spec& spec,
                      ceres::Problem* problem, SetBlocks* sbp,
                      Adjustment* adj) {
  SetBlocks& sb = *sbp;
  auto& ids = adj->residual_ids;
  const double k = spec.ImuSigmaScale();
  const double bias_prior_sigma =
      c.imu.bias_offset_deg_per_h > 0.0
          ? k * DegPerHToRadPerS(c.imu.bias_offset_deg_per_h) / std::sqrt(3.0)
          : 0.0;
  if (bias_prior_sigma > 0.0) {
    ids.push_back(problem->AddResidualBlock(
        PriorFactor<3>::Create(Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Constant(bias_prior_sigma)),
        nullptr, sb.bias.data()));
  }
  if (sb.bias_nodes.empty()) return;
  const double sigma_gm = k * GaussMarkovSigmaPerBiasInstability() *
                          DegPerHToRadPerS(c.imu.bias_instability_deg_per_h);
  ids.push_back(problem->AddResidualBlock(
      GaussMarkovStartFactor::Create(sigma_gm), nullptr,
      sb.bias_nodes[0].data(), sb.bias.data()));
  for (std::size_t j = 0; j + 1 < sb.bias_nodes.size(); ++j) {
    ids.push_back(problem->AddResidualBlock(
        GaussMarkovBiasFactor::Create(DiscreteGaussMarkov(
            sigma_gm, c.imu.bias_correlation_time_s,
            sb.node_t_s[j + 1] - sb.node_t_s[j])),
        nullptr, sb.bias_nodes[j].data(), sb.bias_nodes[j + 1].data(),
        sb.bias.data()));
  }
}

// Gyro residuals of the pre-integrated intervals (static chunks and ride
// intervals) and the levelling residual of each rest.
void AddImuResiduals(const CampaignData& c, const BatchOptions& opt,
                     const Spec& spec, ceres::Problem* problem,
                     SetBlocks* sbp, Adjustment* adj) {
  SetBlocks& sb = *sbp;
  const SetData& s = *sb.data;
  auto& ids = adj->residual_ids;
  const double arw =
      spec.ImuSigmaScale() *
      ArwDegPerHPerSqrtHzToRadPerSqrtS(c.imu.arw_deg_per_h_per_sqrt_hz);
  const double accel_noise =
      MgToMPerS2(c.imu.accel_noise_mg_per_sqrt_hz > 0
                     ? c.imu.accel_noise_mg_per_sqrt_hz
                     : opt.default_accel_noise_mg_per_sqrt_hz);
  const double accel_bias =
      MgToMPerS2(c.imu.accel_bias_mg > 0 ? c.imu.accel_bias_mg
                                         : opt.default_accel_bias_mg);
  for (std::size_t k = 0; k < sb.pre.size(); ++k) {
    const PreintegratedRotation* pre = &sb.pre[k];
    const double sigma = arw * std::sqrt(pre->dt_s);
    const auto [from, to] = sb.pre_states[k];
    const Eigen::Vector3d& omega_in_n = sb.pre_omega_in_n[k];
    if (ceres::ResidualBlockId settled = AddSettleGyro(
            &sb, k, sigma, adj->scale.data(), problem)) {
      ids.push_back(settled);  // a settled rest (settle.h)
    } else if (from == to) {
      ids.push_back(problem->AddResidualBlock(
          GyroStaticFactor::Create(pre, omega_in_n, sigma), nullptr,
          sb.q[from].data(), sb.BiasOf(k), adj->scale.data()));
    } else {
      ids.push_back(problem->AddResidualBlock(
          GyroBetweenFactor::Create(pre, omega_in_n, sigma), nullptr,
          sb.q[from].data(), sb.q[to].data(), sb.BiasOf(k),
          adj->scale.data()));
    }
  }
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const StaticPeriod& sp = s.static_periods[p];
    const Eigen::Vector3d f = MeanAccel(s, sp);
    const double T = static_cast<double>(sp.end - sp.begin) / s.rate_hz;
    const double sigma_tilt =
        spec.ImuSigmaScale() *
        std::sqrt(accel_noise * accel_noise / T + accel_bias * accel_bias) /
        f.norm();
    ceres::ResidualBlockId id = AddSettleLevelling(
        &sb, static_cast<int>(p), f, sigma_tilt, problem);
    if (id == nullptr) {
      id = problem->AddResidualBlock(StaticAccelFactor::Create(f, sigma_tilt),
                                     nullptr, sb.q[sb.period_state[p]].data());
    }
    ids.push_back(id);
  }
}

// The AC residuals of the readings in use (Huber loss when asked).
void AddAcResiduals(const CampaignData& c, const BatchOptions& opt,
                    const Spec& spec, ceres::Problem* problem, SetBlocks* sbp,
                    Adjustment* adj) {
  SetBlocks& sb = *sbp;
  const SetData& s = *sb.data;
  for (std::size_t k = 0; k < s.ac.size(); ++k) {
    if (!spec.Used(sb.set_index, static_cast<int>(k))) continue;
    const AcObservation& a = s.ac[k];
    double* o = spec.per_occupation
                    ? &adj->occupation.at({sb.set_index, a.period})
                    : &adj->station_values.at(a.station);
    ceres::LossFunction* loss =
        opt.huber_ac_k > 0.0 ? new ceres::HuberLoss(opt.huber_ac_k) : nullptr;
    AcRef ref;
    ref.set = sb.set_index;
    ref.index = static_cast<int>(k);
    ref.orientation = o;
    ref.station = a.station;
    const double sigma_scale = spec.AcSigmaScale(a.station);
    adj->ac_sigma_scale[a.station] = sigma_scale;
    ref.id = AddSettleAc(&sb, k, c.ac_sigma_rad * sigma_scale, &adj->delta,
                         &adj->epsilon, o, loss, problem);
    if (ref.id == nullptr) {
      ref.id = problem->AddResidualBlock(
          AcFactor::Create(a.hz_rad, a.v_rad, c.ac_sigma_rad * sigma_scale),
          loss, sb.q[sb.ac_state[k]].data(), &adj->delta, &adj->epsilon, o);
    }
    adj->residual_ids.push_back(ref.id);
    adj->ac.push_back(ref);
  }
}

}  // namespace

void AddParameterBlocks(const CampaignData& c, const Spec& spec,
                        ceres::Problem* problem, Adjustment* adj) {
  adj->params.Clear();
  BlockAdder add(problem, adj);
  add.Add(&adj->delta, 1, "delta", true, !spec.estimate_delta, nullptr, -1,
          Tag(ParameterKind::kDelta));
  add.Add(&adj->epsilon, 1, "epsilon", true, !spec.estimate_epsilon, nullptr,
          -1, Tag(ParameterKind::kEpsilon));
  AddScaleBlock(spec, &add, adj);
  AddOrientationBlocks(c, spec, problem, &add, adj);
  for (auto& sbp : adj->sets) AddSetBlocks(&add, sbp.get());
}

void AddResidualBlocks(const CampaignData& c, const BatchOptions& opt,
                       const Spec& spec, ceres::Problem* problem,
                       Adjustment* adj) {
  AddCalibrationPriors(spec, problem, adj);
  for (auto& sbp : adj->sets) {
    AddBiasResiduals(c, spec, problem, sbp.get(), adj);
    AddImuResiduals(c, opt, spec, problem, sbp.get(), adj);
    AddAcResiduals(c, opt, spec, problem, sbp.get(), adj);
  }
}

}  // namespace detail
}  // namespace batch
}  // namespace azt
