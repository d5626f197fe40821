// The batch's settle model (settle.h).
#include "estimator/batch/settle.h"

#include <algorithm>
#include <cmath>

#include "estimator/batch/factors/settle_factor.h"
#include "estimator/batch/preintegration.h"
#include "models/conventions.h"

namespace azt {
namespace batch {
namespace detail {
namespace {

// Below this the settle term is rounding (1e-12 of theta): the plain
// residual applies.
constexpr double kSettleNegligibleG = 1e-12;

bool StartMoved(const std::vector<KnotMove>& moves, int set, int period) {
  for (const KnotMove& k : moves)
    if (k.set_index == set && k.period == period && k.at_start) return true;
  return false;
}

// The settle block of the rest whose state is `state`, -1 when none.
int SettleOfState(const SetBlocks& sb, int state) {
  for (std::size_t p = 0; p < sb.period_state.size(); ++p) {
    if (sb.period_state[p] == state) {
      return p < sb.period_settle.size() ? sb.period_settle[p] : -1;
    }
  }
  return -1;
}

// The settle angle to start the solve from (the pair theta, tau is
// nonlinear; from theta = 0 the derivative in tau vanishes): minus the
// rate integrated over the rest from its start, less the mean rate of its
// second half, where the settle has died out (bias and earth rate), in
// body axes. Its error, the angle random walk over the rest (a few mgon),
// is well inside the solve's range.
Eigen::Vector3d StartingSettleAngle(const SetData& set,
                                    const StaticPeriod& q) {
  const std::size_t mid = q.begin + (q.end - q.begin) / 2;
  Eigen::Vector3d late_c = Eigen::Vector3d::Zero();
  for (std::size_t i = mid; i < q.end; ++i)
    late_c += set.samples[i].omega_ib_c_rad_s;
  late_c /= static_cast<double>(q.end - mid);
  Eigen::Vector3d turned_c = Eigen::Vector3d::Zero();
  for (std::size_t i = q.begin; i < q.end; ++i)
    turned_c += (set.samples[i].omega_ib_c_rad_s - late_c) *
                SampleDtS(set.samples, i, set.rate_hz);
  return -(CaseToBody() * turned_c);
}

}  // namespace

std::vector<RestSettle> PlanSettles(const std::vector<KnotMove>& moves,
                                    CampaignData* data) {
  std::vector<RestSettle> out;
  for (std::size_t si = 0; si < data->sets.size(); ++si) {
    SetData& set = data->sets[si];
    for (std::size_t p = 1; p < set.static_periods.size(); ++p) {
      StaticPeriod& q = set.static_periods[p];
      const StaticPeriod& before = set.static_periods[p - 1];
      if (!(q.settle_tau_s > 0.0) || q.settle_modelled) continue;
      // A ride of at least one sample interval before the settle.
      if (q.settle_begin >= q.begin || q.settle_begin <= before.end) continue;
      if (q.end > set.samples.size() || q.end <= q.begin) continue;
      if (StartMoved(moves, static_cast<int>(si), static_cast<int>(p)))
        continue;
      const double t0 = set.samples[q.settle_begin].time_s;
      const double t_end = set.samples[q.end - 1].time_s;
      if (std::exp(-(t_end - t0) / q.settle_tau_s) > kSettleGoneG) continue;
      RestSettle r;
      r.set = set.name;
      r.set_index = static_cast<int>(si);
      r.period = static_cast<int>(p);
      r.begin = q.settle_begin;
      r.t0_s = t0;
      r.detected_t0_s = q.t0_s;
      r.tau_s = q.settle_tau_s;
      out.push_back(r);
      q.begin = q.settle_begin;
      q.t0_s = t0;
      q.settle_modelled = true;
      q.settle_theta_b_rad = StartingSettleAngle(set, q);
    }
  }
  return out;
}

void BuildSettleBlocks(SetBlocks* sb) {
  const SetData& s = *sb->data;
  sb->period_settle.assign(s.static_periods.size(), -1);
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const StaticPeriod& q = s.static_periods[p];
    if (!q.settle_modelled || !(q.settle_tau_s > 0.0)) continue;
    sb->period_settle[p] = static_cast<int>(sb->settle_theta.size());
    sb->settle_theta.push_back({q.settle_theta_b_rad.x(),
                                q.settle_theta_b_rad.y(),
                                q.settle_theta_b_rad.z()});
    sb->settle_t0_s.push_back(s.samples[q.begin].time_s);
    sb->settle_tau_s.push_back(q.settle_tau_s);
  }
}

ceres::ResidualBlockId AddSettleGyro(SetBlocks* sbp, std::size_t k,
                                     double sigma_rad, double* scale,
                                     ceres::Problem* problem) {
  SetBlocks& sb = *sbp;
  if (sb.settle_theta.empty()) return nullptr;
  const PreintegratedRotation* pre = &sb.pre[k];
  const auto [from, to] = sb.pre_states[k];
  const int block = SettleOfState(sb, to);
  if (block < 0) return nullptr;
  const double t_a = sb.data->samples[pre->begin].time_s;
  const double s_a = std::max(0.0, t_a - sb.settle_t0_s[block]);
  const double s_b = std::max(0.0, t_a + pre->dt_s - sb.settle_t0_s[block]);
  double* theta = sb.settle_theta[block].data();
  double* tau = &sb.settle_tau_s[block];
  if (from == to) {
    if (sb.SettleG(block, t_a) < kSettleNegligibleG) return nullptr;
    return problem->AddResidualBlock(
        GyroSettleStaticFactor::Create(pre, sb.pre_omega_in_n[k], sigma_rad,
                                       s_a, s_b),
        nullptr, sb.q[from].data(), theta, tau, sb.BiasOf(k), scale);
  }
  // The ride's interval into the settled rest (it ends at t0: s_b = 0).
  return problem->AddResidualBlock(
      GyroIntoSettleFactor::Create(pre, sb.pre_omega_in_n[k], sigma_rad, s_b),
      nullptr, sb.q[from].data(), sb.q[to].data(), theta, tau, sb.BiasOf(k),
      scale);
}

ceres::ResidualBlockId AddSettleLevelling(SetBlocks* sbp, int p,
                                          const Eigen::Vector3d& f_mean_c,
                                          double sigma_tilt_rad,
                                          ceres::Problem* problem) {
  SetBlocks& sb = *sbp;
  if (sb.period_settle.empty() || sb.period_settle[p] < 0) return nullptr;
  const int block = sb.period_settle[p];
  const SetData& s = *sb.data;
  const StaticPeriod& q = s.static_periods[p];
  double g_sum = 0.0;
  for (std::size_t i = q.begin; i < q.end; ++i)
    g_sum += sb.SettleG(block, s.samples[i].time_s);
  const double g_mean = g_sum / static_cast<double>(q.end - q.begin);
  return problem->AddResidualBlock(
      StaticAccelSettleFactor::Create(f_mean_c, sigma_tilt_rad, g_mean),
      nullptr, sb.q[sb.period_state[p]].data(),
      sb.settle_theta[block].data());
}

ceres::ResidualBlockId AddSettleAc(SetBlocks* sbp, std::size_t k,
                                   double sigma_rad, double* delta,
                                   double* epsilon, double* orientation,
                                   ceres::LossFunction* loss,
                                   ceres::Problem* problem) {
  SetBlocks& sb = *sbp;
  const AcObservation& a = sb.data->ac[k];
  if (sb.period_settle.empty() || a.period < 0) return nullptr;
  const int block = sb.period_settle[a.period];
  if (block < 0 || sb.ac_state[k] != sb.period_state[a.period]) return nullptr;
  if (sb.SettleG(block, a.time_s) < kSettleNegligibleG) return nullptr;
  const double s_r = std::max(0.0, a.time_s - sb.settle_t0_s[block]);
  return problem->AddResidualBlock(
      AcSettleFactor::Create(a.hz_rad, a.v_rad, sigma_rad, s_r), loss,
      sb.q[sb.ac_state[k]].data(), sb.settle_theta[block].data(),
      &sb.settle_tau_s[block], delta, epsilon, orientation);
}

std::vector<RestSettle> ExtractSettles(const Adjustment& adj) {
  std::vector<RestSettle> out;
  for (const auto& sbp : adj.sets) {
    const SetData& s = *sbp->data;
    for (std::size_t p = 0; p < sbp->period_settle.size(); ++p) {
      const int block = sbp->period_settle[p];
      if (block < 0) continue;
      const StaticPeriod& q = s.static_periods[p];
      RestSettle r;
      r.set = s.name;
      r.set_index = sbp->set_index;
      r.period = static_cast<int>(p);
      r.begin = q.begin;
      r.t0_s = sbp->settle_t0_s[block];
      r.tau_s = sbp->settle_tau_s[block];
      r.tau_sigma_s = adj.SigmaOf(&sbp->settle_tau_s[block], 0);
      const auto& th = sbp->settle_theta[block];
      r.theta_b_rad = Eigen::Vector3d(th[0], th[1], th[2]);
      for (int i = 0; i < 3; ++i)
        r.theta_sigma_b_rad(i) = adj.SigmaOf(th.data(), i);
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace detail
}  // namespace batch
}  // namespace azt
