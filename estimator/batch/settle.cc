// The batch's settle model (settle.h).
#include "estimator/batch/settle.h"

#include <algorithm>
#include <cmath>

#include "estimator/batch/factors/settle_factor.h"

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
      q.settle_theta_b_rad.setZero();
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
  const double g_a = sb.SettleG(block, t_a);
  const double g_b = sb.SettleG(block, t_a + pre->dt_s);
  double* theta = sb.settle_theta[block].data();
  if (from == to) {
    if (g_a < kSettleNegligibleG) return nullptr;
    return problem->AddResidualBlock(
        GyroSettleStaticFactor::Create(pre, sb.pre_omega_in_n[k], sigma_rad,
                                       g_a, g_b),
        nullptr, sb.q[from].data(), theta, sb.BiasOf(k), scale);
  }
  // The ride's interval into the settled rest (it ends at t0: g_b = 1).
  return problem->AddResidualBlock(
      GyroIntoSettleFactor::Create(pre, sb.pre_omega_in_n[k], sigma_rad, g_b),
      nullptr, sb.q[from].data(), sb.q[to].data(), theta, sb.BiasOf(k),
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
  const double g = sb.SettleG(block, a.time_s);
  if (g < kSettleNegligibleG) return nullptr;
  return problem->AddResidualBlock(
      AcSettleFactor::Create(a.hz_rad, a.v_rad, sigma_rad, std::min(g, 1.0)),
      loss, sb.q[sb.ac_state[k]].data(), sb.settle_theta[block].data(), delta,
      epsilon, orientation);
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
