// The settle model of the batch adjustment (internal, see adjustment.h;
// docs/rests.md "The settle in the batch"; residuals in
// factors/settle_factor.h).
//
// Where the motion detection fitted a first-order settle at a rest's start
// (StaticPeriod::settle_begin, settle_tau_s), the batch begins the rest
// where the fit shows the decay first-order and the accelerometers steady
// (about one window after the settle's onset) and gives it a settle block
// theta_b and a time constant tau: attitude
// C_n_b_rest Exp(theta_b exp(-(t - t0) / tau)). The ride's pre-integration
// then ends at t0 instead of some 15 s later, where the settle has died
// out to the detection's 0.17 mgon: the angle random walk of those
// seconds (N_g sqrt(M), ~0.7 mgon) is replaced by the settle angle's own
// sigma from the rest's gyro.
//
// tau is estimated with theta (one per rest, from the detection's fit; a
// nonlinear pair, solved from theta's integral over the rest): the Fisher
// information of the pair over the decay gives sigma_theta = N_g
// sqrt(4 tau) (0.48 mgon at tau = 2 s; N_g sqrt(2 tau) = 0.34 with tau
// known) and sigma_tau = N_g sqrt(8 tau^3) / |theta|. Holding tau at the
// fit instead would leave the fit's tau error out of every sigma (on the
// settle case the spread then exceeded sigma by 3 %) and would have to
// begin the rest where that error no longer matters, ~4 s later.
#ifndef AZT_ESTIMATOR_BATCH_SETTLE_H_
#define AZT_ESTIMATOR_BATCH_SETTLE_H_

#include <ceres/problem.h>

#include <vector>

#include "estimator/batch/adjustment.h"
#include "estimator/rest_check.h"

namespace azt {
namespace batch {
namespace detail {

// g below this counts as the settle having died out: 1e-6 of theta (a few
// 1e-8 rad). A rest is modelled only when g at its end is below it (the
// ride that leaves it then starts from the rest's attitude).
constexpr double kSettleGoneG = 1e-6;


// The rests whose settle the batch models: a fitted settle (tau > 0)
// whose start lies after the previous rest's end, no knot-chain move at
// the rest's start (the detection's start still turned: the fit is in
// doubt) and g <= kSettleGoneG at the rest's end. Begins each of them at
// its settle's start (settle_modelled, theta from the rest's integrated
// rate) in *data and returns them.
std::vector<RestSettle> PlanSettles(const std::vector<KnotMove>& moves,
                                    CampaignData* data);

// The settle blocks of set `sb` (one per modelled rest, theta from the
// period's settle_theta_b_rad, tau from its settle_tau_s) with their t0.
void BuildSettleBlocks(SetBlocks* sb);

// The residuals of a settled rest, or nullptr where the plain ones apply
// (no settle, or g < 1e-12 at the epochs concerned):
//   pre interval k (a static chunk, or the ride's interval into the rest);
ceres::ResidualBlockId AddSettleGyro(SetBlocks* sb, std::size_t k,
                                     double sigma_rad, double* scale,
                                     ceres::Problem* problem);
//   the levelling of period p;
ceres::ResidualBlockId AddSettleLevelling(SetBlocks* sb, int p,
                                          const Eigen::Vector3d& f_mean_c,
                                          double sigma_tilt_rad,
                                          ceres::Problem* problem);
//   AC reading k (its rest's state only, not a knot).
ceres::ResidualBlockId AddSettleAc(SetBlocks* sb, std::size_t k,
                                   double sigma_rad, double* delta,
                                   double* epsilon, double* orientation,
                                   ceres::LossFunction* loss,
                                   ceres::Problem* problem);

// The estimated settles of the adjustment, in set and rest order.
std::vector<RestSettle> ExtractSettles(const Adjustment& adj);

}  // namespace detail
}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_SETTLE_H_
